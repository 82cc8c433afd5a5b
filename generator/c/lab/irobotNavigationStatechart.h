/* irobotNavigationStatechart.h -- the controller function of the lab template (SPEC §4). */
#ifndef IROBOT_NAVIGATION_STATECHART_H
#define IROBOT_NAVIGATION_STATECHART_H

#include "irobotSensorTypes.h"

/* Accelerometer reading in g: x forward, y left, z up (thesis 2.1). */
typedef struct {
    double x;
    double y;
    double z;
} accelerometer_t;

/* One control period of the navigation statechart. Note: right wheel before left. */
void irobotNavigationStatechart(
    const int32_t netDistance,            /* mm */
    const int32_t netAngle,               /* deg */
    const irobotSensorGroup6_t sensors,   /* by value */
    const accelerometer_t accelAxes,      /* g */
    const bool isSimulator,
    int16_t * const pRightWheelSpeed,     /* mm/s */
    int16_t * const pLeftWheelSpeed);     /* mm/s */

#endif /* IROBOT_NAVIGATION_STATECHART_H */
