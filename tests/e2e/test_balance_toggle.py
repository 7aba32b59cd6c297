"""The Balance toggle in the browser: a design with a left leg grafted (one that tips the body the drawn
path chose), balanced by default, the toggle turning it off as an undo step that the shown motion, the saved
design, its export and a reload follow.
"""

from __future__ import annotations

import numpy as np

from driver import DESKTOP, mouse_stroke, open_app, path_stroke, state, wait_for, wait_idle
from dualmotion.io import parse_bvh

# Left legs from other clips (kicks, dance, a ladder), tried in turn on the body the path chose.
FEET = ["49_22@40", "14_27@400", "29_04@220", "14_33@10", "09_12@330", "01_03@300", "14_25@800", "135_02@0"]


def test_the_balance_toggle_is_the_designs_and_everything_follows_it(browser, server):
    page = open_app(browser, server.url + "?mode=two-stage", DESKTOP)
    page.get_by_test_id("follow").uncheck()  # the motion as chosen, not bent onto the stroke, as api/compose gives it
    assert page.get_by_test_id("balance").is_disabled()  # nothing to balance before a body
    mouse_stroke(page, path_stroke(state(page)["camera"]))
    s = wait_for(page, "s.chosen.global !== null && s.pending === 0")
    # A left leg that tips this body (a kick on a walk): the balance has something to do.
    choice = {"global": {"window": s["chosen"]["global"], "placement": s["placement"]}}
    for window in FEET:
        choice["limbs"] = {"left_foot": window}
        balanced = server.post("api/compose", choice).json()
        grafted = server.post("api/compose", {**choice, "balance": False}).json()
        if not np.allclose(balanced["positions"], grafted["positions"], atol=0.01):
            break
    else:
        raise AssertionError(f"none of {FEET} needs balancing on {choice['global']['window']}")
    design = server.get(f"api/designs/{s['design']}").json()
    state_now = design["state"]
    camera = state_now["global"]["camera"]
    step = {**state_now, "limbs": {"left_foot": {"window": window, "stroke": [], "camera": camera}}}
    server.post(f"api/designs/{s['design']}/steps", {"base_revision": design["revision"], "label": "leg", "state": step})
    page.reload()
    page.wait_for_function("() => !!window.dualmotion")
    s = wait_for(page, "s.chosen.limbs.left_foot && s.pending === 0 && s.character === 'motion'")
    assert s["balance"] and s["balanceToggle"] and not page.get_by_test_id("balance").is_disabled()
    assert "balance" not in server.get(f"api/designs/{s['design']}").json()["state"]
    shown = server.get(f"api/designs/{s['design']}/motion").json()
    np.testing.assert_allclose(shown["positions"], balanced["positions"], atol=1e-9)

    # Off: an undo step; the design's motion and its BVH are the graft alone.
    revision = s["revision"]
    page.get_by_test_id("balance").uncheck()
    s = wait_for(page, f"!s.balance && !s.balanceToggle && s.pending === 0 && s.revision > {revision}")
    design = server.get(f"api/designs/{s['design']}").json()
    assert design["state"]["balance"] is False
    np.testing.assert_allclose(server.get(f"api/designs/{s['design']}/motion").json()["positions"],
                               grafted["positions"], atol=1e-9)
    exported = parse_bvh(server.get(f"api/designs/{s['design']}/export.bvh").text)
    np.testing.assert_allclose(exported.global_positions(), np.asarray(grafted["positions"]), atol=1e-3)

    # A reload opens it off; undo turns it back on, redo off again.
    page.reload()
    page.wait_for_function("() => !!window.dualmotion")
    s = wait_for(page, "s.character === 'motion' && s.pending === 0")
    assert not s["balance"] and not s["balanceToggle"]
    page.keyboard.press("Control+z")
    s = wait_for(page, "s.balance && s.balanceToggle && s.pending === 0")
    assert "balance" not in server.get(f"api/designs/{s['design']}").json()["state"]
    page.keyboard.press("Control+Shift+z")
    wait_for(page, "!s.balance && !s.balanceToggle && s.pending === 0")
    wait_idle(page)
    assert page.errors == []
    page.context.close()
