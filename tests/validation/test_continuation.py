"""Continuation: stops on the window's edge, and draws a smooth path (issue 7, defect 6)."""

import numpy as np
import pytest

import biqs
from biqs.analysis.frequency.curves import curve_scaling
from biqs.analysis.frequency.response import frequency_response
from biqs.solvers.paths.continuation import (MAX_ANGLE, ScaledCurve, StepRule, continue_curve, correct,
                                       window_crossing)
from biqs.solvers.hb.balance import HarmonicBalance
from biqs.solvers.paths.nonlinear import newton

SOFT = biqs.Params(c=0.02, Cd=0.0)   # lightly damped: the response folds back at F = 0.5


def _path(omega_start, omega_end, force=0.5, harmonics=3):
    hb = HarmonicBalance(biqs.BIQS(SOFT), harmonics, force)
    x0 = hb.linear_guess([omega_start])[0]
    xs = np.max(hb.scales(np.array([hb.omega_ref]))[0], axis=0)
    path = continue_curve(hb.curve_equations, x0, omega_start, omega_end, x_scale=xs,
                          f_scale=force, ds=0.02, ds_max=0.2)
    curve = ScaledCurve(hb.curve_equations, xs, abs(omega_end - omega_start), force)
    return hb, path, curve


@pytest.mark.parametrize("start,end", [(8.0, 5.0), (5.0, 8.0)])
def test_the_path_ends_exactly_on_the_end_frequency(start, end):
    hb, path, curve = _path(start, end)
    assert path.message == "reached omega_end"
    assert path.omega[-1] == end                         # was 4.84 for 8 -> 5
    assert np.all((path.omega >= min(start, end)) & (path.omega <= max(start, end)))
    R = hb.evaluate(path.x[-1], end, jacobian=False).residual
    assert np.max(np.abs(R)) / 0.5 < 1e-10               # corrected there, not interpolated
    assert len(path.folds) == 2


def test_the_path_is_smooth():
    """Consecutive secants (in the path's scaled variables) turn by less than a bound."""
    _, path, curve = _path(8.0, 5.0)
    Z = np.array([curve.z(x, w) for x, w in zip(path.x, path.omega)])
    S = np.diff(Z, axis=0)
    S /= np.linalg.norm(S, axis=1, keepdims=True)
    angles = np.arccos(np.clip(np.sum(S[1:] * S[:-1], axis=1), -1.0, 1.0))
    assert angles.max() < MAX_ANGLE
    # between the folds and the end (5-6 rad/s) the path is many short steps, not 3 segments
    assert np.sum((path.omega > 5.0) & (path.omega < 6.0)) >= 6


def test_frequency_response_continuation_stays_in_the_window():
    f = frequency_response(biqs.BIQS(SOFT), [8.0, 5.0], 0.5, harmonics=3, strategy="continuation")
    assert f.omega[0] == 8.0 and f.omega[-1] == 5.0
    assert f.omega.min() >= 5.0 and f.omega.max() <= 8.0


def test_folds_are_refined_to_the_extremum_of_omega():
    """A fold is where omega is extremal along the path: a dense re-solve around it agrees."""
    f = frequency_response(biqs.BIQS(SOFT), [8.0, 5.0], 0.5, harmonics=3, strategy="continuation",
                           stability=False)
    hb = HarmonicBalance(biqs.BIQS(SOFT), 3, 0.5)
    curve = ScaledCurve(hb.curve_equations, *curve_scaling(hb, 8.0, 5.0))
    assert len(f.folds) == 2
    for fold in f.folds:
        assert fold.refined
        i = fold.index
        z0 = curve.z(f.coefficients[i], f.omega[i])
        z1 = curve.z(f.coefficients[i + 1], f.omega[i + 1])
        chord = (z1 - z0) / np.linalg.norm(z1 - z0)
        ws = []
        # 201 points: the grid's extremum is within 5e-10 of the smooth one (omega is
        # quadratic there), while the path points on either side are ~1e-5 off
        for f_ in np.linspace(0.0, 1.0, 201):
            c = correct(curve, z0 + f_ * (z1 - z0), chord, 1e-12)
            assert c.converged
            ws.append(curve.omega(c.z))
        dense = max(ws) if fold.kind == "right" else min(ws)
        assert fold.omega == pytest.approx(dense, rel=1e-6)
        R = hb.evaluate(fold.x, fold.omega, jacobian=False).residual
        assert np.max(np.abs(R)) / 0.5 < 1e-9
    s = f.summary()
    assert all(fd["refined"] for fd in s["folds"])


def test_step_rule_follows_curvature():
    rule = StepRule(ds=0.1, ds_min=1e-6, ds_max=1.0)
    rule.after_success(iterations=2, angle=0.01)        # straight and easy: grow
    assert rule.ds == pytest.approx(0.2)
    rule.after_success(iterations=2, angle=0.08)        # curved: shrink towards the target angle
    assert rule.ds < 0.2
    assert not rule.accepts(2 * MAX_ANGLE)


def test_window_crossing():
    assert window_crossing(6.0, 4.9, 8.0, 5.0) == 5.0
    assert window_crossing(7.9, 8.1, 8.0, 5.0) == 8.0    # turned back out of the window
    assert window_crossing(6.0, 5.5, 8.0, 5.0) is None


def test_newton_border_solves_a_bordered_system():
    """The arclength constraint as a function: x^2 + y^2 = 2 bordered by x - y = 0."""
    def fun(X, idx, jacobian=True):
        F = (X[:, 0] ** 2 + X[:, 1] ** 2 - 2.0)[:, None]
        return (F, 2 * X[:, None, :]) if jacobian else F

    def border(X, idx):
        return X[:, 0] - X[:, 1], np.broadcast_to([1.0, -1.0], X.shape)

    r = newton(fun, np.array([[2.0, 0.5]]), border=border, tol=1e-14)
    np.testing.assert_allclose(r.x, [[1.0, 1.0]], rtol=1e-12)
