"""Hill's method against the RK4 Floquet reference (issue 11): the same multipliers."""

import numpy as np
import pytest

import biqs
from biqs.analysis.frequency.response import frequency_response
from biqs.errors import ParameterError
from biqs.models.polynomial import Polynomial
from biqs.solvers.hb.balance import HarmonicBalance
from biqs.solvers.stability.floquet import (floquet_multipliers, hill_exponents, hill_multipliers,
                                    is_stable, multipliers)

SOFT = biqs.Params(c=0.02, Cd=0.0)      # folds at F = 0.5 (6.38 and 6.72 rad/s)


def _matched_distance(mu_a, mu_b):
    """Per point, the largest distance from a multiplier of ``mu_a`` to the nearest of ``mu_b``."""
    return np.max(np.min(np.abs(mu_a[:, :, None] - mu_b[:, None, :]), axis=2), axis=1)


@pytest.mark.parametrize("kb", [0.0, 300.0])
def test_hill_agrees_with_rk4_floquet_along_a_path_with_folds(kb):
    model = biqs.BIQS(SOFT.replace(kb=kb))
    f = frequency_response(model, [8.0, 5.0], 0.5, harmonics=9, strategy="continuation",
                           stability=None)
    assert len(f.folds) == 2
    hb = HarmonicBalance(model, 9, 0.5)
    hill = hill_multipliers(hb, f.coefficients, f.omega)
    rk4 = floquet_multipliers(hb, f.coefficients, f.omega, steps=3000)
    assert hill.shape == rk4.shape == (f.omega.size, 2 if kb == 0 else 4)
    assert np.max(_matched_distance(hill, rk4)) < 1e-6
    assert np.max(_matched_distance(rk4, hill)) < 1e-6
    # the branch between the folds is unstable, the rest stable: both methods say so
    assert np.array_equal(is_stable(hill), is_stable(rk4))
    assert 0 < np.sum(~is_stable(hill)) < f.omega.size


def test_hill_converges_with_the_order():
    """Low orders disagree with RK4 (the truncated perturbation), high orders agree.

    Each order cuts the error ~200 times (7e-2 at N = 3 to 1e-8 at N = 9); RK4's own
    error at 1500 steps a period is ~1e-9, below the last of them.
    """
    model = biqs.BIQS(SOFT)
    errors = []
    for N in (3, 5, 7, 9):
        f = frequency_response(model, [8.0, 5.0], 0.5, harmonics=N, strategy="continuation",
                               stability=None)
        hb = HarmonicBalance(model, N, 0.5)
        errors.append(np.max(_matched_distance(hill_multipliers(hb, f.coefficients, f.omega),
                                               floquet_multipliers(hb, f.coefficients, f.omega,
                                                                   steps=1500))))
    assert all(b < 0.2 * a for a, b in zip(errors, errors[1:]))


def test_linear_oscillator_exponents_are_the_closed_form():
    """A linear isolator: the exponents are the roots of m_eq s^2 + c s + k = 0."""
    m1, m2, c, k = 2.0, 100.0, 0.3, 1200.0
    model = Polynomial(m1, m2, damping=(c,), elastic=(0.0, k))
    hb = HarmonicBalance(model, 4, 1.0)
    omega = np.array([3.0, 7.0, 20.0])
    lam = hill_exponents(hb, hb.linear_guess(omega), omega)
    meq = m1 * m2 / (m1 + m2)
    roots = np.roots([meq, c, k])
    # each exponent is a root up to the family shift i k w
    T = 2 * np.pi / omega
    expected = np.exp(roots[None, :] * T[:, None])
    assert np.max(_matched_distance(np.exp(lam * T[:, None]), expected)) < 1e-12


def test_multipliers_refuses_an_unknown_method():
    hb = HarmonicBalance(biqs.BIQS(SOFT), 1, 0.5)
    with pytest.raises(ParameterError, match="stability"):
        multipliers(hb, hb.linear_guess([6.0]), np.array([6.0]), method="monodromy")


def test_hill_agrees_with_rk4_floquet_through_a_period_doubling():
    """The Helmholtz oscillator past its period doubling: both multipliers real and negative,
    one family each (Hill's matrix holds two members of each with |Im| = w / 2)."""
    model = Polynomial(1.0, 1000.0, damping=(0.1,), elastic=(0.0, 1.0, -1.0))
    f = frequency_response(model, [1.2, 0.5], 0.08, harmonics=13, strategy="continuation",
                           stability=None)
    hb = HarmonicBalance(model, 13, 0.08)
    hill = hill_multipliers(hb, f.coefficients, f.omega)
    rk4 = floquet_multipliers(hb, f.coefficients, f.omega, steps=3000)
    negative = np.all((np.abs(rk4.imag) < 1e-12) & (rk4.real < 0), axis=1)
    assert np.sum(negative) > 5 and np.any(np.min(rk4.real, axis=1) < -1)
    assert np.max(_matched_distance(hill, rk4)) < 1e-6
    assert np.max(_matched_distance(rk4, hill)) < 1e-6


@pytest.mark.parametrize("case", ["sweep", "folds", "folds-kb", "period-doubling"])
def test_followed_exponents_are_the_full_computation(case, monkeypatch):
    """Hill's exponents followed from orbit to orbit equal the full eigenvalues."""
    from biqs.solvers.stability import floquet as stability

    from .test_bifurcations import HELMHOLTZ
    model, omega, force, N, strategy = {
        "sweep": (biqs.BIQS(biqs.Params(), form="taylor"), np.linspace(0.3, 30, 400), 2.0, 5,
                  "sweep"),
        "folds": (biqs.BIQS(SOFT), [8.0, 5.0], 0.5, 9, "continuation"),
        "folds-kb": (biqs.BIQS(SOFT.replace(kb=300.0)), [8.0, 5.0], 0.5, 9, "continuation"),
        "period-doubling": (HELMHOLTZ, [1.2, 0.5], 0.08, 9, "continuation")}[case]
    f = frequency_response(model, omega, force, harmonics=N, strategy=strategy, stability=None)
    hb = HarmonicBalance(model, N, force)
    full = hill_exponents(hb, f.coefficients, f.omega, tracked=False)
    rows = []
    eigenpairs = stability._eigenpairs
    monkeypatch.setattr(stability, "_eigenpairs",
                        lambda L0, L1, m: rows.append(L0.shape[0]) or eigenpairs(L0, L1, m))
    followed = hill_exponents(hb, f.coefficients, f.omega)
    assert sum(rows) < 0.05 * f.omega.size   # nearly every orbit was followed
    assert np.max(np.abs(followed - full) / np.maximum(np.abs(full), 1.0)) < 1e-10


def test_centred_members_agree_with_rk4_at_low_frequency():
    """Below w_n / N the member of smallest |Im| is an edge copy of its family (truncated
    harmonics); the centred one keeps the RK4 multipliers (HB5, w = 0.5..2), where the
    smallest |Im| was off by 6e-4 (multipliers of size 2e-3 at w = 1.5)."""
    model = biqs.BIQS(biqs.Params(), form="taylor")
    omega = np.linspace(0.5, 2.0, 12)
    f = frequency_response(model, omega, 2.0, harmonics=5, stability=None)
    hb = HarmonicBalance(model, 5, 2.0)
    rk4 = floquet_multipliers(hb, f.coefficients, f.omega, steps=4000)
    hill = hill_multipliers(hb, f.coefficients, f.omega)
    assert np.max(_matched_distance(hill, rk4)) < 1e-9
