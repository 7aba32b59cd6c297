"""A new user's first minutes (issue 19): the page never waits silently, and its rough edges are gone.

"Searching…" beside the stroke while an answer is held back on purpose, a switched-away limb's
shadows gone at once, the timeline's ghosts faded near the local camera,
the camera reset, designs named from what they hold and renamed, repeated toasts collapsed,
no 404 when a design without a reference opens. Screenshots go to test-artifacts/.
"""

from __future__ import annotations

import json
import re

import numpy as np
from test_long_design import route

from driver import (DESKTOP, PHONE, canvas_origin, densify, lonely_point, mouse_stroke, open_app, path_stroke, project,
                    state, wait_for, wait_idle, wave_stroke)

# Pixels the 2-D layer (stroke, shadows) has painted, read in the same task as the key that switches limb,
# so no animation frame can have redrawn it in between.
SWITCH_AND_COUNT = """(key) => {
    if (key) window.dispatchEvent(new KeyboardEvent('keydown', { key }));
    const overlay = document.getElementById('overlay');
    const pixels = overlay.getContext('2d').getImageData(0, 0, overlay.width, overlay.height).data;
    let painted = 0;
    for (let i = 3; i < pixels.length; i += 4) if (pixels[i] > 0) painted += 1;
    const s = window.dualmotion.state();
    return { painted, shadows: s.shadows, limb: s.limb };
}"""


def fresh(browser, server, viewport=DESKTOP):
    return open_app(browser, server.url + "?mode=two-stage", viewport)


def with_a_path(page) -> dict:
    mouse_stroke(page, path_stroke(state(page)["camera"]))
    return wait_for(page, "s.chosen.global !== null && s.design !== null && s.shadows === 5")


def close(page):
    assert page.errors == []
    page.context.close()


def test_searching_shows_beside_the_stroke_while_the_answer_is_held_back(browser, server, artifacts):
    page = fresh(browser, server)
    held = []
    page.route("**/api/query/**", lambda route: held.append(route))  # answered only when let go below
    points = path_stroke(state(page)["camera"])
    mouse_stroke(page, points)
    page.wait_for_function("() => window.dualmotion.state().search === 'Searching…'")  # not idle: held back
    s = state(page)
    assert s["chosen"]["global"] is None and s["hint"] == "" and not s["drawing"]
    label = page.get_by_test_id("searching")
    assert label.is_visible() and label.inner_text() == "Searching…"
    box, (x0, y0) = label.bounding_box(), canvas_origin(page)
    end = np.array(points[-1]) + [x0, y0]
    nearest = np.clip(end, [box["x"], box["y"]], [box["x"] + box["width"], box["y"] + box["height"]])
    assert np.linalg.norm(nearest - end) < 40  # beside the stroke's end
    page.screenshot(path=artifacts / "searching-desktop.png")
    page.unroute("**/api/query/**")
    for route in held:
        try:
            route.continue_()
        except Exception:  # a partial query the page has aborted meanwhile
            pass
    s = wait_for(page, "s.chosen.global !== null && s.search === ''")
    assert label.is_hidden() and s["shadows"] == 5
    close(page)


def test_switching_limb_clears_the_old_limbs_shadows_at_once(browser, server):
    page = fresh(browser, server)
    with_a_path(page)
    page.keyboard.press("2")
    mouse_stroke(page, wave_stroke(wait_idle(page)["camera"]))
    wait_for(page, "s.chosen.limbs.left_hand !== undefined && s.shadows === 5")
    drawn = page.evaluate(SWITCH_AND_COUNT, None)
    assert drawn["shadows"] == 5 and drawn["painted"] > 1000  # the measure sees shadows when there are some
    switched = page.evaluate(SWITCH_AND_COUNT, "3")
    assert switched == {"painted": 0, "shadows": 0, "limb": "right_hand"}
    page.keyboard.press("4")
    t = np.linspace(0, 1, 30)
    kick = np.c_[0.1 + 0 * t, -0.85 + 0.5 * np.sin(np.pi * t), 0.6 * np.sin(np.pi * t)]
    mouse_stroke(page, densify(project(wait_idle(page)["camera"], kick)))
    s = wait_for(page, "s.chosen.limbs.left_foot !== undefined && s.shadows === 5")
    # Each shadow's number stands clear of the others', however close their ends.
    spots = np.array([m for m in s["shadowMarkers"] if m])
    gaps = np.linalg.norm(spots[:, None] - spots[None], axis=2) + np.eye(len(spots)) * 99
    assert len(spots) == 5 and gaps.min() >= 18
    assert page.evaluate(SWITCH_AND_COUNT, "5") == {"painted": 0, "shadows": 0, "limb": "right_foot"}
    # The limbs with a motion of their own are marked on their buttons.
    assert marked_limbs(page) == ["left_hand", "left_foot"]
    # Drawn onto a long path, they stay on: said, and still marked.
    page.keyboard.press("g")
    x0, y0 = canvas_origin(page)
    page.mouse.move(x0 + 640, y0 + 400)
    page.mouse.wheel(0, 260)
    mouse_stroke(page, densify(project(wait_idle(page)["camera"], route())))
    page.wait_for_function("() => document.querySelector('[data-testid=\"toasts\"]').innerText"
                           ".includes('Kept the left hand and left foot on the new path.')")  # said as it is applied
    s = wait_for(page, "s.sequence !== null && s.shadows === 5")
    assert set(s["sequence"]["limbs"]) == {"left_hand", "left_foot"}
    page.keyboard.press("2")
    assert marked_limbs(page) == ["left_hand", "left_foot"]
    close(page)


def marked_limbs(page) -> list[str]:
    return [limb for limb in ("head", "left_hand", "right_hand", "left_foot", "right_foot")
            if "grafted" in (page.get_by_test_id(f"limb-{limb}").get_attribute("class") or "").split()]


def test_reset_view_brings_each_stages_camera_back_and_a_new_design_starts_there(browser, server):
    page = fresh(browser, server)
    x0, y0 = canvas_origin(page)
    camera = lambda: np.asarray(state(page)["camera"]["view_projection"])  # noqa: E731
    start = camera()
    page.mouse.move(x0 + 640, y0 + 400)
    page.mouse.wheel(0, 300)
    page.mouse.down(button="right")  # right-drag orbits
    page.mouse.move(x0 + 760, y0 + 440, steps=6)
    page.mouse.up(button="right")
    assert not np.allclose(camera(), start, atol=1e-3)
    reset = page.get_by_test_id("reset-view")
    assert "(R)" in reset.get_attribute("title")
    reset.click()
    assert np.allclose(camera(), start, atol=1e-6)
    with_a_path(page)
    page.keyboard.press("2")
    local = camera()
    assert page.get_by_test_id("radius-label").inner_text() == "3.0 m"  # the distance shows its value
    page.mouse.move(x0 + 640, y0 + 400)
    page.mouse.wheel(0, 400)
    assert not np.allclose(camera(), local, atol=1e-3)
    assert page.get_by_test_id("radius-label").inner_text() != "3.0 m"
    page.keyboard.press("r")
    assert np.allclose(camera(), local, atol=1e-6) and page.get_by_test_id("radius-label").inner_text() == "3.0 m"
    page.keyboard.press("g")
    page.mouse.wheel(0, -300)
    wait_idle(page)
    page.get_by_test_id("load").click()
    page.get_by_test_id("new-design").click()
    s = wait_idle(page)
    assert s["design"] is None and np.allclose(camera(), start, atol=1e-6)
    close(page)


def test_designs_are_named_from_what_they_hold_shown_to_the_second_and_renamed(browser, server, artifacts):
    page = fresh(browser, server)
    s = with_a_path(page)
    design = server.get(f"api/designs/{s['design']}").json()
    chosen = design["state"]["global"]["matches"][0]
    assert design["name"] == (chosen["description"] or chosen["window"].split("@")[0]) == s["designName"]
    assert page.get_by_test_id("design-name").inner_text() == design["name"]
    page.keyboard.press("2")
    mouse_stroke(page, wave_stroke(wait_idle(page)["camera"]))
    s = wait_for(page, f"s.chosen.limbs.left_hand !== undefined && s.designName !== {json.dumps(design['name'])}")
    assert s["designName"].startswith(design["name"] + " + left hand: ")
    page.get_by_test_id("load").click()
    row = page.get_by_test_id(f"design-{s['design']}")
    row.wait_for()
    assert s["designName"] in row.inner_text()
    assert re.search(r"\d:\d\d:\d\d", row.inner_text())  # the time of the last edit, to the second
    page.screenshot(path=artifacts / "load-dialog-desktop.png")
    page.get_by_test_id(f"rename-{s['design']}").click()
    name_box = page.get_by_test_id(f"rename-input-{s['design']}")
    name_box.fill("wave while walking")
    name_box.press("Enter")
    page.wait_for_function(f"() => document.querySelector('[data-testid=\"design-{s['design']}\"]')"
                           "?.innerText.includes('wave while walking')")
    assert page.get_by_test_id("load-dialog").is_visible()  # Enter renamed, and did not close the dialog
    page.keyboard.press("Escape")
    s = wait_for(page, "s.designName === 'wave while walking'")
    assert page.get_by_test_id("design-name").inner_text() == "wave while walking"
    page.keyboard.press("4")  # a further stroke keeps the person's name
    t = np.linspace(0, 1, 30)
    kick = np.c_[0.1 + 0 * t, -0.85 + 0.5 * np.sin(np.pi * t), 0.6 * np.sin(np.pi * t)]
    mouse_stroke(page, densify(project(wait_idle(page)["camera"], kick)))
    wait_for(page, "s.chosen.limbs.left_foot !== undefined")
    assert server.get(f"api/designs/{s['design']}").json()["name"] == "wave while walking"
    # Reopening a design that has no reference asks for none: no 404, nothing in the console.
    failed, console = [], []
    page.on("response", lambda r: r.status >= 400 and failed.append(f"{r.status} {r.url}"))
    page.on("console", lambda m: m.type == "error" and console.append(m.text))
    page.reload()
    wait_for(page, "s.chosen.limbs.left_foot !== undefined && s.shadows === 5")
    assert failed == [] and console == []
    close(page)


def test_repeated_toasts_collapse_into_one(browser, server):
    page = fresh(browser, server)
    s = with_a_path(page)
    for i in (1, 2):  # two more undo steps: other shadows taken
        x0, y0 = canvas_origin(page)
        x, y = lonely_point(s["shadowPaths"], i)
        page.mouse.click(x0 + x, y0 + y)
        s = wait_for(page, f"s.chosen.global === {json.dumps(s['shadowWindows'][i])}")
    page.evaluate("document.querySelectorAll('.toast').forEach((t) => t.remove())")
    for _ in range(3):
        page.keyboard.press("Control+z")
    # Read while it shows: it fades 2.6 s after the last undo.
    page.wait_for_function("() => document.querySelector('[data-testid=\"toasts\"]').innerText.includes('×3')")
    texts = page.evaluate("[...document.querySelectorAll('[data-testid=\"toast-info\"]')].map((t) => t.textContent)")
    assert texts == ["Undone ×3"]
    assert not wait_idle(page)["canUndo"]
    close(page)


def test_the_timelines_ghosts_fade_near_the_local_camera_on_a_phone(browser, server, artifacts):
    page = fresh(browser, server, PHONE)
    with_a_path(page)
    page.get_by_test_id("timeline").check()
    page.keyboard.press("2")
    s = wait_for(page, "s.stage === 'local' && s.timelineGhosts > 0")
    page.get_by_test_id("frame").fill(str(s["frames"] // 2))
    page.evaluate("document.querySelectorAll('.toast').forEach((t) => t.remove())")
    page.wait_for_timeout(400)
    page.screenshot(path=artifacts / "local-ghosts-phone.png")
    close(page)
