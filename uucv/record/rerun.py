"""The rerun recording of a mission run (``recording.rrd``): the only module of the reference
run that imports rerun, and only inside :func:`write_recording`.

Entity tree (ft, deg, s; timeline ``time`` is the simulation time as a duration):

- ``world``: view coordinates, right-handed, Z up (static).
- ``world/terrain``: the seabed as a triangle mesh coloured by height (static, logged once).
- ``maps/friction``: the friction multiplier over the field as an image, +Y up (static).
- ``world/vehicles``: the modes' annotation context (class = mode, :data:`MODE_RGB`), static.
- ``world/vehicles/<k>``: vehicle ``k`` as an oriented box (L x B x H) resting on the seabed,
  in its colour, at every guidance step.
- ``world/vehicles/<k>/marker``: a dot of a fixed screen size at the box's centre, coloured
  by the vehicle's mode, with its short label (``k``, ``k leader``), at every guidance step.
- ``world/vehicles/<k>/track``: the path driven so far, a line strip, at every guidance step.
- ``world/paths/<k>``: the whole path, faint, static (logged at the end).
- ``plots/spacing/{x,y,z,3d}/<hi>-<lo>``: neighbour offsets (upper-Y minus lower-Y vehicle) and
  3-D distance, as in Fig 4.3; ``plots/spacing/y/desired`` and ``.../band_low|band_high``.
- ``plots/heading/{command,actual,error}``: the leader's heading at every control step (Fig 4.1).
- ``events``: the run's notable events (mode switch, boundary stops) as text log entries.

The geometry (mesh, box poses, track decimation) is computed by pure numpy helpers below;
the logging functions only hand their arrays to a ``rerun.RecordingStream``.  A recording is
:func:`log_start` (the layout, :func:`default_blueprint`, and the static scene), one
:meth:`StepLog.log` per output row, then :func:`log_end`: :func:`write_recording` calls them
on a finished run, the world's live recording (``world.live``) as the run goes.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from agents.formation import MODE_CENTRALIZED, MODE_DECENTRALIZED, MODE_NAMES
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
#: The leader's colour in the 3-D views.
LEADER_RGB = (245, 245, 245)
#: Each mode's colour (the vehicles' markers and labels): amber while the board commands,
#: cyan once the vehicles decide for themselves.
MODE_RGB = {MODE_CENTRALIZED: (250, 190, 40), MODE_DECENTRALIZED: (60, 210, 230)}
#: The Y-spacing panel's reference lines: the desired spacing and the band's two edges.
SPACING_LINE_RGB = {"desired": (44, 160, 44), "band_low": (120, 170, 255),
                    "band_high": (255, 130, 110)}
#: Radii in the viewer's ui points (scale-free: seen at any zoom): vehicle markers, tracks.
MARKER_UI_POINTS = 6.0
TRACK_UI_POINTS = 1.5
#: Radius of the whole paths (static, under the tracks), ui points, and their opacity.
PATH_UI_POINTS, PATH_ALPHA = 1.0, 120
#: The follow camera's offset from the leader, in widths of the formation: behind, above.
FOLLOW_BEHIND, FOLLOW_ABOVE = 0.8, 1.2
#: The viewer's vertical field of view, as tan(fov / 2) (rerun's 3-D views: about 52 deg), and
#: the width / height of the plan view the layout gives (for framing it).
TAN_HALF_FOV, TOP_VIEW_ASPECT = 0.49, 1.9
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


def box_centers(states: np.ndarray, size_ft: tuple[float, float, float]) -> np.ndarray:
    """float[..., 3]: centre of each vehicle's box, lifted H/2 along its surface normal, ft,
    from state rows float[..., S.WIDTH]."""
    q = body_quaternions(states[..., S.ROLL], states[..., S.PITCH], states[..., S.YAW])
    up = rotate(q, np.broadcast_to([0.0, 0.0, 1.0], q.shape[:-1] + (3,)))
    return states[..., [S.X, S.Y, S.Z]] + 0.5 * size_ft[2] * up


def track_indices(i: int, max_points: int) -> np.ndarray:
    """int[<= max_points]: the steps 0..i drawn in the track at step ``i``, evenly decimated,
    always including the first and the current step."""
    if i + 1 <= max_points:
        return np.arange(i + 1)
    return np.unique(np.linspace(0, i, max_points).round().astype(int))


# --- what the recording draws ------------------------------------------------------------------


@dataclass(frozen=True)
class Scene:
    """What stays the same over a run's recording: the vehicles, who leads, the neighbour
    pairs of the spacing plots, the field and the run's length (the view is framed on them)."""

    n_vehicles: int
    #: The group leader (the follow camera tracks it; drawn white).
    leader: int
    #: int[P, 2]: (lower-Y, upper-Y) neighbours in initial-Y order (``figures_data``).
    pairs: np.ndarray
    #: The hull, length x width x height, ft.
    size_ft: tuple[float, float, float]
    desired_spacing_ft: float
    #: The run's length, s: the time axis of the plots.
    duration_s: float
    #: float[N, 3]: every vehicle's position at the start, ft.
    start_ft: np.ndarray
    #: ((x0, x1), (y0, y1)) of the field, ft.
    extent_ft: tuple[tuple[float, float], tuple[float, float]]
    #: The leader's heading at the start, rad (the follow camera sits behind it).
    start_yaw_rad: float = 0.0

    @property
    def colors(self) -> list[tuple[int, int, int]]:
        """Each vehicle's colour: the figures' tab10, the leader white (the figures' black
        would not show on the viewer's dark background)."""
        return [LEADER_RGB if k == self.leader else _TAB10[k % 10]
                for k in range(self.n_vehicles)]


def scene_of(result: RunResult) -> Scene:
    """The :class:`Scene` of a finished run."""
    pos = figures_data.positions(result)
    return Scene(result.n_vehicles, int(result.leader), figures_data.neighbour_pairs(result),
                 tuple(result.vehicle_size_ft), float(result.desired_spacing_ft),
                 float(result.t[-1]), pos[0].copy(), figures_data.field_extent(result.fields, pos),
                 float(result.states[0, result.leader, S.YAW]))


def scene_at_start(plan: Any, fields: Any, start_states: np.ndarray) -> Scene:
    """The :class:`Scene` of a run about to be recorded step by step (the world's live
    recording): ``plan`` an ``agents.guidance.Plan``, ``start_states`` float[N, S.WIDTH]."""
    pos = start_states[None, :, [S.X, S.Y, S.Z]]
    return Scene(plan.n_vehicles, int(plan.topology.leader),
                 figures_data.pairs_in_y_order(pos[0, :, 1]), tuple(plan.vehicle_size_ft),
                 float(plan.params.desired_spacing_ft), plan.n_steps * plan.dt, pos[0].copy(),
                 figures_data.field_extent(fields, pos),
                 float(start_states[plan.topology.leader, S.YAW]))


def mode_class_ids(mode: np.ndarray) -> np.ndarray:
    """uint16[N]: the annotation class of each vehicle's mode (:data:`MODE_RGB`)."""
    return np.asarray(mode, dtype=np.uint16)


# --- the viewer's layout ------------------------------------------------------------------------


def follow_eye(scene: Scene) -> Any:
    """The follow camera: behind the leader (against the heading it starts with) and above
    it, looking at it and tracking it, far enough for the whole formation."""
    import rerun.blueprint as rrb

    span = float(np.ptp(scene.start_ft[:, :2], axis=0).max()) + 4.0 * scene.size_ft[0]
    target = scene.start_ft[scene.leader]
    yaw = scene.start_yaw_rad if np.isfinite(scene.start_yaw_rad) else 0.0
    offset = np.array([-FOLLOW_BEHIND * np.cos(yaw), -FOLLOW_BEHIND * np.sin(yaw),
                       FOLLOW_ABOVE]) * max(span, 20.0)
    return rrb.EyeControls3D(kind=rrb.Eye3DKind.Orbital, position=target + offset,
                             look_target=target, eye_up=(0.0, 0.0, 1.0),
                             tracking_entity=f"world/vehicles/{scene.leader}/marker")


def top_eye(scene: Scene) -> Any:
    """The plan view of Fig 4.2: straight down on the middle of the field, +Y up, high
    enough for the whole field."""
    import rerun.blueprint as rrb

    (x0, x1), (y0, y1) = scene.extent_ft
    centre = np.array([0.5 * (x0 + x1), 0.5 * (y0 + y1), 0.0])
    height = 1.05 * max(y1 - y0, (x1 - x0) / TOP_VIEW_ASPECT) / (2.0 * TAN_HALF_FOV)
    return rrb.EyeControls3D(kind=rrb.Eye3DKind.Orbital, position=centre + [0.0, 0.0, height],
                             look_target=centre, eye_up=(0.0, 1.0, 0.0))


def whole_run_axis(scene: Scene) -> Any:
    """The plots' time axis: 0 to the end of the run (not rerun's default window around the
    time cursor)."""
    import rerun as rr
    import rerun.blueprint as rrb

    return rrb.TimeAxis(view_range=rr.TimeRange(
        start=rr.TimeRangeBoundary.absolute(seconds=0.0),
        end=rr.TimeRangeBoundary.absolute(seconds=scene.duration_s)))


def default_blueprint(scene: Scene) -> Any:
    """The viewer layout: on the left the formation seen from behind and above, the camera
    following the leader, over the whole field seen from above with the tracks (Fig 4.2; the
    friction map in a tab beside it); on the right the leader's heading, the neighbour Y
    spacing and the 3-D distances over the whole run."""
    import rerun.blueprint as rrb

    axis = whole_run_axis(scene)
    plots = rrb.Vertical(
        rrb.TimeSeriesView(origin="plots/heading", name="leader heading (deg)", axis_x=axis),
        rrb.TimeSeriesView(origin="plots/spacing/y", name="neighbour Y spacing (ft)",
                           axis_x=axis),
        rrb.TimeSeriesView(origin="plots/spacing/3d", name="neighbour 3-D distance (ft)",
                           axis_x=axis),
    )
    follow = rrb.Spatial3DView(origin="world", name="formation (following the leader)",
                               eye_controls=follow_eye(scene))
    field = rrb.Tabs(rrb.Spatial3DView(origin="world", name="field from above",
                                       eye_controls=top_eye(scene)),
                     rrb.Spatial2DView(origin="maps/friction", name="friction multiplier"))
    return rrb.Blueprint(rrb.Horizontal(rrb.Vertical(follow, field, row_shares=[1, 1]), plots,
                                        column_shares=[3, 2]),
                         rrb.TimePanel(state="collapsed", timeline=TIMELINE),
                         collapse_panels=True)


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
        _log_run(rr, rec, result)
        rec.flush()
        return None
    return _save(rr, rec, result, Path(path))


def _log_run(rr: Any, rec: Any, result: RunResult) -> None:
    """The whole recording of ``result`` (the world's live recording logs the same parts
    as the run goes: ``world.live``)."""
    steps = log_start(rr, rec, scene_of(result), result.fields)
    log_rows(steps, result)
    log_end(rr, rec, result)


def log_start(rr: Any, rec: Any, scene: Scene, fields: Any) -> StepLog:
    """What a recording starts with: the viewer's layout and the static scene; returns the
    :class:`StepLog` the steps go through.  The layout is made active, not only the default:
    a viewer keeps the last layout it showed for the application id ``uucv`` (an older
    uucv's, or one rearranged by hand) and would show that one instead."""
    rec.send_blueprint(default_blueprint(scene), make_active=True, make_default=True)
    log_scene(rr, rec, scene, fields)
    return StepLog(rr, rec, scene)


def log_rows(steps: StepLog, result: RunResult, first: int = 0) -> None:
    """The output rows ``first`` onwards of ``result``, one step each."""
    for i in range(first, len(result.t)):
        steps.log(float(result.t[i]), result.states[i], result.mode[i])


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
            _log_run(rr, rec, result)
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


def log_scene(rr: Any, rec: Any, scene: Scene, fields: Any) -> None:
    """What never changes, static: world axes, the terrain mesh and friction map, the
    modes' colours and names, the series' styles."""
    rec.log("world", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
    rec.log("world/vehicles", rr.AnnotationContext(
        [(mode, MODE_NAMES[mode], MODE_RGB[mode]) for mode in sorted(MODE_NAMES)]), static=True)
    if fields is not None:
        x_range, y_range = scene.extent_ft
        vertices, triangles, normals = terrain_mesh(fields, x_range, y_range,
                                                    step_ft=TERRAIN_MESH_STEP_FT)
        rec.log("maps/friction", rr.Image(friction_image(fields, x_range, y_range,
                                                         step_ft=TERRAIN_MESH_STEP_FT)),
                static=True)
        rec.log("world/terrain", rr.Mesh3D(vertex_positions=vertices, triangle_indices=triangles,
                                           vertex_normals=normals,
                                           vertex_colors=height_colors(vertices[:, 2])),
                static=True)
    for axis in ("x", "y", "z", "3d"):
        for p, (lo, hi) in enumerate(scene.pairs):
            rec.log(f"plots/spacing/{axis}/{hi}-{lo}",
                    rr.SeriesLines(colors=[_TAB10[p % 10]], names=[f"{hi} - {lo}"]),
                    static=True)
    for name, color in SPACING_LINE_RGB.items():
        rec.log(f"plots/spacing/y/{name}", rr.SeriesLines(colors=[color], names=[name]),
                static=True)
    for name, color in (("command", (200, 200, 200)), ("actual", (214, 39, 40)),
                        ("error", (255, 127, 14))):
        rec.log(f"plots/heading/{name}", rr.SeriesLines(colors=[color], names=[name]),
                static=True)


class StepLog:
    """Logs a run one output step at a time: each vehicle's box, marker and track, and the
    spacing series.  The tracks are kept here, so the same object serves a finished run
    (:func:`write_recording`) and one still going (``world.live``)."""

    def __init__(self, rr: Any, rec: Any, scene: Scene) -> None:
        self.rr, self.rec, self.scene = rr, rec, scene
        self.path: list[np.ndarray] = []  # float[N, 3] per step logged
        self.colors = scene.colors

    def log(self, t: float, states: np.ndarray, mode: np.ndarray) -> None:
        """Step at ``t`` s: the vehicles' state rows float[N, S.WIDTH] (NaN for one lost) and
        modes int[N]."""
        rr, rec, scene = self.rr, self.rec, self.scene
        rec.set_time(TIMELINE, duration=t)
        pos = states[:, [S.X, S.Y, S.Z]]
        self.path.append(pos)
        quats = body_quaternions(states[:, S.ROLL], states[:, S.PITCH], states[:, S.YAW])
        centers = box_centers(states, scene.size_ft)
        track = np.stack([self.path[i] for i in  # the decimated steps only
                          track_indices(len(self.path) - 1, MAX_TRACK_POINTS)])
        half = [0.5 * v for v in scene.size_ft]
        classes = mode_class_ids(mode)
        for k in range(scene.n_vehicles):
            rec.log(f"world/vehicles/{k}", rr.Boxes3D(
                centers=[centers[k]], half_sizes=[half], quaternions=[quats[k]],
                colors=[self.colors[k]], fill_mode="solid"))
            rec.log(f"world/vehicles/{k}/marker", rr.Points3D(
                [centers[k]], radii=[-MARKER_UI_POINTS], class_ids=[classes[k]],
                labels=[vehicle_label(scene, k)], show_labels=True))
            rec.log(f"world/vehicles/{k}/track",
                    rr.LineStrips3D([track[:, k]], colors=[self.colors[k]],
                                    radii=[-TRACK_UI_POINTS]))
        d = pos[scene.pairs[:, 1]] - pos[scene.pairs[:, 0]]
        offsets = np.concatenate([d, np.linalg.norm(d, axis=-1, keepdims=True)], axis=-1)
        for j, axis in enumerate(("x", "y", "z", "3d")):
            for p, (lo, hi) in enumerate(scene.pairs):
                rec.log(f"plots/spacing/{axis}/{hi}-{lo}", rr.Scalars(offsets[p, j]))
        desired, band = scene.desired_spacing_ft, figures_data.SPACING_BAND_FT
        for name, value in (("desired", desired), ("band_low", desired - band),
                            ("band_high", desired + band)):
            rec.log(f"plots/spacing/y/{name}", rr.Scalars(value))


def vehicle_label(scene: Scene, k: int) -> str:
    """The short label of vehicle ``k`` in the 3-D views: its id (``k leader`` for the
    leader); the mode is the marker's colour (:data:`MODE_RGB`)."""
    return f"{k} leader" if k == scene.leader else str(k)


def log_end(rr: Any, rec: Any, result: RunResult) -> None:
    """What the run gives at its end: the whole paths (static: seen at any time, as in
    Fig 4.2), the leader's heading at every control step and the events; the time reset
    after."""
    _log_paths(rr, rec, result)
    _log_heading(rr, rec, result)
    _log_events(rr, rec, result)
    rec.reset_time()


def _log_paths(rr: Any, rec: Any, result: RunResult) -> None:
    """Each vehicle's whole path (decimated as the tracks are), faint, static."""
    pos = figures_data.positions(result)[track_indices(len(result.t) - 1, MAX_TRACK_POINTS)]
    for k, rgb in enumerate(scene_of(result).colors):
        alive = np.isfinite(pos[:, k]).all(axis=1)
        rec.log(f"world/paths/{k}", rr.LineStrips3D([pos[alive, k]], colors=[(*rgb, PATH_ALPHA)],
                                                     radii=[-PATH_UI_POINTS]), static=True)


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
