"""Section 3.1: accuracy of the Taylor forms of ``1/r^2`` and ``1/r`` (Fig. 5)."""

from __future__ import annotations

import numpy as np

from ..frf_figures import taylor_relative_error
from .record import Checker, Claim, fmt

__all__ = ["claims"]


def claims(ck: Checker) -> list[Claim]:
    """The maximum relative errors of the Taylor forms on the paper's domain."""
    Y1, Y2, _ = taylor_relative_error(1)
    corner = float(np.max(np.abs(Y1 - Y2)))
    err = {k: 100 * float(np.max(np.abs(taylor_relative_error(k)[2]))) for k in (1, 2, 3)}
    g3 = 100 * float(np.max(np.abs(taylor_relative_error(3, "g")[2])))
    # the largest |u| for which the third-order error stays below the paper's bound
    bound = ck.paper("taylor-f3-max-error")
    u = np.linspace(0, 0.12, 1201)
    _, _, e_line = taylor_relative_error(3, y1=u, y2=np.array([0.0]))
    reach = float(u[np.abs(e_line[0]) <= bound / 100].max())
    domain = "y1 in [-0.1, 0.1], y2 in [-0.02, 0.02]"
    out = [ck.number("taylor-f3-max-error", err[3], f"direct evaluation on {domain}",
                     f"the error is largest at the corners where |u| = |y1 - y2| = {corner:.3g}; "
                     f"the paper's {bound:g} % holds only for |u| <= {reach:.3f} (computed on "
                     "y2 = 0). The coefficients themselves are right: they equal the exact "
                     "derivatives.")]
    p1, p2 = ck.paper("taylor-f1-max-error"), ck.paper("taylor-f2-max-error")
    for order in (1, 2):
        out.append(ck.number(f"taylor-f{order}-max-error", err[order],
                             "direct evaluation on the paper's domain",
                             f"computed errors fall with the order ({fmt([err[1], err[2], err[3]])} "
                             f"% for orders 1, 2, 3); the paper's {p2:g} % for order 2 exceeds its "
                             f"own {p1:g} % for order 1, which a Taylor series on this domain "
                             "cannot do"))
    paper_g3 = ck.paper("taylor-g3-max-error")
    out.append(ck.number("taylor-g3-max-error", g3, "direct evaluation on the paper's domain",
                         f"computed {g3:.3g} %: {g3 / paper_g3:.2g} times the paper's bound on the "
                         "stated domain"))
    return out
