"""The Khronos glTF validator (npm ``gltf-validator``, installed with the page's packages), from Python.

>>> report = validate_glb(path)          # doctest: +SKIP
>>> report["issues"]["numErrors"]        # doctest: +SKIP
0
"""

from __future__ import annotations

import json
import subprocess
from pathlib import Path

import numpy as np
import pygltflib

from dualmotion.motion.kinematics import forward_kinematics

VALIDATOR = Path(__file__).parents[1] / "src/dualmotion/web/node_modules/gltf-validator"
SCRIPT = """
const validator = require(process.argv[1]);
const data = require('fs').readFileSync(process.argv[2]);
validator.validateBytes(new Uint8Array(data), { maxIssues: 100 })
  .then((report) => process.stdout.write(JSON.stringify(report)))
  .catch((error) => { console.error(String(error)); process.exit(1); });
"""


def validate_glb(path: str | Path) -> dict:
    """The validator's report on the ``.glb`` at ``path`` (``issues.numErrors``, ``issues.messages``)."""
    if not VALIDATOR.is_dir():
        raise RuntimeError(f"{VALIDATOR} is missing: run `make setup` (npm ci in src/dualmotion/web)")
    done = subprocess.run(["node", "-e", SCRIPT, str(VALIDATOR), str(path)], capture_output=True, text=True,
                          check=True)
    return json.loads(done.stdout)


def errors_and_warnings(report: dict) -> list[dict]:
    """The report's messages of severity error (0) or warning (1)."""
    return [m for m in report["issues"]["messages"] if m["severity"] <= 1]


COMPONENTS = {5121: np.uint8, 5123: np.uint16, 5125: np.uint32, 5126: np.float32}
WIDTH = {"SCALAR": 1, "VEC3": 3, "VEC4": 4, "MAT4": 16}


def read_accessor(gltf, index: int) -> np.ndarray:
    """Accessor ``index`` of a loaded ``.glb`` as an array ``(count, width)``."""
    accessor = gltf.accessors[index]
    view = gltf.bufferViews[accessor.bufferView]
    start = (view.byteOffset or 0) + (accessor.byteOffset or 0)
    width = WIDTH[accessor.type]
    data = np.frombuffer(gltf.binary_blob(), COMPONENTS[accessor.componentType], accessor.count * width, start)
    return data.reshape(accessor.count, width)


def glb_joint_positions(path: str | Path, joints: int) -> np.ndarray:
    """World positions ``(F, J, 3)`` of the first ``joints`` nodes, posed by the file's animation on
    every key, by our own forward kinematics: the file read back the way the writer meant it."""
    gltf = pygltflib.GLTF2().load_binary(str(path))
    nodes = gltf.nodes[:joints]
    parents = np.full(joints, -1)
    for j, node in enumerate(nodes):
        for child in node.children:
            parents[child] = j
    frames = gltf.accessors[gltf.animations[0].samplers[0].input].count
    translations = np.tile([node.translation or [0, 0, 0] for node in nodes], (frames, 1, 1)).astype(float)
    rotations = np.tile([node.rotation or [0, 0, 0, 1] for node in nodes], (frames, 1, 1)).astype(float)
    animation = gltf.animations[0]
    for channel in animation.channels:
        values = read_accessor(gltf, animation.samplers[channel.sampler].output)
        target = translations if channel.target.path == "translation" else rotations
        target[:, channel.target.node] = values
    return forward_kinematics(parents, translations, rotations)[0]
