"""Tests of uucv.record.rerun: the pure geometry by hand and against scipy, and a recording of a
synthetic run saved to a temporary .rrd and read back with rerun's chunk reader."""

from __future__ import annotations

from collections import defaultdict
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from uucv.record import figures_data
from uucv.record import rerun as record_rerun
from world import state as S
from world.fields import Fields, build_field, plane_spec

N_STEPS = 40


# --- pure geometry ------------------------------------------------------------------------------


def test_quaternion_of_pure_yaw_by_hand():
    q = record_rerun.body_quaternions(np.array(0.0), np.array(0.0), np.array(np.pi / 2))
    np.testing.assert_allclose(q, [0.0, 0.0, np.sqrt(0.5), np.sqrt(0.5)], atol=1e-15)
    # +X body axis points along +Y after a 90 degree yaw (yaw from +X towards +Y).
    np.testing.assert_allclose(record_rerun.rotate(q, np.array([1.0, 0.0, 0.0])), [0, 1, 0],
                               atol=1e-15)


def test_quaternions_match_rx_ry_rz_from_scipy():
    rng = np.random.default_rng(7)
    angles = rng.uniform(-1.2, 1.2, size=(50, 3))
    q = record_rerun.body_quaternions(angles[:, 0], angles[:, 1], angles[:, 2])
    ref = Rotation.from_euler("XYZ", angles)  # intrinsic X, Y, Z: R = Rx Ry Rz
    np.testing.assert_allclose(Rotation.from_quat(q).as_matrix(), ref.as_matrix(), atol=1e-12)
    v = rng.normal(size=(50, 3))
    np.testing.assert_allclose(record_rerun.rotate(q, v), ref.apply(v), atol=1e-12)


def test_body_up_axis_is_the_surface_normal_of_notes():
    # docs/paper.md#errata-in-section-2: R e3 = (S2, -S1 C2, C1 C2), independent of yaw.
    roll, pitch = np.array([0.3, -0.2]), np.array([0.1, 0.4])
    for yaw in (0.0, 2.0):
        q = record_rerun.body_quaternions(roll, pitch, np.full(2, yaw))
        up = record_rerun.rotate(q, np.array([[0.0, 0.0, 1.0]] * 2))
        expected = np.stack([np.sin(pitch), -np.sin(roll) * np.cos(pitch),
                             np.cos(roll) * np.cos(pitch)], -1)
        np.testing.assert_allclose(up, expected, atol=1e-12)


def _plane_fields() -> Fields:
    """z = 0.1 x + 0.2 y + 3 on 0..40 x 0..20 ft (a spline reproduces a plane to rounding)."""
    plane = build_field(plane_spec(slope_x=0.1, slope_y=0.2, z0_ft=3.0,
                                   size_x_ft=40.0, size_y_ft=20.0))
    return Fields(terrain=plane, friction=plane)


def test_terrain_mesh_of_a_plane():
    v, tri, n = record_rerun.terrain_mesh(_plane_fields(), (0.0, 40.0), (0.0, 20.0), step_ft=10.0)
    assert v.shape == (5 * 3, 3) and tri.shape == (2 * 4 * 2, 3) and tri.dtype == np.uint32
    np.testing.assert_allclose(v[:, 2], 0.1 * v[:, 0] + 0.2 * v[:, 1] + 3.0, atol=1e-12)
    np.testing.assert_allclose(v[1], [10.0, 0.0, 4.0], atol=1e-12)  # row-major: X varies fastest
    expected_normal = np.array([-0.1, -0.2, 1.0]) / np.sqrt(1.05)
    np.testing.assert_allclose(n, np.broadcast_to(expected_normal, n.shape), atol=1e-12)
    # Every triangle counter-clockwise seen from above, and the cells tile the field: total
    # projected area = 40 x 20 ft.
    a, b, c = v[tri[:, 0], :2], v[tri[:, 1], :2], v[tri[:, 2], :2]
    cross = (b - a)[:, 0] * (c - a)[:, 1] - (b - a)[:, 1] * (c - a)[:, 0]
    assert np.all(cross > 0)
    assert cross.sum() / 2 == pytest.approx(800.0)


def test_height_colors_follow_the_ramp():
    rgb = record_rerun.height_colors(np.array([0.0, 30.0, 15.0]))
    assert rgb[0].tolist() == [40, 50, 120] and rgb[1].tolist() == [245, 235, 225]
    assert record_rerun.height_colors(np.array([5.0, 5.0])).tolist() == [[40, 50, 120]] * 2


def test_friction_image_is_a_diverging_map_with_y_up():
    low = build_field(plane_spec(slope_y=1.0 / 20.0, z0_ft=0.5, size_x_ft=40.0, size_y_ft=20.0))
    fields = Fields(terrain=low, friction=low)  # friction 0.5 at Y = 0 rising to 1.5 at Y = 20
    img = record_rerun.friction_image(fields, (0.0, 40.0), (0.0, 20.0), step_ft=10.0)
    assert img.shape == (3, 5, 3) and img.dtype == np.uint8
    assert img[-1, 0].tolist() == [50, 90, 200]  # bottom row: Y = 0, slippery blue
    assert img[1, 2].tolist() == [250, 250, 250]  # Y = 10: nominal 1.0, white
    assert img[0, 4].tolist() == [200, 50, 40]  # top row: Y = 20, grippy red


def test_track_indices_keep_first_and_current_step():
    np.testing.assert_array_equal(record_rerun.track_indices(4, 10), np.arange(5))
    idx = record_rerun.track_indices(5000, 1000)
    assert len(idx) <= 1000 and idx[0] == 0 and idx[-1] == 5000
    assert np.all(np.diff(idx) > 0)


# --- round trip through an .rrd file ------------------------------------------------------------


def _read(path: Path) -> dict[str, list]:
    """Chunks of the first recording in ``path``, by entity path."""
    from rerun.chunk import RrdReader

    chunks = defaultdict(list)
    for chunk in RrdReader(path).stream().to_chunks():
        chunks[chunk.entity_path].append(chunk)
    return chunks


def _temporal(chunks: list, column: str) -> tuple[np.ndarray, list]:
    """Time (s) and values of ``column`` over all temporal chunks of one entity, time-sorted."""
    times, values = [], []
    for chunk in chunks:
        if chunk.is_static:
            continue
        batch = chunk.to_record_batch()
        times += [v.value / 1e9 for v in batch.column(record_rerun.TIMELINE)]
        values += batch.column(column).to_pylist()
    order = np.argsort(times, kind="stable")
    return np.asarray(times)[order], [values[i] for i in order]


@pytest.fixture(scope="module")
def recorded(tmp_path_factory, synthetic_result):
    result = synthetic_result(N_STEPS)
    path = tmp_path_factory.mktemp("rrd") / "sub" / "recording.rrd"
    assert record_rerun.write_recording(result, path) == path
    return result, _read(path)


def test_entity_paths(recorded):
    result, chunks = recorded
    n = result.n_vehicles
    pairs = ["1-0", "2-1", "3-2", "4-3"]  # synthetic vehicles start in index order along Y
    expected = {"/world", "/world/terrain", "/maps/friction", "/events"}
    expected |= {"/world/vehicles"}  # the modes' annotation context
    expected |= {f"/world/vehicles/{k}{part}" for k in range(n)
                 for part in ("", "/marker", "/track")}
    expected |= {f"/world/paths/{k}" for k in range(n)}
    expected |= {f"/plots/spacing/{a}/{p}" for a in ("x", "y", "z", "3d") for p in pairs}
    expected |= {f"/plots/spacing/y/{s}" for s in ("desired", "band_low", "band_high")}
    expected |= {f"/plots/heading/{s}" for s in ("command", "actual", "error")}
    assert set(chunks) - {"/__properties"} == expected


def test_terrain_is_one_static_mesh_of_the_field(recorded):
    result, chunks = recorded
    terrain = chunks["/world/terrain"]
    assert len(terrain) == 1 and terrain[0].is_static and terrain[0].timeline_names == []
    batch = terrain[0].to_record_batch()
    vertices = np.array(batch.column("Mesh3D:vertex_positions").to_pylist()[0])
    assert vertices.shape == (101 * 61, 3)  # 500 x 300 ft at 5 ft
    assert vertices[:, 0].min() == 0.0 and vertices[:, 0].max() == 500.0
    assert vertices[:, 1].max() == 300.0
    np.testing.assert_allclose(vertices[:, 2],
                               result.fields.terrain.height(vertices[:, 0], vertices[:, 1]),
                               rtol=1e-6, atol=1e-4)  # float32 storage
    assert len(batch.column("Mesh3D:triangle_indices").to_pylist()[0]) == 2 * 100 * 60
    (friction,) = chunks["/maps/friction"]
    assert friction.is_static


def test_one_vehicle_pose_per_step_resting_on_the_seabed(recorded):
    result, chunks = recorded
    pos = figures_data.positions(result)
    normal = result.fields.terrain.normal(pos[..., 0], pos[..., 1])
    lift = 0.5 * result.vehicle_size_ft[2]
    for k in range(result.n_vehicles):
        t, centers = _temporal(chunks[f"/world/vehicles/{k}"], "Boxes3D:centers")
        np.testing.assert_allclose(t, result.t)  # N_STEPS distinct steps on the timeline
        centers = np.array([row[0] for row in centers])
        np.testing.assert_allclose(centers, pos[:, k] + lift * normal[:, k], atol=1e-3)
        t, marked = _temporal(chunks[f"/world/vehicles/{k}/marker"], "Points3D:positions")
        np.testing.assert_allclose(np.array([row[0] for row in marked]), centers, atol=1e-6)


def test_labels_are_short_ids_the_mode_is_the_markers_colour(recorded):
    """One short label per vehicle (its id; the leader's says so), on the marker; the mode
    is the marker's annotation class, whose colour and name the static context gives."""
    result, chunks = recorded
    for k in range(result.n_vehicles):
        _, labels = _temporal(chunks[f"/world/vehicles/{k}/marker"], "Points3D:labels")
        want = f"{k} leader" if k == result.leader else str(k)
        assert labels == [[want]] * N_STEPS
        _, classes = _temporal(chunks[f"/world/vehicles/{k}/marker"], "Points3D:class_ids")
        assert np.ravel(classes).tolist() == result.mode[:, k].tolist()  # 0 -> 1 at 9 s
        box = chunks[f"/world/vehicles/{k}"][0].to_record_batch()
        assert "Boxes3D:labels" not in box.schema.names  # no second, overlapping label
    (context,) = chunks["/world/vehicles"]
    assert context.is_static
    ((classes,),) = context.to_record_batch().column("AnnotationContext:context").to_pylist()
    by_id = {c["class_id"]: c["class_description"]["info"] for c in classes}
    assert {i: info["label"] for i, info in by_id.items()} == {0: "centralized",
                                                               1: "decentralized"}
    assert [_rgb(by_id[i]["color"]) for i in (0, 1)] == [record_rerun.MODE_RGB[0],
                                                         record_rerun.MODE_RGB[1]]
    assert record_rerun.MODE_RGB[0] != record_rerun.MODE_RGB[1]


def _rgb(packed: int) -> tuple[int, int, int]:
    """rerun's 0xRRGGBBAA colour as (R, G, B)."""
    return (packed >> 24) & 255, (packed >> 16) & 255, (packed >> 8) & 255


def _luminance(rgb: tuple[int, int, int]) -> float:
    return (0.2126 * rgb[0] + 0.7152 * rgb[1] + 0.0722 * rgb[2]) / 255.0


def test_the_leader_is_drawn_bright_on_the_dark_viewer(recorded):
    result, chunks = recorded
    _, colors = _temporal(chunks[f"/world/vehicles/{result.leader}"], "Boxes3D:colors")
    _, track = _temporal(chunks[f"/world/vehicles/{result.leader}/track"],
                         "LineStrips3D:colors")
    assert _rgb(colors[0][0]) == _rgb(track[0][0])
    assert _luminance(_rgb(colors[0][0])) > 0.8  # not the figures' near-black


def test_markers_and_tracks_have_a_screen_size(recorded):
    """Radii in ui points (rerun: negative), so a 2-ft vehicle and its track show at the
    scale of the whole field."""
    result, chunks = recorded
    _, radii = _temporal(chunks["/world/vehicles/0/marker"], "Points3D:radii")
    assert radii[0][0] == -record_rerun.MARKER_UI_POINTS and radii[0][0] <= -4
    _, radii = _temporal(chunks["/world/vehicles/0/track"], "LineStrips3D:radii")
    assert radii[0][0] == -record_rerun.TRACK_UI_POINTS and radii[0][0] <= -1


def test_whole_paths_are_static(recorded):
    """Every vehicle's whole path, static: seen from the first instant the file opens at."""
    result, chunks = recorded
    pos = figures_data.positions(result)
    for k in range(result.n_vehicles):
        (path,) = chunks[f"/world/paths/{k}"]
        assert path.is_static
        (strip,) = path.to_record_batch().column("LineStrips3D:strips").to_pylist()[0]
        np.testing.assert_allclose(np.array(strip), pos[:, k], atol=1e-3)


def test_band_edges_have_their_own_colours(recorded):
    _, chunks = recorded
    colors = {}
    for name in ("desired", "band_low", "band_high"):
        static = [c for c in chunks[f"/plots/spacing/y/{name}"] if c.is_static]
        colors[name] = static[0].to_record_batch().column("SeriesLines:colors").to_pylist()[0]
    assert len({tuple(c) for c in colors.values()}) == 3


def _views(container) -> list:
    """Every view of a blueprint container, depth first."""
    import rerun.blueprint as rrb

    if isinstance(container, rrb.View):
        return [container]
    return [v for c in container.contents for v in _views(c)]


def _value(batch) -> list:
    return batch.as_arrow_array().to_pylist()


def test_default_view_frames_the_formation_and_the_whole_run(synthetic_result):
    """The layout: a 3-D view tracking the leader from behind and above, a plan view of
    the whole field, and plots whose time axis is the whole run."""
    result = synthetic_result(N_STEPS)
    scene = record_rerun.scene_of(result)
    views = _views(record_rerun.default_blueprint(scene).root_container)
    eyes = {v.name: v.properties["EyeControls3D"] for v in views
            if "EyeControls3D" in v.properties}
    follow = eyes["formation (following the leader)"]
    assert _value(follow.tracking_entity) == [f"world/vehicles/{result.leader}/marker"]
    start = figures_data.positions(result)[0, result.leader]
    np.testing.assert_allclose(_value(follow.look_target)[0], start, rtol=1e-6)
    eye = np.array(_value(follow.position)[0]) - start
    spread = np.ptp(figures_data.positions(result)[0, :, 1])  # the abreast line, ft
    yaw = result.states[0, result.leader, S.YAW]
    heading = np.array([np.cos(yaw), np.sin(yaw)])
    assert eye[:2] @ heading < 0 and eye[2] > 0  # behind the leader, above it
    assert abs(eye[0] * heading[1] - eye[1] * heading[0]) < 1e-6  # on its axis
    assert np.linalg.norm(eye) > spread  # far enough to see the whole line
    top = eyes["field from above"]
    (x0, x1), (y0, y1) = figures_data.field_extent(result.fields, figures_data.positions(result))
    target = _value(top.look_target)[0]
    np.testing.assert_allclose(target[:2], [(x0 + x1) / 2, (y0 + y1) / 2])
    np.testing.assert_allclose(np.array(_value(top.position)[0])[:2], target[:2])
    height = _value(top.position)[0][2] - target[2]
    assert 2 * height * record_rerun.TAN_HALF_FOV >= y1 - y0  # the field's height fits
    plots = [v for v in views if "TimeAxis" in v.properties]
    assert len(plots) == 3
    for view in plots:
        assert _value(view.properties["TimeAxis"].view_range) == [
            {"start": 0, "end": int(round(result.t[-1] * 1e9))}]


def test_tracks_grow_by_one_point_per_step(recorded):
    result, chunks = recorded
    pos = figures_data.positions(result)
    t, strips = _temporal(chunks["/world/vehicles/3/track"], "LineStrips3D:strips")
    assert [len(s[0]) for s in strips] == list(range(1, N_STEPS + 1))
    np.testing.assert_allclose(np.array(strips[-1][0]), pos[:, 3], atol=1e-3)


def test_spacing_and_heading_series(recorded):
    result, chunks = recorded
    offsets = figures_data.neighbour_offsets(result)
    t, y = _temporal(chunks["/plots/spacing/y/2-1"], "Scalars:scalars")
    np.testing.assert_allclose(t, result.t)
    np.testing.assert_allclose(np.ravel(y), offsets[:, 1, 1])
    assert 23.5 < y[0][0] < 24.5 and abs(y[-1][0] - 27.0) < 1.0  # converging 24 -> 27 ft
    _, desired = _temporal(chunks["/plots/spacing/y/desired"], "Scalars:scalars")
    assert np.ravel(desired).tolist() == [27.0] * N_STEPS
    t, cmd = _temporal(chunks["/plots/heading/command"], "Scalars:scalars")
    np.testing.assert_allclose(t, result.fine_t, atol=1e-9)
    np.testing.assert_allclose(np.ravel(cmd), np.degrees(result.fine_leader_heading_cmd))
    t, text = _temporal(chunks["/events"], "TextLog:text")
    assert t.tolist() == [9.0]
    assert text == [["mode_switch (from=centralized, to=decentralized)"]]


def test_caller_stream_is_used_and_file_finalized(tmp_path, synthetic_result):
    import rerun as rr
    from rerun.chunk import RrdReader

    rec = rr.RecordingStream("uucv_test", recording_id="run-42")
    path = record_rerun.write_recording(synthetic_result(5), tmp_path / "r.rrd",
                                     recording=rec)
    reader = RrdReader(path)
    (entry,) = reader.recordings()
    assert entry.application_id == "uucv_test" and entry.recording_id == "run-42"
    (blueprint,) = reader.blueprints()  # the default viewer layout travels with the file
    assert blueprint.application_id == "uucv_test"


def test_bad_input_raises_recording_error(tmp_path, synthetic_result):
    result = synthetic_result(5)
    empty = replace(result, t=result.t[:0], states=result.states[:0], mode=result.mode[:0])
    with pytest.raises(record_rerun.RecordingError, match="empty run"):
        record_rerun.write_recording(empty, tmp_path / "e.rrd")
    with pytest.raises(record_rerun.RecordingError, match="give an .rrd path"):
        record_rerun.write_recording(result, None)
    blocker = tmp_path / "file"
    blocker.write_text("")
    with pytest.raises(OSError) as failed:  # the file is named, for the command's one line
        record_rerun.write_recording(result, blocker / "r.rrd")
    assert failed.value.filename == str(blocker / "r.rrd")


def test_caller_stream_without_path_keeps_its_sinks(tmp_path, synthetic_result):
    import rerun as rr

    rec = rr.RecordingStream("uucv_test")
    memory = rec.memory_recording()
    assert record_rerun.write_recording(synthetic_result(6), None, recording=rec) is None
    path = tmp_path / "memory.rrd"
    path.write_bytes(memory.drain_as_bytes())
    chunks = _read(path)
    t, _ = _temporal(chunks["/world/vehicles/0"], "Boxes3D:centers")
    assert t.tolist() == [0.0, 1.0, 2.0, 3.0, 4.0, 5.0]
    assert chunks["/world/terrain"][0].is_static


def test_the_boxes_are_the_mission_vehicle(tmp_path, synthetic_result):
    """The recording draws each vehicle with its mission's hull, not the paper's."""
    import dataclasses

    result = dataclasses.replace(synthetic_result(3), vehicle_size_ft=(4.0, 3.0, 1.5))
    chunks = _read(record_rerun.write_recording(result, tmp_path / "big.rrd"))
    _, halves = _temporal(chunks[f"/world/vehicles/{result.leader}"], "Boxes3D:half_sizes")
    np.testing.assert_allclose(halves[0], [[2.0, 1.5, 0.75]])


def test_the_layout_is_made_active(synthetic_result):
    """A viewer keeps the last layout it showed for the application id: the recording makes
    its own the active one, not only the default (which a kept layout would hide)."""
    import rerun as rr

    class Spy:
        """A real stream that notes how its layout was sent."""

        def __init__(self) -> None:
            self.stream = rr.RecordingStream("uucv_test")
            self.stream.memory_recording()
            self.sent: list[dict] = []

        def send_blueprint(self, blueprint, **how) -> None:
            self.sent.append(how)
            self.stream.send_blueprint(blueprint, **how)

        def __getattr__(self, name):
            return getattr(self.stream, name)

    spy = Spy()
    record_rerun.write_recording(synthetic_result(3), None, recording=spy)
    assert spy.sent == [{"make_active": True, "make_default": True}]


def test_the_follow_camera_sits_behind_the_starting_heading(synthetic_result):
    """A formation that starts heading +Y is seen from -Y (from behind), not from -X."""
    scene = replace(record_rerun.scene_of(synthetic_result(5)), start_yaw_rad=np.pi / 2)
    eye = record_rerun.follow_eye(scene)
    offset = np.array(_value(eye.position)[0]) - np.array(_value(eye.look_target)[0])
    assert offset[1] < 0 and offset[2] > 0 and abs(offset[0]) < 1e-6
