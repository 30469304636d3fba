"""The claims report: every numerical claim and trend of the paper, checked by computation.

:func:`check_claims` returns a list of :class:`Claim`; :func:`write_report`
writes ``claims.json`` and ``claims.md``.  Harmonic-balance values are computed
at the converged order ``N = 5`` with the exact model (``N = 5`` and ``N = 7``
agree to the digits shown, see the report header), and the paper's own method
(``N = 1``, Taylor form) is reported beside them where the two differ.
Tolerance: 2 % for numbers read off plots or printed with two or three digits.
"""

from __future__ import annotations

import json
import math
from dataclasses import asdict, dataclass
from functools import lru_cache
from pathlib import Path

import numpy as np

from ..analysis.impulse import impulse_response
from ..analysis.studies import impulse_study, make_isolator
from ..models import BIQS, natural_frequencies
from .compute import CONVERGED_ORDER, frf, grid, refined_max, refined_peak
from .values import REF, STUDY_VALUES
from .frf_figures import taylor_relative_error

__all__ = ["Claim", "check_claims", "write_report", "TOLERANCE"]

TOLERANCE = 0.02


@dataclass(frozen=True)
class Claim:
    """One claim of the paper and its computed verdict."""

    id: str
    where: str
    quantity: str
    paper_value: float | None
    computed_value: float | str | None
    relative_difference: float | None
    verdict: str
    explanation: str
    tolerance: float | None
    method: str


def _number(cid: str, where: str, quantity: str, paper: float, computed: float, method: str,
            explain_differs: str = "", tol: float = TOLERANCE, explain_ok: str = "") -> Claim:
    rel = abs(computed - paper) / abs(paper)
    ok = rel <= tol
    return Claim(cid, where, quantity, float(paper), float(computed), float(rel),
                 "reproduced" if ok else "differs",
                 explain_ok if ok else (explain_differs or "computed value stands"), tol, method)


def _trend(cid: str, where: str, quantity: str, holds: bool, computed: str, method: str,
           explain_differs: str = "", explain_ok: str = "") -> Claim:
    return Claim(cid, where, quantity, None, computed, None,
                 "reproduced" if holds else "differs",
                 explain_ok if holds else explain_differs, None, method)


def _fmt(values) -> str:
    return ", ".join(f"{v:.4g}" for v in values)


# ----------------------------------------------------------------- cached studies
@lru_cache(maxsize=None)
def _impulse(parameter: str, values: tuple) -> object:
    return impulse_study(REF, parameter, list(values)).result.metrics


def _impulse_metric(parameter: str, name: str) -> np.ndarray:
    values = tuple(STUDY_VALUES[parameter])
    return np.asarray(getattr(_impulse(parameter, values), name))


def _monotone(values, increasing: bool) -> bool:
    d = np.diff(np.asarray(values, dtype=float))
    return bool(np.all(d > 0) if increasing else np.all(d < 0))


# ------------------------------------------------------------------------ claims
def _section_3_1() -> list[Claim]:
    out = []
    err = {k: 100 * float(np.max(np.abs(taylor_relative_error(k)[2]))) for k in (1, 2, 3)}
    g3 = 100 * float(np.max(np.abs(taylor_relative_error(3, "g")[2])))
    # the largest |u| for which the third-order error stays below the paper's 0.4 %
    u = np.linspace(0, 0.12, 1201)
    _, _, e_line = taylor_relative_error(3, y1=u, y2=np.array([0.0]))
    within = u[np.abs(e_line[0]) <= 0.004]
    reach = float(within.max())
    out.append(_number("taylor-f3-max-error", "Section 3.1, Fig. 5",
                       "max relative error of the 3rd-order Taylor form of 1/r^2 (%)", 0.4, err[3],
                       "direct evaluation on y1 in [-0.1, 0.1], y2 in [-0.02, 0.02]",
                       f"the error is largest at the corners where |u| = |y1 - y2| = 0.12; the "
                       f"paper's 0.4 % holds only for |u| <= {reach:.3f} (computed on y2 = 0). The "
                       f"coefficients themselves are right: they equal the exact derivatives."))
    for order, paper in ((1, 6.0), (2, 13.0)):
        out.append(_number(f"taylor-f{order}-max-error", "Section 3.1",
                           f"max relative error of the order-{order} Taylor form of 1/r^2 (%)",
                           paper, err[order], "direct evaluation on the paper's domain",
                           f"computed errors fall with the order ({_fmt([err[1], err[2], err[3]])} % "
                           f"for orders 1, 2, 3); the paper's 13 % for order 2 exceeds its own 6 % "
                           f"for order 1, which a Taylor series on this domain cannot do"))
    out.append(_number("taylor-g3-max-error", "Section 3.1",
                       "max relative error of the 3rd-order Taylor form of 1/r (%)", 0.02, g3,
                       "direct evaluation on the paper's domain",
                       f"computed {g3:.3g} %: ten times the paper's bound on the stated domain"))
    return out


def _section_4_1() -> list[Claim]:
    out = []
    method = "Eq. (22) with a1 = k tan^2(theta0) / n^2"
    for cid, p, paper in (("omega-ref", REF, 7.14), ("omega-n3", REF.replace(n=3), 4.76),
                          ("omega-n4", REF.replace(n=4), 3.57),
                          ("omega-theta-pi4", REF.replace(theta0=math.pi / 4), 12.37),
                          ("omega-theta-pi3", REF.replace(theta0=math.pi / 3), 21.42)):
        out.append(_number(cid, "Section 4.1, 4.4.1", "linear natural frequency Omega2 (rad/s)",
                           paper, natural_frequencies(BIQS(p))[1], method, tol=0.005))
    ks = np.linspace(500, 3000, 6)
    om_k = natural_frequencies(BIQS([REF.replace(k=k) for k in ks]))[1]
    out.append(_trend("omega-vs-k", "Section 4.1, Fig. 6(a)", "Omega rises with k",
                      _monotone(om_k, True), _fmt(om_k), "Eq. (22) over k = 500..3000"))
    om_n = natural_frequencies(BIQS([REF.replace(n=n) for n in range(1, 8)]))[1]
    out.append(_trend("omega-vs-n", "Section 4.1, Fig. 6(b)", "Omega falls with n",
                      _monotone(om_n, False), _fmt(om_n), "Eq. (22) over n = 1..7"))
    th = np.radians(np.linspace(5, 85, 17))
    om_t = natural_frequencies(BIQS([REF.replace(theta0=t) for t in th]))[1]
    out.append(_trend("omega-vs-theta", "Section 4.1, Fig. 6(c)", "Omega rises with theta0",
                      _monotone(om_t, True), _fmt(om_t[::4]), "Eq. (22) over 5..85 deg"))
    # "almost linearly for theta0 < 57.3 deg": Omega is proportional to tan(theta0)
    t_lin = np.radians(np.linspace(1, 57.3, 200))
    om_lin = natural_frequencies(BIQS([REF.replace(theta0=t) for t in t_lin]))[1]
    slope0 = om_lin[0] / t_lin[0]
    deviation = float(np.max(np.abs(om_lin / (slope0 * t_lin) - 1)))
    out.append(_trend("omega-linear-in-theta", "Section 4.1, Fig. 6(c)",
                      "Omega increases almost linearly with theta0 up to 57.3 deg",
                      deviation < 0.1, f"Omega / (its initial slope x theta0) - 1 reaches "
                      f"{100 * deviation:.0f} % at 57.3 deg",
                      "Eq. (22): Omega = tan(theta0) (k (m1 + m2) / (n^2 m1 m2))^(1/2)",
                      "Omega is exactly proportional to tan(theta0), which departs from a "
                      f"straight line by {100 * deviation:.0f} % at 57.3 deg (1 rad): not almost linear"))
    om_l = natural_frequencies(BIQS([REF.replace(l=v) for v in (0.05, 0.2, 0.5)]))[1]
    out.append(_trend("omega-vs-l", "Section 4.1, Fig. 6(d)", "Omega is independent of l",
                      bool(np.ptp(om_l) < 1e-12 * om_l[0]), _fmt(om_l), "Eq. (22)"))
    return out


def _section_4_2() -> list[Claim]:
    out = []
    u = np.linspace(-0.1, 0.1, 201)
    for name, increasing, text in (("n", False, "smaller n increases the damping"),
                                   ("theta0", True, "larger theta0 increases the damping"),
                                   ("l", False, "smaller l increases the damping")):
        d = np.array([BIQS(REF.replace(**{name: v})).damping(u) for v in STUDY_VALUES[name]])
        holds = bool(np.all(np.diff(d, axis=0) > 0) if increasing else np.all(np.diff(d, axis=0) < 0))
        out.append(_trend(f"damping-vs-{name}", "Section 4.2, Fig. 7", text, holds,
                          f"D(0) = {_fmt(d[:, 100])} for {name} = {_fmt(STUDY_VALUES[name])}",
                          "Eq. (23) on y1 in [-0.1, 0.1], y2 = 0"))
    return out


def _hb_peak_claims(cid, where, params, paper_w, paper_a, tol=TOLERANCE) -> list[Claim]:
    w5, a5 = refined_peak(params)
    w1, a1 = refined_peak(params, form="taylor", order=1)
    note = (f"the paper's method (HB1, Taylor form) gives omega = {w1:.4g}, A = {a1:.4g}; "
            f"converged HB{CONVERGED_ORDER} (exact model) gives omega = {w5:.4g}, A = {a5:.4g}")
    method = f"HB{CONVERGED_ORDER}, exact model, refined peak of A_y1"
    out = [_number(f"{cid}-omega", where, "resonance frequency of A_y1 (rad/s)", paper_w, w5, method,
                   note + (": HB1 matches the paper, the first-order truncation moves the peak"
                           if abs(w1 / paper_w - 1) <= tol else ""), tol, note),
           _number(f"{cid}-amplitude", where, "peak amplitude A_y1 (m)", paper_a, a5, method,
                   note + (": HB1 matches the paper, the first-order truncation overestimates "
                           "the peak" if abs(a1 / paper_a - 1) <= tol else ""), tol, note)]
    return out


def _ordering_boundaries(name: str, which: str, order: int = CONVERGED_ORDER,
                         form: str = "exact") -> tuple[float, float]:
    """Where the ordering of the curves by parameter changes: (low, high) boundaries.

    The scan starts above the anti-resonances of ``y1`` (``omega = sqrt(a1/m2)``
    of each design, times 1.3), where the curves dip one after the other.
    """
    designs = [REF.replace(**{name: v}) for v in STUDY_VALUES[name]]
    curves = [frf(p, order=order, form=form) for p in designs]
    w = curves[0].omega
    A = np.array([getattr(c, which) for c in curves])
    up = np.all(np.diff(A, axis=0) > 0, axis=0)       # A(v1) < A(v2) < A(v3)
    down = np.all(np.diff(A, axis=0) < 0, axis=0)
    anti = max(math.sqrt(float(BIQS(p).alphas[0]) / p.m2) for p in designs)
    start = int(np.searchsorted(w, max(1.5, 1.3 * anti)))
    low_order = up if up[start] else down
    fails = np.flatnonzero(~low_order[start:])
    low = float(w[start + fails[0]]) if fails.size else float(w[-1])
    high_order = down if low_order is up else up
    bad = np.flatnonzero(~high_order)
    high = float(w[bad[-1] + 1]) if bad.size and bad[-1] + 1 < w.size else float(w[0])
    return low, high


def _region_claims(cid: str, where: str, name: str, which: str, label: str, paper_low: float,
                   paper_high: float) -> list[Claim]:
    low, high = _ordering_boundaries(name, which)
    low1, high1 = _ordering_boundaries(name, which, order=1, form="taylor")
    note = f"HB1 (Taylor, the paper's method) gives {low1:.4g} and {high1:.4g}"
    method = f"HB{CONVERGED_ORDER}, exact model, ordering of the curves on a 0.05 grid"
    return [_number(f"{cid}-low-region", where, f"upper end of the low-frequency region of {label} (rad/s)",
                    paper_low, low, method, note, explain_ok=note),
            _number(f"{cid}-high-region", where, f"lower end of the high-frequency region of {label} (rad/s)",
                    paper_high, high, method, note, explain_ok=note)]


def _section_4_3_4_4() -> list[Claim]:
    out = []
    out += _hb_peak_claims("fig8-peak", "Section 4.3, Fig. 8", REF, 6.68, 0.047)
    # HB1 against long time integration, over the whole curve (Fig. 8)
    from ..analysis.frequency_response import steady_state_amplitudes
    w = np.array([1.0, 2.0, 3.0, 5.0, 6.7, 10.0, 20.0])
    ss = steady_state_amplitudes(make_isolator(REF), w, 2.0, settle_time=25.0)
    hb1 = frf(REF, form="taylor", order=1, omega=w)
    hb5 = frf(REF, omega=w)
    dev1 = np.abs(hb1.amplitude_y1 / ss.amplitude_y1 - 1)
    dev5 = np.abs(hb5.amplitude_y1 / ss.amplitude_y1 - 1)
    out.append(_trend("fig8-hb1-accuracy", "Section 4.3, Fig. 8",
                      "HB1 agrees very well with RK4 (HB1 is sufficiently accurate)",
                      bool(np.max(dev1) < 0.02),
                      f"|HB1/RK4 - 1| = {_fmt(100 * dev1)} % at omega = {_fmt(w)}; "
                      f"HB{CONVERGED_ORDER}: at most {100 * np.max(dev5):.2g} %",
                      "long RK4 runs from rest (25 s, >= 200 steps per period) against HB",
                      "HB1 misses the second and higher harmonics of the quadratic stiffness "
                      "(a2 = -500): it is 1.5 % off at the resonance and 39 % off at the "
                      "anti-resonance omega ~ 1, where the first harmonic of y1 nearly cancels; "
                      f"HB{CONVERGED_ORDER} matches RK4 everywhere. On a log plot the curves look alike."))
    f = frf(REF)
    low = f.omega < 2.0
    k = int(np.argmin(np.where(low, f.amplitude_y1, np.inf)))
    out.append(_number("fig8-minimum", "Section 4.3, Fig. 8", "frequency of the minimum of A_y1 "
                       "(rad/s)", 1.0, float(f.omega[k]), f"HB{CONVERGED_ORDER}, exact model",
                       "the minimum lies where the rigid-body and relative first harmonics of y1 "
                       "cancel, omega = sqrt(a1 / m1) for m2 >> m1 (computed on a 0.05 grid)",
                       tol=0.1))
    out.append(_trend("fig8-y2-monotone", "Section 4.3, Fig. 8(b)",
                      "A_y2 decreases monotonically with omega", _monotone(f.amplitude_y2, False),
                      f"A_y2 from {f.amplitude_y2[0]:.3g} to {f.amplitude_y2[-1]:.3g}",
                      f"HB{CONVERGED_ORDER}, omega = 0.3..30"))
    high = f.omega > 8
    ratio = float(np.median(f.amplitude_y1[high] / f.amplitude_y2[high]))
    out.append(_trend("fig8-y2-order", "Section 4.3, Fig. 8(b)",
                      "A_y2 is about one order of magnitude smaller than A_y1 (real working "
                      "conditions, i.e. high frequency)", 10**0.5 < ratio < 10**1.5,
                      f"median A_y1/A_y2 = {ratio:.3g} for omega > 8", f"HB{CONVERGED_ORDER}",
                      f"the ratio is {ratio:.3g}, between two and three orders of magnitude (it "
                      "grows as omega^2, from ~10 near omega = 3 to ~500 at omega = 30), as "
                      "Section 4.4.1 says for Fig. 10, not one order"))
    ratios = np.concatenate([
        (lambda g: g.amplitude_y1[g.omega > 8] / g.amplitude_y2[g.omega > 8])(
            frf(REF.replace(n=n))) for n in STUDY_VALUES["n"]])
    lo, hi = float(np.min(ratios)), float(np.max(ratios))
    out.append(_trend("fig10-y2-orders", "Section 4.4.1, Fig. 10",
                      "A_y2 is two to three orders of magnitude smaller than A_y1",
                      bool(lo > 10**1.5 and hi < 10**3.5),
                      f"A_y1/A_y2 from {lo:.3g} to {hi:.3g} for omega > 8, n = 2, 3, 4",
                      f"HB{CONVERGED_ORDER}", "the ratio leaves the two-to-three-orders band"))
    # Section 4.4.1: n
    for n, w_, a_ in ((2, 6.68, 0.047), (3, 4.40, 0.116), (4, 3.12, 0.225)):
        out += _hb_peak_claims(f"n{n}-peak", "Section 4.4.1, Fig. 10", REF.replace(n=n), w_, a_)
    peaks_n = [refined_peak(REF.replace(n=n))[1] for n in (2, 3, 4)]
    out.append(_trend("n-raises-peak", "Section 4.4.1", "a larger n raises the maximum amplitude",
                      _monotone(peaks_n, True), _fmt(peaks_n), f"HB{CONVERGED_ORDER}"))
    out += _region_claims("n-A_y1", "Section 4.4.1, Fig. 10", "n", "amplitude_y1", "A_y1", 4.25, 6.68)
    out += _region_claims("n-A_y2", "Section 4.4.1, Fig. 10", "n", "amplitude_y2", "A_y2", 3.69, 5.38)
    # theta0
    for name, th, w_, a_, w_lin in (("pi6", math.pi / 6, 6.68, 4.7e-2, 7.14),
                                    ("pi4", math.pi / 4, 11.93, 1.8e-2, 12.37),
                                    ("pi3", math.pi / 3, 20.67, 5.2e-3, 21.42)):
        p = REF.replace(theta0=th)
        out += _hb_peak_claims(f"theta-{name}-peak", "Section 4.4.1, Fig. 11", p, w_, a_)
        w5 = refined_peak(p)[0]
        w1 = refined_peak(p, form="taylor", order=1)[0]
        lin = natural_frequencies(BIQS(p))[1]
        paper_err = {"pi6": 6.44, "pi4": 3.55, "pi3": 3.50}[name]
        note = (f"from the HB1 (Taylor) peak at {w1:.4g} the shift is {100 * abs(lin - w1) / lin:.3g} %; "
                f"the converged peak lies at {w5:.4g} rad/s. The paper's own pairs (7.14, 6.68), "
                "(12.37, 11.93), (21.42, 20.67) give 6.44 %, 3.56 %, 3.50 %")
        out.append(_number(f"theta-{name}-resonance-shift", "Section 4.4.1",
                           "relative difference of resonance and natural frequency (%)", paper_err,
                           100 * abs(lin - w5) / lin, f"HB{CONVERGED_ORDER} peak against Eq. (22)",
                           note, tol=0.1, explain_ok=note))
    out += _region_claims("theta", "Section 4.4.1, Fig. 11", "theta0", "amplitude_y1", "A_y1",
                          11.93, 20.67)
    # l
    peaks_l = [refined_peak(REF.replace(l=v)) for v in STUDY_VALUES["l"]]
    out.append(_trend("l-smaller-weaker", "Section 4.4.1, Fig. 12",
                      "a smaller l gives a weaker vibration near the resonance",
                      _monotone([p[1] for p in peaks_l], True), _fmt([p[1] for p in peaks_l]),
                      f"HB{CONVERGED_ORDER} peaks for l = 0.2, 0.3, 0.4"))
    ws = [p[0] for p in peaks_l]
    out.append(_trend("l-same-resonance", "Section 4.4.1, Fig. 12",
                      "the resonance frequency does not depend on l", bool(np.ptp(ws) < 0.02 * ws[0]),
                      f"resonance at {_fmt(ws)} rad/s", f"HB{CONVERGED_ORDER} peaks",
                      "the linear natural frequency does not depend on l, but the nonlinear "
                      "resonance does: a longer rod weakens the damping and the softening shift"))
    # c
    for c, w_, a_ in ((0.2, 6.66, 0.048), (0.3, 6.37, 0.032), (0.4, 5.81, 0.025)):
        out += _hb_peak_claims(f"c{int(10 * c)}-peak", "Section 4.4.2, Fig. 13", REF.replace(c=c), w_, a_)
    amps_c = np.array([refined_peak(REF.replace(c=c))[1] for c in STUDY_VALUES["c"]])
    prod = amps_c * np.array(STUDY_VALUES["c"])
    out.append(_trend("c-inverse", "Section 4.4.2", "the maximum amplitude is approximately "
                      "inversely proportional to c", bool(np.ptp(prod) / prod.mean() < 0.1),
                      f"c * max A_y1 = {_fmt(prod)}", f"HB{CONVERGED_ORDER}",
                      "c * A_max varies by more than 10 %: the linear damper Cd and the "
                      "nonlinear terms break the proportionality"))
    fc = [frf(REF.replace(c=c)) for c in STUDY_VALUES["c"]]
    spread = np.ptp([f_.amplitude_y2 for f_ in fc], axis=0) / fc[0].amplitude_y2
    region = fc[0].omega[spread > 0.05]
    out.append(_number("c-y2-region-low", "Section 4.4.2, Fig. 13(b)",
                       "lower end of the region where c changes A_y2 by > 5 % (rad/s)", 3.8,
                       float(region.min()), f"HB{CONVERGED_ORDER}", tol=0.1))
    out.append(_number("c-y2-region-high", "Section 4.4.2, Fig. 13(b)",
                       "upper end of the region where c changes A_y2 by > 5 % (rad/s)", 9.5,
                       float(region.max()), f"HB{CONVERGED_ORDER}", tol=0.1,
                       explain_differs="above the resonance the damping force c*omega keeps "
                       "changing A_y2 by more than 5 %: the paper's 'does not notably take "
                       "effect' holds only for a looser threshold"))
    # masses
    for m1, w_, a_ in ((2.0, 6.68, 0.048), (3.0, 5.53, 0.057), (4.0, 4.82, 0.065)):
        out += _hb_peak_claims(f"m1-{int(m1)}-peak", "Section 4.4.3, Fig. 14", REF.replace(m1=m1), w_, a_)
    fm1 = [frf(REF.replace(m1=v)) for v in STUDY_VALUES["m1"]]
    hf = fm1[0].omega > 10
    out.append(_trend("m1-high-frequency", "Section 4.4.3, Fig. 14(a, b)",
                      "a larger m1 gives smaller amplitudes in the high-frequency region",
                      bool(np.all(np.diff([f_.amplitude_y1[hf] for f_ in fm1], axis=0) < 0)
                           and np.all(np.diff([f_.amplitude_y2[hf] for f_ in fm1], axis=0) < 0)),
                      "A_y1 and A_y2 for omega > 10 ordered by m1", f"HB{CONVERGED_ORDER}"))
    fm2 = [frf(REF.replace(m2=v)) for v in STUDY_VALUES["m2"]]
    away = fm2[0].omega > 3
    rel_y1 = float(np.max(np.abs(fm2[2].amplitude_y1 / fm2[0].amplitude_y1 - 1)[away]))
    out.append(_trend("m2-little-effect-y1", "Section 4.4.3, Fig. 14(c)",
                      "m2 has little impact on the response of y1", rel_y1 < 0.1,
                      f"A_y1 changes by at most {100 * rel_y1:.3g} % (omega > 3) from m2 = 50 to 200",
                      f"HB{CONVERGED_ORDER}",
                      "m2 moves the anti-resonance sqrt(a1/m2) of y1 (1.41 to 0.71 rad/s), where "
                      "A_y1 changes a lot; away from it (omega > 3) the change is small",
                      explain_ok="true away from the anti-resonance sqrt(a1/m2) (0.7-1.4 rad/s), "
                      "which m2 moves"))
    out.append(_trend("m2-reduces-y2", "Section 4.4.3, Fig. 14(d)",
                      "a larger m2 reduces the vibration of y2",
                      bool(np.all(np.diff([f_.amplitude_y2 for f_ in fm2], axis=0) < 0)),
                      "A_y2 ordered by m2 at every frequency", f"HB{CONVERGED_ORDER}"))
    return out


def _section_4_4_4_and_4_5() -> list[Claim]:
    out = []
    w_all = grid("main")
    for name, direction, text in (("n", False, "a larger n lowers T_d"),
                                  ("theta0", True, "a smaller theta0 lowers T_d"),
                                  ("m2", False, "a larger m2 lowers T_d")):
        td = np.array([frf(REF.replace(**{name: v})).transmissibility for v in STUDY_VALUES[name]])
        mask = w_all > 3.0
        ordered = np.all(np.diff(td[:, mask], axis=0) > 0) if direction else \
            np.all(np.diff(td[:, mask], axis=0) < 0)
        out.append(_trend(f"td-{name}", "Section 4.4.4, Fig. 15", text, bool(ordered),
                          f"T_d ordered by {name} for omega > 3", f"HB{CONVERGED_ORDER}"))
    for name, limit, text in (("l", 5.0, "l does not affect T_d for omega < 5"),
                              ("c", 3.5, "c does not affect T_d for omega < 3.5")):
        td = np.array([frf(REF.replace(**{name: v})).transmissibility for v in STUDY_VALUES[name]])
        low = (w_all < limit) & (w_all > 2.0)
        spread = float(np.max(np.ptp(td[:, low], axis=0) / td[0, low]))
        out.append(_trend(f"td-{name}-low", "Section 4.4.4, Fig. 15", text, spread < 0.05,
                          f"largest spread {100 * spread:.3g} % on 2 < omega < {limit}",
                          f"HB{CONVERGED_ORDER} (the peak near omega ~ 1 excluded)",
                          "the curves separate before the stated frequency"))
    for name, increasing, text in (("l", False, "increasing l lowers T_d at high frequency"),
                                   ("c", True, "decreasing c lowers T_d at high frequency")):
        td = np.array([frf(REF.replace(**{name: v})).transmissibility for v in STUDY_VALUES[name]])
        hi = w_all > 15
        ok = np.all(np.diff(td[:, hi], axis=0) > 0) if increasing else np.all(np.diff(td[:, hi], axis=0) < 0)
        out.append(_trend(f"td-{name}-high", "Section 4.4.4, Fig. 15", text, bool(ok),
                          f"T_d ordered by {name} for omega > 15", f"HB{CONVERGED_ORDER}"))
    td = np.array([frf(REF.replace(m1=v)).transmissibility for v in STUDY_VALUES["m1"]])
    mask = w_all > 2
    spread = float(np.max(np.ptp(td[:, mask], axis=0) / td[0, mask]))
    out.append(_trend("td-m1", "Section 4.4.4, Fig. 15(e)", "m1 does not influence T_d significantly",
                      spread < 0.1, f"largest spread {100 * spread:.3g} % for omega > 2",
                      f"HB{CONVERGED_ORDER}"))
    # Section 4.5, Fig. 17
    td_b5 = refined_max(REF)
    td_b1 = refined_max(REF, form="taylor", order=1)
    td_s = refined_max(REF, isolator="smd")
    td_s29 = refined_max(REF.replace(c=0.29), isolator="smd")
    hb1_note = (f"only the converged response reproduces it: the paper's method (HB1, Taylor) "
                f"gives {td_b1[1]:.4g} at omega = {td_b1[0]:.4g}, because the T_d peak sits at the "
                "anti-resonance of y1, where the first harmonic of y1 nearly cancels")
    out.append(_number("fig17-td-max-biqs", "Section 4.5, Fig. 17", "maximum T_d of the BIQS",
                       11.59, td_b5[1], f"HB{CONVERGED_ORDER}, exact model, refined near omega ~ 1",
                       explain_ok=hb1_note, explain_differs=
                       f"the T_d peak sits at the anti-resonance of y1 (omega = {td_b5[0]:.4g}), "
                       f"where HB1 is least accurate: HB1 (Taylor) gives {td_b1[1]:.4g} at omega = "
                       f"{td_b1[0]:.4g}, HB{CONVERGED_ORDER} {td_b5[1]:.4g}. The sharp peak also "
                       "needs a fine grid: on the 1000-point grid of 0.3..30 HB1 shows 15.6"))
    out.append(_number("fig17-td-max-smd", "Section 4.5, Fig. 17", "maximum T_d of the SMD (c = 0.2)",
                       16.88, td_s[1], "closed-form linear response (HB exact), refined",
                       f"the SMD's T_d has a closed form; its maximum is {td_s[1]:.4g} at omega = "
                       f"{td_s[0]:.4g} (the paper's value is probably read off a coarse grid)"))
    out.append(_trend("fig17-biqs-better", "Section 4.5, Fig. 17",
                      "the BIQS has a lower maximum T_d than the SMD", td_b5[1] < td_s[1],
                      f"BIQS {td_b5[1]:.4g} (HB1: {td_b1[1]:.4g}), SMD {td_s[1]:.4g}",
                      f"HB{CONVERGED_ORDER}",
                      "with HB1 on a coarse grid the BIQS peak can even appear above the SMD's"))
    out.append(_number("fig17-smd-c029", "Section 4.5, Fig. 17",
                       "SMD with c = 0.29: maximum T_d at the level of the BIQS with c = 0.2",
                       td_b5[1], td_s29[1], "ratio of the two refined maxima",
                       "the SMD needs a different c to match the converged BIQS peak", tol=0.1))
    f_b = frf(REF)
    f_s29 = frf(REF.replace(c=0.29), isolator="smd")
    hi = f_b.omega > 10
    out.append(_trend("fig17-smd-high-frequency", "Section 4.5, Fig. 17",
                      "the SMD with c = 0.29 transmits more than the BIQS at high frequency",
                      bool(np.all(f_s29.transmissibility[hi] > f_b.transmissibility[hi])),
                      f"T_d ratio SMD/BIQS at omega = 30: "
                      f"{f_s29.transmissibility[-1] / f_b.transmissibility[-1]:.3g}",
                      f"HB{CONVERGED_ORDER}"))
    f_nl = frf(REF, form="taylor")
    f_l = frf(REF, form="taylor-linear-damping")
    lowf = f_nl.omega < 2
    dev = float(np.max(np.abs(f_nl.transmissibility[lowf] / f_l.transmissibility[lowf] - 1)))
    out.append(_trend("fig18-agree-low", "Section 4.5, Fig. 18",
                      "nonlinear and linear damping agree for omega < 2", dev < 0.05,
                      f"largest difference {100 * dev:.3g} % for omega < 2", f"HB{CONVERGED_ORDER}, Taylor forms"))
    hi = f_nl.omega > 10
    gain = float(np.median(f_l.transmissibility[hi] / f_nl.transmissibility[hi]))
    out.append(_trend("fig18-nonlinear-better", "Section 4.5, Fig. 18",
                      "nonlinear damping gives a much better isolation at high frequency",
                      gain > 1.05, f"median T_d(linear)/T_d(nonlinear) = {gain:.4g} for omega > 10",
                      f"HB{CONVERGED_ORDER}, Taylor forms",
                      "the two curves are within a few per cent at high frequency: the nonlinear "
                      "damping terms g1..g3 matter only where |u| is large, near resonance"))
    return out


def _section_4_6() -> list[Claim]:
    out = []
    method = "exact model, RK4 dt = 0.01 over 10 s, I = 0.6 (drift removed for displacements)"
    ref = impulse_response(make_isolator(REF), 0.6)
    m = ref.metrics
    smd = impulse_response(make_isolator(REF, "smd"), 0.6).metrics
    for cid, q, paper, value in (
            ("impulse-v1-0", "y1'(0+) (m/s)", 0.3, float(ref.v1[0])),
            ("impulse-y1-max", "|y1|max (m)", 3.2e-2, m.max_abs_y1),
            ("impulse-y2-max", "|y2|max (m)", 6.4e-4, m.max_abs_y2),
            ("impulse-v1-max", "|y1'|max (m/s)", 0.3, m.max_abs_v1),
            ("impulse-v2-max", "|y2'|max (m/s)", 9.1e-3, m.max_abs_v2),
            ("impulse-a1-max", "|y1''|max (m/s^2)", 1.56, m.max_abs_a1),
            ("impulse-a2-max", "|y2''|max (m/s^2)", 0.0313, m.max_abs_a2),
            ("smd-a1-max", "|y1''|max of the SMD (m/s^2)", 1.72, smd.max_abs_a1),
            ("smd-a2-max", "|y2''|max of the SMD (m/s^2)", 0.0343, smd.max_abs_a2)):
        out.append(_number(cid, "Section 4.6, Figs. 19-21", q, paper, value, method))
    t_v2 = float(ref.t[np.argmax(np.abs(ref.v2))])
    out.append(_number("impulse-v2-time", "Section 4.6", "time of |y2'|max (s)", 0.5, t_v2, method,
                       "the paper says 'in 0.5 s' (read off the plot)", tol=0.2))
    out.append(_number("impulse-drift", "Section 4.6", "drift speed v_d (cm/s)", 5.91,
                       100 * m.drift_velocity, "momentum: v_d = I / (m1 + m2)",
                       f"I/(m1 + m2) = 0.6/102 m/s = {100 * m.drift_velocity:.4g} cm/s = "
                       f"{1000 * m.drift_velocity:.3g} mm/s: the paper's figure is off by a factor "
                       "of ten in its unit (5.91 mm/s would match to 0.5 %)"))
    out.append(_number("impulse-a2-mg", "Section 4.6", "platform acceleration bound (mg)", 3.1,
                       m.max_abs_a2_mg, "|y2''|max / g with g = 9.80665",
                       f"0.0313 m/s^2 is {m.max_abs_a2_mg:.3g} mg, above the paper's 'less than 3.1 mg'"))
    u = np.abs(ref.u)
    t_05 = float(ref.t[np.flatnonzero(u > 0.005 * u.max())[-1]])
    out.append(_number("impulse-decay", "Section 4.6", "vibrations damped out after (s)", 4.0,
                       m.decay_time, "last time |u| > 2 % of its maximum",
                       f"the 2 % decay time is {m.decay_time:.3g} s; |u| stays above 0.5 % of its "
                       f"maximum until {t_05:.3g} s: 'about four seconds' fits only a 0.3 % threshold",
                       tol=0.1))
    excess1 = 100 * (smd.max_abs_a1 / m.max_abs_a1 - 1)
    excess2 = 100 * (smd.max_abs_a2 / m.max_abs_a2 - 1)
    for cid, q, paper, value in (("smd-excess-a1", "|y1''|max of the SMD above the BIQS (%)", 10.3, excess1),
                                 ("smd-excess-a2", "|y2''|max of the SMD above the BIQS (%)", 9.58, excess2)):
        out.append(_number(cid, "Section 4.6.1, Fig. 21", q, paper, value, method,
                           "with kb = 0 and no force m1 y1'' = -m2 y2'' at every instant, so both "
                           f"excesses are equal ({excess1:.3g} %); the paper's two values come from "
                           "its rounded accelerations (1.72/1.56, 0.0343/0.0313)", tol=0.05))
    # 4.6.2 impulse magnitude
    y1 = _impulse_metric("impulse", "max_abs_y1")
    y2 = _impulse_metric("impulse", "max_abs_y2")
    v2 = _impulse_metric("impulse", "max_abs_v2")
    a1 = _impulse_metric("impulse", "max_abs_a1")
    a2 = _impulse_metric("impulse", "max_abs_a2")
    for i, I in enumerate((0.6, 0.8, 1.0)):
        out.append(_number(f"fig22-y1-{I}", "Section 4.6.2, Fig. 22", f"|y1|max for I = {I} (m)",
                           (0.32, 0.44, 0.56)[i], y1[i], method,
                           f"computed {y1[i]:.4g}: the paper's values are ten times too large (its "
                           "own Fig. 20 gives 3.2e-2 for I = 0.6)"))
        out.append(_number(f"fig22-y2-{I}", "Section 4.6.2, Fig. 22", f"|y2|max for I = {I} (m)",
                           (6.42e-4, 8.73e-4, 11.11e-4)[i], y2[i], method))
        out.append(_number(f"fig22-v2-{I}", "Section 4.6.2, Fig. 22", f"|y2'|max for I = {I} (m/s)",
                           (1.5e-2, 1.2e-2, 9.1e-3)[i], v2[i], method,
                           f"computed {_fmt(v2)} for I = 0.6, 0.8, 1.0: the paper lists the same "
                           "values in reverse order"))
        a0 = float(REF.Cd + 7 * REF.c / (2 * 4 * REF.l**2) * 4 / 3) * I / REF.m1**2
        out.append(_number(f"fig22-a1-{I}", "Section 4.6.2, Fig. 22", f"|y1''|max for I = {I} (m/s^2)",
                           (0.90, 1.21, 1.51)[i], a1[i], method,
                           f"the maximum is {a1[i]:.4g}; the paper's value is the acceleration at "
                           f"t = 0+, g0 I / m1^2 = {a0:.3g} (its own Fig. 21 gives 1.56 for I = 0.6)"))
        out.append(_number(f"fig22-a2-{I}", "Section 4.6.2, Fig. 22", f"|y2''|max for I = {I} (m/s^2)",
                           (0.031, 0.040, 0.049)[i], a2[i], method))
    ratio = y1 / y1[0] / (np.array([0.6, 0.8, 1.0]) / 0.6)
    out.append(_trend("fig22-proportional", "Section 4.6.2",
                      "displacements, velocities and accelerations are proportional to the impulse",
                      bool(np.max(np.abs(ratio - 1)) < 0.05),
                      f"|y1|max / I relative to I = 0.6: {_fmt(ratio)}", method,
                      explain_ok="nearly: the nonlinearity adds up to "
                      f"{100 * np.max(np.abs(ratio - 1)):.2g} % at I = 1.0"))
    dec = _impulse_metric("impulse", "decay_time")
    out.append(_trend("fig22-decay", "Section 4.6.2", "the decay time increases only slightly with I",
                      bool(_monotone(dec, True) and np.ptp(dec) < 0.05 * dec[0]),
                      f"decay times {_fmt(dec)} s", method))
    # 4.6.3 structural parameters
    for cid, param, qty, paper in (
            ("fig23-a1", "n", "max_abs_a1", (1.56, 1.04, 0.78)),
            ("fig23-a2", "n", "max_abs_a2", (0.0313, 0.021, 0.0156)),
            ("fig24-a1", "k", "max_abs_a1", (1.56, 1.77, 2.09)),
            ("fig24-a2", "k", "max_abs_a2", (0.0313, 0.035, 0.0416))):
        values = _impulse_metric(param, qty)
        label = {"max_abs_a1": "|y1''|max (m/s^2)", "max_abs_a2": "|y2''|max (m/s^2)"}[qty]
        for i, v in enumerate(STUDY_VALUES[param]):
            out.append(_number(f"{cid}-{v:g}", f"Section 4.6.3, Fig. {cid[3:5]}",
                               f"{label} for {param} = {v:g}", paper[i], values[i], method))
    trends = [
        ("n", "max_abs_y1", True, "a larger n raises the amplitudes"),
        ("n", "decay_time", True, "a larger n lengthens the decay time"),
        ("n", "max_abs_a2", False, "a larger n lowers the accelerations"),
        ("k", "max_abs_y1", False, "a larger k slightly lowers |y1|max"),
        ("k", "max_abs_a1", True, "a larger k raises the accelerations"),
        ("theta0", "max_abs_y1", False, "a larger theta0 lowers the amplitudes"),
        ("theta0", "decay_time", False, "a larger theta0 shortens the decay time"),
        ("theta0", "max_abs_a2", True, "a larger theta0 raises the accelerations"),
        ("l", "max_abs_y1", True, "a shorter rod lowers the amplitudes"),
        ("l", "max_abs_v2", True, "a shorter rod lowers the maximum velocity of m2"),
        ("l", "max_abs_a2", True, "a shorter rod lowers the accelerations"),
        ("l", "decay_time", True, "a shorter rod shortens the decay time"),
        ("c", "max_abs_y1", False, "a larger c lowers the amplitudes"),
        ("c", "max_abs_v2", False, "a larger c lowers the velocities"),
        ("c", "max_abs_a1", False, "a larger c lowers the accelerations"),
        ("c", "decay_time", False, "a larger c shortens the decay time"),
        ("m1", "max_abs_y1", False, "a larger m1 lowers the amplitude of m1"),
        ("m1", "max_abs_y2", True, "a larger m1 raises the amplitude of m2"),
        ("m1", "max_abs_a1", False, "a larger m1 lowers the acceleration of m1"),
        ("m1", "max_abs_a2", False, "a larger m1 lowers the acceleration of m2"),
        ("m2", "max_abs_y2", False, "a larger m2 lowers the amplitude of m2"),
        ("m2", "max_abs_a2", False, "a larger m2 lowers the acceleration of m2"),
        ("m2", "decay_time", False, "a larger m2 moderately shortens the decay time"),
    ]
    figs = {"n": 23, "k": 24, "theta0": 25, "l": 26, "c": 27, "m1": 28, "m2": 29}
    why = {("c", "max_abs_a1"): "the damping force is largest at the start: D(0) I / m1^2 = "
                                + _fmt([float(BIQS(REF.replace(c=c)).gammas[0]) * 0.6 / 4
                                        for c in STUDY_VALUES["c"]]) + " m/s^2 at t = 0+ for c = "
                                "0.2, 0.3, 0.4; it grows with c and, for c >= 0.3, sets the maximum",
           ("m2", "decay_time"): "the decay time grows slightly with m2 (the relative motion's "
                                 "mass m_eq = m1 m2 / (m1 + m2) grows)"}
    for param, qty, increasing, text in trends:
        values = _impulse_metric(param, qty)
        out.append(_trend(f"fig{figs[param]}-{param}-{qty}", f"Section 4.6.3-4.6.5, Fig. {figs[param]}",
                          text, _monotone(values, increasing),
                          f"{qty} = {_fmt(values)} for {param} = {_fmt(STUDY_VALUES[param])}", method,
                          why.get((param, qty), f"computed {qty} goes the other way (or is not "
                                                "monotone) over the studied values")))
    dec_k = _impulse_metric("k", "decay_time")
    out.append(_trend("fig24-k-decay", "Section 4.6.3, Fig. 24", "the decay time does not change with k",
                      bool(np.ptp(dec_k) < 0.05 * dec_k[0]), f"decay times {_fmt(dec_k)} s", method))
    a2_t = _impulse_metric("theta0", "max_abs_a2")
    out.append(_number("fig25-a2-ratio", "Section 4.6.3, Fig. 25",
                       "platform acceleration theta0 = pi/3 over pi/6 ('about three times')", 3.0,
                       a2_t[2] / a2_t[0], method, tol=0.1))
    return out


def _conclusions() -> list[Claim]:
    out = []
    method = "exact model, RK4 dt = 0.01 over 10 s"
    ref = _impulse_metric("n", "max_abs_a1")[0]
    smd = impulse_response(make_isolator(REF, "smd"), 0.6).metrics.max_abs_a1
    out.append(_number("conclusion-smd-10pct", "Section 5",
                       "the BIQS is superior to the SMD by about 10 % in acceleration (%)", 10.0,
                       100 * (smd / ref - 1), method, tol=0.05))
    # "maximum accelerations of various BIQS systems (theta0 = pi/6) is 40.8 mg"
    worst = 0.0
    where = ""
    for param in ("impulse", "n", "k", "l", "c", "m1", "m2"):
        a2 = _impulse_metric(param, "max_abs_a2_mg")
        if a2.max() > worst:
            worst, where = float(a2.max()), param
    out.append(_number("conclusion-40.8mg", "Section 5",
                       "maximum platform acceleration over the studied BIQS systems with "
                       "theta0 = pi/6 (mg)", 40.8, worst, method + "; all impulse studies but theta0",
                       f"the largest platform acceleration of the studies is {worst:.3g} mg (the "
                       f"{where} study); 40.8 mg = 0.400 m/s^2 matches none of the computed "
                       "platform or capture-mechanism maxima (|y1''|max is 60-250 mg)"))
    sens = {}
    for param in ("theta0", "n", "k"):
        a = _impulse_metric(param, "max_abs_a2")
        sens[param] = abs(math.log(a[-1] / a[0]))
    order = sorted(sens, key=sens.get, reverse=True)
    out.append(_trend("conclusion-sensitivity", "Section 5",
                      "theta0 is the most sensitive parameter, then n and k",
                      order == ["theta0", "n", "k"],
                      "|log| change of the platform acceleration over the studied values: "
                      + ", ".join(f"{p} {sens[p]:.3g}" for p in order), method))
    return out


def check_claims() -> list[Claim]:
    """Compute every claim (about 150 checks; a few seconds)."""
    return (_section_3_1() + _section_4_1() + _section_4_2() + _section_4_3_4_4()
            + _section_4_4_4_and_4_5() + _section_4_6() + _conclusions())


def convergence_note() -> str:
    """How far HB5 is from HB7 on the reference curve (evidence that N = 5 is converged)."""
    w = np.linspace(0.5, 30, 120)
    a5 = frf(REF, omega=w, order=5).amplitude_y1
    a7 = frf(REF, omega=w, order=7).amplitude_y1
    return (f"HB5 and HB7 differ by at most {np.max(np.abs(a5 / a7 - 1)):.1e} (relative) on A_y1 of "
            "the reference design over omega = 0.5..30")


def write_report(out: str | Path, claims: list[Claim] | None = None) -> tuple[Path, Path]:
    """Write ``claims.json`` and ``claims.md`` into ``out``."""
    claims = check_claims() if claims is None else claims
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    js = out / "claims.json"
    js.write_text(json.dumps([asdict(c) for c in claims], indent=2))
    reproduced = [c for c in claims if c.verdict == "reproduced"]
    differs = [c for c in claims if c.verdict == "differs"]
    lines = ["# The paper's claims, checked by computation", "",
             f"{len(claims)} claims: **{len(reproduced)} reproduced**, **{len(differs)} differ**. "
             f"Numbers: tolerance {100 * TOLERANCE:g} % unless stated. {convergence_note()}; "
             "HB values are HB5 of the exact model unless stated, the paper's HB1 (Taylor "
             "form) is given where it matters.", "",
             "## Claims that differ", "",
             "| id | where | quantity | paper | computed | rel. diff. | why |", "|---|---|---|---|---|---|---|"]
    for c in differs:
        lines.append(_row(c, why=True))
    lines += ["", "## Claims reproduced", "",
              "| id | where | quantity | paper | computed | rel. diff. | note |", "|---|---|---|---|---|---|---|"]
    for c in reproduced:
        lines.append(_row(c, why=True))
    md = out / "claims.md"
    md.write_text("\n".join(lines) + "\n")
    return js, md


def _row(c: Claim, why: bool) -> str:
    paper = "trend" if c.paper_value is None else f"{c.paper_value:.4g}"
    comp = c.computed_value if isinstance(c.computed_value, str) else f"{c.computed_value:.4g}"
    rel = "" if c.relative_difference is None else f"{100 * c.relative_difference:.2g} %"
    return table_row([c.id, c.where, c.quantity, paper, comp, rel, c.explanation])


def table_row(cells: list[str]) -> str:
    """One GFM table row; a ``|`` inside a cell is escaped (it would split the cell,
    even inside backticks)."""
    return "| " + " | ".join(str(cell).replace("|", r"\|") for cell in cells) + " |"
