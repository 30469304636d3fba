"""Shared fixtures and hypothesis strategies."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import strategies as st

import biqs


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
