/* irobotNavigationStatechartSimulation.c -- Open Interface group 6 stream parser and the CyberSim entry.
 *
 * Frame (SPEC §4): [19][53][6][52 data bytes = packets 7..42][checksum]; the 8-bit sum of all 56 bytes
 * is 0. Multi-byte values are big-endian. Every read is at a constant offset below HC_FRAME_SIZE, and
 * the size is checked first, so no input can make the parser read out of bounds. */
#include <stddef.h>

#include "irobotNavigationStatechartSimulation.h"
#include "hc_core.h"

/* offset of packet 7's byte in the frame; the others follow in packet order */
#define HC_DATA 3

static uint16_t be_u16(const uint8_t *frame, int offset)
{
    return (uint16_t)(((unsigned)frame[offset] << 8) | (unsigned)frame[offset + 1]);
}

/* two's complement without implementation-defined conversions */
static int16_t be_i16(const uint8_t *frame, int offset)
{
    int32_t u = (int32_t)be_u16(frame, offset);
    return (int16_t)(u >= 32768 ? u - 65536 : u);
}

static int8_t s8(uint8_t b)
{
    return (int8_t)(b >= 128u ? (int)b - 256 : (int)b);
}

static bool bit(uint8_t b, unsigned n)
{
    return ((b >> n) & 1u) != 0u;
}

int32_t hc_parse_group6(const uint8_t *frame, int32_t size, irobotSensorGroup6_t *sensors)
{
    uint8_t sum = 0u; /* the check is modulo 256: 8-bit lanes (a wider sum was half of this parser) */
    int i;
    if (frame == NULL || sensors == NULL) {
        return HC_ERR_ARGUMENT;
    }
    if (size != HC_FRAME_SIZE) {
        return HC_ERR_SIZE;
    }
    if (frame[0] != HC_FRAME_HEADER) {
        return HC_ERR_HEADER;
    }
    if (frame[1] != HC_FRAME_COUNT) {
        return HC_ERR_COUNT;
    }
    if (frame[2] != HC_FRAME_PACKET_ID) {
        return HC_ERR_PACKET_ID;
    }
    for (i = 0; i < HC_FRAME_SIZE; ++i) {
        sum = (uint8_t)(sum + frame[i]);
    }
    if (sum != 0u) {
        return HC_ERR_CHECKSUM;
    }
    sensors->bumps_wheelDrops.bumpRight = bit(frame[HC_DATA + 0], 0);        /* 7 */
    sensors->bumps_wheelDrops.bumpLeft = bit(frame[HC_DATA + 0], 1);
    sensors->bumps_wheelDrops.wheeldropRight = bit(frame[HC_DATA + 0], 2);
    sensors->bumps_wheelDrops.wheeldropLeft = bit(frame[HC_DATA + 0], 3);
    sensors->bumps_wheelDrops.wheeldropCaster = bit(frame[HC_DATA + 0], 4);
    sensors->wall = frame[HC_DATA + 1] != 0u;                                 /* 8 */
    sensors->cliffLeft = frame[HC_DATA + 2] != 0u;                            /* 9 */
    sensors->cliffFrontLeft = frame[HC_DATA + 3] != 0u;                       /* 10 */
    sensors->cliffFrontRight = frame[HC_DATA + 4] != 0u;                      /* 11 */
    sensors->cliffRight = frame[HC_DATA + 5] != 0u;                           /* 12 */
    sensors->virtualWall = frame[HC_DATA + 6] != 0u;                          /* 13 */
    sensors->overcurrents = frame[HC_DATA + 7];                               /* 14; 15, 16 unused */
    sensors->infrared = frame[HC_DATA + 10];                                  /* 17 */
    sensors->buttons.play = bit(frame[HC_DATA + 11], 0);                      /* 18 */
    sensors->buttons.advance = bit(frame[HC_DATA + 11], 2);
    sensors->distance = be_i16(frame, HC_DATA + 12);                          /* 19 */
    sensors->angle = be_i16(frame, HC_DATA + 14);                             /* 20 */
    sensors->chargingState = frame[HC_DATA + 16];                             /* 21 */
    sensors->voltage = be_u16(frame, HC_DATA + 17);                           /* 22 */
    sensors->current = be_i16(frame, HC_DATA + 19);                           /* 23 */
    sensors->batteryTemperature = s8(frame[HC_DATA + 21]);                    /* 24 */
    sensors->batteryCharge = be_u16(frame, HC_DATA + 22);                     /* 25 */
    sensors->batteryCapacity = be_u16(frame, HC_DATA + 24);                   /* 26 */
    sensors->wallSignal = be_u16(frame, HC_DATA + 26);                        /* 27 */
    sensors->cliffLeftSignal = be_u16(frame, HC_DATA + 28);                   /* 28 */
    sensors->cliffFrontLeftSignal = be_u16(frame, HC_DATA + 30);              /* 29 */
    sensors->cliffFrontRightSignal = be_u16(frame, HC_DATA + 32);             /* 30 */
    sensors->cliffRightSignal = be_u16(frame, HC_DATA + 34);                  /* 31 */
    sensors->cargoBayDigitalInputs = frame[HC_DATA + 36];                     /* 32 */
    sensors->cargoBayAnalogSignal = be_u16(frame, HC_DATA + 37);              /* 33 */
    sensors->chargingSourcesAvailable = frame[HC_DATA + 39];                  /* 34 */
    sensors->oiMode = frame[HC_DATA + 40];                                    /* 35 */
    sensors->songNumber = frame[HC_DATA + 41];                                /* 36 */
    sensors->songPlaying = frame[HC_DATA + 42];                               /* 37 */
    sensors->numberOfStreamPackets = frame[HC_DATA + 43];                     /* 38 */
    sensors->requestedVelocity = be_i16(frame, HC_DATA + 44);                 /* 39 */
    sensors->requestedRadius = be_i16(frame, HC_DATA + 46);                   /* 40 */
    sensors->requestedRightVelocity = be_i16(frame, HC_DATA + 48);            /* 41 */
    sensors->requestedLeftVelocity = be_i16(frame, HC_DATA + 50);             /* 42 */
    return HC_OK;
}

int32_t hc_decode_stream(const uint8_t *frame, int32_t size, hc_inputs_t *in)
{
    irobotSensorGroup6_t sensors;
    accelerometer_t zero = {0.0, 0.0, 0.0};
    int32_t status;
    if (in == NULL) {
        return HC_ERR_ARGUMENT;
    }
    status = hc_parse_group6(frame, size, &sensors);
    if (status == HC_OK) {
        *in = hc_inputs_from_sensors(0, 0, sensors, zero);
    }
    return status;
}

int32_t hc_simulation_step(hc_controller_t *c, int32_t netDistance, int32_t netAngle,
                           const uint8_t *sensorStream, int32_t sensorStreamSize,
                           const double *accelAxes, int32_t accelAxesSize,
                           int16_t *pRightWheelSpeed, int16_t *pLeftWheelSpeed,
                           hc_outputs_t *out)
{
    irobotSensorGroup6_t sensors;
    accelerometer_t accel;
    hc_inputs_t in;
    hc_outputs_t local;
    int32_t status;
    if (c == NULL || sensorStream == NULL || accelAxes == NULL || accelAxesSize != 3
        || pRightWheelSpeed == NULL || pLeftWheelSpeed == NULL) {
        return HC_ERR_ARGUMENT;
    }
    status = hc_parse_group6(sensorStream, sensorStreamSize, &sensors);
    if (status != HC_OK) {
        *pRightWheelSpeed = 0; /* garbage sensors: stop rather than keep driving */
        *pLeftWheelSpeed = 0;
        return status;
    }
    accel.x = accelAxes[0];
    accel.y = accelAxes[1];
    accel.z = accelAxes[2];
    in = hc_inputs_from_sensors(netDistance, netAngle, sensors, accel);
    hc_step(c, &in, out != NULL ? out : &local);
    *pRightWheelSpeed = (out != NULL ? out : &local)->rightWheelSpeed;
    *pLeftWheelSpeed = (out != NULL ? out : &local)->leftWheelSpeed;
    return HC_OK;
}

int32_t hc_stream_step_batch(hc_controller_t *cs, const hc_inputs_t *in,
                             const uint8_t *frames, const uint8_t *active,
                             hc_outputs_t *out, int32_t *status, int32_t n)
{
    int32_t i;
    int32_t first = HC_OK;
    if (cs == NULL || in == NULL || frames == NULL || out == NULL || status == NULL || n < 0) {
        return HC_ERR_ARGUMENT;
    }
    for (i = 0; i < n; ++i) {
        double accel[3];
        int16_t right = 0;
        int16_t left = 0;
        if (active != NULL && active[i] == 0) {
            status[i] = HC_OK;
            continue;
        }
        accel[0] = in[i].accelX;
        accel[1] = in[i].accelY;
        accel[2] = in[i].accelZ;
        status[i] = hc_simulation_step(&cs[i], in[i].netDistance, in[i].netAngle,
                                       &frames[(size_t)i * HC_FRAME_SIZE], HC_FRAME_SIZE,
                                       accel, 3, &right, &left, &out[i]);
        if (status[i] != HC_OK && first == HC_OK) {
            first = status[i];
        }
    }
    return first;
}

int32_t irobotNavigationStatechartSimulation(
    const int32_t netDistance,
    const int32_t netAngle,
    const uint8_t * const sensorStream,
    const int32_t sensorStreamSize,
    const double * const accelAxes,
    const int32_t accelAxesSize,
    int16_t * const pRightWheelSpeed,
    int16_t * const pLeftWheelSpeed)
{
    /* isSimulator = true is implied: the cores see only the inputs record */
    return hc_simulation_step(hc_static_instance(), netDistance, netAngle, sensorStream, sensorStreamSize,
                              accelAxes, accelAxesSize, pRightWheelSpeed, pLeftWheelSpeed, NULL);
}
