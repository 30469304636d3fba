"""Half peak-to-peak amplitudes find the global extrema of any trigonometric polynomial.

:func:`~biqs.solvers.hb.balance.half_peak_to_peak` brackets the extrema
on ``8 N`` samples and polishes every candidate within the curvature margin;
the truth here is a grid of ``2**16 N`` phases (an inverse FFT, checked against
the basis's synthesis on a coarse grid), whose own error is at most
:func:`~biqs.solvers.hb.basis.candidate_margin` of that grid.
"""

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from biqs.solvers.hb.amplitude import half_peak_to_peak_many
from biqs.solvers.hb.basis import HarmonicBasis, candidate_margin, half_peak_to_peak

FINE = 2**16


def grid_values(c, N, M):
    """``c @ HarmonicBasis(N, M).synthesis.T`` of one polynomial (``M``,) by an inverse FFT."""
    spectrum = np.zeros(M // 2 + 1, dtype=complex)
    spectrum[0] = c[0] * M
    spectrum[1:N + 1] = (c[1::2] - 1j * c[2::2]) * (M / 2)
    return np.fft.irfft(spectrum, n=M)


def fine_grid(c, N):
    """``(max - min) / 2`` on ``2**16 N`` phases, and that grid's error bound."""
    coarse = HarmonicBasis(N, 16 * N)       # the FFT samples the basis's own synthesis
    np.testing.assert_allclose(grid_values(c, N, 16 * N), c @ coarse.synthesis.T,
                               rtol=0.0, atol=1e-14 * np.sum(np.abs(c)))
    values = grid_values(c, N, FINE * N)
    return 0.5 * (values.max() - values.min()), candidate_margin(c, N, FINE * N)


def polynomials(N_max=7):
    """Random trigonometric polynomials ``(N, c)`` with harmonics of every size."""
    return st.integers(2, N_max).flatmap(lambda N: st.tuples(
        st.just(N), st.lists(st.floats(-1.0, 1.0), min_size=2 * N + 1, max_size=2 * N + 1),
        st.lists(st.floats(0.0, 3.0), min_size=N, max_size=N)))


@settings(max_examples=300, deadline=None)
@given(polynomials())
@example((3, [0.0, -0.375, -1.0, -0.90625, -1.0, -0.203125, 0.859375],
          [2.046875, 2.234375, 2.328125]))          # a flat minimum: six polish steps fell short
def test_the_polish_finds_the_global_extrema(case):
    N, c, decay = case
    c = np.array(c)
    c[1:] *= np.repeat(10.0 ** -np.array(decay), 2)     # harmonics from 1 to 1e-3 of the first
    truth, err = fine_grid(c, N)
    ours, compiled = half_peak_to_peak(c, N), half_peak_to_peak_many(c[None], N)[0]
    scale = np.sum(np.abs(c))
    # ours is y at two phases, so at most the true half range (<= the fine grid + its error);
    # a local extremum instead of the global one would fall below the fine grid
    assert truth - 1e-13 * scale <= ours <= truth + err + 1e-13 * scale
    assert compiled == pytest.approx(ours, rel=1e-13, abs=1e-15 * scale)


@pytest.mark.parametrize("delta", [1e-3, 1e-6, 1e-9])
def test_nearly_equal_maxima_take_the_higher(delta):
    """``cos 2t + delta cos t``: maxima ``1 + delta`` at 0 and ``1 - delta`` at pi."""
    N = 2
    for shift in np.linspace(0.0, 2 * np.pi, 7, endpoint=False):   # maxima between samples
        c = np.zeros(5)
        c[1], c[2] = delta * np.cos(shift), delta * np.sin(shift)   # delta cos(t - shift)
        c[3], c[4] = np.cos(2 * shift), np.sin(2 * shift)           # cos 2(t - shift)
        expected = 0.5 * ((1 + delta) - min_of_cos2_plus(delta))
        assert half_peak_to_peak(c, N) == pytest.approx(expected, rel=1e-13)
        assert half_peak_to_peak_many(c[None], N)[0] == pytest.approx(expected, rel=1e-13)


def min_of_cos2_plus(delta):
    """The minimum of ``cos 2t + delta cos t``: at ``cos t = -delta / 4``."""
    x = -delta / 4
    return 2 * x**2 - 1 + delta * x


def test_non_finite_coefficients_give_nan():
    c = np.ones((3, 7))
    c[0, 2], c[1, 5] = np.nan, np.inf
    for f in (half_peak_to_peak, half_peak_to_peak_many):
        out = f(c, 3)
        assert np.isnan(out[0]) and np.isnan(out[1]) and np.isfinite(out[2])


def test_the_higher_of_two_close_maxima_of_an_hb5_orbit():
    """y1 of the reference design (exact form, HB5) at w = 0.99032118: maxima 2.28403e-3
    and 2.28393e-3 at 0.358 and 2.916 rad.  The 64N + 1 grid of the former procedure
    polished the lower one (1.78996e-3 instead of 1.79001e-3), and the refined
    transmissibility maximum of the README came out 1.3e-5 too high at this kink."""
    c = np.array([0.0009999276267122494, -0.00021846366491606374, 0.0012097061577715181,
                  0.001055778073759646, 0.00025091056445722973, 9.123876331632231e-05,
                  5.1270145969527856e-05, 8.873711646960061e-06, 1.1431781187523898e-05,
                  3.043959818543895e-07, 2.640355041121959e-06])
    truth, err = fine_grid(c, 5)
    assert truth == pytest.approx(1.790005308e-3, rel=1e-9)
    for ours in (half_peak_to_peak(c, 5), half_peak_to_peak_many(c[None], 5)[0]):
        assert truth - 1e-18 <= ours <= truth + err
