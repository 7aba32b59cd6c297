"""The caption naming a shadow by its window and its clip's description, on hover and once chosen."""

from __future__ import annotations

from driver import DESKTOP, canvas_origin, lonely_point, mouse_stroke, open_app, path_stroke, state, wait_for


def named(match: dict) -> str:
    """The window and, where the match carries one, the clip's description."""
    return f"{match['window']} · {match['description']}" if match.get("description") else match["window"]


def test_the_chosen_and_the_hovered_shadow_are_named_with_their_clips_description(browser, server):
    page = open_app(browser, server.url + "?mode=two-stage", DESKTOP)
    caption = page.get_by_test_id("candidate")
    assert caption.is_hidden()  # nothing drawn, nothing to name
    mouse_stroke(page, path_stroke(state(page)["camera"]))
    s = wait_for(page, "s.chosen.global !== null && s.design !== null && s.shadows === 5")
    matches = server.get(f"api/designs/{s['design']}").json()["state"]["global"]["matches"]
    assert caption.inner_text() == f"Chosen: {named(matches[0])}"
    x0, y0 = canvas_origin(page)
    x, y = lonely_point(s["shadowPaths"], 2)
    page.mouse.move(x0 + x, y0 + y)
    page.wait_for_function("() => window.dualmotion.state().hovered === 2")
    assert caption.inner_text() == f"Candidate 3: {named(matches[2])}"
    page.mouse.move(x0 + 5, y0 + 5)  # off every shadow: back to the chosen one
    page.wait_for_function("() => window.dualmotion.state().hovered === -1")
    assert caption.inner_text() == f"Chosen: {named(matches[0])}"
    assert page.errors == []
    page.context.close()
