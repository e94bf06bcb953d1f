"""The rerun recording of a mission run (``recording.rrd``): the only module of the reference
run that imports rerun, and only inside :func:`write_recording`.

Entity tree (ft, deg, s; timeline ``time`` is the simulation time as a duration):

- ``world``: view coordinates, right-handed, Z up (static).
- ``world/terrain``: the seabed as a triangle mesh coloured by height (static, logged once).
- ``maps/friction``: the friction multiplier over the field as an image, +Y up (static).
- ``world/vehicles/<k>``: vehicle ``k`` as an oriented box (L x B x H) resting on the seabed,
  labelled with its id, role and mode, at every guidance step.
- ``world/vehicles/<k>/track``: the path driven so far, a line strip, at every guidance step.
- ``plots/spacing/{x,y,z,3d}/<hi>-<lo>``: neighbour offsets (upper-Y minus lower-Y vehicle) and
  3-D distance, as in Fig 4.3; ``plots/spacing/y/desired`` and ``.../band_low|band_high``.
- ``plots/heading/{command,actual,error}``: the leader's heading at every control step (Fig 4.1).
- ``events``: the run's notable events (mode switch, boundary stops) as text log entries.

The geometry (mesh, box poses, track decimation) is computed by pure numpy helpers below;
``write_recording`` only hands their arrays to a ``rerun.RecordingStream``.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from agents.formation import MODE_NAMES
from uucv.record import figures_data
from uucv.record.result import RunResult
from uucv_common.errors import UucvError
from world import state as S

#: Terrain mesh vertex spacing, ft (a 500 x 300 ft field gives 101 x 61 vertices).
TERRAIN_MESH_STEP_FT = 5.0
#: Most points kept in one logged track; longer tracks are decimated (the last point is kept).
MAX_TRACK_POINTS = 1000
#: The simulation timeline.
TIMELINE = "time"
#: Height colour ramp (fraction of the height range -> RGB 0-255), dark deep to pale shallow.
_HEIGHT_RAMP = (
    (0.00, (40, 50, 120)),
    (0.30, (50, 120, 130)),
    (0.55, (90, 150, 80)),
    (0.80, (190, 170, 110)),
    (1.00, (245, 235, 225)),
)
_LEADER_RGB = (20, 20, 20)
#: matplotlib's tab10 cycle, as in the figures.
_TAB10 = ((31, 119, 180), (255, 127, 14), (44, 160, 44), (214, 39, 40), (148, 103, 189),
          (140, 86, 75), (227, 119, 194), (127, 127, 127), (188, 189, 34), (23, 190, 207))


class RecordingError(UucvError):
    """The recording could not be written (bad destination, empty result)."""


# --- pure geometry ------------------------------------------------------------------------------


def terrain_mesh(
    fields: Any, x_range: tuple[float, float], y_range: tuple[float, float], *, step_ft: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The seabed as a triangle mesh over the field.

    Returns vertices float[V, 3] (X, Y, Z ft, row-major over Y then X), triangles uint32[F, 3]
    (counter-clockwise seen from +Z, two per grid cell) and unit vertex normals float[V, 3].
    """
    gx, gy, gz = figures_data.terrain_grid(fields, x_range, y_range, step_ft=step_ft)
    ny, nx = gz.shape
    vertices = np.stack([gx, gy, gz], axis=-1).reshape(-1, 3)
    idx = np.arange(ny * nx).reshape(ny, nx)
    a, b = idx[:-1, :-1].ravel(), idx[:-1, 1:].ravel()
    c, d = idx[1:, :-1].ravel(), idx[1:, 1:].ravel()
    triangles = np.concatenate([np.stack([a, b, d], 1), np.stack([a, d, c], 1)]).astype(np.uint32)
    dz_dy, dz_dx = np.gradient(gz, gy[:, 0], gx[0, :])
    normals = np.stack([-dz_dx, -dz_dy, np.ones_like(gz)], axis=-1).reshape(-1, 3)
    return vertices, triangles, normals / np.linalg.norm(normals, axis=1, keepdims=True)


def height_colors(z: np.ndarray) -> np.ndarray:
    """uint8[V, 3] colours of heights ``z`` (ft) along the deep-to-shallow ramp."""
    z = np.asarray(z, dtype=float)
    span = np.ptp(z)
    frac = (z - z.min()) / span if span > 0 else np.zeros_like(z)
    stops = np.array([s for s, _ in _HEIGHT_RAMP])
    rgb = np.array([c for _, c in _HEIGHT_RAMP], dtype=float)
    return np.stack([np.interp(frac, stops, rgb[:, i]) for i in range(3)], -1).astype(np.uint8)


def friction_image(fields: Any, x_range: tuple[float, float], y_range: tuple[float, float],
                   *, step_ft: float) -> np.ndarray:
    """uint8[rows, cols, 3]: the friction multiplier over the field as an RGB map, +Y up.

    Diverging ramp centred on the nominal multiplier 1: blue (0.5, slippery) - white (1) -
    red (1.5, grippy); one pixel per ``step_ft`` ft.
    """
    gx, gy, _ = figures_data.terrain_grid(fields, x_range, y_range, step_ft=step_ft)
    s = np.asarray(fields.friction.value(gx, gy), dtype=float)
    stops, blue, white, red = [0.5, 1.0, 1.5], (50, 90, 200), (250, 250, 250), (200, 50, 40)
    ramp = np.array([blue, white, red], dtype=float)
    rgb = np.stack([np.interp(s, stops, ramp[:, i]) for i in range(3)], axis=-1)
    return np.ascontiguousarray(rgb[::-1].astype(np.uint8))  # image row 0 is the top (max Y)


def body_quaternions(roll: np.ndarray, pitch: np.ndarray, yaw: np.ndarray) -> np.ndarray:
    """float[..., 4] quaternions (x, y, z, w) of R = Rx(roll) Ry(pitch) Rz(yaw), body to fixed
    (eq. 2.9 as read in docs/paper.md#errata-in-section-2); angles in rad."""
    hr, hp, hy = 0.5 * np.asarray(roll), 0.5 * np.asarray(pitch), 0.5 * np.asarray(yaw)
    cr, sr, cp, sp, cy, sy = np.cos(hr), np.sin(hr), np.cos(hp), np.sin(hp), np.cos(hy), np.sin(hy)
    # qx(roll) * qy(pitch), then * qz(yaw) (Hamilton products written out).
    x, y, z, w = sr * cp, cr * sp, sr * sp, cr * cp
    return np.stack([x * cy + y * sy, y * cy - x * sy, z * cy + w * sy, w * cy - z * sy], -1)


def rotate(quaternions: np.ndarray, vectors: np.ndarray) -> np.ndarray:
    """float[..., 3]: ``vectors`` rotated by unit ``quaternions`` (x, y, z, w)."""
    q, w = quaternions[..., :3], quaternions[..., 3:]
    t = 2.0 * np.cross(q, vectors)
    return vectors + w * t + np.cross(q, t)


def box_centers(result: RunResult, size_ft: tuple[float, float, float]) -> np.ndarray:
    """float[T, N, 3]: centre of each vehicle's box, lifted H/2 along its surface normal, ft."""
    s = result.states
    q = body_quaternions(s[:, :, S.ROLL], s[:, :, S.PITCH], s[:, :, S.YAW])
    up = rotate(q, np.broadcast_to([0.0, 0.0, 1.0], q.shape[:-1] + (3,)))
    return figures_data.positions(result) + 0.5 * size_ft[2] * up


def track_indices(i: int, max_points: int) -> np.ndarray:
    """int[<= max_points]: the steps 0..i drawn in the track at step ``i``, evenly decimated,
    always including the first and the current step."""
    if i + 1 <= max_points:
        return np.arange(i + 1)
    return np.unique(np.linspace(0, i, max_points).round().astype(int))


# --- logging ------------------------------------------------------------------------------------


def write_recording(
    result: RunResult,
    path: str | Path | None,
    *,
    recording: Any = None,
) -> Path | None:
    """Log ``result`` to a rerun recording and return the ``.rrd`` path written (or None).

    With ``recording=None`` a new ``rerun.RecordingStream`` (application id ``uucv``, no
    wall-clock ``log_time`` timeline) is made, saved to ``path`` and closed at the end, so the
    file is complete when this returns.  rerun's global stream is never used.
    With a caller's stream, ``path=None`` logs to the sinks the caller attached (a viewer,
    a memory sink); a ``path`` replaces them with that file, finalized at the end.
    The vehicles are boxes of the mission's hull (``result.vehicle_size_ft``).
    Raises :class:`RecordingError` for an empty result, OSError (naming ``path``) when the
    file cannot be written.
    """
    if len(result.t) == 0 or result.n_vehicles == 0:
        raise RecordingError(f"{path}: cannot record an empty run (no steps or vehicles)")
    if path is None and recording is None:
        raise RecordingError("write_recording: give an .rrd path or a recording stream")
    import rerun as rr

    rec = recording
    if rec is None:
        rec = rr.RecordingStream("uucv")
        rec.set_log_time_enabled(False)  # simulation time only: the content depends on the run
    if path is None:
        rec.send_blueprint(default_blueprint(), make_active=False, make_default=True)
        for log in _PARTS:
            log(rr, rec, result)
        rec.reset_time()
        rec.flush()
        return None
    return _save(rr, rec, result, Path(path))


def _save(rr: Any, rec: Any, result: RunResult, path: Path) -> Path:
    """Log ``result`` into ``path`` (written whole or not at all).  The bytes go through
    rerun's binary stream and are written here, in one piece (each read of the stream is a
    whole encoded stream of its own): a full disk is an OSError naming ``path``, never an
    error (or a stall) in rerun's own writer thread."""
    from uucv_common.files import atomic_binary_file

    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        with atomic_binary_file(path) as fh:
            stream = rec.binary_stream()
            rec.send_blueprint(default_blueprint(), make_active=False, make_default=True)
            for log in _PARTS:
                log(rr, rec, result)
            rec.reset_time()
            _drain(stream, fh)
            rec.disconnect()  # close the stream now rather than at garbage collection
    except OSError as exc:
        raise OSError(exc.errno, exc.strerror, str(path)) from None
    return path


def _drain(stream: Any, fh: Any) -> None:
    """Move what rerun encoded into the file (the stream flushed first)."""
    data = stream.read(flush=True)
    if data:
        fh.write(data)


def default_blueprint() -> Any:
    """The viewer layout: the 3-D world on the left; heading, Y spacing and 3-D distance
    plots stacked on the right (the user can still rearrange everything)."""
    import rerun.blueprint as rrb

    plots = rrb.Vertical(
        rrb.TimeSeriesView(origin="plots/heading", name="leader heading (deg)"),
        rrb.TimeSeriesView(origin="plots/spacing/y", name="neighbour Y spacing (ft)"),
        rrb.TimeSeriesView(origin="plots/spacing/3d", name="neighbour 3-D distance (ft)"),
    )
    world = rrb.Tabs(rrb.Spatial3DView(origin="world", name="mission field"),
                     rrb.Spatial2DView(origin="maps/friction", name="friction multiplier"))
    return rrb.Blueprint(rrb.Horizontal(world, plots, column_shares=[3, 2]),
                         rrb.TimePanel(state="expanded"), collapse_panels=False)


def _vehicle_rgb(result: RunResult) -> list[tuple[int, int, int]]:
    """The figures' vehicle colours (tab10), the leader in near-black."""
    return [_LEADER_RGB if k == result.leader else _TAB10[k % 10]
            for k in range(result.n_vehicles)]


def _log_static(rr: Any, rec: Any, result: RunResult) -> None:
    """World axes, the terrain mesh and the series styles, all static."""
    rec.log("world", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
    if result.fields is not None:
        x_range, y_range = figures_data.field_extent(result.fields, figures_data.positions(result))
        vertices, triangles, normals = terrain_mesh(result.fields, x_range, y_range,
                                                    step_ft=TERRAIN_MESH_STEP_FT)
        rec.log("maps/friction", rr.Image(friction_image(result.fields, x_range, y_range,
                                                         step_ft=TERRAIN_MESH_STEP_FT)),
                static=True)
        rec.log("world/terrain", rr.Mesh3D(vertex_positions=vertices, triangle_indices=triangles,
                                           vertex_normals=normals,
                                           vertex_colors=height_colors(vertices[:, 2])),
                static=True)
    for axis in ("x", "y", "z", "3d"):
        for p, (lo, hi) in enumerate(figures_data.neighbour_pairs(result)):
            color = _TAB10[p % 10]
            rec.log(f"plots/spacing/{axis}/{hi}-{lo}",
                    rr.SeriesLines(colors=[color], names=[f"{hi} - {lo}"]), static=True)
    for name, color in (("desired", (44, 160, 44)), ("band_low", (150, 200, 150)),
                        ("band_high", (150, 200, 150))):
        rec.log(f"plots/spacing/y/{name}", rr.SeriesLines(colors=[color], names=[name]),
                static=True)
    for name, color in (("command", (200, 200, 200)), ("actual", (214, 39, 40)),
                        ("error", (255, 127, 14))):
        rec.log(f"plots/heading/{name}", rr.SeriesLines(colors=[color], names=[name]),
                static=True)


def _log_heading(rr: Any, rec: Any, result: RunResult) -> None:
    """The leader's heading command, actual yaw and error, deg, at every control step."""
    t, cmd, err = figures_data.leader_heading(result)
    t, cmd, err = rr.TimeColumn(TIMELINE, duration=t), np.degrees(cmd), np.degrees(err)
    for name, values in (("command", cmd), ("actual", cmd + err), ("error", err)):
        rec.send_columns(f"plots/heading/{name}", indexes=[t],
                         columns=rr.Scalars.columns(scalars=values))


def _log_events(rr: Any, rec: Any, result: RunResult) -> None:
    for event in result.events:
        rec.set_time(TIMELINE, duration=float(event["t"]))
        details = ", ".join(f"{k}={v}" for k, v in event.items() if k not in ("t", "kind"))
        level = "WARN" if event["kind"] == "boundary" else "INFO"
        rec.log("events", rr.TextLog(f"{event['kind']}" + (f" ({details})" if details else ""),
                                     level=level))


def _log_steps(rr: Any, rec: Any, result: RunResult, size_ft: tuple[float, float, float]) -> None:
    """Vehicles, tracks and spacing series at every guidance step."""
    s = result.states
    quats = body_quaternions(s[:, :, S.ROLL], s[:, :, S.PITCH], s[:, :, S.YAW])
    centers = box_centers(result, size_ft)
    pos = figures_data.positions(result)
    offsets = figures_data.neighbour_offsets(result)
    pairs = figures_data.neighbour_pairs(result)
    colors = _vehicle_rgb(result)
    half = [0.5 * v for v in size_ft]
    d = result.desired_spacing_ft
    for i, t in enumerate(np.asarray(result.t, dtype=float)):
        rec.set_time(TIMELINE, duration=t)
        keep = track_indices(i, MAX_TRACK_POINTS)
        for k in range(result.n_vehicles):
            rec.log(f"world/vehicles/{k}", rr.Boxes3D(
                centers=[centers[i, k]], half_sizes=[half], quaternions=[quats[i, k]],
                colors=[colors[k]], labels=[_vehicle_text(result, i, k)],
                fill_mode="solid"))
            rec.log(f"world/vehicles/{k}/track",
                    rr.LineStrips3D([pos[keep, k]], colors=[colors[k]], radii=[0.3]))
        for j, axis in enumerate(("x", "y", "z", "3d")):
            for p, (lo, hi) in enumerate(pairs):
                rec.log(f"plots/spacing/{axis}/{hi}-{lo}", rr.Scalars(offsets[i, p, j]))
        for name, value in (("desired", d), ("band_low", d - figures_data.SPACING_BAND_FT),
                            ("band_high", d + figures_data.SPACING_BAND_FT)):
            rec.log(f"plots/spacing/y/{name}", rr.Scalars(value))


def _vehicle_text(result: RunResult, i: int, k: int) -> str:
    role = "leader" if k == result.leader else f"follows {int(result.leaders[k])}"
    return f"{k} {role}, {MODE_NAMES.get(int(result.mode[i, k]), '?')}"


def _log_vehicles(rr: Any, rec: Any, result: RunResult) -> None:
    _log_steps(rr, rec, result, result.vehicle_size_ft)


#: What a recording holds, logged in this order.
_PARTS = (_log_static, _log_heading, _log_events, _log_vehicles)
