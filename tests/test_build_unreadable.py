"""`db build` over a folder with bad files in it: the good files are built, each bad one is named with why."""

from __future__ import annotations

import shutil

import pytest

from dualmotion.cli import main
from dualmotion.database.build import build_database
from dualmotion.errors import DatabaseError, MotionFileError

GOOD = ("cmu-bvh/02_01.bvh.gz", "cmu-bvh/cmu_12_01_walk.bvh.gz")
SHORT = {"window_length": 60, "stride": 10}  # both good clips are longer than a 60-frame window


@pytest.fixture
def folder(mocap, tmp_path):
    """Two good BVH files, a binary file named .bvh and an AMC whose ASF is not beside it."""
    folder = tmp_path / "mixed"
    (folder / "sub").mkdir(parents=True)
    for name in GOOD:
        shutil.copy(mocap / name, folder)
    (folder / "garbage.bvh").write_bytes(bytes(range(128, 256)) * 16)  # no newline: line 1
    shutil.copy(mocap / "cmu-asfamc/16_15.amc.gz", folder / "sub")
    return folder


def test_bad_files_are_left_out_and_named_with_their_error(folder, tmp_path, capsys):
    report = build_database([folder], tmp_path / "mixed.dmdb", **SHORT)
    assert [c.id for c in report.database.clips] == ["02_01", "cmu_12_01_walk"]
    assert [(e.path, e.line) for e in report.unreadable] == [(str(folder / "garbage.bvh"), 1),
                                                           (str(folder / "sub/16_15.amc.gz"), None)]
    assert "not UTF-8" in report.unreadable[0].message and "16.asf" in report.unreadable[1].message

    assert main(["db", "build", str(folder), "-o", str(tmp_path / "cli.dmdb"), "--window", "60"]) == 0
    said = capsys.readouterr().out
    assert "wrote" in said and "left out 2 files that could not be read" in said
    for error in report.unreadable:
        assert f"  {error}\n" in said


def test_bad_neighbours_change_nothing_in_what_is_written(folder, tmp_path):
    build_database([folder], tmp_path / "mixed.dmdb", **SHORT)
    (folder / "garbage.bvh").unlink()
    shutil.rmtree(folder / "sub")
    report = build_database([folder], tmp_path / "clean.dmdb", **SHORT)
    assert report.unreadable == []
    assert (tmp_path / "mixed.dmdb").read_bytes() == (tmp_path / "clean.dmdb").read_bytes()


def test_strict_stops_at_the_first_bad_file(folder, tmp_path, capsys):
    out = tmp_path / "strict.dmdb"
    with pytest.raises(MotionFileError, match=r"garbage\.bvh:1: not UTF-8"):
        build_database([folder], out, strict=True, **SHORT)
    assert main(["db", "build", str(folder), "-o", str(out), "--window", "60", "--strict"]) == 1
    assert f"{folder / 'garbage.bvh'}:1: not UTF-8" in capsys.readouterr().err
    assert not out.exists()


def test_a_folder_of_only_bad_files_fails_naming_each(folder, tmp_path):
    for name in GOOD:
        (folder / name.split("/")[-1]).unlink()
    out = tmp_path / "none.dmdb"
    with pytest.raises(DatabaseError, match="could not read any of the 2 motion files") as raised:
        build_database([folder], out, **SHORT)
    assert "garbage.bvh:1: not UTF-8" in str(raised.value) and "16_15.amc.gz: no skeleton" in str(raised.value)
    assert not out.exists()
