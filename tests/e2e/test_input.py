"""Pointer input: a finger draws like the mouse; camera gestures move the camera, never draw."""

from __future__ import annotations

import numpy as np

from driver import (DESKTOP, canvas_origin, lonely_point, mouse_stroke, open_app, path_stroke, state, touch_stroke,
                    wait_for, wait_idle)


def fresh(browser, server, **context):
    return open_app(browser, server.url + "?mode=two-stage", DESKTOP, **context)


def test_a_touch_stroke_on_a_hidpi_screen_finds_what_the_same_mouse_stroke_finds(browser, server):
    by_mouse = fresh(browser, server)
    points = path_stroke(state(by_mouse)["camera"])
    mouse_stroke(by_mouse, points)
    mouse = wait_for(by_mouse, "s.chosen.global !== null")

    # Twice the device pixels: the page still speaks CSS pixels and the same camera to the server.
    by_finger = fresh(browser, server, has_touch=True, device_scale_factor=2)
    assert state(by_finger)["camera"] == state(by_mouse)["camera"]
    touch_stroke(by_finger, points)
    finger = wait_for(by_finger, "s.chosen.global !== null")
    assert finger["shadows"] == 5
    assert finger["shadowWindows"] == mouse["shadowWindows"]
    assert finger["chosen"] == mouse["chosen"] and finger["placement"] == mouse["placement"]
    assert finger["design"] != mouse["design"]
    for page in (by_mouse, by_finger):
        assert page.errors == []
        page.context.close()


def test_two_fingers_pinch_and_drag_the_camera_without_drawing(browser, server):
    page = fresh(browser, server, has_touch=True)
    x0, y0 = canvas_origin(page)
    before = state(page)["camera"]["view_projection"]
    cdp = page.context.new_cdp_session(page)

    def touch(kind, points):
        cdp.send("Input.dispatchTouchEvent", {"type": kind, "touchPoints": [
            {"x": x0 + x, "y": y0 + y, "id": i} for i, (x, y) in enumerate(points)]})

    touch("touchStart", [(600, 400), (700, 400)])
    for step in range(1, 11):  # spread apart (zoom in) while the pair drifts right (orbit)
        touch("touchMove", [(600 - 8 * step + 4 * step, 400), (700 + 8 * step + 4 * step, 400)])
    touch("touchEnd", [])
    cdp.detach()
    s = wait_idle(page)
    assert s["shadows"] == 0 and not s["drawing"] and s["chosen"]["global"] is None
    after = np.asarray(s["camera"]["view_projection"])
    assert not np.allclose(after, before)
    assert page.errors == []
    page.context.close()


def test_wheel_zooms_and_select_mode_drags_orbit(browser, server):
    page = fresh(browser, server)
    x0, y0 = canvas_origin(page)
    camera = lambda: np.asarray(state(page)["camera"]["view_projection"])  # noqa: E731
    start = camera()
    page.mouse.move(x0 + 640, y0 + 400)
    page.mouse.wheel(0, 400)
    page.wait_for_timeout(100)
    zoomed = camera()
    assert not np.allclose(zoomed, start)
    page.keyboard.press("s")
    assert state(page)["tool"] == "select"
    page.mouse.down()
    page.mouse.move(x0 + 760, y0 + 420, steps=8)
    page.mouse.up()
    page.wait_for_timeout(100)
    assert not np.allclose(camera(), zoomed)
    s = wait_idle(page)
    assert s["shadows"] == 0 and s["chosen"]["global"] is None  # dragging in select mode never draws
    page.keyboard.press("d")
    assert state(page)["tool"] == "draw"
    assert page.get_by_test_id("tool-draw").get_attribute("aria-checked") == "true"
    assert page.errors == []
    page.context.close()


def test_hovering_a_shadow_previews_it_and_leaving_restores_the_choice(browser, server):
    page = fresh(browser, server)
    mouse_stroke(page, path_stroke(state(page)["camera"]))
    s = wait_for(page, "s.chosen.global !== null")
    x0, y0 = canvas_origin(page)
    x, y = lonely_point(s["shadowPaths"], 2)
    page.mouse.move(x0 + x, y0 + y)
    hovered = wait_for(page, f"s.previewing === {s['shadowWindows'][2]!r}".replace("'", '"'))
    assert hovered["hovered"] == 2 and hovered["chosen"] == s["chosen"]  # a preview is not a choice
    page.mouse.move(x0 + 5, y0 + 5)
    left = wait_for(page, "s.previewing === null && s.hovered === -1")
    assert left["chosen"] == s["chosen"] and left["revision"] == s["revision"]
    assert page.errors == []
    page.context.close()
