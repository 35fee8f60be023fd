"""Running a large batch in chunks on threads, for both runners.

numpy releases the GIL inside its loops, so chunks of a batch run side by
side on the machine's cores; a chunk is also small enough for its arrays to
stay in cache.  Each runner cuts its batch, runs the chunks and joins their
results in order, so chunking never changes a number.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from typing import TypeVar

T = TypeVar("T")


def chunks(n: int, size: int) -> list[slice]:
    """Consecutive slices of at most `size` covering range(n)."""
    return [slice(i, min(i + size, n)) for i in range(0, n, size)]


def run_chunked(run: Callable[[slice], T], n: int, size: int, workers: int | None = None) -> list[T]:
    """`run` on every chunk of a batch of n, on up to `workers` threads (default: the CPUs)."""
    parts = chunks(n, size)
    if len(parts) == 1:
        return [run(parts[0])]
    with ThreadPoolExecutor(max_workers=workers or os.cpu_count() or 1) as pool:
        return list(pool.map(run, parts))
