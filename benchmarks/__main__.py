"""`make bench`: run every benchmarks/bench_*.py (or those named) and print their tables.

Each benchmark module has ``run(out_dir: Path) -> None``: it prints a table on
stdout and writes ``out_dir/<name>.json`` with the same figures.
"""

from __future__ import annotations

import importlib
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
OUT = HERE.parent / "bench-results"


def main(names: list[str]) -> int:
    OUT.mkdir(exist_ok=True)
    modules = sorted(p.stem for p in HERE.glob("bench_*.py"))
    chosen = [m for m in modules if not names or m in names or m.removeprefix("bench_") in names]
    if not chosen:
        print(f"no benchmark matches {names}; have {modules}", file=sys.stderr)
        return 2
    for name in chosen:
        print(f"\n== {name} ==", flush=True)
        importlib.import_module(f"benchmarks.{name}").run(OUT)
    print(f"\nFigures written to {OUT}/")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
