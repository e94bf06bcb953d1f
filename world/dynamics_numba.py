"""The compiled twin of :func:`world.dynamics.step` (numba; the optional ``fast`` extra).

:func:`step` has the signature and the semantics of ``world.dynamics.step`` (which stays the
reference): the same equations, the same order of every floating-point operation, the same
spline evaluation (``world.spline``, terrain to order 2 then 1, the friction value clipped to
its bounds, ``world.field_batch.FieldBatch`` members included), Coulomb projections, edge
clipping, :func:`world.dynamics.slide_along_edge`, the corner rule, the EDGE flag and the
carried-over columns.  It is a loop over the rows (in blocks of 64, three passes each, no
value crossing rows), compiled with ``nogil=True`` and ``cache=True`` and without
``fastmath``: no contraction into fused multiply-adds, no reassociation, no reductions over
rows, so a row's result does not depend on the batch, the order of the rows, the thread that
steps it or the process.

The results match numpy's to rounding, not to the bit: elementwise arithmetic and ``sqrt``
are correctly rounded in both, but numpy's ``sin``, ``cos``, ``arctan2`` and ``arcsin`` are
its own (vectorized) implementations and numba calls the C library's, which may differ by an
ulp (tests/world/test_dynamics_numba.py states and checks the tolerance).

:func:`step_rows` steps a block of rows into a given output array, without the GIL: threads
stepping disjoint blocks of one batch give the bits of one call.
"""

from __future__ import annotations

import math

import numpy as np

from uucv_common import numba_support
from uucv_common.numba_support import check_layout, jit, jit_inline
from world import state as S
from world.dynamics import check_step_inputs
from world.errors import WorldError

# The world.state columns the compiled code reads, written here and checked at import
# (numba's cache would not see an edit of world/state.py: uucv_common.numba_support).
X, Y, Z, ROLL, PITCH, YAW, U, V, R, NORMAL_FORCE, EDGE = range(11)
check_layout(__file__, {
    S: dict(X=X, Y=Y, Z=Z, ROLL=ROLL, PITCH=PITCH, YAW=YAW, U=U, V=V, R=R,
            NORMAL_FORCE=NORMAL_FORCE, EDGE=EDGE),
    numba_support: dict(JIT_OPTIONS=dict(nogil=True, cache=True, fastmath=False,
                                         error_model="numpy")),
})

#: Indices of the constants in the float64 vector :func:`constants` builds.
(_LIMIT, _WEIGHT, _MASS, _DT, _DT_M, _K_YAW, _MU_YAW, _YAW_DRAG, _NEG_W, _MU_X, _MU_Y,
 _SURGE_DRAG, _SWAY_DRAG, _X_MAX, _Y_MAX, _X_MIN, _Y_MIN) = range(17)
N_CONSTANTS = 17


def constants(params, fields, dt: float) -> np.ndarray:
    """float64[N_CONSTANTS]: every scalar of the step, computed as ``world.dynamics`` computes
    it (the same Python float expressions, so the same bits)."""
    m, iz = params.mass_slug, params.iz_slug_ft2
    c = np.empty(N_CONSTANTS)
    c[_LIMIT] = params.max_track_force_lb
    c[_WEIGHT], c[_MASS], c[_DT] = params.weight_lb, m, dt
    c[_DT_M] = dt / m
    c[_K_YAW] = dt * (0.5 * params.track_gauge_ft / iz)
    c[_MU_YAW] = params.mu_phi0 * params.turn_arm_ft * m / iz
    c[_YAW_DRAG] = dt * params.yaw_drag_lb_ft_s2 / iz
    c[_NEG_W] = -params.weight_lb
    c[_MU_X], c[_MU_Y] = params.mu_x0, params.mu_y0
    c[_SURGE_DRAG] = dt * params.surge_drag_lb_s2_ft2 / m
    c[_SWAY_DRAG] = dt * params.sway_drag_lb_s2_ft2 / m
    (c[_X_MIN], c[_X_MAX]), (c[_Y_MIN], c[_Y_MAX]) = fields.terrain.x_range, (
        fields.terrain.y_range)
    return c


def _spline_view(field, n: int, clipped: bool):
    """(coef float[16, cells], offset int64[1 or n], grid float64[2] (hx, hy), cells
    int64[2] (ncx, ncy), low float64[1 or n], high float64[1 or n]) of a Field or FieldBatch.

    Reads the fields' private arrays (same package): the kernel needs the spline itself.
    """
    from world.field_batch import FieldBatch
    from world.fields import Field

    inf = np.inf
    if isinstance(field, FieldBatch):
        first = field._first
        field.check_points(np.empty(n))
        offset, coef = field._offset.astype(np.int64), field._coef
        low, high = (field._lo, field._hi) if clipped else (np.full(1, -inf), np.full(1, inf))
    elif isinstance(field, Field):
        first, coef, offset = field, field._coef, np.zeros(1, np.int64)
        clip = field.spec.clip if clipped else None
        low = np.full(1, -inf if clip is None else clip[0])
        high = np.full(1, inf if clip is None else clip[1])
    else:
        raise WorldError(f"step: fields: the numba kernel evaluates world.fields.Field and "
                         f"FieldBatch, got {type(field).__name__}")
    return (coef, offset, np.array([first._hx, first._hy]),
            np.array([first._ncx, first._ncy], dtype=np.int64),
            np.ascontiguousarray(low, dtype=np.float64),
            np.ascontiguousarray(high, dtype=np.float64))


def step(state: np.ndarray, track_forces: np.ndarray, fields, params, dt: float) -> np.ndarray:
    """``world.dynamics.step`` compiled: advance every vehicle by ``dt`` seconds.

    Same arguments, checks (:class:`world.errors.WorldError`) and result as the numpy step, to
    rounding of the trigonometric functions (see the module docstring).
    """
    out, args = prepare_step(state, track_forces, fields, params, dt)
    step_rows(*args, 0, out.shape[0])
    return out


def prepare_step(state, track_forces, fields, params, dt: float):
    """The checked inputs and the output array of one step: ``(out, args)``; then
    ``step_rows(*args, start, stop)`` fills rows ``start:stop`` of ``out`` (any split)."""
    if not numba_support.available():
        raise WorldError(f"step: the numba kernel is unavailable "
                         f"({numba_support.IMPORT_ERROR})")
    state = np.ascontiguousarray(state, dtype=np.float64)
    track_forces = np.ascontiguousarray(track_forces, dtype=np.float64)
    check_step_inputs(state, track_forces, dt)
    out = np.empty_like(state)
    return out, (state, track_forces, out, *_step_arguments(fields, params, float(dt),
                                                            state.shape[0]))


#: Recent (fields, params, dt, rows) -> the kernel's field and constant arguments; the entry
#: keeps its objects alive, so their ids are not reused while it is here.
_ARGUMENTS: dict[tuple, tuple] = {}
_ARGUMENTS_KEPT = 16


def _step_arguments(fields, params, dt: float, n: int) -> tuple:
    """The spline views of both fields and the constants (built once per fields, params,
    dt and, for field batches, number of rows: a step of a few vehicles costs microseconds)."""
    key = (id(fields.terrain), id(fields.friction), id(params), dt, n)
    hit = _ARGUMENTS.get(key)
    if hit is not None and hit[0] is fields.terrain and hit[1] is fields.friction and (
            hit[2] is params):
        return hit[3]
    terrain = _spline_view(fields.terrain, n, clipped=False)
    friction = _spline_view(fields.friction, n, clipped=True)
    args = (*terrain[:4], *friction, constants(params, fields, dt))
    if len(_ARGUMENTS) >= _ARGUMENTS_KEPT:
        _ARGUMENTS.pop(next(iter(_ARGUMENTS)), None)
    _ARGUMENTS[key] = (fields.terrain, fields.friction, params, args)
    return args


def step_rows(state, forces, out, t_coef, t_off, t_grid, t_cells, f_coef, f_off, f_grid,
              f_cells, f_low, f_high, c, start: int, stop: int) -> None:
    """Rows ``start:stop`` of one step into ``out`` (compiled, GIL released)."""
    _rows(state, forces, out, t_coef, t_off, t_grid, t_cells, f_coef, f_off, f_grid, f_cells,
          f_low, f_high, c, start, stop)


# ---- the compiled kernel ------------------------------------------------------------------
# The helpers are inlined into the row loop (``jit_inline``); they are defined in this file,
# not shared, so that numba's cache of the loop sees every edit of them.

@jit_inline
def _clip(v, lo, hi):
    """numpy's clip of one float (NaN stays NaN; ``max`` then ``min``)."""
    if v != v:
        return v
    a = v if v > lo else lo
    return a if a < hi else hi


@jit_inline
def _coulomb(velocity, impulse):
    """:func:`world.dynamics.coulomb_projection` of one value."""
    if abs(velocity) > impulse:
        return velocity - math.copysign(impulse, velocity)
    return 0.0


@jit_inline
def _cell(x, y, grid, cells):
    """:func:`world.spline.cell_coordinates` of one point: (cell, t, s)."""
    gx = x / grid[0]
    gy = y / grid[1]
    fx = gx if gx > 0.0 else 0.0  # fmax(gx, 0): NaN -> 0
    fy = gy if gy > 0.0 else 0.0
    mx = float(cells[0] - 1)
    my = float(cells[1] - 1)
    ix = int(fx if fx < mx else mx)
    iy = int(fy if fy < my else my)
    return ix * cells[1] + iy, gx - ix, gy - iy


@jit_inline
def _row_in_s(coef, cell, i, s):
    """Row i of :func:`world.spline.evaluate`: its polynomial in s (b), of the s-derivative
    (bs) and of the second s-derivative (bss)."""
    a0 = coef[4 * i, cell]
    a1 = coef[4 * i + 1, cell]
    a2 = coef[4 * i + 2, cell]
    a3 = coef[4 * i + 3, cell]
    return (a0 + s * (a1 + s * (a2 + s * a3)), a1 + s * (2.0 * a2 + s * (3.0 * a3)),
            2.0 * a2 + s * (6.0 * a3))


@jit_inline
def _value(coef, cell, t, s):
    """Order 0 of :func:`world.spline.evaluate`."""
    b0 = coef[0, cell] + s * (coef[1, cell] + s * (coef[2, cell] + s * coef[3, cell]))
    b1 = coef[4, cell] + s * (coef[5, cell] + s * (coef[6, cell] + s * coef[7, cell]))
    b2 = coef[8, cell] + s * (coef[9, cell] + s * (coef[10, cell] + s * coef[11, cell]))
    b3 = coef[12, cell] + s * (coef[13, cell] + s * (coef[14, cell] + s * coef[15, cell]))
    return b0 + t * (b1 + t * (b2 + t * b3))


@jit_inline
def _gradient(coef, cell, t, s, grid):
    """Order 1 of :func:`world.spline.evaluate`: (f, f_x, f_y)."""
    b0, bs0, _ = _row_in_s(coef, cell, 0, s)
    b1, bs1, _ = _row_in_s(coef, cell, 1, s)
    b2, bs2, _ = _row_in_s(coef, cell, 2, s)
    b3, bs3, _ = _row_in_s(coef, cell, 3, s)
    f = b0 + t * (b1 + t * (b2 + t * b3))
    f_t = b1 + t * (2.0 * b2 + t * (3.0 * b3))
    f_s = bs0 + t * (bs1 + t * (bs2 + t * bs3))
    return f, f_t / grid[0], f_s / grid[1]


@jit_inline
def _hessian(coef, cell, t, s, grid):
    """Order 2 of :func:`world.spline.evaluate` without f: (f_x, f_y, f_xx, f_xy, f_yy)."""
    b0, bs0, bss0 = _row_in_s(coef, cell, 0, s)
    b1, bs1, bss1 = _row_in_s(coef, cell, 1, s)
    b2, bs2, bss2 = _row_in_s(coef, cell, 2, s)
    b3, bs3, bss3 = _row_in_s(coef, cell, 3, s)
    f_t = b1 + t * (2.0 * b2 + t * (3.0 * b3))
    f_s = bs0 + t * (bs1 + t * (bs2 + t * bs3))
    f_tt = 2.0 * b2 + t * (6.0 * b3)
    f_ts = bs1 + t * (2.0 * bs2 + t * (3.0 * bs3))
    f_ss = bss0 + t * (bss1 + t * (bss2 + t * bss3))
    hx, hy = grid[0], grid[1]
    return f_t / hx, f_s / hy, f_tt / (hx * hx), f_ts / (hx * hy), f_ss / (hy * hy)


@jit_inline
def _slide(u, v, row_1, row_2):
    """:func:`world.dynamics.slide_along_edge` of one hit row."""
    norm = row_1 * row_1 + row_2 * row_2
    if not (norm >= 1e-12 or norm != norm):  # np.maximum(norm, 1e-12), NaN kept
        norm = 1e-12
    across = (u * row_1 + v * row_2) / norm
    return u - across * row_1, v - across * row_2


#: Rows per block of :func:`_rows`'s three passes (their temporaries stay in L1).
_BLOCK = 64


@jit
def _rows(state, forces, out, t_coef, t_off, t_grid, t_cells, f_coef, f_off, f_grid, f_cells,
          f_low, f_high, c, start, stop):
    """Rows ``start:stop``, in blocks of :data:`_BLOCK` rows and three passes per block: the
    surface under each vehicle, the motion, the new attitude.  Each row's operations are the
    same whatever the block (no value crosses rows), so the passes change no bits; they let
    the CPU overlap the rows' long dependency chains (about 20 % faster than one pass)."""
    tmp = np.empty((10, _BLOCK))
    for b0 in range(start, stop, _BLOCK):
        b1 = min(b0 + _BLOCK, stop)
        _surface(state, t_coef, t_off, t_grid, t_cells, f_coef, f_off, f_grid, f_cells, f_low,
                 f_high, tmp, b0, b1)
        _motion(state, forces, out, c, tmp, b0, b1)
        _attitude(state, out, t_coef, t_off, t_grid, t_cells, tmp, b0, b1)


@jit_inline
def _surface(state, t_coef, t_off, t_grid, t_cells, f_coef, f_off, f_grid, f_cells, f_low,
             f_high, tmp, b0, b1):
    """Pass 1: the terrain's curvature and tilt (``surface_tilt``) and the friction
    multiplier under each row, into ``tmp``."""
    n_off_t, n_off_f, n_clip = t_off.shape[0], f_off.shape[0], f_low.shape[0]
    for j in range(b1 - b0):
        i = b0 + j
        x, y = state[i, X], state[i, Y]
        cell, t, s = _cell(x, y, t_grid, t_cells)
        hx, hy, hxx, hxy, hyy = _hessian(t_coef, cell + t_off[i if n_off_t > 1 else 0], t, s,
                                         t_grid)
        sec1 = math.sqrt(1.0 + hy * hy)
        n_z = 1.0 / math.sqrt(1.0 + hx * hx + hy * hy)
        c1 = 1.0 / sec1
        tmp[0, j] = c1
        tmp[1, j] = hy * c1
        tmp[2, j] = sec1 * n_z
        tmp[3, j] = -hx * n_z
        tmp[4, j] = n_z
        tmp[5, j], tmp[6, j], tmp[7, j] = hxx, hxy, hyy
        fcell, ft, fs = _cell(x, y, f_grid, f_cells)
        mu = _value(f_coef, fcell + f_off[i if n_off_f > 1 else 0], ft, fs)
        k = i if n_clip > 1 else 0
        tmp[8, j] = _clip(mu, f_low[k], f_high[k])


@jit_inline
def _motion(state, forces, out, c, tmp, b0, b1):
    """Pass 2: normal force, yaw rate, turn, surge and sway, positions and the edge (eq. 2.1,
    2.3, 2.12-2.13); the yaw before its terrain term."""
    limit, dt = c[_LIMIT], c[_DT]
    for j in range(b1 - b0):
        i = b0 + j
        x, y = state[i, X], state[i, Y]
        yaw = state[i, YAW]
        u, v, r = state[i, U], state[i, V], state[i, R]
        f_l = _clip(forces[i, 0], -limit, limit)
        f_r = _clip(forces[i, 1], -limit, limit)
        c1, s1, c2, s2, n_z = tmp[0, j], tmp[1, j], tmp[2, j], tmp[3, j], tmp[4, j]
        hxx, hxy, hyy, mu = tmp[5, j], tmp[6, j], tmp[7, j], tmp[8, j]
        c0, s0 = math.cos(yaw), math.sin(yaw)
        r11, r12 = c2 * c0, -c2 * s0
        r21, r22 = s1 * s2 * c0 + c1 * s0, c1 * c0 - s1 * s2 * s0
        vx, vy = u * r11 + v * r12, u * r21 + v * r22
        curvature = vx * vx * hxx + 2.0 * vx * vy * hxy + vy * vy * hyy
        n_f = n_z * (c[_WEIGHT] + c[_MASS] * curvature)
        if n_f < 0.0:
            n_f = 0.0
        grip = n_f * mu * c[_DT_M]
        r_new = _coulomb(r + c[_K_YAW] * (f_r - f_l), c[_MU_YAW] * grip)
        r_new = r_new / (1.0 + c[_YAW_DRAG] * abs(r))
        yaw_turned = yaw + dt * r_new
        c3, s3 = math.cos(yaw_turned), math.sin(yaw_turned)
        r11, r12 = c2 * c3, -c2 * s3
        r21, r22 = s1 * s2 * c3 + c1 * s3, c1 * c3 - s1 * s2 * s3
        r31, r32 = s1 * s3 - c1 * s2 * c3, c1 * s2 * s3 + s1 * c3
        cos_turn, sin_turn = c3 * c0 + s3 * s0, s3 * c0 - c3 * s0
        u, v = cos_turn * u + sin_turn * v, cos_turn * v - sin_turn * u
        u_free = u + dt * (f_l + f_r + c[_NEG_W] * r31) / c[_MASS]
        v_free = v + dt * (c[_NEG_W] * r32) / c[_MASS]
        u_new = _coulomb(u_free, c[_MU_X] * grip) / (1.0 + c[_SURGE_DRAG] * abs(u))
        v_new = _coulomb(v_free, c[_MU_Y] * grip) / (1.0 + c[_SWAY_DRAG] * abs(v))
        u, v = u_new, v_new
        x_free = x + dt * (u * r11 + v * r12)
        y_free = y + dt * (u * r21 + v * r22)
        x_new = _clip(x_free, c[_X_MIN], c[_X_MAX])
        y_new = _clip(y_free, c[_Y_MIN], c[_Y_MAX])
        hit_x, hit_y = x_new != x_free, y_new != y_free
        if hit_x:
            u, v = _slide(u, v, r11, r12)
        if hit_y:
            u, v = _slide(u, v, r21, r22)
        if hit_x and hit_y:
            u, v = 0.0, 0.0
        out[i, X], out[i, Y] = x_new, y_new
        out[i, YAW] = yaw_turned
        out[i, U], out[i, V], out[i, R] = u, v, r_new
        out[i, NORMAL_FORCE] = n_f
        out[i, EDGE] = 1.0 if (hit_x or hit_y) else 0.0


@jit_inline
def _attitude(state, out, t_coef, t_off, t_grid, t_cells, tmp, b0, b1):
    """Pass 3: height and attitude at the new positions (eq. 2.14, 2.18-2.19), the yaw's
    terrain term (eq. 2.20 corrected) and the carried-over columns."""
    n_off_t = t_off.shape[0]
    for j in range(b1 - b0):
        i = b0 + j
        cell, t, s = _cell(out[i, X], out[i, Y], t_grid, t_cells)
        z_new, gx, gy = _gradient(t_coef, cell + t_off[i if n_off_t > 1 else 0], t, s, t_grid)
        inv = 1.0 / math.sqrt(1.0 + gx * gx + gy * gy)
        out[i, Z] = z_new
        tmp[0, j], tmp[1, j], tmp[2, j] = -gx * inv, -gy * inv, inv
    for j in range(b1 - b0):
        i = b0 + j
        roll, pitch = state[i, ROLL], state[i, PITCH]
        roll_new = math.atan2(-tmp[1, j], tmp[2, j])
        pitch_new = math.asin(_clip(tmp[0, j], -1.0, 1.0))
        out[i, ROLL], out[i, PITCH] = roll_new, pitch_new
        out[i, YAW] = out[i, YAW] - math.sin(0.5 * (pitch + pitch_new)) * (roll_new - roll)
        for k in range(EDGE + 1, state.shape[1]):
            out[i, k] = state[i, k]
