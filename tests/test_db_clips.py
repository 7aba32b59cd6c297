"""``dualmotion db clips``: what is in a database, to find the motions a query can return."""

from __future__ import annotations

import json

from dualmotion.cli import main


def clips_json(capsys, *args) -> list[dict]:
    assert main(["db", "clips", "--json", *args]) == 0
    return json.loads(capsys.readouterr().out)


def test_grep_finds_the_cmu_walks_by_description_in_any_case(capsys):
    walks = clips_json(capsys, "--grep", "WALK")
    ids = [c["id"] for c in walks]
    assert {"05_01", "16_15", "16_11", "29_01", "127_04"} <= set(ids)  # 127_04: "Walk to Run"
    assert all("walk" in c["description"].lower() or "walk" in c["id"].lower() for c in walks)
    assert [c["id"] for c in clips_json(capsys, "--grep", "16_1")] == [f"16_1{k}" for k in range(10)]  # ids too


def test_json_lists_every_clip_with_its_length_and_window_ids(capsys, db):
    clips = clips_json(capsys)
    assert [c["id"] for c in clips] == [c.id for c in db.clips]
    assert sum(len(c["window_ids"]) for c in clips) == db.n_windows
    walk = next(c for c in clips if c["id"] == "05_01")
    assert set(walk) == {"id", "description", "source", "frames", "seconds", "window_ids", "window_frames"}
    assert walk["description"] == "walk" and walk["source"].endswith("05_01.amc.gz")
    assert walk["frames"] == 150 and walk["seconds"] == 5.0
    assert walk["window_ids"] == [f"05_01@{s}" for s in range(0, 51, 10)]  # 100-frame windows every 10
    assert walk["window_frames"] == 100


def test_the_table_names_each_clip_and_says_when_nothing_matches(capsys, db):
    assert main(["db", "clips", "--grep", "veer left"]) == 0
    table = capsys.readouterr().out.splitlines()
    assert table[0].split() == ["clip", "frames", "seconds", "windows", "description"]
    assert table[1].split() == ["16_11", "134", "4.5", "4:", "16_11@0", "…", "@30", "walk,", "veer", "left"]
    assert table[3].split() == ["16_23", "75", "2.5", "1:", "16_23@0", "(all", "of", "it)", "walk,", "veer", "left"]
    assert table[-1].startswith(f"7 of {len(db.clips)} clips")  # walks and runs, five shorter than a window
    assert main(["db", "clips", "--grep", "moonwalk on mars"]) == 0
    assert "no clip of" in capsys.readouterr().out


def test_an_unknown_database_file_is_a_clear_error(capsys, tmp_path):
    assert main(["db", "clips", "--db", str(tmp_path / "absent.dmdb")]) == 1
    assert f"{tmp_path / 'absent.dmdb'}: no such database file" in capsys.readouterr().err


def test_info_json_gives_each_clips_frames_and_window_count(capsys, db):
    assert main(["db", "info", "--json"]) == 0
    listed = json.loads(capsys.readouterr().out)["clip_list"]
    assert listed[0] == {"id": db.clips[0].id, "frames": db.clips[0].frames,
                         "windows": int((db.window_clip == 0).sum()), "window_frames": 100}
    assert sum(c["windows"] for c in listed) == db.n_windows and len(listed) == len(db.clips)
