/* navigation.c -- bit-exact C port of runtime/grid.py, runtime/heading.py, runtime/navigation.py.
 *
 * Rules kept throughout (docs/c-generation.md, "Bit-exact navigation"):
 * - the same operations in the same order as the Python, no algebraic rewriting, no accumulated
 *   offsets (step i is computed as i * slope, like the Python);
 * - no fused multiply-add: gcc in ISO mode (-std=c99) does not contract, clang and MSVC are told so
 *   below (a*a + b*b contracted to fma(a, a, b*b) differs in the last bit);
 * - Python int -> float conversions are exact here (|i| < 2^31), so "i * slope" is (double)i * slope;
 * - a float becomes an index only after the check 0 <= f < cells, so (int32_t)f (truncation) equals
 *   Python's int(f) and math.floor(f), and NaN or infinity never reach a cast (that would be UB);
 * - ray scores are int64: Python's ints do not overflow, highest * (reach - summed) may exceed int32.
 */
#include <math.h>
#include <stddef.h>

#include "navigation.h"

#if defined(__clang__)
#pragma STDC FP_CONTRACT OFF
#elif defined(_MSC_VER)
#pragma fp_contract(off)
#endif

/* Python: DEG = math.pi / 180.0 -- the same correctly rounded quotient, folded at compile time. */
#define HC_NAV_DEG (3.141592653589793 / 180.0)
#define HC_NAV_INT32_MAX 2147483647

static void nav_empty(hc_nav_t *nav)
{
    nav->cells = 0;
    nav->n_directions = 2;
    nav->reach = 0;
    nav->max_track_steps = 0;
    nav->cell_size = 1.0;
    nav->offset = 0.0;
    nav->obstacle_cells = 0.0;
    nav->hill_threshold = 0.0;
    nav->ray_min_free = 0;
}

int32_t hc_nav_setup(hc_nav_t *nav, int32_t grid_cells, double cell_size, int32_t n_directions,
                     double search_distance, double obstacle_distance, double hill_threshold)
{
    double reach;
    if (nav == NULL) {
        return HC_NAV_BAD_GRID;
    }
    nav_empty(nav);
    /* "!(x > 0)" also rejects NaN */
    if (grid_cells < 1 || grid_cells > HC_NAV_MAX_CELLS || !(cell_size > 0.0)) {
        return HC_NAV_BAD_GRID;
    }
    if (n_directions < 2) {
        return HC_NAV_BAD_DIRECTIONS;
    }
    /* Python: int(math.floor(float(search_distance) / self.cell_size)) */
    reach = floor(search_distance / cell_size);
    if (!(reach >= 0.0 && reach <= (double)HC_NAV_MAX_REACH)) {
        return HC_NAV_BAD_REACH;
    }
    nav->cells = grid_cells;
    nav->n_directions = n_directions;
    nav->reach = (int32_t)reach;
    nav->max_track_steps = 4 * grid_cells;
    nav->cell_size = cell_size;
    nav->offset = (double)grid_cells * 0.5;
    nav->obstacle_cells = obstacle_distance / cell_size;
    nav->hill_threshold = hill_threshold;
    return HC_NAV_OK;
}

int32_t hc_nav_set_ray_min_free(hc_nav_t *nav, int32_t min_free)
{
    if (nav == NULL || min_free < 0 || min_free > HC_NAV_MAX_REACH) {
        return HC_NAV_BAD_REACH;
    }
    nav->ray_min_free = min_free;
    return HC_NAV_OK;
}

void hc_nav_reset(const hc_nav_t *nav, int32_t *grid)
{
    int32_t i;
    if (nav == NULL || grid == NULL) {
        return;
    }
    for (i = 0; i < nav->cells * nav->cells; ++i) {
        grid[i] = 0;
    }
}

/* runtime.grid.x_major: decided in degrees with fmod/fabs (exact), 45 deg counts as x-major. */
static int nav_x_major(double heading_deg)
{
    double f = fmod(fabs(heading_deg), 180.0);
    if (f > 90.0) {
        f = 180.0 - f;
    }
    return f <= 45.0;
}

int32_t hc_nav_index(const hc_nav_t *nav, double c)
{
    double f = c + nav->offset;
    /* Python: "if not (0.0 <= f < self.cells)"; the int compares exactly as a double */
    if (!(0.0 <= f && f < (double)nav->cells)) {
        return -1;
    }
    return (int32_t)f;
}

int32_t hc_nav_read(const hc_nav_t *nav, const int32_t *grid, double x, double y)
{
    int32_t ix = hc_nav_index(nav, x);
    int32_t iy = hc_nav_index(nav, y);
    if (ix < 0 || iy < 0) {
        return HC_NAV_OBSTACLE;
    }
    return grid[ix * nav->cells + iy];
}

int32_t hc_nav_highest(const hc_nav_t *nav, const int32_t *grid)
{
    /* four running maxima (the same maximum in any order): one chain of compares through every cell
     * made this scan of the 26 000-cell grid a few percent of a whole simulated mission */
    int32_t b0 = 0, b1 = 0, b2 = 0, b3 = 0;
    const int32_t n = nav->cells * nav->cells;
    int32_t i = 0;
    for (; i + 4 <= n; i += 4) {
        b0 = grid[i] > b0 ? grid[i] : b0;
        b1 = grid[i + 1] > b1 ? grid[i + 1] : b1;
        b2 = grid[i + 2] > b2 ? grid[i + 2] : b2;
        b3 = grid[i + 3] > b3 ? grid[i + 3] : b3;
    }
    for (; i < n; ++i) {
        b0 = grid[i] > b0 ? grid[i] : b0;
    }
    b0 = b1 > b0 ? b1 : b0;
    b2 = b3 > b2 ? b3 : b2;
    return b2 > b0 ? b2 : b0;
}

/* NavigationGrid.visit: increment unless an obstacle (never over -1) or saturated at INT32_MAX. */
static int nav_visit(const hc_nav_t *nav, int32_t *grid, double x, double y)
{
    int32_t ix = hc_nav_index(nav, x);
    int32_t iy = hc_nav_index(nav, y);
    int32_t v;
    if (ix < 0 || iy < 0) {
        return 0;
    }
    v = grid[ix * nav->cells + iy];
    if (v == HC_NAV_OBSTACLE || v >= HC_NAV_INT32_MAX) {
        return 0;
    }
    grid[ix * nav->cells + iy] = v + 1;
    return 1;
}

int32_t hc_nav_mark_track(const hc_nav_t *nav, int32_t *grid, double x0, double y0, double heading_deg,
                          double distance_mm)
{
    double a = heading_deg * HC_NAV_DEG;
    double c = cos(a);
    double s = sin(a);
    double along = fabs(distance_mm) / nav->cell_size;
    double steps;
    double slope;
    double sign;
    double last_x = x0;
    double last_y = y0;
    int32_t marked = 0;
    int32_t i = 0;
    if (nav_x_major(heading_deg)) {
        steps = along * fabs(c);
        sign = c > 0.0 ? 1.0 : -1.0; /* -0.0 > 0.0 is false in both languages */
        slope = s / fabs(c);
        for (i = 0; (double)i < steps && i < nav->max_track_steps; ++i) {
            marked += nav_visit(nav, grid, x0 + (double)i * sign, y0 + (double)i * slope);
        }
        last_x = x0 + (double)(i - 1) * sign;
        last_y = y0 + (double)(i - 1) * slope;
    } else {
        steps = along * fabs(s);
        sign = s > 0.0 ? 1.0 : -1.0;
        slope = c / fabs(s);
        for (i = 0; (double)i < steps && i < nav->max_track_steps; ++i) {
            marked += nav_visit(nav, grid, x0 + (double)i * slope, y0 + (double)i * sign);
        }
        last_x = x0 + (double)(i - 1) * slope;
        last_y = y0 + (double)(i - 1) * sign;
    }
    /* the end cell when the steps stopped short of it (runtime/grid.py) */
    if (i > 0) {
        double end_x = x0 + along * c;
        double end_y = y0 + along * s;
        if (hc_nav_index(nav, end_x) != hc_nav_index(nav, last_x)
            || hc_nav_index(nav, end_y) != hc_nav_index(nav, last_y)) {
            marked += nav_visit(nav, grid, end_x, end_y);
        }
    }
    return marked;
}

/* NavigationGrid.cell_centre: centre of the cell holding c (c itself off the grid). */
static double nav_cell_centre(const hc_nav_t *nav, double c)
{
    int32_t i = hc_nav_index(nav, c);
    return i < 0 ? c : ((double)i + 0.5) - nav->offset;
}

int32_t hc_nav_mark_obstacle(const hc_nav_t *nav, int32_t *grid, double x, double y, double heading_deg)
{
    /* step k of the ray from the centre of the robot's cell (runtime/navigation.py) */
    double a = heading_deg * HC_NAV_DEG;
    double c = cos(a);
    double s = sin(a);
    double cx = nav_cell_centre(nav, x);
    double cy = nav_cell_centre(nav, y);
    double k;
    double ox;
    double oy;
    int32_t ix;
    int32_t iy;
    if (nav_x_major(heading_deg)) {
        k = floor(nav->obstacle_cells * fabs(c) + 0.5);
        k = k > 1.0 ? k : 1.0;
        ox = cx + k * (c > 0.0 ? 1.0 : -1.0);
        oy = cy + k * (s / fabs(c));
    } else {
        k = floor(nav->obstacle_cells * fabs(s) + 0.5);
        k = k > 1.0 ? k : 1.0;
        ox = cx + k * (c / fabs(s));
        oy = cy + k * (s > 0.0 ? 1.0 : -1.0);
    }
    ix = hc_nav_index(nav, ox);
    iy = hc_nav_index(nav, oy);
    if (ix < 0 || iy < 0) {
        return 0;
    }
    grid[ix * nav->cells + iy] = HC_NAV_OBSTACLE;
    return 1;
}

double hc_nav_wrap180(double a)
{
    /* math.fmod(a, 360.0) is C fmod for finite a (Python raises for a = +-inf, C returns NaN) */
    double r = fmod(a, 360.0);
    if (r > 180.0) {
        r -= 360.0;
    } else if (r <= -180.0) {
        r += 360.0;
    }
    return r;
}

int32_t hc_nav_turn_direction(double target_deg, double current_deg)
{
    return hc_nav_wrap180(target_deg - current_deg) >= 0.0 ? 1 : -1;
}

int32_t hc_nav_direction_index(double heading_deg, int32_t n)
{
    double step = 360.0 / (double)n;
    double b = fmod(heading_deg, 360.0);
    double k;
    if (b < 0.0) {
        b += 360.0;
    }
    /* b in [0, 360] so k in [0, n]: the cast is in range (NaN cannot occur for finite headings) */
    k = floor(b / step + 0.5);
    if (!(k >= 0.0 && k <= (double)n)) {
        return 0;
    }
    return (int32_t)k >= n ? (int32_t)k - n : (int32_t)k;
}

int32_t hc_nav_is_grid_heading(const hc_nav_t *nav, double heading_deg)
{
    int32_t k = hc_nav_direction_index(heading_deg, nav->n_directions);
    return fabs(hc_nav_wrap180(heading_deg - (double)k * (360.0 / (double)nav->n_directions))) <= 1e-6;
}

int64_t hc_nav_ray_score(const hc_nav_t *nav, const int32_t *grid, double x, double y, double heading_deg,
                         int32_t reach, int32_t highest)
{
    double a = heading_deg * HC_NAV_DEG;
    double c = cos(a);
    double s = sin(a);
    double sign;
    double slope;
    int64_t total = 0;
    int32_t summed = 0;
    int32_t i;
    int32_t v;
    if (nav_x_major(heading_deg)) {
        sign = c > 0.0 ? 1.0 : -1.0;
        slope = s / fabs(c);
        for (i = 1; i <= reach; ++i) {
            v = hc_nav_read(nav, grid, x + (double)i * sign, y + (double)i * slope);
            if (v == HC_NAV_OBSTACLE) {
                break;
            }
            total += v;
            summed += 1;
        }
    } else {
        sign = s > 0.0 ? 1.0 : -1.0;
        slope = c / fabs(s);
        for (i = 1; i <= reach; ++i) {
            v = hc_nav_read(nav, grid, x + (double)i * slope, y + (double)i * sign);
            if (v == HC_NAV_OBSTACLE) {
                break;
            }
            total += v;
            summed += 1;
        }
    }
    if (nav->ray_min_free > 0) {
        if (summed < nav->ray_min_free) {
            return 2 * (int64_t)highest * (int64_t)reach + (int64_t)(reach - summed);
        }
        /* Python: (total * reach) // summed, exact; here split as q * reach + (r * reach) / summed
         * (total = q * summed + r, q <= highest) so no product leaves int64 */
        return (total / summed) * (int64_t)reach + ((total % summed) * (int64_t)reach) / summed;
    }
    if (summed < reach) {
        total += (int64_t)highest * (int64_t)(reach - summed);
    }
    return total;
}

double hc_nav_choose_heading(const hc_nav_t *nav, const int32_t *grid, double x, double y,
                             double blocked_heading_deg)
{
    int32_t n = nav->n_directions;
    double step = 360.0 / (double)n;
    int32_t skipped = hc_nav_direction_index(blocked_heading_deg, n);
    int32_t highest = hc_nav_highest(nav, grid);
    int32_t best_k = -1;
    int64_t best_score = 0;
    double best_away = 0.0;
    int32_t k;
    /* rays start at the centre of the robot's cell (runtime/navigation.py) */
    x = nav_cell_centre(nav, x);
    y = nav_cell_centre(nav, y);
    for (k = 0; k < n; ++k) {
        double heading;
        int64_t score;
        double away;
        int better;
        if (k == skipped) {
            continue;
        }
        heading = (double)k * step;
        score = hc_nav_ray_score(nav, grid, x, y, heading, nav->reach, highest);
        away = hc_nav_wrap180(heading - blocked_heading_deg);
        /* ties: farthest from the blocked heading, then counter-clockwise (runtime/heading.py) */
        if (best_k < 0 || score < best_score) {
            better = 1;
        } else if (score > best_score) {
            better = 0;
        } else if (fabs(away) != fabs(best_away)) {
            better = fabs(away) > fabs(best_away);
        } else {
            better = away > best_away;
        }
        if (better) {
            best_k = k;
            best_score = score;
            best_away = away;
        }
    }
    return hc_nav_wrap180((double)best_k * step);
}

int32_t hc_nav_hill_detected(const hc_nav_t *nav, double ax, double ay)
{
    return ax * ax + ay * ay >= nav->hill_threshold;
}

double hc_nav_advance_x(const hc_nav_t *nav, double x, double heading_deg, double distance_mm)
{
    return x + (distance_mm / nav->cell_size) * cos(heading_deg * HC_NAV_DEG);
}

double hc_nav_advance_y(const hc_nav_t *nav, double y, double heading_deg, double distance_mm)
{
    return y + (distance_mm / nav->cell_size) * sin(heading_deg * HC_NAV_DEG);
}
