/* navigation.h -- the chart navigation functions (runtime/navigation.py) in C, bit for bit.
 *
 * Thesis 3.2.1 (grid), 3.2.2 (choosing a direction), 3.2.3 (hill detection). Every function does the
 * same floating-point operations in the same order as the Python runtime (runtime/grid.py,
 * runtime/heading.py, runtime/navigation.py) and calls the same libm functions, so on one platform the
 * results are identical; docs/c-generation.md lists the points that needed care.
 *
 * Storage: the bound parameters live in an hc_nav_t, the grid values in a caller-owned int32_t array
 * of cells * cells entries, row-major [ix][iy] like the numpy array (index ix * cells + iy). A
 * generated core keeps both inside its controller struct, the array sized by GRID_CELLS at compile
 * time (HC_NAV_GRID_SIZE), so there is no heap and no pointer inside the struct (instances can be
 * copied byte for byte). Every access is checked against nav->cells: a position off the grid reads
 * as an obstacle and is never written. */
#ifndef HC_NAVIGATION_H
#define HC_NAVIGATION_H

#include <stdint.h>

#include "hc_platform.h"

/* Entries of the grid array for GRID_CELLS = cells. */
#define HC_NAV_GRID_SIZE(cells) ((cells) * (cells))

/* Cell value of an obstacle (thesis 3.2.1). */
#define HC_NAV_OBSTACLE (-1)

/* hc_nav_setup() status codes */
#define HC_NAV_OK 0
#define HC_NAV_BAD_GRID 1       /* grid_cells < 1 or > HC_NAV_MAX_CELLS, or cell_size not > 0 */
#define HC_NAV_BAD_DIRECTIONS 2 /* n_directions < 2 */
#define HC_NAV_BAD_REACH 3      /* floor(search_distance / cell_size) outside [0, HC_NAV_MAX_REACH] */

/* Defaults of runtime.navigation.Navigation: a chart that does not declare a bound parameter (because
 * the functions it calls never read it) gets these, in sismic and in C alike. */
#define HC_NAV_DEFAULT_GRID_CELLS 161
#define HC_NAV_DEFAULT_CELL_SIZE 350.0
#define HC_NAV_DEFAULT_N_DIRECTIONS 18
#define HC_NAV_DEFAULT_SEARCH_DISTANCE 5000.0
#define HC_NAV_DEFAULT_OBSTACLE_DISTANCE 200.0
#define HC_NAV_DEFAULT_HILL_THRESHOLD 0.02

/* Limits that keep every int32 computation in range (scores are int64). */
#define HC_NAV_MAX_CELLS 16384
#define HC_NAV_MAX_REACH 1000000

/* Parameters bound at instance creation (runtime.navigation.Navigation). */
typedef struct hc_nav {
    int32_t cells;           /* GRID_CELLS: cells per side of the grid array */
    int32_t n_directions;    /* N_DIRECTIONS */
    int32_t reach;           /* floor(SEARCH_DISTANCE / CELL_SIZE): cells per ray */
    int32_t max_track_steps; /* 4 * cells: safety cap of one track */
    double cell_size;        /* CELL_SIZE, mm */
    double offset;           /* cells * 0.5: the start is the centre of the grid */
    double obstacle_cells;   /* OBSTACLE_DISTANCE / CELL_SIZE */
    double hill_threshold;   /* HILL_THRESHOLD, g^2 */
    int32_t ray_min_free;    /* RAY_MIN_FREE: 0 = Figure 3.5's ray score (hc_nav_set_ray_min_free) */
} hc_nav_t;

/* Bind the parameters (Navigation.__init__); returns HC_NAV_OK or a status code above, and on error
 * leaves *nav describing an empty 0-cell grid (every read is an obstacle, nothing is written). */
HC_API int32_t HC_CALL hc_nav_setup(hc_nav_t *nav, int32_t grid_cells, double cell_size, int32_t n_directions,
                                    double search_distance, double obstacle_distance, double hill_threshold);

/* Bind RAY_MIN_FREE (runtime.heading.ray_score's min_free; hc_nav_setup leaves it 0, the thesis's
 * score): with min_free > 0 a ray that runs at least min_free cells before an obstacle is scored by the
 * mean visits of those cells scaled to the reach, a shorter one ranks after all such rays. Returns
 * HC_NAV_OK, or HC_NAV_BAD_REACH (and leaves it unchanged) outside [0, HC_NAV_MAX_REACH]. */
HC_API int32_t HC_CALL hc_nav_set_ray_min_free(hc_nav_t *nav, int32_t min_free);
/* Zero the grid (a new mission). */
HC_API void HC_CALL hc_nav_reset(const hc_nav_t *nav, int32_t *grid);

/* NavigationGrid.index: cell index of coordinate c, or -1 off the grid (or not finite). */
HC_API int32_t HC_CALL hc_nav_index(const hc_nav_t *nav, double c);
/* NavigationGrid.read: value at (x, y); HC_NAV_OBSTACLE off the grid. */
HC_API int32_t HC_CALL hc_nav_read(const hc_nav_t *nav, const int32_t *grid, double x, double y);
/* NavigationGrid.highest: the largest grid value, at least 0. */
HC_API int32_t HC_CALL hc_nav_highest(const hc_nav_t *nav, const int32_t *grid);

/* The registry's functions (runtime.navigation.NAVIGATION_FUNCTIONS); chart bool results are 0/1. */
HC_API int32_t HC_CALL hc_nav_mark_track(const hc_nav_t *nav, int32_t *grid, double x0, double y0,
                                         double heading_deg, double distance_mm);
HC_API int32_t HC_CALL hc_nav_mark_obstacle(const hc_nav_t *nav, int32_t *grid, double x, double y,
                                            double heading_deg);
HC_API double HC_CALL hc_nav_choose_heading(const hc_nav_t *nav, const int32_t *grid, double x, double y,
                                            double blocked_heading_deg);
HC_API int32_t HC_CALL hc_nav_hill_detected(const hc_nav_t *nav, double ax, double ay);
HC_API double HC_CALL hc_nav_advance_x(const hc_nav_t *nav, double x, double heading_deg, double distance_mm);
HC_API double HC_CALL hc_nav_advance_y(const hc_nav_t *nav, double y, double heading_deg, double distance_mm);
HC_API double HC_CALL hc_nav_wrap180(double a);
HC_API int32_t HC_CALL hc_nav_turn_direction(double target_deg, double current_deg);
HC_API int32_t HC_CALL hc_nav_is_grid_heading(const hc_nav_t *nav, double heading_deg);

/* Pieces of choose_heading, exported for the bit-exactness tests. */
HC_API int32_t HC_CALL hc_nav_direction_index(double heading_deg, int32_t n);
HC_API int64_t HC_CALL hc_nav_ray_score(const hc_nav_t *nav, const int32_t *grid, double x, double y,
                                        double heading_deg, int32_t reach, int32_t highest);

#endif /* HC_NAVIGATION_H */
