"""One BLAS thread for the batched HB arithmetic (stacks of small matrix products).

The HB of a curve (Section 3.2) is arithmetic on stacks of small matrices:
``(K, 2N+1) x (2N+1, M)`` syntheses, ``(K, 8N+2) x (8N+2, (2N+1)**2)``
Jacobians, ``K`` systems of size ``2N + 1``.  OpenBLAS splits each product
over its threads, which on a machine whose cores are busy costs far more than
it gains (the HB7 sweep of the reference curve: 0.59 s with OpenBLAS's two
threads against 0.10 s with one, on a 2-core machine with six jobs running).
:func:`one_blas_thread` holds BLAS to one thread for a block of work and
restores the setting afterwards (threadpoolctl); it works as a decorator too.
"""

from __future__ import annotations

from contextlib import contextmanager
from functools import lru_cache
from typing import Iterator

__all__ = ["one_blas_thread"]


@lru_cache(maxsize=1)
def _controller():
    from threadpoolctl import ThreadpoolController

    return ThreadpoolController()


@contextmanager
def one_blas_thread() -> Iterator[None]:
    """Within the block (or the decorated function), BLAS runs on one thread."""
    with _controller().limit(limits=1, user_api="blas"):
        yield
