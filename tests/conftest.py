"""Shared fixtures and hypothesis strategies."""

from __future__ import annotations

import math
import os
import time

import numpy as np
import pytest
from hypothesis import strategies as st

import biqs


def pytest_configure(config):
    """Compile every kernel once, before the test processes start.

    In the controlling process (or a run without xdist) the kernels that are not yet
    in numba's cache compile in parallel, one process per core, as ``biqs warmup`` does;
    the test processes then load them, instead of each compiling the same kernels
    while the other waits on its share of the cores.  ``BIQS_BACKGROUND_COMPILE=0``
    keeps ``backend="auto"`` from starting compiles of its own.
    """
    os.environ["BIQS_BACKGROUND_COMPILE"] = "0"
    if hasattr(config, "workerinput"):         # an xdist worker: the controller compiled them
        return
    from biqs.cli.warmup import compile_all, pending

    pairs = pending()
    if pairs:
        start = time.perf_counter()
        compile_all(pairs, workers=max(os.cpu_count() or 1, 1))
        config.biqs_warmup = (len(pairs), time.perf_counter() - start)


def pytest_collection_modifyitems(config, items):
    """The tests marked slow first, so that the test processes end together (a long test
    handed out last would run on one core while the other waits)."""
    items.sort(key=lambda item: item.get_closest_marker("slow") is None)


def pytest_report_header(config):
    """The compile time of the warm-up, in the run's header."""
    done = getattr(config, "biqs_warmup", None)
    return None if done is None else f"biqs: compiled {done[0]} kernel sets in {done[1]:.0f} s"


@pytest.fixture
def ref() -> biqs.Params:
    """The paper's reference design."""
    return biqs.Params()


def valid_params() -> st.SearchStrategy[biqs.Params]:
    """Random valid designs around the paper's parameter studies."""
    return st.builds(
        biqs.Params,
        m1=st.floats(0.5, 10.0),
        m2=st.floats(20.0, 500.0),
        k=st.floats(300.0, 5000.0),
        n=st.integers(1, 6),
        theta0=st.floats(math.radians(10), math.radians(65)),
        l=st.floats(0.05, 0.5),
        c=st.one_of(st.just(0.0), st.floats(1e-3, 1.0)),
        Cd=st.one_of(st.just(0.0), st.floats(1e-3, 2.0)),
        kb=st.just(0.0),
    )


def cauchy_taylor(f, order: int, radius: float, points: int = 64) -> np.ndarray:
    """Taylor coefficients of an analytic ``f`` at 0 from a Cauchy integral (FFT on a circle)."""
    z = radius * np.exp(2j * np.pi * np.arange(points) / points)
    coeffs = np.fft.fft(f(z)) / points
    return (coeffs[: order + 1] / radius ** np.arange(order + 1)).real
