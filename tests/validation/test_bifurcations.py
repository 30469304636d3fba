"""Bifurcations located and typed (issue 11): folds by the extended system, period doubling.

Independent truths: the HB1 frequency-amplitude equation of a Duffing isolator
(its folds in closed algebraic form), warm-started sweeps that jump at the
folds, the RK4 Floquet reference (also at a Neimark-Sacker bifurcation of two
modes tuned 1:3), and long RK4 runs that settle on a period-2 orbit past a
period doubling and on a period-1 orbit before it.
"""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.optimize import fsolve

import biqs
from biqs.analysis.frequency.response import frequency_response
from biqs.models.loads.forcing import Harmonic
from biqs.models.polynomial import Polynomial
from biqs.solvers.bifurcations.locate import (Bifurcation, crossing_functions, crossing_multiplier,
                                       may_cross, refine_fold)
from biqs.solvers.paths.continuation import ScaledCurve
from biqs.solvers.hb.balance import HarmonicBalance
from biqs.solvers.time.integrator import integrate
from biqs.solvers.stability.floquet import floquet_multipliers, is_stable, multipliers
from biqs.analysis.frequency.curves import CurveRefiner, curve_scaling

SOFT = biqs.Params(c=0.02, Cd=0.0)      # folds at F = 0.5
# the Helmholtz oscillator u'' + 0.1 u' + u - u^2 = F cos(w t) (m2 >> m1: the relative motion
# of the pair), whose period-1 orbit period-doubles near w = 0.8 at F = 0.08 (Thompson 1989)
HELMHOLTZ = Polynomial(1.0, 1000.0, damping=(0.1,), elastic=(0.0, 1.0, -1.0))
# two lightly damped modes tuned 1:3 (kb = 6.5: 0.922 and 2.765 rad/s) with a cubic coupling:
# near the first mode's resonance a complex pair leaves the unit circle (Neimark-Sacker)
TWO_MODES = Polynomial(1.0, 1.0, damping=(0.01,), elastic=(0.0, 1.0, 0.0, 1.0), kb=6.5)


@pytest.fixture(scope="module")
def soft_path():
    return frequency_response(biqs.BIQS(SOFT), [8.0, 5.0], 0.5, harmonics=5,
                              strategy="continuation")


@pytest.fixture(scope="module")
def helmholtz_path():
    return frequency_response(HELMHOLTZ, [1.2, 0.5], 0.08, harmonics=9, strategy="continuation")


@pytest.fixture(scope="module")
def two_modes_path():
    return frequency_response(TWO_MODES, [0.85, 1.05], 0.05, harmonics=9, strategy="continuation")


def test_folds_are_bifurcations_refined_by_the_extended_system(soft_path):
    f = soft_path
    folds = [b for b in f.bifurcations if b.kind == "fold"]
    assert [b.side for b in folds] == ["left", "right"] == [fd.kind for fd in f.folds]
    hb = HarmonicBalance(f.model, 5, 0.5)
    curve = ScaledCurve(hb.curve_equations, *curve_scaling(hb, 8.0, 5.0))
    for b, fd in zip(folds, f.folds):
        assert isinstance(b, Bifurcation) and b.refined and fd.refined
        assert fd.omega == b.omega
        # R = 0 and dR/dx singular there; the critical multiplier is +1
        R, J = curve.equations(curve.z(b.x, b.omega))
        assert np.max(np.abs(R)) < 1e-10
        sv = np.linalg.svd(J[:, :-1], compute_uv=False)
        assert sv[-1] / sv[0] < 1e-9
        assert abs(b.critical_multiplier - 1.0) < 1e-8
        # the extended system from a rough start (the nearest path point) lands there too
        z, ok = refine_fold(curve, curve.z(f.coefficients[fd.index], f.omega[fd.index]))
        assert ok and float(curve.omega(z)) == pytest.approx(b.omega, rel=1e-10)
        # and it is the extremum of omega along the path (Brent on path probes)
        brent = CurveRefiner(hb, f.omega, f.coefficients, along_path=True, stability=None)
        assert brent.fold(fd).omega == pytest.approx(b.omega, rel=1e-8)


def test_refined_folds_bracket_the_jumps_of_up_and_down_sweeps(soft_path):
    left, right = sorted(b.omega for b in soft_path.bifurcations if b.kind == "fold")
    grid = np.linspace(6.0, 7.0, 1001)                  # 1e-3 apart
    up = frequency_response(biqs.BIQS(SOFT), grid, 0.5, harmonics=5, stability=None)
    down = frequency_response(biqs.BIQS(SOFT), grid[::-1], 0.5, harmonics=5, stability=None)
    for f, fold in ((up, right), (down, left)):
        jump = int(np.argmax(np.abs(np.diff(f.amplitude_y1))))
        lo, hi = sorted(f.omega[jump:jump + 2])
        assert lo < fold < hi


def test_duffing_hb1_folds_match_the_frequency_amplitude_equation():
    """HB1 of m_eq u'' + c u' + k u + k3 u^3 = (m2/M) F cos: the folds of its closed form."""
    m1, m2, c, k, k3, F = 2.0, 100.0, 0.4, 1200.0, 1e4, 4.0
    iso = Polynomial(m1, m2, damping=(c,), elastic=(0.0, k, 0.0, k3))
    f = frequency_response(iso, [20.0, 45.0], F, harmonics=1, strategy="continuation")
    meq, force = m1 * m2 / (m1 + m2), m2 * F / (m1 + m2)

    def equations(v):          # G(w, s) = 0 and dG/ds = 0 with s = U^2
        w, s = v
        d = k - meq * w**2 + 0.75 * k3 * s
        return [(d**2 + (c * w) ** 2) * s - force**2, d**2 + (c * w) ** 2 + 1.5 * k3 * s * d]

    folds = [b for b in f.bifurcations if b.kind == "fold"]
    assert len(folds) == 2
    for b in folds:
        U = float(np.hypot(*(b.x[1:3] - b.x[4:6])))
        w, s = fsolve(equations, [b.omega, U**2], xtol=1e-14)
        assert b.omega == pytest.approx(w, rel=1e-8)
        assert U == pytest.approx(np.sqrt(s), rel=1e-7)


def test_stability_changes_exactly_at_the_located_bifurcations(soft_path, helmholtz_path,
                                                               two_modes_path):
    for f, kind in ((soft_path, "fold"), (helmholtz_path, "period-doubling"),
                    (two_modes_path, None)):
        changes = np.flatnonzero(f.stable[1:] != f.stable[:-1])
        located = [b for b in f.bifurcations if b.kind == kind or kind is None]
        assert len(located) == len(changes) > 0
        assert [b.index for b in located] == list(changes)
        for b in located:
            lo, hi = sorted(f.omega[b.index:b.index + 2])
            if b.kind == "fold":      # the extremum of omega, beyond both neighbours
                assert b.omega <= lo if b.side == "left" else b.omega >= hi
            else:
                assert lo <= b.omega <= hi
            assert abs(abs(b.critical_multiplier) - 1.0) < 1e-9


def test_a_period_doubling_is_located_typed_and_confirmed_by_rk4(helmholtz_path):
    f = helmholtz_path
    pds = [b for b in f.bifurcations if b.kind == "period-doubling"]
    assert len(pds) == 1
    pd = pds[0]
    assert pd.refined and 0.79 < pd.omega < 0.81
    assert abs(pd.critical_multiplier + 1.0) < 1e-9
    hb = HarmonicBalance(HELMHOLTZ, 9, 0.08)
    rk4 = floquet_multipliers(hb, pd.x[None], np.array([pd.omega]), steps=4000)[0]
    assert np.min(np.abs(rk4 + 1.0)) < 1e-6
    # long RK4 runs (80 T, one batch of the two) from the orbit: period 1 on the stable
    # side, period 2 past the PD (settled to ~1e-13 by 70 T, the last 6 periods checked)
    n = pd.x.size // 2
    a, b = pd.x[:n], pd.x[n:]
    i = np.arange(1, 10)
    w = pd.omega + np.array([+0.005, -0.005])
    y0 = [np.full(2, a[0] + a[1::2].sum() + 1e-3), np.full(2, b[0] + b[1::2].sum()),
          w * np.sum(i * a[2::2]), w * np.sum(i * b[2::2])]
    T, S = 2 * np.pi / w, 200
    r = integrate(HELMHOLTZ, 80 * T, T / S, forcing=Harmonic(0.08, w), y0=y0)
    for column, period in ((0, 1), (1, 2)):
        u = (r.y1 - r.y2)[::-S, column][:6]             # stroboscopic, every period
        assert np.ptp(u[::2]) < 1e-6                    # u(t + 2T) = u(t)
        assert (np.ptp(u) < 1e-6) == (period == 1)      # u(t + T) = u(t) only before the PD
        if period == 2:
            assert np.ptp(u) > 0.1


def test_a_neimark_sacker_bifurcation_is_located_and_confirmed_by_rk4(two_modes_path):
    f = two_modes_path
    assert sorted(b.kind for b in f.bifurcations) == ["fold"] * 2 + ["neimark-sacker"] * 2
    hb = HarmonicBalance(TWO_MODES, 9, 0.05)
    for b in (b for b in f.bifurcations if b.kind == "neimark-sacker"):
        assert b.refined and len(b.multipliers) == 4
        mu = b.critical_multiplier
        assert abs(abs(mu) - 1.0) < 1e-9 and abs(mu.imag) > 0.1
        rk4 = floquet_multipliers(hb, b.x[None], np.array([b.omega]), steps=3000)[0]
        pair = rk4[np.argsort(-np.abs(rk4))[:2]]
        assert np.all(np.abs(np.abs(pair) - 1.0) < 1e-6)
        assert np.allclose(pair, [mu, mu.conjugate()], atol=1e-6) or \
            np.allclose(pair, [mu.conjugate(), mu], atol=1e-6)


def test_crossing_functions_change_sign_only_through_their_bifurcation():
    inside = np.array([[0.5 + 0.5j, 0.5 - 0.5j, -0.3, 0.2]])
    pd = np.array([[0.5 + 0.5j, 0.5 - 0.5j, -1.2, 0.2]])
    ns = np.array([[0.9 + 0.9j, 0.9 - 0.9j, -0.3, 0.2]])
    fold = np.array([[0.5 + 0.5j, 0.5 - 0.5j, -0.3, 1.3]])
    base = crossing_functions(inside)[0]
    assert np.sign(crossing_functions(pd)[0, 0]) != np.sign(base[0])
    assert np.sign(crossing_functions(pd)[0, 1]) == np.sign(base[1])
    assert np.sign(crossing_functions(ns)[0, 1]) != np.sign(base[1])
    assert np.sign(crossing_functions(ns)[0, 0]) == np.sign(base[0])
    assert np.all(np.sign(crossing_functions(fold)[0]) == np.sign(base))
    assert crossing_multiplier(ns[0], "neimark-sacker") == 0.9 + 0.9j
    assert crossing_multiplier(pd[0], "period-doubling") == -1.2


def test_bifurcations_are_in_the_summary_and_json(soft_path, helmholtz_path):
    import json

    s = json.loads(json.dumps(helmholtz_path.summary()))
    assert [b["kind"] for b in s["bifurcations"]] == ["period-doubling"]
    assert s["bifurcations"][0]["multipliers"][0][0] == pytest.approx(-1.0, abs=1e-8)
    assert s["stability"] == "hill"
    assert any(line.strip().startswith("period-doubling at omega = 0.79")
               for line in helmholtz_path.summary_lines())
    assert [b["side"] for b in soft_path.summary()["bifurcations"]] == ["left", "right"]


def test_hill_and_floquet_give_the_same_bifurcations(helmholtz_path):
    g = frequency_response(HELMHOLTZ, [1.2, 0.5], 0.08, harmonics=9, strategy="continuation",
                           stability="floquet")
    assert g.stability_method == "floquet"
    assert [b.kind for b in g.bifurcations] == [b.kind for b in helmholtz_path.bifurcations]
    for b, h in zip(g.bifurcations, helmholtz_path.bifurcations):
        assert b.omega == pytest.approx(h.omega, rel=1e-6)


def test_bifurcations_are_drawn_on_frequency_response_plots(helmholtz_path, soft_path):
    import matplotlib

    matplotlib.use("Agg")
    from biqs import plotting

    axes = plotting.frequency_response_panels([soft_path, helmholtz_path])
    for ax in axes:
        marks = [ln for ln in ax.get_lines() if ln.get_marker() in ("o", "s")]
        assert len(marks) == 3                           # two folds and one period doubling
    legend = [t.get_text() for t in axes[0].get_legend().get_texts()]
    assert legend.count("fold") == 1 and legend.count("period-doubling") == 1
    pd = helmholtz_path.bifurcations[0]
    square = [ln for ln in axes[0].get_lines() if ln.get_marker() == "s"][0]
    assert square.get_xdata()[0] == pd.omega and square.get_ydata()[0] == pd.amplitude_y1


def test_a_sweep_locates_the_period_doubling_of_the_path(helmholtz_path):
    f = frequency_response(HELMHOLTZ, np.linspace(1.2, 0.7, 51), 0.08, harmonics=9)
    (pd,) = f.bifurcations
    assert pd.kind == "period-doubling" and pd.refined
    assert pd.omega == pytest.approx(helmholtz_path.bifurcations[0].omega, rel=1e-10)
    assert f.omega[pd.index] > pd.omega > f.omega[pd.index + 1]


# multipliers of a d = 2 or 4 orbit near where the test functions vanish: real ones at
# -1 (and a rounding off it), pairs on the unit circle, and ordinary ones inside it
_NEAR_CRITICAL = st.sampled_from([-1.0, -1.0 + 1e-16, -1.0 - 2e-16, 1.0, 0.3, -0.7, 1e-300,
                                  complex(np.cos(1.0), np.sin(1.0)),
                                  complex(0.6, 0.8), complex(0.6, 0.8) * (1 + 1e-16)])
_MULTIPLIER = st.one_of(_NEAR_CRITICAL, st.complex_numbers(max_magnitude=3.0))


@settings(max_examples=300, deadline=None)
@given(st.integers(2, 6), st.sampled_from([2, 4]), st.data())
def test_may_cross_wherever_a_crossing_function_changes_sign(P, d, data):
    mu = np.array(data.draw(st.lists(st.lists(_MULTIPLIER, min_size=d, max_size=d),
                                     min_size=P, max_size=P)), dtype=complex)
    with np.errstate(all="ignore"):
        for layout in (mu, np.asfortranarray(mu)):    # numpy rounds the two differently
            psi = crossing_functions(layout)
            if np.any(psi[:-1] * psi[1:] < 0):
                assert may_cross(mu)


def test_may_cross_is_false_along_curves_that_cannot_cross():
    rng = np.random.default_rng(0)
    theta = rng.uniform(0, np.pi, 200)
    radius = rng.uniform(0.05, 0.95, 200)
    pair = radius * np.exp(1j * theta)
    assert not may_cross(np.stack([pair, pair.conjugate()], axis=1))
    reals = rng.uniform(-0.9, 0.9, (200, 4))
    assert not may_cross(reals.astype(complex))
    assert not may_cross(reals[:1].astype(complex))          # a single point
    crossing = reals.astype(complex)
    crossing[100:, 2] = -1.1                                  # one real multiplier past -1
    assert may_cross(crossing)
    # psi_PD within rounding of zero at a point (1 + mu = 2**-52): its sign is not trusted
    assert may_cross(np.array([[0.3, -1.0 + 2.0**-52], [0.3, 0.3]], dtype=complex))
    outward = np.stack([pair, pair.conjugate()], axis=1) / np.where(theta > 1.5, 0.5, 1.0)[:, None]
    assert may_cross(outward) == bool(np.any(np.abs(outward) > 1))


def test_stability_summaries_are_the_multipliers_moduli(two_modes_path):
    f = two_modes_path
    hb = HarmonicBalance(TWO_MODES, 9, 0.05)
    mu = multipliers(hb, f.coefficients, f.omega, "hill")
    assert mu.shape[1] == 4
    assert np.array_equal(f.max_multiplier, np.max(np.abs(mu), axis=1))
    assert np.array_equal(f.stable, is_stable(mu)) and not f.stable.all() and f.stable.any()
