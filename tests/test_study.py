"""The simulated user and a small study run on real CMU clips."""

from __future__ import annotations

import csv
from dataclasses import replace

import numpy as np
import pytest

from dualmotion.cli import main
from dualmotion.database import Database
from dualmotion.database.build import build_database
from dualmotion.errors import DatabaseError
from dualmotion.evaluate import references
from dualmotion.evaluate.references import Recipe, build_references
from dualmotion.evaluate.report import results_table, write_study
from dualmotion.evaluate.pace import pace_figures
from dualmotion.evaluate.simulated_user import NOISELESS, NoiseModel, draw_stroke, draw_timed_stroke
from dualmotion.evaluate.study import run_study

STILL_HAND = replace(NOISELESS, points=(50, 50))
PATH = np.array([[100.0, 500.0], [400.0, 500.0], [400.0, 200.0]])  # 600 px long, an L


def arc_position(points: np.ndarray) -> np.ndarray:
    """Where each point of a stroke lies along PATH (arc length), for points on it or its extensions."""
    return np.where(points[:, 1] >= 500.0, points[:, 0] - 100.0, 300.0 + 500.0 - points[:, 1])


def test_a_noiseless_user_draws_the_path_exactly():
    stroke = draw_stroke(PATH, np.random.default_rng(0), STILL_HAND)
    assert len(stroke) == 50
    np.testing.assert_allclose(stroke[[0, -1]], PATH[[0, -1]], atol=1e-9)
    np.testing.assert_allclose(np.diff(arc_position(stroke)), 600.0 / 49)


def test_ends_drawn_short_or_long_stay_on_the_path_and_its_extensions():
    noise = replace(STILL_HAND, end_error=0.2)
    for seed in range(20):
        stroke = draw_stroke(PATH, np.random.default_rng(seed), noise)
        s = arc_position(stroke)
        assert -120.0 - 1e-9 <= s[0] <= 120.0 + 1e-9 and 480.0 - 1e-9 <= s[-1] <= 720.0 + 1e-9
        on_path = (np.isclose(stroke[:, 1], 500.0) & (stroke[:, 0] <= 400.0)) | np.isclose(stroke[:, 0], 400.0)
        assert on_path.all()
    starts = [arc_position(draw_stroke(PATH, np.random.default_rng(seed), noise))[0] for seed in range(20)]
    assert min(starts) < 0.0 < max(starts)  # both drawn long (before the start) and short


def test_uneven_spacing_varies_the_gaps_but_keeps_order():
    stroke = draw_stroke(PATH, np.random.default_rng(1), replace(STILL_HAND, spacing_shape=1.0))
    gaps = np.diff(arc_position(stroke))
    assert (gaps > 0).all() and gaps.max() > 3 * gaps.min()


def test_each_noise_term_moves_the_stroke_by_about_its_size():
    rng = np.random.default_rng(2)
    for term, value, typical in (("jitter_px", 3.0, 3.0), ("wobble", 0.03, 0.03 * 670), ("offset", 0.05, 0.05 * 670)):
        clean = draw_stroke(PATH, np.random.default_rng(5), STILL_HAND)
        noisy = draw_stroke(PATH, np.random.default_rng(5), replace(STILL_HAND, **{term: value}))
        error = np.abs(noisy - clean).mean()
        assert 0.2 * typical < error < 3 * typical, term
    scaled = draw_stroke(PATH, rng, replace(STILL_HAND, scale_sd=0.5))
    assert not np.isclose(np.ptp(scaled[:, 0]), 300.0)


def test_one_user_per_seed():
    a, b, c = (draw_stroke(PATH, np.random.default_rng(s)) for s in (7, 7, 8))
    np.testing.assert_array_equal(a, b)
    assert a.shape != c.shape or not np.allclose(a, c)


def test_a_still_joint_gets_a_small_rough_stroke():
    stroke = draw_stroke(np.array([[640.0, 400.0]] * 5), np.random.default_rng(3))
    assert np.isfinite(stroke).all() and np.ptp(stroke, axis=0).max() < 40


RECIPES = (Recipe("walk + drinking left hand", "walk", "left_hand", "drink soda", ("walk", "drink")),
           Recipe("veering walk + punching right hand", "walk, veer left", "right_hand", "punch/strike", ("veer", "punch")))


@pytest.fixture(scope="module")
def db(mocap, tmp_path_factory):
    amc = mocap / "cmu-asfamc"
    files = [amc / f"{clip}.amc.gz" for clip in ("16_15", "16_11", "14_37", "02_05")]
    return build_database(files, tmp_path_factory.mktemp("db") / "study.dmdb",
                          descriptions=mocap / "cmu-clip-descriptions.tsv").database


def test_references_come_from_the_described_clips(db):
    references = build_references(db, RECIPES)
    assert [r.name for r in references] == ["R1", "R2"]
    assert references[0].design.global_window.startswith("16_15@")
    assert references[0].limb_window.startswith("14_37@")
    assert references[1].design.global_window.startswith("16_11@")
    assert references[1].limb_window.startswith("02_05@")
    for r in references:
        assert r.motion.n_frames == db.window_length == len(r.com) == len(r.limb_body)
        # The body window starts on the origin; the grafted limb shifts the centre of mass a little.
        np.testing.assert_allclose(r.com[0, [0, 2]], 0.0, atol=0.05)
    with pytest.raises(DatabaseError, match="'boxing'"):
        build_references(db, (Recipe("walk + boxing", "walk", "left_hand", "boxing", ("walk", "box")),))


def test_a_small_study_writes_every_output_with_sane_numbers(db, tmp_path):
    references = build_references(db, RECIPES)
    trials = run_study(db, references, users=2, seed=0, progress=False)
    control = run_study(db, references, users=2, seed=0, noise=NOISELESS, progress=False)
    assert len(trials) == len(control) == 2 * 2 * 2
    rows = write_study(tmp_path, db, references, trials, control, users=2, seed=0, noise=NoiseModel())
    assert {p.name for p in tmp_path.iterdir()} == {"report.md", "results.csv", "trials.csv", "mse.png"}

    written = list(csv.DictReader(open(tmp_path / "results.csv", encoding="utf-8")))
    assert [(r["strokes"], r["reference"]) for r in written] == [
        ("noisy", "R1"), ("noisy", "R2"), ("noisy", "all"), ("noise-free", "R1"), ("noise-free", "R2"),
        ("noise-free", "all")]
    for row in written:
        assert row["users"] == "2"
        for metric in ("euler_mse", "geodesic_deg", "position_m"):
            for interface in ("two-stage", "one-stage"):
                assert 0.0 <= float(row[f"{metric}_{interface}_mean"]) < {"euler_mse": 1e5, "geodesic_deg": 180,
                                                                          "position_m": 10}[metric]
            p = float(row[f"{metric}_p"])
            assert np.isnan(p) or 0.0 <= p <= 1.0
        for stage in ("global", "two-stage_limb", "one-stage_limb"):
            assert 0.0 <= float(row[f"{stage}_top1"]) <= float(row[f"{stage}_top5"]) <= 1.0
    # Strokes that follow the true paths find the true body among this database's few walks.
    assert float(written[-1]["global_top1"]) == 1.0
    assert len(list(csv.DictReader(open(tmp_path / "trials.csv", encoding="utf-8")))) == 16

    report = (tmp_path / "report.md").read_text(encoding="utf-8")
    assert "one-tailed paired t" in report and "### Control" in report and "![Euler MSE per reference](mse.png)" in report
    assert "Balance: of the frames where a design stands on planted feet" in report  # both interfaces
    assert results_table(rows) in report
    assert (tmp_path / "mse.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_study_command_needs_the_default_recipes_clips(db, tmp_path, capsys):
    assert main(["study", "--db", str(db.path), "--users", "1", "-o", str(tmp_path)]) == 1
    assert "boxing" in capsys.readouterr().err


def test_study_command_on_the_default_database(tmp_path, capsys):
    assert main(["study", "--users", "1", "-o", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert out.count("\n| R") == len(references.RECIPES) and "| all |" in out
    assert (tmp_path / "report.md").is_file() and (tmp_path / "mse.png").is_file()


def test_a_user_takes_the_shadow_nearest_the_reference_they_watched():
    from dualmotion.evaluate.simulated_user import pick_shadow
    from dualmotion.retrieval import Match

    line = np.c_[np.linspace(0, 300, 20), np.full(20, 200.0)]
    shadows = [Match(f"c{i}@0", f"c{i}", "", 0, 100, float(i), line + [0, offset], None)
               for i, offset in enumerate((40.0, 5.0, -60.0))]
    assert pick_shadow(shadows, line).window == "c1@0"  # the second shadow lies nearest
    assert pick_shadow(shadows[:1] + shadows[2:], line).window == "c0@0"
    assert pick_shadow(shadows, line + [0, 40.0]).window == "c0@0"  # the first, when it is already nearest
    # A 40-frame dash along the path of a 100-frame walk is passed over, unless every shadow is as short.
    dash = Match("d@0", "d", "", 0, 40, 0.0, line, None)
    assert pick_shadow([dash, *shadows], line, frames=100).window == "c1@0"
    assert pick_shadow([dash, *shadows], line).window == "d@0"
    assert pick_shadow([dash], line, frames=100).window == "d@0"


def test_timed_users_get_motions_at_the_pace_they_drew():
    # A small run of the study's pace figures (the report's use 200 strokes): fixed seeds, so the same each time.
    figures = pace_figures(Database.open_default(), strokes=24, seed=3)
    assert figures["slow"] >= 0.8 and figures["fast"] >= 0.8
    assert figures["slow_drawn"] >= 0.8 and figures["fast_drawn"] >= 0.8  # at the pace drawn, misjudged or not
    assert figures["junctions"] <= 0.15 and figures["junctions_counted"] >= 10
    assert figures["walk_then_run"] >= 0.5


def test_a_timed_stroke_follows_the_pace_the_motion_was_watched_at():
    rng = np.random.default_rng(4)
    path = np.c_[np.linspace(100, 700, 100), np.full(100, 400.0)]  # 100 frames at an even pace
    stroke, times = draw_timed_stroke(path, 30.0, rng, NOISELESS)
    np.testing.assert_allclose(times[-1], 99 / 30, rtol=1e-2)
    assert np.all(np.diff(times) > 0) and len(times) == len(stroke)
    slow = [draw_timed_stroke(path, 30.0, np.random.default_rng(s))[1][-1] for s in range(200)]
    assert 0.1 < np.std(np.log(slow)) < 0.3  # the pace misjudged by about pace_sd
