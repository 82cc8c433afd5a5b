"""Robot state layout, differential-drive integration and surface changes (numba kernels).

A robot's state is one float64 row of the ``(n, S_SIZE)`` state matrix (columns ``S_*``). Its pose
is kept in the 2-D coordinates of the surface it is on (floor: world x, y; ramp: face u, v) with a
heading in that plane, CCW from the surface's first axis; the 3-D pose is derived by :func:`frame`.

Wheels follow their commands with a limited acceleration (``wheel_accel``); each wheel's travel over
a sub-step is integrated exactly (ramp, then constant speed), and the pose moves along the chord at
the mid-step heading. A floor robot whose centre enters a ramp footprint (only possible across the
low end: the raised edges are walls, see :mod:`sim.scene`) moves onto the ramp; a ramp robot whose
centre goes below the line where the face emerges from the floor moves back onto the floor — once its
body there is clear of every floor wall (issue 9 item 3: near the low corners the ramp's raised side
edges are floor walls, and placing the body across one made the next sub-step push it out by 3–9 cm).
Until then, at most a body radius further, it stays on the face's extended plane, its height clamped
to the floor (it straddles the foot). The heading is carried over by projecting the forward vector onto
the new plane.

All kernels are ``@njit(cache=True)`` and also run as plain Python (``NUMBA_DISABLE_JIT=1``).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from sim.contacts import clear_of
from sim.robot import BODY_RADIUS
from sim.scene import R_ENTER, R_EU, R_EV, R_INV, R_LEN, R_N, R_ORIGIN, R_UENTRY, R_USLOPE, R_WID

# state columns: pose, wheels, motion of the last tick, impact, odometry, referee
S_U, S_V, S_H, S_SURF, S_VL, S_VR, S_VLIN, S_OMEGA, S_ACCF = range(9)
S_IMPT, S_IMPF, S_IMPL, S_CONTACT, S_COLL, S_DIST = range(9, 15)
S_ODD, S_ODA, S_REPD, S_REPA, S_NETD = range(15, 20)
S_ONRAMP, S_TOP, S_CLIMBT, S_OUT, S_ENDT, S_ANCX, S_ANCY, S_ANCZ, S_ANCT, S_FALSE = range(20, 30)
S_X, S_Y, S_Z, S_WH, S_TICK = range(30, 35)
# referee: the controller's phase at the last step; the ramp (1 + r, 0 none) last driven in the climb phase
S_PHASE, S_CLIMBR = range(35, 37)
# heading trig cache (see heading_cs): an angle, its cosine and sine, and what is valid (TRIG_*)
S_TRH, S_TRC, S_TRS, S_TRK = range(37, 41)
S_SIZE = 41
#: S_TRK values: nothing cached (a zeroed row), the angle's cosine and sine only; from TRIG_WH on,
#: also S_WH was computed from that angle on surface S_TRK - TRIG_WH (sim.engine._finish_tick)
TRIG_NONE, TRIG_CS, TRIG_WH = 0, 1, 2


@njit(cache=True, inline="always")
def same_angle(a: float, b: float) -> bool:
    """Whether ``a`` and ``b`` are the same float (-0.0 is not 0.0: their sines differ in sign)."""
    return a == b and math.copysign(1.0, a) == math.copysign(1.0, b)


@njit(cache=True, inline="always")
def trig_cached(state: np.ndarray, a: float) -> bool:
    """Whether the state row's trig cache holds the cosine and sine of angle ``a``."""
    return state[S_TRK] != TRIG_NONE and same_angle(a, state[S_TRH])


@njit(cache=True, inline="always")
def heading_cs(state: np.ndarray) -> tuple[float, float]:
    """Cosine and sine of the heading, cached in the state row (columns S_TR*): a robot driving
    straight keeps its heading bit for bit (83 % of the robot-ticks of generated-world missions), so
    the cosine and sine of the heading, the mid-step heading of the next sub-step and the world
    heading's atan2 are the cached ones. A pure function of the angle, so no value changes."""
    h = state[S_H]
    if trig_cached(state, h):
        return state[S_TRC], state[S_TRS]
    c, s = math.cos(h), math.sin(h)
    state[S_TRH], state[S_TRC], state[S_TRS], state[S_TRK] = h, c, s, TRIG_CS
    return c, s


@njit(cache=True, inline="always")
def frame(state: np.ndarray, ramps: np.ndarray, out: np.ndarray) -> tuple[float, float]:
    """Write the 3-D pose into ``out`` (4, 3): position, forward, left, up (world, unit vectors);
    returns the cosine and sine of the heading."""
    surf = int(state[S_SURF])
    c, s = heading_cs(state)
    if surf == 0:
        out[0, 0], out[0, 1], out[0, 2] = state[S_U], state[S_V], 0.0
        out[1, 0], out[1, 1], out[1, 2] = c, s, 0.0
        out[2, 0], out[2, 1], out[2, 2] = -s, c, 0.0
        out[3, 0], out[3, 1], out[3, 2] = 0.0, 0.0, 1.0
        return c, s
    r = ramps[surf - 1]
    for k in range(3):
        eu, ev, nk = r[R_EU + k], r[R_EV + k], r[R_N + k]
        out[0, k] = r[R_ORIGIN + k] + state[S_U] * eu + state[S_V] * ev
        out[1, k] = c * eu + s * ev
        out[2, k] = -s * eu + c * ev  # n × forward, since (e_u, e_v, n) is right-handed
        out[3, k] = nk
    out[0, 2] = max(0.0, out[0, 2])  # straddling the foot (see change_surface): on the floor
    return c, s


@njit(cache=True)
def plane_height(ramp: np.ndarray, u: float, v: float) -> float:
    """Height above the floor of the (extended) face plane at face coordinates (u, v)."""
    return ramp[R_ORIGIN + 2] + u * ramp[R_EU + 2] + v * ramp[R_EV + 2]


@njit(cache=True)
def wheel_travel(v0: float, target: float, accel: float, dt: float) -> tuple[float, float]:
    """New wheel speed and the exact distance travelled in ``dt`` with an acceleration limit."""
    dv = target - v0
    # at the target speed (dv = 0) t1 = min(dt, 0 / accel) = 0 without the division
    t1 = min(dt, abs(dv) / accel) if accel > 0 and dv != 0.0 else 0.0
    a = accel if dv >= 0 else -accel
    v1 = target if t1 < dt else v0 + a * dt
    return v1, v0 * t1 + 0.5 * a * t1 * t1 + v1 * (dt - t1)


@njit(cache=True)
def to_ramp(state: np.ndarray, ramps: np.ndarray, r: int) -> None:
    """Move a floor robot onto ramp ``r`` (its centre is inside the footprint)."""
    ramp = ramps[r]
    dx, dy = state[S_U] - ramp[R_ORIGIN], state[S_V] - ramp[R_ORIGIN + 1]
    u = ramp[R_INV] * dx + ramp[R_INV + 1] * dy
    v = ramp[R_INV + 2] * dx + ramp[R_INV + 3] * dy
    fx, fy = math.cos(state[S_H]), math.sin(state[S_H])
    a = fx * ramp[R_EU] + fy * ramp[R_EU + 1]
    b = fx * ramp[R_EV] + fy * ramp[R_EV + 1]
    state[S_U], state[S_V], state[S_H] = u, v, math.atan2(b, a)
    state[S_SURF] = r + 1
    state[S_ONRAMP] = 1.0


@njit(cache=True)
def to_floor(state: np.ndarray, ramps: np.ndarray) -> None:
    """Move a ramp robot onto the floor below its centre."""
    ramp = ramps[int(state[S_SURF]) - 1]
    u, v = state[S_U], state[S_V]
    c, s = math.cos(state[S_H]), math.sin(state[S_H])
    fx = c * ramp[R_EU] + s * ramp[R_EV]
    fy = c * ramp[R_EU + 1] + s * ramp[R_EV + 1]
    state[S_U] = ramp[R_ORIGIN] + u * ramp[R_EU] + v * ramp[R_EV]
    state[S_V] = ramp[R_ORIGIN + 1] + u * ramp[R_EU + 1] + v * ramp[R_EV + 1]
    state[S_H] = math.atan2(fy, fx)
    state[S_SURF] = 0.0


@njit(cache=True)
def entry_u(ramp: np.ndarray, v: float) -> float:
    """Slope coordinate of the ramp's low end (where the face meets the floor) across it at v."""
    return ramp[R_UENTRY] + v * ramp[R_USLOPE]


@njit(cache=True)
def floor_clear(state: np.ndarray, ramps: np.ndarray, segs: np.ndarray, lo: int, hi: int,
                index: np.ndarray) -> bool:
    """Whether a ramp robot's body, placed on the floor below its centre, overlaps no floor wall
    (``segs[lo:hi]``, the floor's ``COLLIDE`` rows), or is a body radius below the face's low end."""
    ramp = ramps[int(state[S_SURF]) - 1]
    u, v = state[S_U], state[S_V]
    if u < entry_u(ramp, v) - BODY_RADIUS:
        return True
    x = ramp[R_ORIGIN] + u * ramp[R_EU] + v * ramp[R_EV]
    y = ramp[R_ORIGIN + 1] + u * ramp[R_EU + 1] + v * ramp[R_EV + 1]
    return clear_of(x, y, segs, lo, hi, index, 0)


@njit(cache=True)
def entered_ramp(ramps: np.ndarray, x: float, y: float) -> int:
    """The first enterable ramp whose footprint holds the floor point (x, y), or −1 (the floor half of
    :func:`change_surface`; scalars and 2-D indexing only, no row views: a row view costs two atomic
    reference-count updates, as much as the test itself)."""
    for r in range(ramps.shape[0]):
        dx, dy = x - ramps[r, R_ORIGIN], y - ramps[r, R_ORIGIN + 1]
        u = ramps[r, R_INV] * dx + ramps[r, R_INV + 1] * dy
        v = ramps[r, R_INV + 2] * dx + ramps[r, R_INV + 3] * dy
        if (ramps[r, R_UENTRY] + v * ramps[r, R_USLOPE] <= u <= ramps[r, R_LEN]
                and 0.0 <= v <= ramps[r, R_WID] and ramps[r, R_ENTER] > 0):
            return r
    return -1


@njit(cache=True)
def leave_floor(state: np.ndarray, ramps: np.ndarray) -> None:
    """The floor half of :func:`change_surface`: onto the ramp whose footprint the centre entered."""
    r = entered_ramp(ramps, state[S_U], state[S_V])
    if r >= 0:
        to_ramp(state, ramps, r)


@njit(cache=True)
def change_surface(state: np.ndarray, ramps: np.ndarray, fall_depth: float, segs: np.ndarray, lo: int,
                   hi: int, index: np.ndarray) -> bool:
    """Apply floor↔ramp transitions (``segs[lo:hi]``: the floor's ``COLLIDE`` rows, see
    :func:`floor_clear`); returns True when the centre is over a drop deeper than ``fall_depth``
    (``SimConfig.fall_depth``: the robot fell); over a shallower edge it steps down to the floor."""
    surf = int(state[S_SURF])
    if surf == 0:
        leave_floor(state, ramps)
        return False
    ramp = ramps[surf - 1]
    u, v = state[S_U], state[S_V]
    if u < entry_u(ramp, v):
        if floor_clear(state, ramps, segs, lo, hi, index):
            to_floor(state, ramps)
        return False
    if u > ramp[R_LEN] or v < 0.0 or v > ramp[R_WID]:
        if plane_height(ramp, u, v) > fall_depth:
            return True  # centre of mass over the edge: the robot falls off (SPEC §2 "fell")
        if floor_clear(state, ramps, segs, lo, hi, index):
            to_floor(state, ramps)
    return False
