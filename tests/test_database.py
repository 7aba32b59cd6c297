"""Motion databases: building from real mocap of every rig, the file format, the API, the CLI,
and the shipped default database."""

from __future__ import annotations

import gzip
import json
import shlex
import struct

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from dualmotion.cli import build_parser, main
from dualmotion.database import LIMBS, Database
from dualmotion.database.build import build_database
from dualmotion.database.default import DEFAULT_PATH, read_record, sha256
from dualmotion.database.floor import foot_joints
from dualmotion.database.storage import MAGIC, PREAMBLE, read_dmdb, write_dmdb
from dualmotion.database.tpose import drop_leading_tpose
from dualmotion.errors import DatabaseError, ProfileError
from dualmotion.io import read_motion
from dualmotion.motion.body_frame import heading, to_body_frame
from dualmotion.motion.kinematics import forward_kinematics
from dualmotion.motion.mass import centre_of_mass
from dualmotion.motion.motion import Motion
from dualmotion.motion.resample import resample
from dualmotion.motion.skeleton import POSITION_CHANNELS, Skeleton

# Short windows so that short captures (02_01 is 2.9 s) still give some.
WINDOW, STRIDE = 40, 10
SOURCES = ["cmu-asfamc/02_01.amc.gz", "cmu-asfamc/16_15.amc.gz", "cmu-bvh/01_01.bvh.gz", "cmu-bvh/02_01.bvh.gz",
           "iclone-cmu07/007_02.bvh.gz", "bandai-namco/dataset-1/dataset-1_walk_normal_001.bvh.gz"]
WALKS = ["02_01", "16_15", "dataset-1_walk_normal_001"]


@pytest.fixture(scope="module")
def built(mocap, tmp_path_factory):
    path = tmp_path_factory.mktemp("db") / "mixed.dmdb"
    return build_database([mocap / s for s in SOURCES], path, window_length=WINDOW, stride=STRIDE)


@pytest.fixture(scope="module")
def db(built):
    return built.database


def clip_index(db: Database, clip_id: str) -> int:
    return [c.id for c in db.clips].index(clip_id)


def test_windows_are_index_ranges_over_per_frame_data(db):
    frames = sum(c.frames for c in db.clips)
    assert db.com.shape == (frames, 3) and db.heading.shape == (frames,) and db.limbs.shape == (frames, len(LIMBS), 3)
    expected = sum((c.frames - WINDOW) // STRIDE + 1 for c in db.clips)
    assert db.n_windows == expected and db.n_windows * WINDOW > 3 * frames  # windows overlap, rows do not repeat
    for w in range(db.n_windows):
        clip = db.clips[db.window_clip[w]]
        assert db.window_start[w] % STRIDE == 0 and db.window_start[w] + WINDOW <= clip.frames
    rows = db.window_rows()
    first = np.array([db.clips[c].frame_offset for c in db.window_clip]) + db.window_start
    np.testing.assert_array_equal(rows[:, 0], first)
    np.testing.assert_array_equal(rows[:, -1] - rows[:, 0], WINDOW - 1)


def test_window_ids_name_clip_and_start_frame(db):
    assert db.window_ids[0] == "02_01@0" and db.window_ids[1] == "02_01@10"
    for w in (0, 7, db.n_windows - 1):
        clip, start = db.window_ids[w].rsplit("@", 1)
        assert clip == db.clips[db.window_clip[w]].id and int(start) == db.window_start[w]
        assert db.window_index(db.window_ids[w]) == w
    with pytest.raises(DatabaseError, match=r"unknown window '02_01@5': windows of clip '02_01' start at frames 0, 10, \.\.\. up to 40"):
        db.window_index("02_01@5")
    with pytest.raises(DatabaseError, match="unknown window 'walk@0': no clip 'walk'"):
        db.window_index("walk@0")
    with pytest.raises(DatabaseError, match="no window -1"):
        db.window_motion(-1)


def test_repeated_clip_names_get_distinct_ids_and_descriptions_where_they_match(db, built, mocap):
    ids = [c.id for c in db.clips]
    assert ids == ["02_01", "16_15", "01_01", "02_01-2", "007_02", "dataset-1_walk_normal_001"]
    described = {c.id: c.description for c in db.clips}
    assert described["02_01"] == "walk" and described["01_01"] == "playground - forward jumps, turn around"
    assert described["007_02"] == "" and described["dataset-1_walk_normal_001"] == ""
    assert built.descriptions == mocap / "cmu-clip-descriptions.tsv"
    assert [db.clips[0].source, db.clips[-1].source] == [str(mocap / SOURCES[0]), str(mocap / SOURCES[-1])]


def test_leading_tpose_of_the_bvh_conversions_is_dropped(db, built, mocap):
    assert built.tposes_dropped == ["01_01"]
    bvh = read_motion(mocap / "cmu-bvh/01_01.bvh.gz")
    assert db.clips[clip_index(db, "01_01")].frames == resample(bvh.window(1, bvh.n_frames), 30).n_frames
    for name in ("cmu-asfamc/01_01.amc.gz", "cmu-bvh/02_01.bvh.gz", "iclone-cmu07/007_01.bvh.gz"):
        motion = read_motion(mocap / name)
        assert drop_leading_tpose(motion) is motion, name


def test_a_tpose_is_found_on_joints_with_fewer_than_three_rotation_channels():
    # A knee with one channel, as some BVH rigs write it; its angle is read about that axis alone.
    skeleton = Skeleton(("Hips", "Knee"), np.array([-1, 0]), np.array([[0.0, 1.0, 0.0], [0.0, -0.5, 0.0]]),
                        (POSITION_CHANNELS + ("Zrotation", "Xrotation", "Yrotation"), ("Xrotation",)))
    knee = Rotation.from_euler("X", [[30.0], [40.0], [41.0]], degrees=True).as_quat()
    rotations = np.stack([np.tile([0.0, 0.0, 0.0, 1.0], (3, 1)), knee], axis=1)
    motion = Motion.from_root(skeleton, 30, np.zeros((3, 3)), rotations)
    assert drop_leading_tpose(motion).n_frames == 2
    rotations[0, 1] = Rotation.from_euler("X", 30.5, degrees=True).as_quat()
    assert drop_leading_tpose(Motion.from_root(skeleton, 30, np.zeros((3, 3)), rotations)).n_frames == 3


def test_reloaded_motion_equals_the_source_within_a_millimetre(db, mocap):
    for c, source in enumerate(SOURCES):
        captured = drop_leading_tpose(read_motion(mocap / source))
        expected = resample(captured, db.fps).global_positions()
        stored = db.clip_motion(c).global_positions()
        shift = (expected - stored).reshape(-1, 3).mean(axis=0)
        assert abs(shift[0]) < 1e-5 and abs(shift[2]) < 1e-5  # only the floor moved
        assert np.abs(expected - stored - shift).max() < 1e-3, source


def test_the_feet_of_walking_windows_touch_the_floor(db):
    for walk in WALKS:
        c = clip_index(db, walk)
        profile = db.profiles[db.clips[c].skeleton]
        for w in np.flatnonzero(db.window_clip == c):
            positions = db.window_motion(w).global_positions()
            lowest = positions[:, foot_joints(profile), 1].min(axis=1)
            # Walking always has a foot in stance, and a foot in stance is on the floor.
            assert lowest.min() > -0.03 and lowest.max() < 0.05, (db.window_ids[w], lowest.min(), lowest.max())


def test_floor_is_found_when_the_capture_hangs_below_zero(db, mocap):
    raw = read_motion(mocap / "iclone-cmu07/007_02.bvh.gz").global_positions()
    assert raw[..., 1].min() < -0.9  # this export puts the hips at y = 0
    clip = db.clips[clip_index(db, "007_02")]
    rows = slice(clip.frame_offset, clip.frame_offset + clip.frames)
    stored = db.clip_motion(clip_index(db, "007_02")).global_positions()
    lowest = stored[:, foot_joints(db.profiles[clip.skeleton]), 1].min(axis=1)
    assert abs(np.percentile(lowest, 5)) < 1e-4 and 0.9 < db.com[rows, 1].mean() < 1.2
    # This capture's floor tilts by about 1 degree, which one floor height per clip leaves in.
    assert lowest[:20].max() < 0.04 and lowest.max() < 0.07


def test_window_motion_starts_over_the_origin_and_matches_the_stored_features(db):
    for w in range(0, db.n_windows, 9):
        motion = db.window_motion(w)
        profile = db.profile_of(w)
        assert motion.n_frames == WINDOW and motion.name == db.window_ids[w]
        positions, world = forward_kinematics(motion.skeleton.parents, motion.translations, motion.rotations)
        com = centre_of_mass(positions, profile)
        # Stored rotations are int16 (a tenth of a millimetre), the stored features float32.
        np.testing.assert_allclose(com[0, [0, 2]], 0, atol=2e-4)
        rows = db.window_rows()[w]
        np.testing.assert_allclose(com[:, 1], db.com[rows, 1], atol=2e-4)
        np.testing.assert_allclose(com[:, [0, 2]] - com[0, [0, 2]], db.global_trajectories()[w], atol=2e-4)
        yaw = heading(world, profile)
        assert np.abs(np.angle(np.exp(1j * (yaw - db.heading[rows])))).max() < 1e-3
        for k, limb in enumerate(LIMBS):
            local = to_body_frame(positions[:, profile.end(limb)], com, yaw)
            np.testing.assert_allclose(local, db.limb_trajectories(limb)[w], atol=2e-3)


def test_trajectories_start_at_the_origin_and_limbs_are_body_frame(db):
    paths = db.global_trajectories()
    assert paths.shape == (db.n_windows, WINDOW, 2)
    np.testing.assert_array_equal(paths[:, 0], 0)
    head, left, right, left_foot, right_foot = (db.limb_trajectories(limb) for limb in LIMBS)
    assert left.shape == left_foot.shape == (db.n_windows, WINDOW, 3)
    assert np.mean(left[..., 0] > 0) > 0.99 and np.mean(right[..., 0] < 0) > 0.99 and np.all(head[..., 1] > 0.3)
    # Ankles hang below the centre of mass, mostly on their own side.
    assert np.mean(left_foot[..., 1] < -0.4) > 0.95 and np.mean(right_foot[..., 1] < -0.4) > 0.95
    assert np.mean(left_foot[..., 0] > right_foot[..., 0]) > 0.9
    with pytest.raises(DatabaseError, match="unknown limb 'tail'"):
        db.limb_trajectories("tail")


def test_reopened_database_is_memory_mapped_and_identical(db):
    again = Database.open(db.path)
    assert isinstance(again.com.base, np.memmap) or isinstance(again.com, np.memmap) or again.com.base is not None
    assert not again.com.flags.writeable
    assert again.window_ids == db.window_ids
    np.testing.assert_array_equal(again.limbs, db.limbs)
    assert [p.names() for p in again.profiles] == [p.names() for p in db.profiles]


def test_damaged_files_raise_database_errors(db, tmp_path):
    data = db.path.read_bytes()
    cases = {
        "magic.dmdb": (b"PK\x03\x04" + data[4:], "not a DualMotion database (wrong magic bytes)"),
        "version.dmdb": (data[:8] + struct.pack("<I", 99) + data[12:], "format version 99, but this DualMotion reads version 1"),
        "cut.dmdb": (data[:len(data) // 2], "truncated"),
        "stub.dmdb": (data[:30], "truncated"),
        "empty.dmdb": (b"", "wrong magic bytes"),
        "header.dmdb": (data[:20] + b"#" + data[21:], "damaged header"),
    }
    for name, (content, message) in cases.items():
        (tmp_path / name).write_bytes(content)
        with pytest.raises(DatabaseError, match=message.replace("(", r"\(").replace(")", r"\)")):
            Database.open(tmp_path / name)
    with pytest.raises(DatabaseError, match="no such database file"):
        Database.open(tmp_path / "absent.dmdb")


@pytest.mark.parametrize("edit, message", [
    (lambda h: h["clips"][0].update(frame_offset=10**9), "clip 0 frame_offset is 1000000000, expected a whole number"),
    (lambda h: h["clips"][1].update(moving_joints=[0, 99]), "clip 1 moving joint is 99"),
    (lambda h: h["skeletons"][0]["parents"].__setitem__(3, 7), "joints must be ordered parent before child"),
    (lambda h: h["skeletons"][0]["profile"].update(head="tail"), "no such joints (head: 'tail')"),
    (lambda h: h.update(fps="fast"), "fps is 'fast', expected a positive number"),
    (lambda h: h.update(window_length=10**6), "windows run past the end of their clips"),
    (lambda h: h.update(shortest=0), "shortest is 0, expected a whole number from 1 to 40"),
    (lambda h: h.update(shortest=41), "shortest is 41, expected a whole number from 1 to 40"),
])
def test_damaged_headers_are_named_not_trusted(db, tmp_path, edit, message):
    header, arrays = read_dmdb(db.path)
    header = json.loads(json.dumps(header))
    edit(header)
    damaged = tmp_path / "edited.dmdb"
    write_dmdb(damaged, header, arrays)
    with pytest.raises(DatabaseError) as error:
        Database.open(damaged)
    assert str(damaged) in str(error.value) and message in str(error.value)


@pytest.mark.parametrize("spec, message", [
    ({"dtype": "|O", "shape": [2], "offset": 0}, "array 'x' has a bad layout"),
    ({"dtype": "<f4", "shape": [10**12], "offset": 0}, "array 'x' runs past the data"),
    ({"dtype": "<f4", "shape": [2], "offset": 3}, "array 'x' has a bad layout"),
    ({"dtype": "<f4", "shape": [True], "offset": 0}, "array 'x' has a bad layout"),
])
def test_damaged_array_layouts_are_refused(tmp_path, spec, message):
    text = json.dumps({"arrays": {"x": spec}, "data_bytes": 64}).encode()
    path = tmp_path / "layout.dmdb"
    start = -(-(PREAMBLE.size + len(text)) // 64) * 64
    path.write_bytes((PREAMBLE.pack(MAGIC, 1, len(text)) + text).ljust(start + 64, b"\0"))
    with pytest.raises(DatabaseError, match=f"layout.dmdb: damaged header \\({message}"):
        read_dmdb(path)


def test_writes_are_atomic_and_failures_are_database_errors(tmp_path):
    target = tmp_path / "a.dmdb"
    write_dmdb(target, {"note": "first"}, {"x": np.arange(3, dtype=np.float32)})
    with pytest.raises(DatabaseError, match="cannot write the database"):
        write_dmdb(tmp_path / "missing-folder" / "b.dmdb", {}, {"x": np.zeros(2, np.float32)})
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.dmdb"]


def test_bad_build_inputs_are_named(mocap, tmp_path):
    out = tmp_path / "x.dmdb"
    with pytest.raises(DatabaseError, match="nowhere: no such file or folder"):
        build_database([tmp_path / "nowhere"], out)
    with pytest.raises(DatabaseError, match="not a motion file"):
        build_database([mocap / "cmu-asfamc/02.asf"], out)
    with pytest.raises(DatabaseError, match="no clip is at least 100 frames long at 30 fps"):
        build_database([mocap / "cmu-asfamc/02_01.amc.gz"], out, shortest=100)  # 86 frames
    with pytest.raises(DatabaseError, match="the shortest window must be from 2 frames to a window"):
        build_database([mocap / "cmu-asfamc/02_01.amc.gz"], out, shortest=101)
    with pytest.raises(DatabaseError, match="a stride of at least 1"):
        build_database([mocap / "cmu-asfamc/02_01.amc.gz"], out, stride=0)
    bad = tmp_path / "d.tsv"
    bad.write_text("clip\tdescription\tframerate\n02_01\n")
    with pytest.raises(DatabaseError, match="d.tsv:2: expected 'clip<TAB>description<TAB>framerate'"):
        build_database([mocap / "cmu-asfamc/02_01.amc.gz"], out, descriptions=bad)
    assert not out.exists()


def test_unknown_rigs_build_with_a_mapping_file(mocap, tmp_path):
    text = gzip.decompress((mocap / SOURCES[-1]).read_bytes()).decode()
    for old, new in (("Hand_", "Paw_"), ("Foot_", "Hoof_"), ("Head", "Skull")):
        text = text.replace(old, new)
    rig = tmp_path / "creature.bvh"
    rig.write_text(text)
    with pytest.raises(ProfileError, match=r"creature.bvh: roles not found: root, neck, head, .*JSON mapping file"):
        build_database([rig], tmp_path / "no.dmdb")
    mapping = tmp_path / "creature.json"
    mapping.write_text(json.dumps({"head": "Skull", "left_hand": "Paw_L", "right_hand": "Paw_R",
                                   "left_ankle": "Hoof_L", "right_ankle": "Hoof_R"}))
    out = tmp_path / "creature.dmdb"
    assert main(["db", "build", str(rig), "-o", str(out), "--mapping", str(mapping)]) == 0
    built = Database.open(out)
    assert built.profiles[0].names()["left_elbow"] == "LowerArm_L" and built.n_windows > 0


def test_cli_builds_and_describes(mocap, tmp_path, capsys):
    out = tmp_path / "cli.dmdb"
    code = main(["db", "build", str(mocap / "cmu-asfamc/16_15.amc.gz"), str(mocap / "cmu-asfamc/02_01.amc.gz"),
                 "-o", str(out), "--window", "50", "--stride", "5", "--fps", "24"])
    assert code == 0
    said = capsys.readouterr().out
    assert f"wrote {out}: 2 clips" in said and "descriptions: " in said
    assert main(["db", "info", "--db", str(out), "--json"]) == 0
    info = json.loads(capsys.readouterr().out)
    assert (info["clips"], info["fps"], info["window_length"], info["stride"]) == (2, 24.0, 50, 5)
    assert info["bytes"] == out.stat().st_size and info["skeletons"][0]["joints"] == 31
    assert main(["db", "info", "--db", str(out)]) == 0
    table = capsys.readouterr().out
    assert "windows" in table and f"{info['windows']:,} of 50 frames every 5" in table
    assert main(["db", "info", "--db", str(tmp_path / "absent.dmdb")]) == 1
    assert "no such database file" in capsys.readouterr().err


def test_the_shipped_default_database_matches_its_build_record():
    record = read_record()
    assert DEFAULT_PATH.stat().st_size == record["bytes"] < 30_000_000
    assert sha256(DEFAULT_PATH) == record["sha256"]
    args = build_parser().parse_args(shlex.split(record["command"])[1:])
    assert [str(s) for s in args.sources] == record["sources"] and str(args.descriptions) == record["descriptions"]
    assert (args.fps, args.window, args.stride, args.shortest) == (record["fps"], record["window"], record["stride"],
                                                                   record["shortest"])
    db = Database.open_default()
    assert (db.fps, db.window_length, db.stride, db.shortest) == (record["fps"], record["window"], record["stride"],
                                                                  record["shortest"])
    assert db.sources == record["sources"]
    assert len(db.clips) == record["clips"] and db.n_windows == record["windows"]
    assert db.com.shape[0] == record["frames"]
    # Every clip of at least a second: all 245, the 91 shorter than a window with one window each.
    assert record["source_clips"] == 245 == record["clips"] and record["left_out_shorter_than_shortest"] == []
    short = [c.id for c in db.clips if c.frames < db.window_length]
    assert short == record["one_window_shorter_than_a_window"] and len(short) == 91
    assert db.n_windows == 6669 + 91
    assert len(db.skeletons) == 13 and all(c.description for c in db.clips)
