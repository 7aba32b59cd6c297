"""The mannequin in the page and the glTF download, read back by three.js's own GLTFLoader.

The Mannequin toggle draws the exported .glb's skinned mesh instead of the
stick figure, at both page sizes (screenshots in test-artifacts/); the glTF
button downloads the design as .glb, which passes the Khronos validator and
which GLTFLoader poses with the joint positions our BVH reader gives the
same design (within 1e-4 m).
"""

from __future__ import annotations

import base64

import numpy as np
import pytest
from gltf_check import errors_and_warnings, validate_glb
from test_layout import check_layout, still

from driver import DESKTOP, PHONE, mouse_stroke, open_app, path_stroke, state, wait_for
from dualmotion.io import parse_bvh

POSE = """async ([data, names, times]) => {
    const THREE = await import('three');
    const { GLTFLoader } = await import('three/addons/loaders/GLTFLoader.js');
    const bytes = Uint8Array.from(atob(data), (c) => c.charCodeAt(0));
    const gltf = await new GLTFLoader().parseAsync(bytes.buffer, '');
    const mixer = new THREE.AnimationMixer(gltf.scene);
    const action = mixer.clipAction(gltf.animations[0]);
    action.setLoop(THREE.LoopOnce, 1);
    action.clampWhenFinished = true;
    action.play();
    let skinned = 0;
    gltf.scene.traverse((o) => { if (o.isSkinnedMesh) skinned += o.geometry.index.count / 3; });
    const bones = names.map((n) => gltf.scene.getObjectByName(n));
    const poses = times.map((t) => {
        mixer.setTime(t);
        gltf.scene.updateMatrixWorld(true);
        return bones.map((b) => b.getWorldPosition(new THREE.Vector3()).toArray());
    });
    return { found: bones.map((b) => !!b?.isBone), poses, triangles: skinned };
}"""


@pytest.mark.parametrize("name, viewport", [("desktop", DESKTOP), ("phone", PHONE)])
def test_the_mannequin_toggle_draws_the_skinned_character(browser, server, artifacts, name, viewport):
    page = open_app(browser, server.url + "?mode=two-stage", viewport)
    wait_for(page, "s.character === 'rest'")
    assert not state(page)["mannequin"]  # the stick figure by default
    page.get_by_test_id("mannequin").check()
    wait_for(page, "s.mannequin && s.character === 'rest'")
    mouse_stroke(page, path_stroke(state(page)["camera"]))
    wait_for(page, "s.chosen.global !== null && s.character === 'motion' && s.mannequin")
    still(page)
    check_layout(page, viewport)
    page.screenshot(path=artifacts / f"{name}-mannequin.png")
    # The toggle is remembered in this browser, and off brings the stick figure back.
    page.reload()
    page.wait_for_function("() => !!window.dualmotion")
    wait_for(page, "s.character === 'motion' && s.mannequin")
    page.get_by_test_id("mannequin").uncheck()
    wait_for(page, "!s.mannequin")
    assert page.errors == []
    page.context.close()


def test_the_gltf_button_downloads_what_three_poses_like_our_reader(browser, server, tmp_path):
    page = open_app(browser, server.url + "?mode=two-stage", DESKTOP)
    mouse_stroke(page, path_stroke(state(page)["camera"]))
    s = wait_for(page, "s.chosen.global !== null && s.design !== null")
    with page.expect_download() as download:
        page.get_by_test_id("save-glb").click()
    path = tmp_path / download.value.suggested_filename
    download.value.save_as(path)
    assert path.suffix == ".glb"
    report = validate_glb(path)
    assert report["issues"]["numErrors"] == 0 and errors_and_warnings(report) == []

    ours = parse_bvh(server.get(f"api/designs/{s['design']}/export.bvh").text)
    # First, two early ones and the last (0, 17, 41, 99 of a 100-frame window), for a window of any length.
    n = ours.n_frames
    chosen = server.get(f"api/designs/{s['design']}").json()["state"]["global"]["matches"][0]
    assert chosen["window"] == s["chosen"]["global"] and n == chosen["frames"]
    frames = [0, n * 17 // 100, n * 41 // 100, n - 1]
    theirs = page.evaluate(POSE, [base64.b64encode(path.read_bytes()).decode(), list(ours.skeleton.names),
                                  [f / ours.fps for f in frames]])
    assert all(theirs["found"])
    assert 1000 < theirs["triangles"] < 6000
    difference = np.abs(np.asarray(theirs["poses"]) - ours.global_positions()[frames]).max()
    print(f"largest joint-position difference, three.js GLTFLoader vs our BVH reader: {difference:.2e} m")
    assert difference < 1e-4
    assert page.errors == []
    page.context.close()
