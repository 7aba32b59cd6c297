"""A stroke says how fast: the same shape drawn slowly and drawn quickly brings back a walk and a run, each
lasting what the pen drew, and the caption gives their speeds; with Timing off the pace is left to the shape; action words narrow the search."""

from __future__ import annotations

import numpy as np

from driver import DESKTOP, densify, open_app, paced_stroke, project, state, wait_for, wait_idle

# 3.5 m straight ahead: a walk covers it in about 2.7 s, a run in 1 s.
AHEAD = np.c_[np.zeros(20), np.zeros(20), np.linspace(2.0, -1.5, 20)]


def drawn(page, seconds: float) -> dict:
    """Draw the stroke over ``seconds``; the page's state once the best is applied."""
    paced_stroke(page, densify(project(state(page)["camera"], AHEAD)), seconds)
    wait_for(page, "s.design !== null && s.chosen.global !== null && s.shadows === 5 && !s.drawing")
    return wait_idle(page)


def chosen(server, page) -> dict:
    design = server.get(f"api/designs/{state(page)['design']}").json()
    return design["state"]["global"]


def test_the_same_shape_drawn_slowly_and_quickly_brings_a_walk_and_a_run(browser, server):
    page = open_app(browser, server.url + "?mode=two-stage", DESKTOP, timed=True)
    caption = page.get_by_test_id("candidate")
    assert page.get_by_test_id("timing").input_value() == "1"  # as drawn, by default

    drawn(page, 2.8)
    slow = chosen(server, page)
    slow_caption = caption.inner_text()
    page.get_by_test_id("undo").click()
    page.wait_for_function("() => window.dualmotion.state().chosen.global === null")
    drawn(page, 0.9)
    fast = chosen(server, page)
    fast_caption = caption.inner_text()
    played = state(page)["frames"]

    # The strokes kept their pointer times: one took about three times as long as the other.
    slow_seconds, fast_seconds = (np.ptp(s["times"]) for s in (slow, fast))
    assert slow_seconds > 2.2 * fast_seconds, (slow_seconds, fast_seconds)
    first_slow, first_fast = slow["matches"][0], fast["matches"][0]
    assert first_slow["window"] != first_fast["window"]
    assert first_slow["speed"] < 1.8 < 2.4 < first_fast["speed"], (first_slow, first_fast)
    for text, match in ((slow_caption, first_slow), (fast_caption, first_fast)):
        assert text.startswith("Chosen: ") and f"{match['speed']:.1f} m/s" in text, text
    # Each body lasts what the pen drew (its window's first frames), and the player plays those frames.
    fps = server.get("api/info").json()["fps"]
    for body, seconds in ((slow, slow_seconds), (fast, fast_seconds)):
        assert body["frames"] == body["matches"][0]["frames"]
        assert abs(body["frames"] / fps - seconds) <= 0.3 * seconds + 0.1, (body["frames"], seconds)
    assert played == fast["frames"]
    assert page.errors == []
    page.context.close()


def test_timing_off_sends_the_shape_alone_and_words_narrow_the_search(browser, server):
    page = open_app(browser, server.url + "?mode=two-stage", DESKTOP, timed=True)
    page.get_by_test_id("timing").select_option("off")
    page.get_by_test_id("words").fill("jump")
    drawn(page, 0.9)
    first = chosen(server, page)
    assert "times" not in first  # the shape alone
    assert all("jump" in m["description"].lower() for m in first["matches"]), [m["description"] for m in first["matches"]]
    # A word no clip has: the server's message, and nothing applied.
    page.get_by_test_id("words").fill("flibbertigibbet")
    page.get_by_test_id("undo").click()
    page.wait_for_function("() => window.dualmotion.state().chosen.global === null")
    paced_stroke(page, densify(project(state(page)["camera"], AHEAD)), 0.9)
    toasts = page.get_by_test_id("toasts")
    toasts.get_by_text("words that would match").first.wait_for()  # (partial queries say it too)
    assert state(page)["chosen"]["global"] is None
    page.context.close()
