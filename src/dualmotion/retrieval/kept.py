"""Arrays derived from a database and kept with it: a few of each kind, the most recently used.

>>> vectors = recent(db, "skeletons", (limb, skeleton), lambda: build(...), keep=4)  # doctest: +SKIP
"""

from __future__ import annotations

import math
import threading
import weakref
from collections import OrderedDict
from collections.abc import Callable, Hashable
from typing import TypeVar

T = TypeVar("T")

_lock = threading.Lock()
_kept: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def recent(db, kind: str, key: Hashable, build: Callable[[], T], keep: float = math.inf) -> T:
    """``build()`` for ``db``'s ``kind`` of array at ``key``, built once and kept while it is among the
    ``keep`` most recently used of its kind (two threads asking at once may both build it)."""
    with _lock:
        kept = _kept.setdefault(db, {}).setdefault(kind, OrderedDict())
        if key in kept:
            kept.move_to_end(key)
            return kept[key]
    value = build()
    with _lock:
        kept[key] = value
        while len(kept) > keep:
            kept.popitem(last=False)
    return value
