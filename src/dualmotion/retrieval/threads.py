"""How many cores a kernel call uses: all of them only for work that pays for waking them.

Starting a parallel region costs microseconds on an idle machine but can
cost milliseconds when another process holds the other core (the region
waits for its slowest thread), so small work stays on the calling thread.
The choice is made before each call: numba cannot cache kernels that set
their own thread count.
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager

import numba

# Serial work (nanoseconds) above which a call is spread over the cores.
PARALLEL_NS = 300_000


@contextmanager
def cores_for(work_ns: float) -> Iterator[None]:
    """Run the block's kernels on every core if ``work_ns`` of serial work is worth it, else on one.

    >>> with cores_for(len(rows) * BOUND_NS):   # doctest: +SKIP
    ...     bounds = projected_bounds(...)
    """
    previous = numba.get_num_threads()
    numba.set_num_threads(numba.config.NUMBA_NUM_THREADS if work_ns >= PARALLEL_NS else 1)
    try:
        yield
    finally:
        numba.set_num_threads(previous)
