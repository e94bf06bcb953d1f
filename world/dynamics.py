"""Contact dynamics of a tracked crawler on spline terrain (paper section 2;
docs/paper.md#model-choices).

One call advances every vehicle by ``dt`` with semi-implicit Euler: body velocities first
(eq. 2.1 with the normal force of eq. 2.3 and Coulomb friction applied by projection; the
yaw rate, then the body frame turned by it, then surge and sway in the turned frame), then
positions from the new velocities (eq. 2.12-2.14), then the attitude from the surface normal
at the new position (eq. 2.18-2.19 solved exactly) and the yaw with the exact terrain term
(eq. 2.20 corrected: d th3/dt = r - sin(th2) d th1/dt).

Everything is elementwise over the vehicle axis: no reductions, no BLAS, and every input of a
transcendental function is a contiguous array, so a vehicle's next state is bit-identical
whether it is stepped alone or in a batch of any size.
"""

from __future__ import annotations

import numpy as np

from world import state as S
from world.errors import WorldError
from world.fields import Fields
from world.geometry import attitude_from_gradient
from world.vehicle import VehicleParams


def coulomb_projection(velocity: np.ndarray, impulse: np.ndarray) -> np.ndarray:
    """Velocity after a Coulomb friction impulse that may not reverse it.

    ``velocity`` is the velocity the other forces alone would give at the end of the step;
    ``impulse`` (>= 0, same units) is the largest change friction can make in one step
    (dt F_max / m).  If friction can stop the motion it does (stick, exactly zero); otherwise it
    removes ``impulse`` against the motion (slide).  This is backward-Euler Coulomb friction:
    no sign chattering at standstill and no division by a speed.
    """
    return np.where(np.abs(velocity) > impulse, velocity - np.copysign(impulse, velocity), 0.0)


def gyroscopic_rotation(u, v, cos_turn, sin_turn) -> tuple[np.ndarray, np.ndarray]:
    """(u, v) after the H term of eq. 2.1 over a step in which the body turns by an angle phi.

    H = (-m v r, m u r, 0) alone gives du/dt = v r, dv/dt = -u r: the body components of an
    unchanged fixed-frame velocity while the frame turns.  Its exact solution is a rotation by
    -phi, applied here with the cosine and sine of phi, so speed is kept to rounding (explicit
    Euler would grow it by sqrt(1 + (r dt)^2) per step).
    """
    return cos_turn * u + sin_turn * v, cos_turn * v - sin_turn * u


def normal_force(weight_lb, mass_slug, nz, vx, vy, hxx, hxy, hyy) -> np.ndarray:
    """N_f = W N_Z - m v_f . dN/dt (eq. 2.3 with the curvature term), clamped at >= 0, lb.

    For z = h(x, y) and a tangent velocity, v_f . dN/dt = -N_Z (vx^2 h_xx + 2 vx vy h_xy +
    vy^2 h_yy), so a valley (convex, positive curvature) presses the tracks harder.
    """
    curvature = vx * vx * hxx + 2.0 * vx * vy * hxy + vy * vy * hyy
    return np.maximum(nz * (weight_lb + mass_slug * curvature), 0.0)


def surface_tilt(hx: np.ndarray, hy: np.ndarray) -> tuple[np.ndarray, ...]:
    """(C1, S1, C2, S2, N_Z) of the attitude on z = h(x, y), from its gradient.

    th1 = atan(h_y) and th2 = asin(-h_x / |n|), so C1 = 1 / sqrt(1 + h_y^2), S1 = h_y C1,
    C2 = sqrt(1 + h_y^2) / |n|, S2 = -h_x / |n|, N_Z = 1 / |n|: the cosines and sines of the
    state's own roll and pitch, with two square roots instead of four trigonometric calls.
    """
    sec1 = np.sqrt(1.0 + hy * hy)
    n_z = 1.0 / np.sqrt(1.0 + hx * hx + hy * hy)
    c1 = 1.0 / sec1
    return c1, hy * c1, sec1 * n_z, -hx * n_z, n_z


def body_axes(tilt: tuple[np.ndarray, ...], c3: np.ndarray, s3: np.ndarray):
    """(R11, R12, R21, R22, R31, R32): the fixed components of e1 and e2 (eq. 2.9).

    Args:
        tilt: :func:`surface_tilt` output; c3, s3: cosine and sine of the yaw.
    """
    c1, s1, c2, s2, _ = tilt
    return (c2 * c3, -c2 * s3,
            s1 * s2 * c3 + c1 * s3, c1 * c3 - s1 * s2 * s3,
            s1 * s3 - c1 * s2 * c3, c1 * s2 * s3 + s1 * c3)


def yaw_rate_update(r, force, grip, params: VehicleParams, dt: float) -> np.ndarray:
    """New r from the third row of eq. 2.1: I_z dr/dt = b/2 (F_R - F_L) - M_friction - drag.

    The turning friction moment mu_phi0 s N_f L/4 is applied by projection, the yaw drag
    c_r r |r| linearly implicitly (see :func:`translation_update`).  rad/s.
    """
    m, iz = params.mass_slug, params.iz_slug_ft2
    r_free = r + dt * (0.5 * params.track_gauge_ft / iz) * (force[1] - force[0])
    r_new = coulomb_projection(r_free, (params.mu_phi0 * params.turn_arm_ft * m / iz) * grip)
    return r_new / (1.0 + (dt * params.yaw_drag_lb_ft_s2 / iz) * np.abs(r))


def translation_update(u, v, force, gravity_e1, gravity_e2, grip, params: VehicleParams,
                       dt: float) -> tuple[np.ndarray, np.ndarray]:
    """New (u, v) from the first two rows of eq. 2.1, in the already turned body frame.

    Args:
        u, v: body velocities after :func:`gyroscopic_rotation`, ft/s.
        force: (F_L, F_R) track forces, float[N] each, lb, already limited.
        gravity_e1, gravity_e2: weight components along e1, e2 (down the slope), lb.
        grip: s N_f dt / m, the friction impulse per unit coefficient, ft/s.

    B U = (F_L + F_R, 0, .).  Coulomb friction (mu_x0 s N_f, mu_y0 s N_f) is applied by
    projection, then quadratic drag linearly implicitly (c |q_old| q_new): neither can reverse
    a motion, and the drag's steady state c q^2 = net force holds exactly.
    """
    m = params.mass_slug
    u_free = u + dt * (force[0] + force[1] + gravity_e1) / m
    v_free = v + dt * gravity_e2 / m
    u_new = coulomb_projection(u_free, params.mu_x0 * grip)
    v_new = coulomb_projection(v_free, params.mu_y0 * grip)
    u_new = u_new / (1.0 + (dt * params.surge_drag_lb_s2_ft2 / m) * np.abs(u))
    v_new = v_new / (1.0 + (dt * params.sway_drag_lb_s2_ft2 / m) * np.abs(v))
    return u_new, v_new


def slide_along_edge(u, v, hit, row_1, row_2) -> tuple[np.ndarray, np.ndarray]:
    """(u, v) of the vehicles in ``hit`` with their motion across one field edge removed.

    The edge is a vertical wall X = const (``row_1, row_2 = R11, R12``) or Y = const
    (``R21, R22``): the fixed-frame speed across it is ``a . (u, v)`` with ``a = (row_1,
    row_2)``.  Since (u, v) are orthonormal coordinates of the tangent plane, the orthogonal
    projection ``(u, v) - (a . (u, v)) a / |a|^2`` is the nearest velocity that stays on the
    surface and runs along the wall.  Rows not in ``hit`` are returned unchanged.  ft/s.
    """
    across = (u * row_1 + v * row_2) / np.maximum(row_1 * row_1 + row_2 * row_2, 1e-12)
    return np.where(hit, u - across * row_1, u), np.where(hit, v - across * row_2, v)


def check_step_inputs(state: np.ndarray, track_forces: np.ndarray, dt: float) -> None:
    """Raise :class:`world.errors.WorldError` unless ``state`` is float[N, S.WIDTH],
    ``track_forces`` finite float[N, 2] (lb) and ``dt`` > 0 s: the inputs of :func:`step`
    and of its compiled twin (``world.dynamics_numba``)."""
    if state.ndim != 2 or state.shape[1] != S.WIDTH:
        raise WorldError(f"step: state: expected shape (N, {S.WIDTH}), got {state.shape}")
    if track_forces.shape != (state.shape[0], 2):
        raise WorldError(f"step: track_forces: expected shape ({state.shape[0]}, 2), "
                         f"got {track_forces.shape}")
    if not np.isfinite(track_forces).all():
        k = int(np.flatnonzero(~np.isfinite(track_forces).all(axis=1))[0])
        raise WorldError(f"step: track_forces: vehicle {k}: non-finite force "
                         f"{track_forces[k].tolist()}")
    if not dt > 0.0:
        raise WorldError(f"step: dt: expected a time step > 0 s, got {dt!r}")


def step(state: np.ndarray, track_forces: np.ndarray, fields: Fields, params: VehicleParams,
         dt: float) -> np.ndarray:
    """Advance every vehicle by ``dt`` seconds.

    Args:
        state: float64[N, S.WIDTH] (see ``world.state``), on the terrain.
        track_forces: float[N, 2], (F_L, F_R) track forces, lb; clipped to
            +-params.max_track_force_lb (the actuator limit).
        fields: terrain (ft) and friction multiplier fields.
        params: vehicle parameters.
        dt: time step, s.

    Returns:
        A new float64[N, S.WIDTH] state.  A vehicle whose step would leave the field is put on
        the boundary with EDGE = 1: the part of its velocity that would take it out is removed
        (:func:`slide_along_edge`), the motion along the edge is kept; it may drive back in on
        a later step.
    """
    state = np.asarray(state, dtype=np.float64)
    track_forces = np.asarray(track_forces, dtype=np.float64)
    check_step_inputs(state, track_forces, dt)
    # Columns are strided views (exact for arithmetic); inputs of transcendental functions are
    # made contiguous so that a row's result never depends on the batch's memory layout.
    x, y, roll, pitch = state[:, S.X], state[:, S.Y], state[:, S.ROLL], state[:, S.PITCH]
    yaw = np.ascontiguousarray(state[:, S.YAW])
    limit = params.max_track_force_lb
    force = (np.clip(track_forces[:, 0], -limit, limit), np.clip(track_forces[:, 1], -limit, limit))

    _, hx, hy, hxx, hxy, hyy = fields.terrain.evaluate(x, y, 2)
    tilt = surface_tilt(hx, hy)
    u, v, r = state[:, S.U], state[:, S.V], state[:, S.R]
    c0, s0 = np.cos(yaw), np.sin(yaw)
    r11, r12, r21, r22, _, _ = body_axes(tilt, c0, s0)
    n_f = normal_force(params.weight_lb, params.mass_slug, tilt[4], u * r11 + v * r12,
                       u * r21 + v * r22, hxx, hxy, hyy)
    grip = n_f * fields.friction.value(x, y) * (dt / params.mass_slug)

    # Eq. 2.1, semi-implicit: the yaw rate first; the body frame turns by r dt, and H carries
    # (u, v) with it (the fixed-frame velocity is unchanged); forces then act in the new frame.
    r = yaw_rate_update(r, force, grip, params, dt)
    yaw_turned = yaw + dt * r
    c3, s3 = np.cos(yaw_turned), np.sin(yaw_turned)
    r11, r12, r21, r22, r31, r32 = body_axes(tilt, c3, s3)
    # cos and sin of the turn from the two yaws' (angle-difference identities: no more trig).
    u, v = gyroscopic_rotation(u, v, c3 * c0 + s3 * s0, s3 * c0 - c3 * s0)
    # Gravity in body axes: -W times the fixed Z row of R (its e3 part is carried by N_f).
    u, v = translation_update(u, v, force, -params.weight_lb * r31, -params.weight_lb * r32,
                              grip, params, dt)

    # Eq. 2.12-2.13 (errata: S1 S2 C3 in 2.13) with the new velocities; stop at the edge.
    x_free = x + dt * (u * r11 + v * r12)
    y_free = y + dt * (u * r21 + v * r22)
    x_new = np.clip(x_free, *fields.terrain.x_range)
    y_new = np.clip(y_free, *fields.terrain.y_range)
    hit_x, hit_y = x_new != x_free, y_new != y_free
    edge = hit_x | hit_y
    u, v = slide_along_edge(u, v, hit_x, r11, r12)
    u, v = slide_along_edge(u, v, hit_y, r21, r22)
    corner = hit_x & hit_y  # two walls: no motion along both
    u, v = np.where(corner, 0.0, u), np.where(corner, 0.0, v)

    z_new, hx, hy = fields.terrain.evaluate(x_new, y_new, 1)  # eq. 2.14
    roll_new, pitch_new = attitude_from_gradient(hx, hy)  # eq. 2.18-2.19, exact
    out = np.empty_like(state)
    out[:, S.X], out[:, S.Y], out[:, S.Z] = x_new, y_new, z_new
    out[:, S.ROLL], out[:, S.PITCH] = roll_new, pitch_new
    # Eq. 2.20 corrected: d th3/dt = r - sin(th2) d th1/dt (midpoint pitch).
    out[:, S.YAW] = yaw_turned - np.sin(0.5 * (pitch + pitch_new)) * (roll_new - roll)
    out[:, S.U], out[:, S.V] = u, v
    out[:, S.R] = r
    out[:, S.NORMAL_FORCE] = n_f
    out[:, S.EDGE] = edge
    out[:, S.EDGE + 1:] = state[:, S.EDGE + 1:]  # columns added after EDGE are carried over
    return out
