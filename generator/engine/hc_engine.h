/* hc_engine.h -- the chart-independent part of every generated statechart core: event queues, the
 * outbox, the state-tree walks, history memory and the wheel-speed saturation.
 * A static file of the generator (generator/engine/, copied beside every generated core; not a template).
 *
 * Included by hc_statechart.c after hc_core.h, which completes the types used here and defines
 * HC_CHART_EVENTS / HC_CHART_SENDS / HC_CHART_HISTORY / HC_CHART_DEEP_HISTORY / HC_CHART_ORTHOGONAL for
 * the features the chart uses; the chart's tables (parents, children, kinds) are passed as arguments. Every function is
 * static inline, so one the chart does not call costs nothing (docs/c-generation.md, "No dead code"). */
#ifndef HC_ENGINE_H
#define HC_ENGINE_H

#include <stdint.h>
#include <string.h>

#include "hc_core.h"

#define HC_NO_EVENT (-1)

/* what a state is; the generated hc_kind[] table holds one per state */
enum hc_state_kind { HC_BASIC, HC_COMPOUND, HC_ORTHOGONAL, HC_FINAL, HC_SHALLOW_HISTORY, HC_DEEP_HISTORY };

/* a state's entry or exit code, a transition's action (NULL in the tables: no code) */
typedef void (*hc_code_fn)(hc_controller_t *c, const hc_inputs_t *in);
/* a state's transitions for one event: stores the enabled ones, returns how many */
typedef int (*hc_select_fn)(hc_controller_t *c, const hc_inputs_t *in, int16_t event, int16_t *selected);

#ifdef HC_CHART_EVENTS
/* ---- event queues (one internal, served first, and one external) ---------------------------------- */

static inline int32_t hc_queue_push(hc_controller_t *c, hc_event_queue_t *q, const hc_event_t *event)
{
    if (q->count >= HC_EVENT_QUEUE) {
        c->error = (uint8_t)(c->error | HC_CORE_QUEUE_FULL);
        return HC_CORE_QUEUE_FULL;
    }
    q->items[(q->head + q->count) % HC_EVENT_QUEUE] = *event;
    q->count = (uint8_t)(q->count + 1);
    return HC_CORE_OK;
}

/* the event the next macro step considers: the internal queue first (NULL: none) */
static inline const hc_event_t *hc_peek_event(const hc_controller_t *c)
{
    if (c->internal.count > 0) {
        return &c->internal.items[c->internal.head];
    }
    if (c->external.count > 0) {
        return &c->external.items[c->external.head];
    }
    return NULL;
}

static inline void hc_consume_event(hc_controller_t *c)
{
    hc_event_queue_t *q = c->internal.count > 0 ? &c->internal : &c->external;
    if (q->count > 0) {
        q->head = (uint8_t)((q->head + 1) % HC_EVENT_QUEUE);
        q->count = (uint8_t)(q->count - 1);
    }
}
#endif

#ifdef HC_CHART_SENDS
/* send('event', ...): queued as an internal event (served before external ones) and propagated to the
 * listeners: the outbox of the step and the sink of hc_bind() */
static inline void hc_send(hc_controller_t *c, const hc_event_t *event)
{
    (void)hc_queue_push(c, &c->internal, event);
    if (c->n_outbox < HC_OUTBOX) {
        c->outbox[c->n_outbox] = *event;
        c->n_outbox = (uint8_t)(c->n_outbox + 1);
    } else {
        c->error = (uint8_t)(c->error | HC_CORE_OUTBOX_FULL);
    }
    if (c->sink != NULL) {
        c->sink(c->sink_user, event);
    }
}
#endif

/* ---- the state tree --------------------------------------------------------------------------------- */

/* a is a strict ancestor of s (parent[]: the chart's parent table, -1 at the root) */
static inline int hc_is_ancestor(const int16_t *parent, int16_t a, int16_t s)
{
    for (s = parent[s]; s >= 0; s = parent[s]) {
        if (s == a) {
            return 1;
        }
    }
    return 0;
}

/* one of children[first .. end) is active */
static inline int hc_any_active(const uint8_t *active, const int16_t *children, int16_t first, int16_t end)
{
    int16_t k;
    for (k = first; k < end; ++k) {
        if (active[children[k]]) {
            return 1;
        }
    }
    return 0;
}

#ifdef HC_CHART_ORTHOGONAL
/* More than one enabled transition: allowed only when every pair lies in orthogonal regions and none
 * leaves the other's region; else HC_CORE_NONDETERMINISM / HC_CORE_CONFLICT (no step is taken). */
static inline int hc_check_selection(const int16_t *parent, const uint8_t *kind, const int16_t *source,
                                     const int16_t *target, const int16_t *selected, int n)
{
    int i, j, side;
    for (i = 0; i < n; ++i) {
        for (j = i + 1; j < n; ++j) {
            int16_t lca = -1, a;
            for (a = parent[source[selected[i]]]; a >= 0; a = parent[a]) {
                if (hc_is_ancestor(parent, a, source[selected[j]])) {
                    lca = a;
                    break;
                }
            }
            if (lca < 0 || kind[lca] != HC_ORTHOGONAL) {
                return HC_CORE_NONDETERMINISM;
            }
            for (side = 0; side < 2; ++side) {
                const int16_t t = selected[side == 0 ? i : j];
                int16_t last = source[t];
                while (parent[last] != lca) {
                    last = parent[last];
                }
                if (target[t] >= 0 && target[t] != last && !hc_is_ancestor(parent, last, target[t])) {
                    return HC_CORE_CONFLICT;
                }
            }
        }
    }
    return HC_CORE_OK;
}
#endif

/* ---- history memory --------------------------------------------------------------------------------- */

#ifdef HC_CHART_HISTORY
/* shallow history h of a parent with children[first .. end): remember the child active before the step */
static inline void hc_remember_shallow(hc_controller_t *c, int16_t h, const int16_t *children, int16_t first,
                                       int16_t end, const uint8_t *before)
{
    int16_t j;
    for (j = first; j < end; ++j) {
        if (before[children[j]]) {
            c->shallow_memory[h] = children[j];
        }
    }
    c->has_memory[h] = 1;
}
#endif

#ifdef HC_CHART_DEEP_HISTORY
/* deep history h of state s: remember every descendant of s active before the step */
static inline void hc_remember_deep(hc_controller_t *c, int16_t h, int16_t s, const int16_t *parent,
                                    const uint8_t *before)
{
    int16_t j;
    for (j = 0; j < HC_N_STATES; ++j) {
        c->deep_memory[h][j] = (uint8_t)(before[j] && hc_is_ancestor(parent, s, j));
    }
    c->has_memory[h] = 1;
}
#endif

/* ---- outputs ---------------------------------------------------------------------------------------- */

/* a wheel speed as int16_t, saturated (values in range pass unchanged, as through numpy's int16) */
static inline int16_t hc_wheel(int64_t speed)
{
    return (int16_t)(speed < INT16_MIN ? INT16_MIN : speed > INT16_MAX ? INT16_MAX : speed);
}

#endif /* HC_ENGINE_H */
