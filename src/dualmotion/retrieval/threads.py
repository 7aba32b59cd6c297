"""How many cores a kernel call uses: all of them only for work that pays for waking them.

Starting a parallel region costs microseconds on an idle machine but can
cost milliseconds when another process holds the other core (the region
waits for its slowest thread), so small work stays on the calling thread.
The choice is made before each call: numba cannot cache kernels that set
their own thread count.

The threads themselves are OpenMP's where the machine has it (GNU's, as on
any Linux with GCC's runtime): a parallel region costs it about 3 µs to
start, where TBB took 25 µs on one thread and over 200 µs on two. Both are
safe for threads; OpenMP is not for a fork after kernels have run, which
nothing here does. Its idle threads spin for the next region a while
(``SPIN``) before they sleep: long enough for the regions of one query,
short enough that twenty clients' requests on two cores serve as many
queries a second as with TBB. What the user set (``NUMBA_THREADING_LAYER``,
``NUMBA_THREADING_LAYER_PRIORITY``, ``GOMP_SPINCOUNT``) is left as it is.
"""

from __future__ import annotations

import os
from collections.abc import Iterator
from contextlib import contextmanager

import numba

# Serial work (nanoseconds) above which a call is spread over the cores.
PARALLEL_NS = 100_000
# numba picks its threading layer at the first parallel kernel, which comes after this import
# (the package's parallel kernels are all in retrieval), and OpenMP reads its settings then.
LAYERS = ["omp", "tbb", "workqueue"]
SPIN = 100_000  # GOMP_SPINCOUNT: about 0.1 ms (GNU's default is three times as long)

if not {"NUMBA_THREADING_LAYER", "NUMBA_THREADING_LAYER_PRIORITY"} & os.environ.keys():
    numba.config.THREADING_LAYER_PRIORITY = LAYERS
os.environ.setdefault("GOMP_SPINCOUNT", str(SPIN))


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
