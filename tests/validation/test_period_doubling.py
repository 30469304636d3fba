"""Branch switching at a period doubling: the period-2 branch by HB at w / 2 (issue 11).

Independent truths: RK4 integration of the HB period-2 orbit (it closes after
two forcing periods and not after one, and a long run stays on it); the
normal form of a flip bifurcation (the subharmonic amplitude grows as the square
root of the distance to the period doubling); the first instability tongue of
the damped Mathieu equation, which the variational equation of a weakly forced
Helmholtz oscillator near w = 2 is (its boundaries in closed form, and the
softening nonlinearity that makes the branch from the upper boundary stable
and the one from the lower boundary unstable).
"""

import json

import numpy as np
import pytest
from scipy.optimize import brentq

from biqs.analysis.frequency.response import frequency_response
from biqs.analysis.frequency.period_doubling import (RejoinRule, critical_direction, embed_coefficients,
                                           subharmonic_balance)
from biqs.errors import ParameterError
from biqs.models.loads.forcing import Harmonic
from biqs.models.loads.multitone import MultiTone
from biqs.models.polynomial import Polynomial
from biqs.solvers.paths.continuation import continue_curve
from biqs.solvers.hb.balance import HarmonicBalance
from biqs.solvers.time.integrator import integrate
from biqs.solvers.stability.floquet import _hill_matrices

# the Helmholtz oscillator of tests/validation/test_bifurcations.py: u'' + 0.1 u' + u - u^2 =
# F cos(w t) (m2 >> m1), period doubling at w = 0.797653374 for F = 0.08
HELMHOLTZ = Polynomial(1.0, 1000.0, damping=(0.1,), elastic=(0.0, 1.0, -1.0))
# lightly damped and weakly forced near w = 2: the Mathieu tongue of its variational equation
C_MATHIEU, F_MATHIEU = 0.01, 0.04
MATHIEU = Polynomial(1.0, 1000.0, damping=(C_MATHIEU,), elastic=(0.0, 1.0, -1.0))


@pytest.fixture(scope="module")
def helmholtz():
    return frequency_response(HELMHOLTZ, [1.2, 0.5], 0.08, harmonics=9, strategy="continuation",
                              branch_switching=True)


def test_the_branch_emanates_from_the_located_period_doubling(helmholtz):
    (pd,) = [b for b in helmholtz.bifurcations if b.kind == "period-doubling"]
    (br,) = helmholtz.branches
    assert br.source is pd and pd.omega == pytest.approx(0.797653374, rel=1e-8)
    assert br.omega[0] == pd.omega and br.subharmonic_y1[0] == 0.0
    assert np.array_equal(br.coefficients[0], embed_coefficients(pd.x, 9))
    assert br.harmonics == 18 and abs(br.omega[1] - pd.omega) < 1e-4 * pd.omega
    # there the HB at w / 2 is singular in the odd harmonics: the critical direction
    sub = subharmonic_balance(HarmonicBalance(HELMHOLTZ, 9, 0.08))
    v, ratio = critical_direction(sub, br.coefficients[0], 0.5 * pd.omega)
    assert ratio < 1e-12
    # normal form of a flip: w_PD - w = kappa s^2 for the subharmonic amplitude s -> 0
    s, dw = br.subharmonic_y1, pd.omega - br.omega
    near = (s > 0) & (s < 0.05)
    kappa = dw[near] / s[near] ** 2
    assert near.sum() >= 5 and np.ptp(kappa) < 0.01 * kappa.mean()
    # past the PD (w < w_PD, where the primary orbit is unstable) the period-2 orbits are stable
    assert np.all(br.omega[1:20] < pd.omega) and np.all(br.stable[1:20])
    assert np.all(~helmholtz.stable[helmholtz.omega < pd.omega])


def test_the_period_2_orbit_closes_after_two_periods_and_not_after_one(helmholtz):
    br = helmholtz.branches[0]
    j = int(np.argmin(np.abs(br.omega - (br.source.omega - 0.005))))
    w = float(br.omega[j])
    y0 = br.initial_state(j)
    T, S = 2 * np.pi / w, 2000
    r = integrate(HELMHOLTZ, 2 * T, T / S, forcing=Harmonic(0.08, w), y0=y0)
    Y = np.stack([np.ravel(r.y1), np.ravel(r.y2), np.ravel(r.v1), np.ravel(r.v2)])
    scale = np.max(np.abs(Y), axis=1)
    assert np.all(np.abs(Y[:, 2 * S] - y0) < 1e-6 * scale)           # closes after 2T
    assert np.max(np.abs(Y[:, S] - y0) / scale) > 0.1                 # not after T
    # a long run (40 T: the orbit's multiplier is 0.45, so 20 of them shrink any departure
    # by 1e-7) stays on it: the stroboscopic u alternates between two values, those of the
    # HB orbit at t = 0 and t = T (the offset, RK4's from HB's, is reached within the first
    # periods and stays)
    r = integrate(HELMHOLTZ, 40 * T, T / 400, forcing=Harmonic(0.08, w), y0=y0)
    u = np.ravel(r.y1 - r.y2)[::400]
    n = br.coefficients.shape[1] // 2
    cu = br.coefficients[j, :n] - br.coefficients[j, n:]
    basis = HarmonicBalance(HELMHOLTZ, br.harmonics, MultiTone((0.0, 0.08))).basis
    u_hb = basis.synthesis_at(np.array([0.0, np.pi])) @ cu
    assert np.max(np.abs(u[0::2] - u_hb[0])) < 1e-6
    assert np.max(np.abs(u[1::2] - u_hb[1])) < 1e-6
    assert abs(u_hb[0] - u_hb[1]) > 0.1


def test_the_critical_direction_is_the_hill_eigenvector_of_multiplier_minus_one(helmholtz):
    """Hill's exponent ``i w / 2`` at the period doubling, its perturbation ``e^{i w t/2} p(t)``
    (``p`` of period ``T``), is a complex multiple of the odd-harmonic null vector at ``w / 2``."""
    pd = helmholtz.branches[0].source
    hb, w = HarmonicBalance(HELMHOLTZ, 9, 0.08), pd.omega
    L0, L1, m = _hill_matrices(hb, pd.x[None], np.array([w]))
    d = L0.shape[1]
    companion = np.zeros((2 * d, 2 * d))
    companion[:d, d:] = np.eye(d)
    companion[d:, :d], companion[d:, d:] = -L0[0] / m[:, None], -L1[0] / m[:, None]
    lam, vectors = np.linalg.eig(companion)
    k = int(np.argmin(np.abs(lam - 0.5j * w)))
    assert abs(lam[k] - 0.5j * w) < 1e-10                   # the multiplier -1
    t = np.linspace(0.0, 4 * np.pi / w, 200)
    hill = np.exp(0.5j * w * t) * (hb.basis.synthesis_at(w * t) @ vectors[:d, k])
    sub = subharmonic_balance(hb)
    v, _ = critical_direction(sub, embed_coefficients(pd.x, 9), 0.5 * w)
    n = sub.basis.size
    ours = sub.basis.synthesis_at(0.5 * w * t) @ (v[:n] - v[n:])   # the relative motion
    c = (ours @ hill) / (ours @ ours)
    assert np.linalg.norm(hill - c * ours) < 1e-5 * np.linalg.norm(hill)


def _mathieu_tongue() -> list[float]:
    """Where ``m d'' + c d' + (1 - 2 U cos w t) d = 0`` is on its first tongue's boundary.

    First-order HB of the variational equation of the Helmholtz oscillator about
    ``u = U cos(w t)`` (``U`` the linear response): ``d = a cos(w t / 2) + b sin(w t / 2)``
    gives ``U^2 = (1 - m w^2 / 4)^2 + (c w / 2)^2``.
    """
    m = 1000.0 / 1001.0                          # the pair's reduced mass, and the force on u
    force = 1000.0 / 1001.0 * F_MATHIEU

    def boundary(w):
        U = force / abs(1 - m * w**2 + 1j * C_MATHIEU * w)
        return U**2 - ((1 - m * w**2 / 4) ** 2 + (C_MATHIEU * w / 2) ** 2)
    grid = np.linspace(1.95, 2.05, 1001)
    values = boundary(grid)
    return [brentq(boundary, grid[i], grid[i + 1])
            for i in np.flatnonzero(values[:-1] * values[1:] < 0)]


def test_mathieu_tongue_and_the_stability_of_its_two_branches():
    f = frequency_response(MATHIEU, [1.95, 2.05], F_MATHIEU, harmonics=5,
                           strategy="continuation", ds_max=0.1, branch_switching=True)
    pds = [b.omega for b in f.bifurcations if b.kind == "period-doubling"]
    exact = _mathieu_tongue()
    assert len(pds) == len(exact) == 2
    assert np.allclose(pds, exact, rtol=2e-4)    # first-order Mathieu: O(U) ~ 1e-4 off
    lower, upper = sorted(f.branches, key=lambda br: br.source.omega)
    for br in (lower, upper):                     # softening: both bend to lower frequencies
        assert br.omega[-1] == pytest.approx(1.95) and np.all(np.diff(br.omega[:50]) < 0)
    assert np.all(upper.max_multiplier[10:] < 1)  # supercritical, into the tongue: stable
    assert np.all(lower.max_multiplier[10:] > 1)  # subcritical, out of it: unstable
    assert np.all(~f.stable[(f.omega > exact[0] + 1e-4) & (f.omega < exact[1] - 1e-4)])


def test_a_sweep_switches_to_the_same_branch(helmholtz):
    f = frequency_response(HELMHOLTZ, np.linspace(1.2, 0.7, 51), 0.08, harmonics=9,
                           branch_switching=True)
    (br,) = f.branches
    ref = helmholtz.branches[0]
    assert br.source.omega == pytest.approx(ref.source.omega, rel=1e-10)
    assert br.omega[-1] == pytest.approx(0.7)
    k = np.flatnonzero(ref.omega >= 0.75)[-1]
    assert np.interp(0.75, br.omega[::-1], br.amplitude_y1[::-1]) == pytest.approx(
        np.interp(0.75, ref.omega[k + 1::-1], ref.amplitude_y1[k + 1::-1]), rel=1e-4)


def test_branches_on_demand_in_the_summary_and_on_plots(helmholtz):
    import matplotlib

    matplotlib.use("Agg")
    from biqs import plotting

    lazy = frequency_response(HELMHOLTZ, [1.2, 0.5], 0.08, harmonics=9, strategy="continuation")
    assert lazy.branches == ()
    (br,) = lazy.period_doubled_branches()
    assert np.array_equal(br.omega, helmholtz.branches[0].omega)
    s = json.loads(json.dumps(helmholtz.summary()))
    (entry,) = s["period_doubled_branches"]
    assert entry["from_omega"] == pytest.approx(0.797653374, rel=1e-8)
    assert entry["points"] == helmholtz.branches[0].omega.size
    assert any(line.strip().startswith("period-2 branch from omega = 0.79765")
               for line in helmholtz.summary_lines())
    axes = plotting.frequency_response_panels(helmholtz)
    legend = [t.get_text() for t in axes[0].get_legend().get_texts()]
    assert legend.count("period 2") == 1
    drawn = np.concatenate([ln.get_xdata() for ln in axes[0].get_lines()
                            if ln.get_color() == plotting.results.PERIOD_TWO_COLOR])
    assert set(helmholtz.branches[0].omega) <= set(drawn)


def test_branch_switching_needs_stability_and_subharmonic_tones_are_checked():
    with pytest.raises(ParameterError, match="branch_switching needs"):
        frequency_response(HELMHOLTZ, [1.2, 0.5], 0.08, stability=None, branch_switching=True)
    assert MultiTone((1.0, 2.0), (0.5, 0.1)).subharmonic(2) == \
        MultiTone((0.0, 1.0, 0.0, 2.0), (0.0, 0.5, 0.0, 0.1))
    with pytest.raises(ParameterError) as info:
        MultiTone((1.0,)).subharmonic(0)
    assert info.value.field == "divisor"


def test_a_branch_stops_once_it_has_rejoined_the_primary_branch():
    odd = np.array([False, True, True, False])
    rule = RejoinRule(odd, np.array([9.0, 0.01, 0.0, 9.0]))
    # the subharmonic content grows past 4x the first point's, then shrinks back below it
    said = [rule(np.array([0.0, s, 0.0, 0.0]), 0.4) for s in (0.005, 0.02, 0.05, 0.02, 0.009)]
    assert said[:4] == [None] * 4 and said[4] == "rejoined the primary branch near omega = 0.8"
    # and the continuation ends where its stop rule says so
    def line(x, w):
        return x - w, np.eye(1), -np.ones(1)
    path = continue_curve(line, np.zeros(1), 0.0, 1.0, x_scale=np.ones(1), f_scale=1.0,
                          stop=lambda x, w: "far enough" if w > 0.5 else None)
    assert path.message == "far enough" and 0.5 < path.omega[-1] < 1.0
    assert np.all(path.omega[:-1] <= 0.5)
