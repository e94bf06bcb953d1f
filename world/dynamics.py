"""Contact dynamics of a tracked crawler on spline terrain (paper section 2, NOTES model).

One call advances every vehicle by ``dt`` with semi-implicit Euler: body velocities first
(eq. 2.1 with the normal force of eq. 2.3 and Coulomb friction applied by projection), then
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


def normal_force(weight_lb, mass_slug, nz, vx, vy, hxx, hxy, hyy) -> np.ndarray:
    """N_f = W N_Z - m v_f . dN/dt (eq. 2.3 with the curvature term), clamped at >= 0, lb.

    For z = h(x, y) and a tangent velocity, v_f . dN/dt = -N_Z (vx^2 h_xx + 2 vx vy h_xy +
    vy^2 h_yy), so a valley (convex, positive curvature) presses the tracks harder.
    """
    curvature = vx * vx * hxx + 2.0 * vx * vy * hxy + vy * vy * hyy
    return np.maximum(nz * (weight_lb + mass_slug * curvature), 0.0)


def _check(state: np.ndarray, track_forces: np.ndarray, dt: float) -> None:
    if state.ndim != 2 or state.shape[1] != S.WIDTH:
        raise WorldError(f"step: state: expected shape (N, {S.WIDTH}), got {state.shape}")
    if track_forces.shape != (state.shape[0], 2):
        raise WorldError(f"step: track_forces: expected shape ({state.shape[0]}, 2), "
                         f"got {track_forces.shape}")
    if not dt > 0.0:
        raise WorldError(f"step: dt: expected a time step > 0 s, got {dt!r}")


def step(state: np.ndarray, track_forces: np.ndarray, fields: Fields, params: VehicleParams,
         dt: float) -> np.ndarray:
    """Advance every vehicle by ``dt`` seconds.

    Args:
        state: float64[N, S.WIDTH] (see ``world.state``).
        track_forces: float[N, 2], (F_L, F_R) track forces, lb; clipped to
            +-params.max_track_force_lb (the actuator limit).
        fields: terrain (ft) and friction multiplier fields.
        params: vehicle parameters.
        dt: time step, s.

    Returns:
        A new float64[N, S.WIDTH] state.  A vehicle whose step would leave the field is put on
        the boundary with u = v = 0 and EDGE = 1.
    """
    state = np.asarray(state, dtype=np.float64)
    track_forces = np.asarray(track_forces, dtype=np.float64)
    _check(state, track_forces, dt)
    col = np.ascontiguousarray(state.T)  # [WIDTH, N], each row contiguous
    force = np.clip(np.ascontiguousarray(track_forces.T), -params.max_track_force_lb,
                    params.max_track_force_lb)
    x, y, roll, pitch, yaw = col[S.X], col[S.Y], col[S.ROLL], col[S.PITCH], col[S.YAW]
    u, v, r = col[S.U], col[S.V], col[S.R]

    c1, s1 = np.cos(roll), np.sin(roll)
    c2, s2 = np.cos(pitch), np.sin(pitch)
    c3, s3 = np.cos(yaw), np.sin(yaw)
    # Rows X and Y of R's first two columns (e1, e2 in fixed coordinates), eq. 2.9.
    r11, r12 = c2 * c3, -c2 * s3
    r21, r22 = s1 * s2 * c3 + c1 * s3, c1 * c3 - s1 * s2 * s3
    r31, r32 = s1 * s3 - c1 * s2 * c3, c1 * s2 * s3 + s1 * c3

    m, w = params.mass_slug, params.weight_lb
    _, _, _, hxx, hxy, hyy = fields.terrain.evaluate(x, y, 2)
    n_f = normal_force(w, m, c1 * c2, u * r11 + v * r12, u * r21 + v * r22, hxx, hxy, hyy)
    grip = n_f * fields.friction.value(x, y) * (dt / m)  # s N_f dt / m, ft/s per unit mu

    # Eq. 2.1: M dq/dt + H = B U - F_N + F_G, H = (-m v r, m u r, 0); gravity along the slope
    # is -W times the fixed Z row of R.
    u_free = u + dt * (v * r + (force[0] + force[1] - w * r31) / m)
    v_free = v + dt * (-u * r - w * r32 / m)
    r_free = r + dt * (0.5 * params.track_gauge_ft * (force[1] - force[0]) / params.iz_slug_ft2)
    u_new = coulomb_projection(u_free, params.mu_x0 * grip)
    v_new = coulomb_projection(v_free, params.mu_y0 * grip)
    r_new = coulomb_projection(r_free, (params.mu_phi0 * params.turn_arm_ft * m
                                        / params.iz_slug_ft2) * grip)
    # Quadratic drag, linearly implicit (c |q_old| q_new): never reverses the motion and its
    # steady state is exact.
    u_new = u_new / (1.0 + (dt * params.surge_drag_lb_s2_ft2 / m) * np.abs(u))
    v_new = v_new / (1.0 + (dt * params.sway_drag_lb_s2_ft2 / m) * np.abs(v))
    r_new = r_new / (1.0 + (dt * params.yaw_drag_lb_ft_s2 / params.iz_slug_ft2) * np.abs(r))

    # Eq. 2.12-2.13 (errata: S1 S2 C3 in 2.13) with the new velocities.
    x_free = x + dt * (u_new * r11 + v_new * r12)
    y_free = y + dt * (u_new * r21 + v_new * r22)
    (x0, x1), (y0, y1) = fields.terrain.x_range, fields.terrain.y_range
    x_new = np.clip(x_free, x0, x1)
    y_new = np.clip(y_free, y0, y1)
    edge = (x_new != x_free) | (y_new != y_free)
    u_new = np.where(edge, 0.0, u_new)
    v_new = np.where(edge, 0.0, v_new)

    z_new, hx, hy = fields.terrain.evaluate(x_new, y_new, 1)  # eq. 2.14
    roll_new, pitch_new = attitude_from_gradient(hx, hy)
    yaw_new = yaw + dt * r_new - np.sin(0.5 * (pitch + pitch_new)) * (roll_new - roll)

    out = np.empty_like(col)
    out[S.X], out[S.Y], out[S.Z] = x_new, y_new, z_new
    out[S.ROLL], out[S.PITCH], out[S.YAW] = roll_new, pitch_new, yaw_new
    out[S.U], out[S.V], out[S.R] = u_new, v_new, r_new
    out[S.NORMAL_FORCE] = n_f
    out[S.EDGE] = edge
    if S.WIDTH > S.EDGE + 1:
        out[S.EDGE + 1:] = col[S.EDGE + 1:]
    return np.ascontiguousarray(out.T)
