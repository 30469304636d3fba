"""The fit against synthetic records of an independent integration (scipy's DOP853)."""

from __future__ import annotations

import math

import numpy as np
import pytest

import biqs
from biqs.identify import FrequencyRecord, TimeRecord, compare_models, fit
from biqs.identify.timeseries import hermite_quintic, time_predictions

from .synthetic import (biqs_force, duffing_force, forced_history, impulse_history, smd_force,
                        swept_amplitudes)

M1, M2 = 2.0, 100.0
K, CD = 100.0, 0.3


def smd_record(noise: float, seed: int, t_end: float = 4.0, rate: float = 100.0,
               channels=("a1",)) -> TimeRecord:
    t = np.arange(0.0, t_end, 1.0 / rate)
    truth = impulse_history(smd_force(K, CD), t, 0.6)
    rng = np.random.default_rng(seed)
    data = {c: truth[c] + noise * np.max(np.abs(truth[c])) * rng.standard_normal(t.size)
            for c in channels}
    return TimeRecord(t=t, channels=data, impulse=0.6)


def test_the_quintic_hermite_interpolant_is_exact_for_quintics():
    c = np.array([0.3, -1.0, 2.0, 0.5, -0.7, 0.2])
    nodes = np.linspace(0.0, 2.0, 5)
    tau = np.linspace(0.0, 2.0, 37)
    P = np.polynomial.Polynomial(c)
    col = lambda p, x: p(x)[:, None]                       # noqa: E731
    y, v, a = hermite_quintic(col(P, nodes), col(P.deriv(), nodes), col(P.deriv(2), nodes),
                              0.5, tau)
    for got, want in ((y, P), (v, P.deriv()), (a, P.deriv(2))):
        np.testing.assert_allclose(got[:, 0], want(tau), rtol=1e-12, atol=1e-12)


def test_the_predictions_at_off_grid_times_after_a_lead_in_match_dop853():
    t = np.linspace(-0.5, 3.0, 613)                        # off the model's grid, pre-trigger
    record = TimeRecord(t=t, channels={c: np.zeros(t.size) for c in ("a1", "a2", "y1", "u")},
                        impulse=0.6, trigger=0.0)
    for model, force in ((biqs.SMD(M1, M2, [K, 2 * K], CD), None),
                         (biqs.BIQS([biqs.Params()]), biqs_force(1200.0, 0.2, 0.1))):
        got = time_predictions(model, record, dt=0.004)
        forces = [smd_force(K, CD), smd_force(2 * K, CD)] if force is None else [force]
        for j, f in enumerate(forces):
            want = impulse_history(f, t, 0.6)
            for name in record.channel_names:
                scale = np.max(np.abs(want[name]))
                np.testing.assert_allclose(got[name][j], want[name], atol=1e-5 * scale)
            assert np.all(got["a1"][j][t < 0] == 0.0)


@pytest.mark.parametrize("noise", [0.005, 0.02, 0.08])
def test_the_truth_lies_within_its_intervals_at_several_noise_levels(noise):
    record = smd_record(noise, seed=3, rate=500.0)
    result = fit(biqs.SMD(M1, M2, 80.0, 0.5), record, ["k", "Cd"],
                 {"k": (20.0, 500.0), "Cd": (0.01, 5.0)}, multistart=16)
    assert result.status == biqs.Status.OK and not result.warnings
    for name, truth in (("k", K), ("Cd", CD)):
        p = result.parameters[name]
        # one realisation per level: within 3 standard errors (99.7 %); the 95 % calibration
        # is the coverage test's
        assert abs(p.value - truth) < 3 * p.std
        assert p.ci95[0] < p.value < p.ci95[1]
    # the weighted residual is the noise: its rms is 1 to within its sampling error
    assert abs(result.residual_rms - 1.0) < 4 / math.sqrt(result.samples)


def test_the_standard_errors_grow_with_the_noise_in_proportion():
    std = [fit(biqs.SMD(M1, M2, K, CD), smd_record(noise, seed=5), ["k", "Cd"], multistart=0,
               starts=1).parameters["Cd"].std for noise in (0.01, 0.04)]
    assert std[1] / std[0] == pytest.approx(4.0, rel=0.15)


def test_the_intervals_cover_the_truth_about_95_percent_of_the_time():
    z, inside = [], 0
    seeds = range(20)
    for seed in seeds:
        result = fit(biqs.SMD(M1, M2, K, CD), smd_record(0.05, seed, t_end=2.0, rate=50.0),
                     ["k", "Cd"], multistart=0, starts=1)
        for name, truth in (("k", K), ("Cd", CD)):
            p = result.parameters[name]
            z.append((p.value - truth) / p.std)
            inside += p.ci95[0] < truth < p.ci95[1]
    # 40 intervals: 38 expected, binomial sd 1.4; the spread of the errors is their std
    assert inside >= 33
    assert 0.7 < math.sqrt(np.mean(np.square(z))) < 1.35


def test_friction_and_damper_of_the_biqs_cannot_be_told_apart_by_one_small_impulse():
    t = np.arange(0.0, 6.0, 0.01)
    truth = impulse_history(biqs_force(1200.0, 0.2, 0.1), t, 0.6)
    rng = np.random.default_rng(0)
    record = TimeRecord(t=t, channels={"a1": truth["a1"] + 0.005 * rng.standard_normal(t.size)},
                        impulse=0.6)
    result = fit(biqs.BIQS(biqs.Params(c=0.3, Cd=0.2)), record, ["c", "Cd"],
                 {"c": (0.01, 1.0), "Cd": (0.0, 1.0)}, multistart=8, starts=1)
    assert result.correlation[0, 1] < -0.99
    warning = " ".join(result.warnings)
    assert "c and Cd cannot be told apart" in warning and "larger impulse" in warning
    # what is identified is their combination, the linear damping g0 = nx c / (2 n^2 r0^2) + Cd
    g0 = biqs.BIQS(biqs.Params(c=result.value("c"), Cd=result.value("Cd"))).linear_damping
    assert float(g0) == pytest.approx(float(biqs.BIQS().linear_damping), rel=0.02)


@pytest.mark.parametrize("direction", ["up", "down"])
def test_a_frequency_record_is_fitted_on_its_branch_past_the_fold(direction):
    omega = np.linspace(7.0, 12.0, 11)
    sweep = omega if direction == "up" else omega[::-1]
    data = swept_amplitudes(duffing_force(100.0, 2e4, 1.0), sweep, 0.8, periods=55, settle=47)
    jumps = np.abs(np.diff(data["amplitude_y1"])) > 0.02        # the measured jump, one
    assert jumps.sum() == 1
    sigma = 2e-4
    rng = np.random.default_rng(1)
    record = FrequencyRecord(omega=sweep, channels={
        "amplitude_y1": data["amplitude_y1"] + sigma * rng.standard_normal(sweep.size)},
        force_amplitude=0.8, noise={"amplitude_y1": sigma})
    start = biqs.Polynomial(M1, M2, damping=(1.5,), elastic=(0.0, 100.0, 0.0, 1.5e4))
    result = fit(start, record, ["k3", "c0"], {"k3": (5e3, 5e4), "c0": (0.2, 4.0)},
                 multistart=4, starts=1)
    for name, truth in (("k3", 2e4), ("c0", 1.0)):
        p = result.parameters[name]
        assert abs(p.value - truth) < 3 * p.std
    # on the measured branch: every point within its noise, the jump where it was measured
    model = result.predictions[0]["amplitude_y1"]
    assert result.residual_rms < 2.0
    np.testing.assert_array_equal(np.abs(np.diff(model)) > 0.02, jumps)


def test_the_nonlinear_concept_wins_the_model_selection_on_a_hardening_record():
    t = np.arange(0.0, 3.0, 0.01)
    truth = impulse_history(duffing_force(100.0, 2e4, 0.5), t, 0.6)
    rng = np.random.default_rng(2)
    record = TimeRecord(t=t, channels={"u": truth["u"] + 2e-4 * rng.standard_normal(t.size)},
                        impulse=0.6)
    ranking = compare_models([
        ("smd", biqs.SMD(M1, M2, 120.0, 0.5), ["k", "Cd"]),
        ("duffing", biqs.Polynomial(M1, M2, damping=(0.5,), elastic=(0.0, 120.0, 0.0, 1e4)),
         ["k1", "k3", "c0"])], record, multistart=16, starts=2)
    assert ranking.labels[0] == "duffing" and ranking.rows()[1]["delta_bic"] > 100
    assert "duffing" in ranking.summary().splitlines()[1]


def test_a_measured_force_column_drives_the_model():
    t = np.arange(0.0, 2.0, 0.005)
    pulse = biqs.loads.HalfSine(impulse=0.6, duration=0.05)
    F = pulse(t)
    a1 = forced_history(smd_force(K, CD), t, t, F)["a1"]
    rng = np.random.default_rng(4)
    record = TimeRecord(t=t, channels={"a1": a1 + 0.01 * rng.standard_normal(t.size)},
                        force_t=t, force=F)
    result = fit(biqs.SMD(M1, M2, 80.0, 0.5), record, ["k", "Cd"], multistart=8, starts=2)
    for name, value in (("k", K), ("Cd", CD)):
        lo, hi = result.parameters[name].ci95
        assert lo < value < hi


def test_the_bootstrap_spread_agrees_with_the_linearised_errors():
    result = fit(biqs.SMD(M1, M2, K, CD), smd_record(0.05, seed=7, t_end=3.0, rate=50.0),
                 ["k", "Cd"], multistart=0, starts=1, bootstrap=16, seed=1)
    assert result.bootstrap.shape == (16, 2)
    linear = fit(biqs.SMD(M1, M2, K, CD), smd_record(0.05, seed=7, t_end=3.0, rate=50.0),
                 ["k", "Cd"], multistart=0, starts=1)
    for name in ("k", "Cd"):
        assert result.parameters[name].std == pytest.approx(linear.parameters[name].std, rel=0.5)


def test_the_result_exports_its_estimates_and_its_fit():
    result = fit(biqs.SMD(M1, M2, K, CD), smd_record(0.02, seed=1, channels=("a1", "u")),
                 ["k", "Cd"], multistart=0, starts=1)
    d = result.as_dict()
    assert set(d["parameters"]["k"]) >= {"value", "std", "ci95"}
    assert d["status"] == "ok" and len(d["correlation"]) == 2
    ds = result.to_xarray()
    assert float(ds["value"].sel(parameter="k")) == result.value("k")
    np.testing.assert_array_equal(ds["model_0_a1"].values, result.predictions[0]["a1"])
    assert ds["measured_0_u"].attrs["units"] == "m"
    assert result.to_dataframe().loc["Cd", "std"] == result.parameters["Cd"].std
    rows = result.residual_rows()
    assert len(rows["x"]) == result.samples
    assert result.design()["isolator"] == "smd"
    assert "k " in result.summary()


def test_the_stop_is_told_in_biqs_words_and_the_bar_counts_the_designs(capsys):
    record = smd_record(0.01, seed=5)
    done = fit(biqs.SMD(M1, M2, K, CD), record, ["k"], multistart=0, starts=1, progress=True)
    assert done.message.startswith("converged: ") and "`" not in done.message
    assert all(f.message.startswith("converged: ") for f in done.fits)
    err = capsys.readouterr().err
    assert f"fit: {done.evaluations}design" in err        # the bar's last count: every design
    cut = fit(biqs.SMD(M1, M2, 3 * K, CD), record, ["k"], multistart=0, starts=1,
              max_evaluations=2, progress=False)
    assert cut.status == biqs.Status.NOT_CONVERGED
    assert cut.message == ("the local search stopped at its limit of 2 residual evaluations "
                           "before converging")
    assert capsys.readouterr().err == ""


def test_a_fit_that_ends_on_a_bound_is_not_ok_and_names_the_parameter():
    record = smd_record(0.01, seed=5)
    # the truth k = 100 lies below the bounds: the least squares stops on the lower one
    result = fit(biqs.SMD(M1, M2, 115.0, CD), record, ["k"], {"k": (110.0, 300.0)},
                 multistart=0, starts=1)
    assert result.parameters["k"].at_bound and result.parameters["k"].value == \
        pytest.approx(110.0)
    assert result.status == biqs.Status.NOT_CONVERGED
    assert "k on its lower bound" in result.message and "converged" not in result.message
    summary = result.summary()
    assert summary.splitlines()[0].endswith(f"not converged ({result.message})")
    assert any("k = 110 lies on its lower bound" in w for w in result.warnings)


def test_the_summary_counts_samples_and_channels_apart():
    record = smd_record(0.01, seed=5, channels=("a1", "a2", "u"))
    result = fit(biqs.SMD(M1, M2, K, CD), record, ["k"], multistart=0, starts=1)
    assert result.samples == 3 * record.samples              # the residual's entries
    assert f"1 record ({record.samples:,} samples of 3 channels): " in result.summary()


def test_an_unknown_scipy_status_is_not_called_converged():
    from biqs.identify.estimate import _stop_words
    assert _stop_words(7, 1e-8, 100) == "stopped: scipy least_squares status 7"
    assert _stop_words(4, 1e-8, 100).startswith("converged: the cost and the parameters")
