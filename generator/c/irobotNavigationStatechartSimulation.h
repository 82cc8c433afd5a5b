/* irobotNavigationStatechartSimulation.h -- the CyberSim DLL entry point (SPEC §4).
 *
 * CyberSim hands the controller the raw Open Interface stream frame of sensor group 6 (56 bytes), the
 * odometry and the accelerometer; the entry parses the frame and runs irobotNavigationStatechart's
 * controller with isSimulator = true. Returns HC_OK (0) or one of the HC_ERR_* codes of hc_platform.h:
 * 1 null pointer / accelAxesSize != 3, 2 size != 56, 3 header != 19, 4 byte count != 53,
 * 5 packet id != 6, 6 checksum. */
#ifndef IROBOT_NAVIGATION_STATECHART_SIMULATION_H
#define IROBOT_NAVIGATION_STATECHART_SIMULATION_H

#include "hc_platform.h"

HC_API int32_t HC_CALL irobotNavigationStatechartSimulation(
    const int32_t netDistance,
    const int32_t netAngle,
    const uint8_t * const sensorStream,
    const int32_t sensorStreamSize,
    const double * const accelAxes,
    const int32_t accelAxesSize,
    int16_t * const pRightWheelSpeed,
    int16_t * const pLeftWheelSpeed);

#endif /* IROBOT_NAVIGATION_STATECHART_SIMULATION_H */
