"""Desktop and phone layouts: nothing overlaps, nothing leaves the window, targets are finger-sized.

Screenshots of each stage at both sizes go to test-artifacts/ for people to look at.
"""

from __future__ import annotations

import pytest

from driver import DESKTOP, PHONE, mouse_stroke, open_app, path_stroke, state, wait_for, wait_idle, wave_stroke

MIN_TARGET = 44  # CSS pixels, WCAG 2.5.5

# Every visible control and floating panel, with its box; pairs that overlap (neither inside the other).
LAYOUT = """() => {
    const visible = (e) => { const r = e.getBoundingClientRect(); return r.width > 0 && r.height > 0
        && getComputedStyle(e).visibility !== 'hidden' && !e.closest('[hidden], dialog:not([open])'); };
    const items = [...document.querySelectorAll('button, input[type=range], input.words, label.toggle, .hint, .candidate, .inset, .stages .segmented')]
        .filter(visible).map((e) => ({ e, r: e.getBoundingClientRect(),
            name: e.dataset.testid || e.getAttribute('aria-label') || e.className || e.tagName }));
    const overlaps = [];
    for (let i = 0; i < items.length; i++) for (let j = i + 1; j < items.length; j++) {
        const [a, b] = [items[i], items[j]];
        if (a.e.contains(b.e) || b.e.contains(a.e)) continue;
        const x = Math.min(a.r.right, b.r.right) - Math.max(a.r.left, b.r.left);
        const y = Math.min(a.r.bottom, b.r.bottom) - Math.max(a.r.top, b.r.top);
        if (x > 0.5 && y > 0.5) overlaps.push([a.name, b.name]);
    }
    return {
        overlaps,
        outside: items.filter(({ r }) => r.left < 0 || r.top < 0 || r.right > innerWidth + 0.5 || r.bottom > innerHeight + 0.5).map((i) => i.name),
        small: items.filter(({ e, r }) => e.matches('button, input, label') && (r.height < 44 || (e.matches('button') && r.width < 44)))
            .map((i) => `${i.name} ${Math.round(i.r.width)}x${Math.round(i.r.height)}`),
        scroll: [document.documentElement.scrollWidth, document.documentElement.scrollHeight],
    };
}"""


def check_layout(page, viewport):
    layout = page.evaluate(LAYOUT)
    assert layout["overlaps"] == []
    assert layout["outside"] == []
    assert layout["small"] == []
    assert layout["scroll"] == [viewport["width"], viewport["height"]]
    assert state(page)["canvas"]["width"] == viewport["width"]


def still(page, frame: int = 60):
    """A steady picture: paused on one frame, no toasts, after a repaint."""
    page.get_by_test_id("frame").fill(str(frame))
    page.evaluate("document.querySelectorAll('.toast').forEach((t) => t.remove())")
    page.wait_for_timeout(300)


@pytest.mark.parametrize("name, viewport", [("desktop", DESKTOP), ("phone", PHONE)])
def test_both_stages_fit_the_window_without_overlap(browser, server, artifacts, mocap, name, viewport):
    page = open_app(browser, server.url + "?mode=two-stage", viewport)
    wait_for(page, "s.character === 'rest'")  # standing where the first stroke goes
    page.wait_for_timeout(300)
    check_layout(page, viewport)
    page.screenshot(path=artifacts / f"{name}-start.png")
    page.screenshot(path=artifacts / f"{name}-start.png")

    mouse_stroke(page, path_stroke(state(page)["camera"]))
    wait_for(page, "s.chosen.global !== null && s.design !== null")
    page.get_by_test_id("timeline").check()
    still(page)
    check_layout(page, viewport)
    page.screenshot(path=artifacts / f"{name}-global.png")

    page.keyboard.press("2")  # left hand, which also opens the local stage
    s = wait_idle(page)
    assert s["stage"] == "local" and s["limb"] == "left_hand"
    page.get_by_test_id("timeline").uncheck()
    mouse_stroke(page, wave_stroke(s["camera"]))
    wait_for(page, "s.chosen.limbs.left_hand !== undefined && s.shadows === 5")
    page.get_by_test_id("load").click()
    page.get_by_test_id("reference-file").set_input_files(str(mocap / "cmu-bvh" / "02_01.bvh.gz"))
    page.wait_for_function("() => window.dualmotion.state().reference > 0")
    still(page)
    check_layout(page, viewport)
    page.screenshot(path=artifacts / f"{name}-local.png")
    assert page.errors == []
    page.context.close()
