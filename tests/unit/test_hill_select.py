"""The choice of the Floquet exponents among the Hill eigenvalues (stability._select)."""

import numpy as np

from biqs.solvers.stability import _select


def test_negative_multipliers_at_the_truncation_error_of_the_strip_edge():
    # two negative real multipliers: the exponents -0.507 and 0.407 each with Im = w/2,
    # which a truncated Hill matrix (HB9, w = 0.5) places at +-0.24999991 (the HELMHOLTZ
    # path's last point); each conjugate pair is one family, so both exponents are kept
    w = 0.5
    im = 0.24999990747
    lam = np.array([[-0.507279447157 + im * 1j, -0.507279447157 - im * 1j,
                     0.407179447157 + im * 1j, 0.407179447157 - im * 1j,
                     0.40717868 - 0.74999867j, -0.50727868 + 0.74999867j]])
    chosen = _select(lam, np.array([w]), 2)
    assert sorted(np.round(chosen.real, 6)[0]) == [-0.507279, 0.407179]


def test_a_complex_pair_is_two_families():
    w = 2.0
    lam = np.array([[-0.1 + 0.3j, -0.1 - 0.3j, -0.1 + 2.3j, -0.1 - 2.3j]])
    chosen = _select(lam, np.array([w]), 2)
    assert sorted(chosen[0].imag) == [-0.3, 0.3]
