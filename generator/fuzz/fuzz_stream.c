/* fuzz_stream.c -- libFuzzer harness for the CyberSim DLL entry (SPEC §4, §7: never crashes).
 *
 * Each input is used three ways: as a raw stream of any size (reaches every error path), as the data
 * bytes of a well-formed frame plus fuzzed odometry and accelerometer (reaches the controller core),
 * and with null pointers / a bad accelerometer size. Any status outside 0..6, a rejected well-formed
 * frame, or a sanitizer report is a finding. */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "irobotNavigationStatechartSimulation.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    uint8_t frame[HC_FRAME_SIZE];
    double accel[3] = {0.0, 0.0, 1.0};
    int32_t odometry[2] = {0, 0};
    int16_t right = 0;
    int16_t left = 0;
    int32_t status;
    unsigned sum = 0u;
    size_t i;
    const int32_t n = size > (size_t)INT32_MAX ? INT32_MAX : (int32_t)size;

    status = irobotNavigationStatechartSimulation(0, 0, data, n, accel, 3, &right, &left);
    if (status < HC_OK || status > HC_ERR_CHECKSUM) {
        abort();
    }
    if (size >= HC_FRAME_SIZE - 4) {
        const size_t rest = size - (HC_FRAME_SIZE - 4);
        frame[0] = HC_FRAME_HEADER;
        frame[1] = HC_FRAME_COUNT;
        frame[2] = HC_FRAME_PACKET_ID;
        memcpy(&frame[3], data, HC_FRAME_SIZE - 4);
        for (i = 0; i < HC_FRAME_SIZE - 1; ++i) {
            sum += frame[i];
        }
        frame[HC_FRAME_SIZE - 1] = (uint8_t)((256u - (sum & 0xFFu)) & 0xFFu);
        if (rest >= sizeof odometry) {
            memcpy(odometry, data + (HC_FRAME_SIZE - 4), sizeof odometry);
        }
        if (rest >= sizeof odometry + sizeof accel) {
            memcpy(accel, data + (HC_FRAME_SIZE - 4) + sizeof odometry, sizeof accel);
        }
        status = irobotNavigationStatechartSimulation(odometry[0], odometry[1], frame, HC_FRAME_SIZE,
                                                      accel, 3, &right, &left);
        if (status != HC_OK) {
            abort();
        }
    }
    if (irobotNavigationStatechartSimulation(0, 0, NULL, HC_FRAME_SIZE, accel, 3, &right, &left) != 1
        || irobotNavigationStatechartSimulation(0, 0, data, n, NULL, 3, &right, &left) != 1
        || irobotNavigationStatechartSimulation(0, 0, data, n, accel, 2, &right, &left) != 1
        || irobotNavigationStatechartSimulation(0, 0, data, n, accel, 3, NULL, &left) != 1
        || irobotNavigationStatechartSimulation(0, 0, data, n, accel, 3, &right, NULL) != 1) {
        abort();
    }
    return 0;
}
