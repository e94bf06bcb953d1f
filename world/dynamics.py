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


def body_axes(hx: np.ndarray, hy: np.ndarray, yaw: np.ndarray) -> tuple[np.ndarray, ...]:
    """The fixed components of e1 and e2 (first two columns of R, eq. 2.9) and N_Z.

    Roll and pitch come straight from the surface gradient (th1 = atan(h_y), th2 =
    asin(-h_x / |n|)), so C1 = 1 / sqrt(1 + h_y^2), S1 = h_y C1, C2 = sqrt(1 + h_y^2) / |n|,
    S2 = -h_x / |n|: the cosines and sines of the state's own angles, without trigonometry.

    Returns:
        (R11, R12, R21, R22, R31, R32, N_Z).
    """
    sec1 = np.sqrt(1.0 + hy * hy)
    n_z = 1.0 / np.sqrt(1.0 + hx * hx + hy * hy)
    c1 = 1.0 / sec1
    s1 = hy * c1
    c2 = sec1 * n_z
    s2 = -hx * n_z
    c3, s3 = np.cos(yaw), np.sin(yaw)
    return (c2 * c3, -c2 * s3,
            s1 * s2 * c3 + c1 * s3, c1 * c3 - s1 * s2 * s3,
            s1 * s3 - c1 * s2 * c3, c1 * s2 * s3 + s1 * c3, n_z)


def body_velocity_update(u, v, r, force, gravity_e1, gravity_e2, grip, params: VehicleParams,
                         dt: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """New (u, v, r) from eq. 2.1, M dq/dt + H = B U - F_N + F_G, by semi-implicit Euler.

    Args:
        u, v, r: body velocities, ft/s, ft/s, rad/s.
        force: (F_L, F_R) track forces, float[N] each, lb, already limited.
        gravity_e1, gravity_e2: weight components along e1, e2 (down the slope), lb.
        grip: s N_f dt / m, the friction impulse per unit coefficient, ft/s.

    H = (-m v r, m u r, 0), B = [[1, 1], [0, 0], [-b/2, b/2]].  Coulomb friction
    (mu_x0 s N_f, mu_y0 s N_f, mu_phi0 s N_f L/4) is applied by projection, then quadratic
    drag linearly implicitly (c |q_old| q_new): neither can reverse a motion, and the drag's
    steady state c q^2 = net force holds exactly.
    """
    m, iz = params.mass_slug, params.iz_slug_ft2
    u_free = u + dt * (v * r + (force[0] + force[1] + gravity_e1) / m)
    v_free = v + dt * (-u * r + gravity_e2 / m)
    r_free = r + dt * (0.5 * params.track_gauge_ft / iz) * (force[1] - force[0])
    u_new = coulomb_projection(u_free, params.mu_x0 * grip)
    v_new = coulomb_projection(v_free, params.mu_y0 * grip)
    r_new = coulomb_projection(r_free, (params.mu_phi0 * params.turn_arm_ft * m / iz) * grip)
    u_new = u_new / (1.0 + (dt * params.surge_drag_lb_s2_ft2 / m) * np.abs(u))
    v_new = v_new / (1.0 + (dt * params.sway_drag_lb_s2_ft2 / m) * np.abs(v))
    r_new = r_new / (1.0 + (dt * params.yaw_drag_lb_ft_s2 / iz) * np.abs(r))
    return u_new, v_new, r_new


def _check(state: np.ndarray, track_forces: np.ndarray, dt: float) -> None:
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
        the boundary with u = v = 0 and EDGE = 1; it may drive back in on a later step.
    """
    state = np.asarray(state, dtype=np.float64)
    track_forces = np.asarray(track_forces, dtype=np.float64)
    _check(state, track_forces, dt)
    # Columns are strided views (exact for arithmetic); inputs of transcendental functions are
    # made contiguous so that a row's result never depends on the batch's memory layout.
    x, y, roll, pitch = state[:, S.X], state[:, S.Y], state[:, S.ROLL], state[:, S.PITCH]
    yaw = np.ascontiguousarray(state[:, S.YAW])
    limit = params.max_track_force_lb
    force = (np.clip(track_forces[:, 0], -limit, limit), np.clip(track_forces[:, 1], -limit, limit))

    _, hx, hy, hxx, hxy, hyy = fields.terrain.evaluate(x, y, 2)
    r11, r12, r21, r22, r31, r32, n_z = body_axes(hx, hy, yaw)
    u, v, r = state[:, S.U], state[:, S.V], state[:, S.R]
    n_f = normal_force(params.weight_lb, params.mass_slug, n_z, u * r11 + v * r12,
                       u * r21 + v * r22, hxx, hxy, hyy)
    grip = n_f * fields.friction.value(x, y) * (dt / params.mass_slug)
    # Gravity in body axes: -W times the fixed Z row of R (its e3 part is carried by N_f).
    u, v, r = body_velocity_update(u, v, r, force, -params.weight_lb * r31,
                                   -params.weight_lb * r32, grip, params, dt)

    # Eq. 2.12-2.13 (errata: S1 S2 C3 in 2.13) with the new velocities; stop at the edge.
    x_free = x + dt * (u * r11 + v * r12)
    y_free = y + dt * (u * r21 + v * r22)
    x_new = np.clip(x_free, *fields.terrain.x_range)
    y_new = np.clip(y_free, *fields.terrain.y_range)
    edge = (x_new != x_free) | (y_new != y_free)

    z_new, hx, hy = fields.terrain.evaluate(x_new, y_new, 1)  # eq. 2.14
    roll_new, pitch_new = attitude_from_gradient(hx, hy)  # eq. 2.18-2.19, exact
    out = np.empty_like(state)
    out[:, S.X], out[:, S.Y], out[:, S.Z] = x_new, y_new, z_new
    out[:, S.ROLL], out[:, S.PITCH] = roll_new, pitch_new
    # Eq. 2.20 corrected: d th3/dt = r - sin(th2) d th1/dt (midpoint pitch).
    out[:, S.YAW] = yaw + dt * r - np.sin(0.5 * (pitch + pitch_new)) * (roll_new - roll)
    out[:, S.U] = np.where(edge, 0.0, u)
    out[:, S.V] = np.where(edge, 0.0, v)
    out[:, S.R] = r
    out[:, S.NORMAL_FORCE] = n_f
    out[:, S.EDGE] = edge
    out[:, S.EDGE + 1:] = state[:, S.EDGE + 1:]  # columns added after EDGE are carried over
    return out
