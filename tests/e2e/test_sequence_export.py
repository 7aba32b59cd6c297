"""A 30-second sequence export, from the running server, loads in three.js with the same joint positions (issue 10).

The long stroke of ``test_compat_blender_sequence`` goes to ``POST
/api/query/sequence``; the best sequence, at least 30 s long, comes back
as BVH text from ``POST /api/export/sequence``; three's BVHLoader parses
it in the page and its bones' world positions on frames spread over the
whole motion must be ours (``parse_bvh`` and forward kinematics) to 1e-4 m.
"""

from __future__ import annotations

import numpy as np
from test_compat_blender_sequence import SECONDS, long_camera, long_stroke, spread_frames

from driver import DESKTOP, open_app
from dualmotion.io import parse_bvh

# three's BVHLoader on BVH text, played by an AnimationMixer: every bone's world position
# (end sites left out) on each frame, as test_two_stage's BVHLoader test reads them.
THREE_POSES = """async ([text, frames, frameTime]) => {
    const THREE = await import('three');
    const { BVHLoader } = await import('/vendor/three/examples/jsm/loaders/BVHLoader.js');
    const { skeleton, clip } = new BVHLoader().parse(text);
    const root = skeleton.bones[0];
    const mixer = new THREE.AnimationMixer(root);
    const action = mixer.clipAction(clip);
    action.setLoop(THREE.LoopOnce, 1);
    action.clampWhenFinished = true;
    action.play();
    const joints = skeleton.bones.filter((b) => b.name !== 'ENDSITE');
    const poses = frames.map((f) => {
        mixer.setTime(f * frameTime);
        root.updateMatrixWorld(true);
        return joints.map((b) => b.getWorldPosition(new THREE.Vector3()).toArray());
    });
    return { names: joints.map((b) => b.name), poses };
}"""


def test_three_bvhloader_reads_a_thirty_second_sequence_export_with_the_same_joints(browser, server):
    camera = long_camera()
    found = server.post("api/query/sequence", {"points": long_stroke(camera).tolist(), "camera": camera.to_json(),
                                               "k": 1}).json()["sequences"]
    text = server.post("api/export/sequence", {"segments": found[0]["segments"], "limbs": {}}).text
    ours = parse_bvh(text)
    assert len(found[0]["segments"]) >= 2 and ours.n_frames >= SECONDS * ours.fps, (ours.n_frames, ours.fps)
    frames = list(spread_frames(ours.n_frames))
    page = open_app(browser, server.url, DESKTOP)
    try:
        theirs = page.evaluate(THREE_POSES, [text, frames, 1 / ours.fps])
        assert page.errors == []
    finally:
        page.context.close()
    assert theirs["names"] == list(ours.skeleton.names)
    worst = float(np.abs(np.asarray(theirs["poses"]) - ours.global_positions()[frames]).max())
    print(f"{ours.n_frames} frames ({ours.n_frames / ours.fps:.2f} s): three.js within {worst:.2e} m")
    assert worst < 1e-4
