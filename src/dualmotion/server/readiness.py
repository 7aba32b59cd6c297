"""Whether the search engine of this process is still warming up (``/api/info``'s ``ready``).

While :func:`~dualmotion.server.warm_up.warm_up` runs, a first query of a kind may wait for it,
so the page says "Starting the search engine…" until it is done.

>>> with warming_up(db):      # doctest: +SKIP
...     warming(db)
True
"""

from __future__ import annotations

import threading
import weakref
from collections.abc import Iterator
from contextlib import contextmanager

from dualmotion.database import Database

_running: weakref.WeakKeyDictionary[Database, int] = weakref.WeakKeyDictionary()
_lock = threading.Lock()


@contextmanager
def warming_up(db: Database) -> Iterator[None]:
    """Count ``db`` as warming up in this process while the block runs."""
    with _lock:
        _running[db] = _running.get(db, 0) + 1
    try:
        yield
    finally:
        with _lock:
            _running[db] -= 1


def warming(db: Database) -> bool:
    """Whether a warm-up of ``db`` is running in this process."""
    with _lock:
        return _running.get(db, 0) > 0
