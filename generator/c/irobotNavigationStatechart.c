/* irobotNavigationStatechart.c -- the lab's controller function (SPEC §4) over one static instance.
 *
 * The lab template keeps its state in static variables inside the function; here that state is one
 * static hc_controller_t, so the same core also runs many instances side by side (hc_step_batch). */
#include <stddef.h>

#include "hc_platform.h"
#include "hc_core.h"

static hc_controller_t hc_instance;
static bool hc_instance_ready = false;

hc_controller_t *hc_static_instance(void)
{
    if (!hc_instance_ready) {
        hc_init(&hc_instance);
        hc_instance_ready = true;
    }
    return &hc_instance;
}

void hc_static_reset(void)
{
    hc_init(&hc_instance);
    hc_instance_ready = true;
}

/* isSimulator is accepted for compatibility; the cores see only the inputs record, so a controller
 * behaves the same in the simulator and on the robot. */
void irobotNavigationStatechart(
    const int32_t netDistance,
    const int32_t netAngle,
    const irobotSensorGroup6_t sensors,
    const accelerometer_t accelAxes,
    const bool isSimulator,
    int16_t * const pRightWheelSpeed,
    int16_t * const pLeftWheelSpeed)
{
    hc_inputs_t in = hc_inputs_from_sensors(netDistance, netAngle, sensors, accelAxes);
    hc_outputs_t out;
    (void)isSimulator;
    hc_step(hc_static_instance(), &in, &out);
    if (pRightWheelSpeed != NULL) {
        *pRightWheelSpeed = out.rightWheelSpeed;
    }
    if (pLeftWheelSpeed != NULL) {
        *pLeftWheelSpeed = out.leftWheelSpeed;
    }
}
