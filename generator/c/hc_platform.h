/* hc_platform.h -- the contract between the platform layer and a controller core.
 *
 * See README.md in this folder. A core (generated from a statechart, or the test fixture) provides
 * hc_core.h, which completes `struct hc_controller` (all controller state, no globals), and defines the
 * functions marked CORE below. The platform layer (this folder) provides the rest: the lab's
 * irobotNavigationStatechart(), the CyberSim DLL entry with its Open Interface stream parser, and the
 * batch entry used by the Python simulator. */
#ifndef HC_PLATFORM_H
#define HC_PLATFORM_H

#include <stdint.h>

#include "irobotNavigationStatechart.h"
#include "hc_io.h"

/* HC_BUILD_DLL: export the public entry points (SPEC §4: __declspec(dllexport) __cdecl on Windows;
 * default visibility for a -fvisibility=hidden shared object elsewhere). */
#if defined(_WIN32)
#define HC_CALL __cdecl
#if defined(HC_BUILD_DLL)
#define HC_API __declspec(dllexport)
#else
#define HC_API
#endif
#else
#define HC_CALL
#if defined(HC_BUILD_DLL) && (defined(__GNUC__) || defined(__clang__))
#define HC_API __attribute__((visibility("default")))
#else
#define HC_API
#endif
#endif

/* Status codes of hc_parse_group6(), hc_simulation_step() and irobotNavigationStatechartSimulation(). */
#define HC_OK 0
#define HC_ERR_ARGUMENT 1   /* a null pointer, accelAxesSize != 3, or n < 0 */
#define HC_ERR_SIZE 2       /* sensorStreamSize != HC_FRAME_SIZE */
#define HC_ERR_HEADER 3     /* frame[0] != 19 */
#define HC_ERR_COUNT 4      /* frame[1] != 53 */
#define HC_ERR_PACKET_ID 5  /* frame[2] != 6 */
#define HC_ERR_CHECKSUM 6   /* the 8-bit sum of the frame is not 0 */

#define HC_FRAME_SIZE 56
#define HC_FRAME_HEADER 19
#define HC_FRAME_COUNT 53
#define HC_FRAME_PACKET_ID 6

typedef struct hc_controller hc_controller_t;

/* ---- CORE: defined by the controller core ---- */
/* Put a controller into its initial configuration (the lab template starts paused). */
HC_API void HC_CALL hc_init(hc_controller_t *c);
/* One control period: read *in, fill *out completely (wheel speeds, phase, active, fired). */
HC_API void HC_CALL hc_step(hc_controller_t *c, const hc_inputs_t *in, hc_outputs_t *out);
/* Name tables: ids 0..count-1; NULL for any other id. */
HC_API int32_t HC_CALL hc_state_count(void);
HC_API const char *HC_CALL hc_state_name(int32_t id);
HC_API int32_t HC_CALL hc_transition_count(void);
/* "source->target", or "source->" for an internal transition. */
HC_API const char *HC_CALL hc_transition_name(int32_t id);

/* ---- PLATFORM: defined in this folder ---- */
/* hc_batch.c: n instances in one caller-owned buffer (Python allocates it in numpy). */
HC_API int32_t HC_CALL hc_controller_size(void);
HC_API int32_t HC_CALL hc_controller_alignment(void);
HC_API void HC_CALL hc_init_batch(hc_controller_t *cs, int32_t n);
/* Step robots 0..n-1; active may be NULL (all), robots with active[i] == 0 keep out[i] untouched. */
HC_API int32_t HC_CALL hc_step_batch(hc_controller_t *cs, const hc_inputs_t *in, const uint8_t *active,
                                     hc_outputs_t *out, int32_t n);

/* hc_io.c (generated): the lab's arguments as one inputs record. */
hc_inputs_t hc_inputs_from_sensors(const int32_t netDistance, const int32_t netAngle,
                                   const irobotSensorGroup6_t sensors, const accelerometer_t accelAxes);

/* irobotNavigationStatechart.c: the lab function runs on one static instance. */
HC_API hc_controller_t *HC_CALL hc_static_instance(void);
HC_API void HC_CALL hc_static_reset(void);

/* irobotNavigationStatechartSimulation.c: the Open Interface group 6 stream. */
HC_API int32_t HC_CALL hc_parse_group6(const uint8_t *frame, int32_t size, irobotSensorGroup6_t *sensors);
/* Parse a frame straight into an inputs record (odometry and accelerometer zero): a debug entry. */
HC_API int32_t HC_CALL hc_decode_stream(const uint8_t *frame, int32_t size, hc_inputs_t *in);
/* The CyberSim entry on a chosen instance; out may be NULL. On a stream error the wheel speeds are
 * set to 0 (when the pointers are valid) and the controller is not stepped. */
HC_API int32_t HC_CALL hc_simulation_step(hc_controller_t *c, int32_t netDistance, int32_t netAngle,
                                          const uint8_t *sensorStream, int32_t sensorStreamSize,
                                          const double *accelAxes, int32_t accelAxesSize,
                                          int16_t *pRightWheelSpeed, int16_t *pLeftWheelSpeed,
                                          hc_outputs_t *out);
/* Batch of hc_simulation_step over n frames of HC_FRAME_SIZE bytes; odometry and accelerometer come
 * from in[i]; status[i] receives each robot's code; returns the first non-zero code or HC_OK. */
HC_API int32_t HC_CALL hc_stream_step_batch(hc_controller_t *cs, const hc_inputs_t *in,
                                            const uint8_t *frames, const uint8_t *active,
                                            hc_outputs_t *out, int32_t *status, int32_t n);

#endif /* HC_PLATFORM_H */
