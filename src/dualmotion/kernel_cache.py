"""Where numba keeps the compiled kernels: a folder named after their source.

numba's cache (``@njit(cache=True)``) checks only the file that defines a
kernel, so after an edit to a kernel that another file's kernel calls, the
caller's cached machine code, the old callee compiled into it, would still
be loaded. Every kernel is therefore cached in a folder named after a hash
of every dualmotion module that uses numba: an edit to any of them starts a
fresh cache, and the stale one is removed.

:func:`configure` must run before numba reads its settings, so the
package's ``__init__`` runs it first. It sets ``NUMBA_CACHE_DIR``, which
numba reads when first imported (that import stays lazy: commands that run
no kernel never load numba), and numba's config as well if numba is loaded
already. This is process-wide: other libraries' cached numba functions go
to the same folder. The folder is under the package's own ``__pycache__``,
else (a read-only install) under the user's cache folder, else a temporary
folder removed at exit (kernels then compile once per run); a
``NUMBA_CACHE_DIR`` the user set is used instead of the first two.

``make setup`` compiles every kernel ahead of use (:mod:`dualmotion.server.warm_up`)
and :func:`mark_warmed` notes it in the folder; :func:`warmed` asks, cheaply,
whether that still holds (the same source, untouched: see :func:`source_stamp`).
"""

from __future__ import annotations

import hashlib
import os
import sys
from collections.abc import Iterator
from pathlib import Path

PACKAGE = Path(__file__).resolve().parent
PREFIX = "kernels-"
# The user's NUMBA_CACHE_DIR ("" for none) as the first dualmotion process
# found it: processes it starts inherit the NUMBA_CACHE_DIR set here, and
# must choose their own folder from the user's setting, not from ours.
BASE_VARIABLE = "DUALMOTION_NUMBA_CACHE_BASE"
# In the cache folder: the source_stamp() the kernels were last warmed up for (server/warm_up.py).
WARMED = "warmed-up"


def kernel_sources(package: Path = PACKAGE) -> Iterator[tuple[Path, bytes]]:
    """Every module of ``package`` that mentions numba, with its text, in a fixed order."""
    for folder, subfolders, files in os.walk(package):
        # Packages only: the page's node_modules and the __pycache__ folders hold no modules of ours.
        subfolders[:] = sorted(d for d in subfolders if (Path(folder) / d / "__init__.py").is_file())
        for name in sorted(f for f in files if f.endswith(".py")):
            text = (Path(folder) / name).read_bytes()
            if b"numba" in text:
                yield Path(folder) / name, text


def source_hash(package: Path = PACKAGE) -> str:
    """A hash of the name and text of every module of ``package`` that mentions numba."""
    digest = hashlib.sha256()
    for path, text in kernel_sources(package):
        digest.update(path.relative_to(package).as_posix().encode() + b"\0" + text + b"\0")
    return digest.hexdigest()[:16]


def source_stamp(package: Path = PACKAGE) -> str:
    """The kernels' modules as numba's cache sees them: each one's name, size and modification time.

    numba recompiles a kernel whose file's time or size changed, even to the same text (a
    checkout, a rebase), so what was compiled for one stamp is still compiled while it holds.
    """
    digest = hashlib.sha256()
    for path, _ in kernel_sources(package):
        stat = path.stat()
        digest.update(f"{path.relative_to(package).as_posix()}\0{stat.st_size}\0{stat.st_mtime_ns}\0".encode())
    return digest.hexdigest()[:16]


def cache_dir(package: Path = PACKAGE, base: str = "") -> Path:
    """The folder for the kernels of ``package`` as its source is now, made if need be (under ``base`` if given)."""
    name = PREFIX + source_hash(package)
    install = "dualmotion-" + hashlib.sha256(str(package).encode()).hexdigest()[:12]
    homes = [Path(base) / install] if base else [package / "__pycache__", *_user_cache(install)]
    for home in homes:
        folder = home / name
        if folder.is_dir() and os.access(folder, os.W_OK | os.X_OK):
            return folder  # the usual case, and the only one every command pays for
    # Imported only here, where a folder is made: the usual start-up need not load them.
    import atexit
    import shutil
    import tempfile

    for home in homes:
        folder = home / name
        try:
            folder.mkdir(parents=True, exist_ok=True)
            tempfile.TemporaryFile(dir=folder).close()
        except OSError:
            continue
        for stale in home.glob(PREFIX + "*"):
            if stale.name != name:
                shutil.rmtree(stale, ignore_errors=True)
        return folder
    folder = Path(tempfile.mkdtemp(prefix=f"dualmotion-{name}-"))
    atexit.register(shutil.rmtree, folder, True)
    return folder


def configure() -> Path:
    """Point numba's cache at :func:`cache_dir` for this process and those it starts; returns the folder."""
    base = os.environ.get(BASE_VARIABLE, os.environ.get("NUMBA_CACHE_DIR", ""))
    folder = cache_dir(PACKAGE, base)
    os.environ[BASE_VARIABLE] = base
    os.environ["NUMBA_CACHE_DIR"] = str(folder)
    config = sys.modules.get("numba.core.config")
    if config is not None:
        config.CACHE_DIR = str(folder)
    return folder


def warmed() -> bool:
    """Whether this process's kernel cache was warmed up for the kernels' source as it is now."""
    try:
        return (Path(os.environ["NUMBA_CACHE_DIR"]) / WARMED).read_text() == source_stamp()
    except (KeyError, OSError):
        return False


def mark_warmed() -> None:
    """Remember in the cache folder that every kernel is compiled for the source as it is now."""
    (Path(os.environ["NUMBA_CACHE_DIR"]) / WARMED).write_text(source_stamp())


def _user_cache(install: str) -> list[Path]:
    try:
        return [Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache") / install]
    except RuntimeError:  # no home folder
        return []

