"""Periodic response to a multi-tone force ``sum_k A_k cos(k w t + phi_k)`` by HB (issue 10).

Independent truths: the closed-form superposition of the linear SMD's
receptances at ``k w``, long RK4 runs of the nonlinear BIQS under the same
force (their steady orbit's harmonics and amplitude), the RK4 Floquet
multipliers, and the one-cosine HB it must reproduce bit for bit.
"""

import numpy as np
import pytest

import biqs
from biqs.errors import ParameterError
from biqs.models.loads import MultiTone
from biqs.solvers.hb.balance import HarmonicBalance
from biqs.solvers.time.integrator import integrate

P = biqs.Params()
ISO = biqs.BIQS(P)
TONES = MultiTone((2.0, 0.8, 0.5), phases=(0.0, 1.0, -2.0))


def test_multitone_is_validated_with_one_clear_error_per_field():
    for kwargs, field in (({"amplitudes": ()}, "amplitudes"),
                          ({"amplitudes": (1.0, np.nan)}, "amplitudes"),
                          ({"amplitudes": "x"}, "amplitudes"),
                          ({"amplitudes": (1.0, 2.0), "phases": (0.0,)}, "phases"),
                          ({"amplitudes": (1.0,), "phases": (np.inf,)}, "phases"),
                          ({"amplitudes": (1.0,), "on": "m3"}, "on")):
        with pytest.raises(ParameterError) as info:
            MultiTone(**kwargs)
        assert info.value.field == field
    t = MultiTone([1, 2])
    assert t.amplitudes == (1.0, 2.0) and t.phases == (0.0, 0.0) and t.harmonics == 2


def test_the_time_force_and_the_hb_spectrum_are_the_same_function():
    w = 3.7
    theta = np.linspace(0, 2 * np.pi, 41)
    spectrum = TONES.spectrum(5)
    basis = HarmonicBalance(ISO, 5, TONES).basis
    assert np.allclose(basis.synthesis_at(theta) @ spectrum, TONES.at(w)(theta / w), atol=1e-14)
    # batched over frequencies like Harmonic: one column per design
    ws = np.array([1.0, 2.0])
    assert TONES.at(ws)(0.3).shape == (2,)
    assert TONES.at(ws)(0.3)[1] == pytest.approx(TONES.at(2.0)(0.3), rel=1e-15)


def test_one_cosine_is_bit_identical_to_the_plain_amplitude():
    w = np.linspace(1.0, 20.0, 40)
    plain = biqs.frequency_response(ISO, w, 2.0, harmonics=5)
    tone = biqs.frequency_response(ISO, w, MultiTone((2.0,)), harmonics=5)
    assert np.array_equal(plain.coefficients, tone.coefficients)
    assert np.array_equal(plain.max_multiplier, tone.max_multiplier)
    assert plain.load is None and tone.load == MultiTone((2.0,))
    hb, hb_tone = HarmonicBalance(ISO, 5, 2.0), HarmonicBalance(ISO, 5, MultiTone((2.0,)))
    assert np.array_equal(hb.forcing(), hb_tone.forcing())
    assert np.array_equal(hb.linear_guess(w), hb_tone.linear_guess(w))


def test_forcing_harmonics_above_the_order_are_refused_and_auto_starts_at_k():
    with pytest.raises(ParameterError) as info:
        biqs.frequency_response(ISO, [2.0, 3.0], TONES, harmonics=2)
    assert info.value.field == "harmonics" and info.value.limit == 3
    with pytest.raises(ParameterError, match="m1 only"):
        biqs.frequency_response(ISO, [2.0, 3.0], MultiTone((1.0,), on="m2"))
    with pytest.raises(ParameterError, match="non-zero"):
        biqs.frequency_response(ISO, [2.0, 3.0], MultiTone((0.0, 0.0)))
    f = biqs.frequency_response(ISO, np.linspace(2.0, 9.0, 15), TONES)
    assert f.harmonics >= 3 and f.order_selection.trials[0].harmonics == 3


def _receptance(model, w):
    """``Y1 / F`` of the linear two-mass isolator at ``w`` (solved from its 2x2 system)."""
    k, c, m1, m2, kb = (float(v) for v in (model.linear_stiffness, model.linear_damping,
                                            model.m1, model.m2, model.kb))
    z = k + 1j * w * c
    Z = np.array([[-m1 * w**2 + z, -z], [-z, -m2 * w**2 + z + kb]])
    return np.linalg.solve(Z, [1.0, 0.0])


@pytest.mark.parametrize("strategy", ["sweep", "continuation"])
def test_linear_smd_is_the_superposition_of_its_receptances(strategy):
    smd = biqs.SMD.equivalent(P)
    w = np.linspace(2.0, 12.0, 30)
    f = biqs.frequency_response(smd, w if strategy == "sweep" else [2.0, 12.0], TONES,
                                harmonics=3, strategy=strategy)
    t = np.linspace(0.0, 1.0, 257)
    for j in range(0, f.omega.size, 7):
        wj = float(f.omega[j])
        a = f.coefficients[j, :7]
        exact = np.zeros_like(t)
        for k, F in enumerate(TONES.complex_amplitudes(), start=1):
            H1 = _receptance(smd, k * wj)[0]
            # each harmonic: |H(k w)| A_k with the phase of H
            assert np.hypot(a[2 * k - 1], a[2 * k]) == pytest.approx(abs(H1 * F), rel=1e-9)
            exact += np.real(H1 * F * np.exp(1j * k * 2 * np.pi * t))
        hb = a[0] + sum(a[2 * k - 1] * np.cos(2 * np.pi * k * t) + a[2 * k] *
                        np.sin(2 * np.pi * k * t) for k in (1, 2, 3))
        assert np.max(np.abs(hb - a[0] - exact)) < 1e-9 * np.max(np.abs(exact))
        assert f.amplitude_y1[j] <= sum(abs(_receptance(smd, k * wj)[0]) * abs(A)
                                        for k, A in enumerate(TONES.amplitudes, start=1))
    assert np.all(f.stable)


@pytest.fixture(scope="module")
def biqs_curve():
    return biqs.frequency_response(ISO, np.linspace(2.0, 12.0, 31), TONES)


def test_multitone_hb_matches_long_rk4_runs(biqs_curve):
    """The steady orbit of 20 s of RK4 from rest: its harmonics.

    The linearised isolator's transients decay at 1.51 /s (eigenvalues of its
    2x2 system), so by e^-30 in 20 s: far below the 2e-4 asserted.
    """
    f = biqs_curve
    pick = np.array([3, 9, 13, 21, 30])                # 3, 5, 6.33, 9, 12 rad/s
    w = f.omega[pick]
    S = 128                                            # RK4: 5e-6 off, 2e-4 asserted
    T = 2 * np.pi / w
    periods = np.ceil(20.0 / T).astype(int)
    r = integrate(ISO, periods * T, T / S, forcing=TONES.at(w))
    for col, (j, p) in enumerate(zip(pick, periods)):
        u = np.ravel(r.y1[:, col] - r.y2[:, col])[p * S - S:p * S]     # the last period
        n = f.coefficients.shape[1] // 2
        cu = f.coefficients[j, :n] - f.coefficients[j, n:]
        c = np.fft.rfft(u) / S
        for k in range(1, 4):                          # the forced harmonics of u
            rk4 = 2 * abs(c[k])
            assert rk4 == pytest.approx(np.hypot(cu[2 * k - 1], cu[2 * k]), rel=2e-4, abs=1e-7)
        # the orbit's size: half peak-to-peak of u and of y1 within 1e-4
        hb_u = np.ptp(HarmonicBalance(ISO, f.harmonics, TONES).basis.synthesis_at(
            2 * np.pi * np.arange(S) / S) @ cu) / 2
        assert 0.5 * np.ptp(u) == pytest.approx(hb_u, rel=1e-4)
    # the Fig. 8 check under the same force, at curve points (2, 5.33, 8.67, 12 rad/s): y1
    # and y2 themselves (the centre of mass started without mean drift)
    s = f.compare_steady_state(4, settle_time=20.0).summary()
    assert s["max_relative_difference_y1"] < 2e-4 and s["max_relative_difference_y2"] < 2e-4


def test_rk4_floquet_and_hill_agree_on_a_multitone_path():
    g = biqs.frequency_response(ISO, [3.0, 10.0], TONES, harmonics=7, strategy="continuation",
                                stability="floquet")
    h = biqs.frequency_response(ISO, [3.0, 10.0], TONES, harmonics=7, strategy="continuation")
    assert g.stability_method == "floquet" and h.stability_method == "hill"
    assert np.array_equal(g.omega, h.omega)
    assert np.allclose(g.max_multiplier, h.max_multiplier, atol=1e-6)
    assert np.all(g.stable == h.stable)
