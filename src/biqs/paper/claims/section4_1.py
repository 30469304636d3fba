"""Sections 4.1-4.2: the linear natural frequency (Eq. 22, Fig. 6) and the damping (Eq. 23, Fig. 7)."""

from __future__ import annotations

import math

import numpy as np

from ...models import BIQS, natural_frequencies
from ..values import REF, STUDY_VALUES
from .record import Checker, Claim, fmt, monotone

__all__ = ["claims"]


def claims(ck: Checker) -> list[Claim]:
    """Natural frequencies of the designs, their trends, and the trends of ``D(u)``."""
    out = []
    method = "Eq. (22) with a1 = k tan^2(theta0) / n^2"
    for cid, p in (("omega-ref", REF), ("omega-n3", REF.replace(n=3)),
                   ("omega-n4", REF.replace(n=4)),
                   ("omega-theta-pi4", REF.replace(theta0=math.pi / 4)),
                   ("omega-theta-pi3", REF.replace(theta0=math.pi / 3))):
        out.append(ck.number(cid, natural_frequencies(BIQS(p))[1], method))
    ks = np.linspace(500, 3000, 6)
    om_k = natural_frequencies(BIQS([REF.replace(k=k) for k in ks]))[1]
    out.append(ck.trend("omega-vs-k", monotone(om_k, True), fmt(om_k),
                        f"Eq. (22) over k = {ks[0]:g}..{ks[-1]:g}"))
    n_all = range(1, 8)
    om_n = natural_frequencies(BIQS([REF.replace(n=n) for n in n_all]))[1]
    out.append(ck.trend("omega-vs-n", monotone(om_n, False), fmt(om_n),
                        f"Eq. (22) over n = {n_all[0]}..{n_all[-1]}"))
    th = np.radians(np.linspace(5, 85, 17))
    om_t = natural_frequencies(BIQS([REF.replace(theta0=t) for t in th]))[1]
    out.append(ck.trend("omega-vs-theta", monotone(om_t, True), fmt(om_t[::4]),
                        "Eq. (22) over 5..85 deg"))
    # "almost linearly for theta0 < 57.3 deg": Omega is proportional to tan(theta0)
    t_lin = np.radians(np.linspace(1, 57.3, 200))
    om_lin = natural_frequencies(BIQS([REF.replace(theta0=t) for t in t_lin]))[1]
    deviation = float(np.max(np.abs(om_lin / (om_lin[0] / t_lin[0] * t_lin) - 1)))
    out.append(ck.trend("omega-linear-in-theta", deviation < 0.1,
                        f"Omega / (its initial slope x theta0) - 1 reaches {100 * deviation:.0f} % "
                        "at 57.3 deg",
                        "Eq. (22): Omega = tan(theta0) (k (m1 + m2) / (n^2 m1 m2))^(1/2)",
                        "Omega is exactly proportional to tan(theta0), which departs from a "
                        f"straight line by {100 * deviation:.0f} % at 57.3 deg (1 rad): not almost "
                        "linear"))
    om_l = natural_frequencies(BIQS([REF.replace(l=v) for v in (0.05, 0.2, 0.5)]))[1]
    out.append(ck.trend("omega-vs-l", np.ptp(om_l) < 1e-12 * om_l[0], fmt(om_l), "Eq. (22)"))
    u = np.linspace(-0.1, 0.1, 201)
    centre = int(np.argmin(np.abs(u)))
    for name, increasing in (("n", False), ("theta0", True), ("l", False)):
        d = np.array([BIQS(REF.replace(**{name: v})).damping(u) for v in STUDY_VALUES[name]])
        steps = np.diff(d, axis=0)
        out.append(ck.trend(f"damping-vs-{name}", np.all(steps > 0 if increasing else steps < 0),
                            f"D(0) = {fmt(d[:, centre])} for {name} = {fmt(STUDY_VALUES[name])}",
                            "Eq. (23) on y1 in [-0.1, 0.1], y2 = 0"))
    return out
