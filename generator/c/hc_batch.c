/* hc_batch.c -- many controller instances in one caller-owned buffer (the simulator's batch mode). */
#include <stddef.h>

#include "hc_platform.h"
#include "hc_core.h"

/* C99 has no alignof: the offset of a member placed after one char is its alignment. */
typedef struct {
    char c;
    hc_controller_t x;
} hc_alignment_probe;

int32_t hc_controller_size(void)
{
    return (int32_t)sizeof(hc_controller_t);
}

int32_t hc_controller_alignment(void)
{
    return (int32_t)offsetof(hc_alignment_probe, x);
}

void hc_init_batch(hc_controller_t *cs, int32_t n)
{
    int32_t i;
    if (cs == NULL) {
        return;
    }
    for (i = 0; i < n; ++i) {
        hc_init(&cs[i]);
    }
}

int32_t hc_step_batch(hc_controller_t *cs, const hc_inputs_t *in, const uint8_t *active,
                      hc_outputs_t *out, int32_t n)
{
    int32_t i;
    if (cs == NULL || in == NULL || out == NULL || n < 0) {
        return HC_ERR_ARGUMENT;
    }
    for (i = 0; i < n; ++i) {
        if (active == NULL || active[i] != 0) {
            hc_step(&cs[i], &in[i], &out[i]);
        }
    }
    return HC_OK;
}
