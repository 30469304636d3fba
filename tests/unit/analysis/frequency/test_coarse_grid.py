"""Maxima of a coarse sweep: refined on a finer sweep between its points (the grid too coarse for
the curve's bend is not a jump), and a maximum at an end of the range said to be one."""

import numpy as np
import pytest

import biqs

HB = 3


@pytest.fixture(scope="module")
def coarse():
    return biqs.frequency_response(biqs.BIQS(biqs.Params()), np.linspace(0.3, 30.0, 10), 2.0,
                                   harmonics=HB, stability=None, backend="numpy")


@pytest.mark.parametrize("quantity, window", [("transmissibility", (0.8, 1.2)),
                                              ("amplitude_y1", (6.0, 7.5))])
def test_a_coarse_grids_maximum_is_that_of_a_dense_sweep(coarse, quantity, window):
    dense = biqs.frequency_response(biqs.BIQS(biqs.Params()), np.linspace(*window, 801), 2.0,
                                    harmonics=HB, stability=None, backend="numpy")
    values = getattr(dense, quantity)
    k = int(np.argmax(values))
    assert 0 < k < values.size - 1                       # the dense window holds the maximum
    found = (coarse.maximum(quantity) if quantity == "transmissibility"
             else coarse.peaks(quantity)[0])           # A_y1 rises towards omega -> 0
    assert found.refined and not found.boundary
    # the refined value is at least the dense grid's, and above it by less than the grid's
    # steps beside its maximum (T_d peaks in a kink, where the grid's error is one step)
    step = max(abs(values[k] - values[k - 1]), abs(values[k] - values[k + 1]))
    assert values[k] * (1 - 1e-9) <= found.value <= values[k] + step
    assert abs(found.omega - dense.omega[k]) <= dense.omega[1] - dense.omega[0]
    assert "refined" in coarse.summary_lines()[1 if quantity == "amplitude_y1" else 2]


def test_a_maximum_at_the_end_of_the_range_says_so():
    curve = biqs.frequency_response(biqs.BIQS(biqs.Params()), np.linspace(2.0, 5.0, 7), 2.0,
                                    harmonics=HB, stability=None, backend="numpy")
    t = curve.transmissibility
    assert np.all(np.diff(t) < 0)                        # falling over the whole range
    found = curve.maximum("transmissibility")
    assert found.boundary and found.omega == 2.0 and found.value == pytest.approx(t[0])
    line = [s for s in curve.summary_lines() if s.lstrip().startswith("max T_d")][0]
    assert "end of the frequency range" in line and "may lie beyond" in line
