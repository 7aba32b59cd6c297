"""Database build and load: build time and peak memory for all of cmu-asfamc, file size,
load time of the shipped default database."""

from __future__ import annotations

import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from dualmotion.database import Database
from dualmotion.database.default import DEFAULT_PATH

MOCAP = Path(os.environ.get("DUALMOTION_MOCAP", Path(__file__).resolve().parents[1].parent / "shared" / "mocap"))
LOADS = 20
# The build runs in a child process so that its peak resident memory is its own.
BUILD = """
import sys
from dualmotion.database.build import build_database
db = build_database([sys.argv[1]], sys.argv[2]).database
print(len(db.clips), db.com.shape[0], db.n_windows)
"""


def run(out_dir: Path) -> None:
    with tempfile.TemporaryDirectory() as scratch:
        output = Path(scratch) / "cmu.dmdb"
        began = time.perf_counter()
        done = subprocess.run([sys.executable, "-c", BUILD, str(MOCAP / "cmu-asfamc"), str(output)],
                              check=True, capture_output=True, text=True)
        build_seconds = time.perf_counter() - began
        peak_mb = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024  # Linux reports KiB
        clips, frames, windows = map(int, done.stdout.split())
        size_mb = output.stat().st_size / 1e6
    opens = []
    for _ in range(LOADS):
        began = time.perf_counter()
        db = Database.open_default()
        opens.append(time.perf_counter() - began)
    began = time.perf_counter()
    db.global_trajectories()
    for limb in ("head", "left_hand", "right_hand"):
        db.limb_trajectories(limb)
    gather = time.perf_counter() - began
    figures = {
        "build_seconds": round(build_seconds, 2), "build_peak_memory_mb": round(peak_mb, 1),
        "clips": clips, "frames": frames, "windows": windows, "file_mb": round(size_mb, 2),
        "default_file_mb": round(DEFAULT_PATH.stat().st_size / 1e6, 2),
        "default_open_ms_median": round(statistics.median(opens) * 1e3, 2),
        "default_all_trajectories_ms": round(gather * 1e3, 1),
    }
    rows = [
        ("build all of cmu-asfamc (245 files)", f"{build_seconds:.1f} s"),
        ("  peak memory of the build", f"{peak_mb:.0f} MB"),
        ("  clips / frames / windows", f"{clips} / {frames:,} / {windows:,}"),
        ("  file size", f"{size_mb:.1f} MB"),
        ("open the default database (median of 20)", f"{figures['default_open_ms_median']:.1f} ms"),
        ("  then read every global and limb trajectory", f"{figures['default_all_trajectories_ms']:.0f} ms"),
    ]
    width = max(len(name) for name, _ in rows)
    for name, value in rows:
        print(f"{name:<{width}}  {value:>20}")
    (out_dir / "bench_database.json").write_text(json.dumps(figures, indent=2) + "\n")
