"""The ``dualmotion`` command line.

Each stage of the pipeline owns its subcommands in a ``commands.py`` with a
``register(subparsers)`` function; this file only puts them together and
turns :class:`~dualmotion.errors.DualMotionError` into a one-line message
and a non-zero exit, never a traceback.
"""

from __future__ import annotations

import argparse
import importlib
import sys

from dualmotion import __version__
from dualmotion.errors import DualMotionError

# Pipeline order, which is also the order ``--help`` lists them in.
COMMAND_MODULES = [
    "dualmotion.io.commands",
    "dualmotion.database.commands",
    "dualmotion.retrieval.commands",
    "dualmotion.compose.commands",
    "dualmotion.retarget.commands",
    "dualmotion.evaluate.commands",
    "dualmotion.server.commands",
]


def build_parser() -> argparse.ArgumentParser:
    """The ``dualmotion`` parser with every stage's subcommands.

    >>> build_parser().parse_args(["inspect", "02_01.bvh.gz"]).file
    '02_01.bvh.gz'
    """
    parser = argparse.ArgumentParser(
        prog="dualmotion",
        description="Sketch rough strokes, get character animation from real motion capture.",
        epilog="Run 'dualmotion COMMAND --help' for one command's options.",
    )
    parser.add_argument("--version", action="version", version=f"dualmotion {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    for name in COMMAND_MODULES:
        importlib.import_module(name).register(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Run one command (``argv`` defaults to ``sys.argv[1:]``) and return its exit code.

    >>> main(["inspect", "/work/shared/mocap/cmu-bvh/02_01.bvh.gz"])  # doctest: +SKIP
    0
    """
    args = build_parser().parse_args(argv)
    try:
        return args.run(args) or 0
    except DualMotionError as error:
        print(f"dualmotion: error: {error}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        return 130


if __name__ == "__main__":
    sys.exit(main())
