"""The first screen a new user sees: a clean load, the standing character, nothing to play yet."""

from __future__ import annotations

from driver import DESKTOP, mouse_stroke, open_app, path_stroke, state, wait_for, wait_idle


def test_a_fresh_page_loads_without_a_console_error(browser, server):
    page = open_app(browser, server.url + "?mode=two-stage", DESKTOP)
    console, failed = [], []
    page.on("console", lambda m: m.type == "error" and console.append(m.text))
    page.on("response", lambda r: r.status >= 400 and failed.append(f"{r.status} {r.url}"))
    page.reload()  # the listeners see a whole load
    wait_for(page, "s.character === 'rest'")
    assert console == [] and failed == [] and page.errors == []
    # A headless browser asks for no icon; a person's asks for the one the page names, else /favicon.ico.
    icon = page.evaluate("document.querySelector('link[rel=icon]').href")
    for url in (icon, server.url + "favicon.ico"):
        response = page.request.get(url)
        assert response.ok and response.headers["content-type"] == "image/svg+xml", url
    page.context.close()


def test_the_play_button_waits_for_a_motion(browser, server):
    page = open_app(browser, server.url + "?mode=two-stage", DESKTOP)
    wait_for(page, "s.character === 'rest'")
    play, frame = page.get_by_test_id("play"), page.get_by_test_id("frame")
    assert play.is_disabled() and frame.is_disabled() and page.get_by_test_id("frame-label").inner_text() == "–"
    assert play.get_attribute("aria-label") == "Nothing to play yet"
    assert play.locator("use").get_attribute("href") == "#i-play"
    page.keyboard.press(" ")  # Space pauses nothing, so the first motion still plays
    mouse_stroke(page, path_stroke(state(page)["camera"]))
    s = wait_for(page, "s.chosen.global !== null && s.character === 'motion'")
    assert s["playing"] and play.is_enabled() and frame.is_enabled()
    assert play.get_attribute("aria-label") == "Pause" and play.locator("use").get_attribute("href") == "#i-pause"
    # The player counts the applied window's own frames (a short clip's window is all of it).
    chosen = server.get(f"api/designs/{s['design']}").json()["state"]["global"]["matches"][0]
    assert chosen["window"] == s["chosen"]["global"] and s["frames"] == chosen["frames"]
    assert page.get_by_test_id("frame-label").inner_text().endswith(f"/ {chosen['frames']}")
    play.click()
    assert not wait_idle(page)["playing"] and play.get_attribute("aria-label") == "Play"
    assert page.errors == []
    page.context.close()
