/* hc_python_ops.h -- Python's operator semantics in C99, for the generated statechart code.
 * A static file of the generator (generator/engine/, copied beside every generated core; not a template).
 * docs/c-generation.md gives the translation rules.
 *
 * Python ints are unbounded, these are int64_t. Where Python raises (division by zero, float -> int of
 * NaN/inf), these return 0: the chart's Python code would stop with an exception, the C carries on. */
#ifndef HC_PYTHON_OPS_H
#define HC_PYTHON_OPS_H

#include <math.h>
#include <stdint.h>

/* CPython: degToRad = Py_MATH_PI / 180.0, radToDeg = 180.0 / Py_MATH_PI (folded the same way). */
#define HC_DEG_TO_RAD (3.141592653589793 / 180.0)
#define HC_RAD_TO_DEG (180.0 / 3.141592653589793)

/* a // b on ints: floor division (C's / truncates toward zero). */
static inline int64_t hc_floordiv_i(int64_t a, int64_t b)
{
    int64_t q;
    if (b == 0 || (a == INT64_MIN && b == -1)) {
        return 0;
    }
    q = a / b;
    if (a % b != 0 && ((a < 0) != (b < 0))) {
        q -= 1;
    }
    return q;
}

/* a % b on ints: the result has the sign of b. */
static inline int64_t hc_mod_i(int64_t a, int64_t b)
{
    int64_t r;
    if (b == 0 || b == -1) {
        return 0;
    }
    r = a % b;
    if (r != 0 && ((r < 0) != (b < 0))) {
        r += b;
    }
    return r;
}

/* a % b on floats: CPython's float_rem. */
static inline double hc_mod_d(double a, double b)
{
    double mod;
    if (b == 0.0) {
        return 0.0;
    }
    mod = fmod(a, b);
    if (mod != 0.0) {
        if ((b < 0.0) != (mod < 0.0)) {
            mod += b;
        }
    } else {
        mod = copysign(0.0, b);
    }
    return mod;
}

/* a // b on floats: CPython's _float_div_mod (floordiv part). */
static inline double hc_floordiv_d(double a, double b)
{
    double mod, div, floordiv;
    if (b == 0.0) {
        return 0.0;
    }
    mod = fmod(a, b);
    div = (a - mod) / b;
    if (mod != 0.0) {
        if ((b < 0.0) != (mod < 0.0)) {
            div -= 1.0;
        }
    }
    if (div != 0.0) {
        floordiv = floor(div);
        if (div - floordiv > 0.5) {
            floordiv += 1.0;
        }
    } else {
        floordiv = copysign(0.0, a / b);
    }
    return floordiv;
}

/* abs() of an int. */
static inline int64_t hc_abs_i(int64_t a)
{
    return (a < 0 && a != INT64_MIN) ? -a : a;
}

/* min()/max(): Python keeps the first extreme (min(a, b) is b only if b < a), also with NaN. */
static inline int64_t hc_min_i(int64_t a, int64_t b) { return (b < a) ? b : a; }
static inline int64_t hc_max_i(int64_t a, int64_t b) { return (b > a) ? b : a; }
static inline double hc_min_d(double a, double b) { return (b < a) ? b : a; }
static inline double hc_max_d(double a, double b) { return (b > a) ? b : a; }

/* math.floor / math.ceil of a float return an int in Python 3. */
static inline int64_t hc_floor_i(double a)
{
    double f = floor(a);
    return (f >= -9223372036854775808.0 && f < 9223372036854775808.0) ? (int64_t)f : 0;
}

static inline int64_t hc_ceil_i(double a)
{
    double f = ceil(a);
    return (f >= -9223372036854775808.0 && f < 9223372036854775808.0) ? (int64_t)f : 0;
}

#endif /* HC_PYTHON_OPS_H */
