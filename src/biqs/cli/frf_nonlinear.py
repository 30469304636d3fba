"""``biqs frf --backbone`` and ``--fold-curve``: the nonlinear-mode extras of ``frf`` (issue 11).

:func:`extras` computes what the options ask for beside the frequency
response; :func:`extra_lines`, :func:`extra_json` and :func:`draw_extras` put
it into the text, the JSON and the figures of ``frf``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..analysis.backbone import Backbone, backbone
from ..analysis.fold_curve import FoldCurve, fold_curve
from ..analysis.frequency_response import FrequencyResponse
from ..models.base import Isolator
from .messages import CliError

__all__ = ["Extras", "force_range", "extras", "extra_lines", "extra_json", "draw_extras"]


@dataclass(frozen=True)
class Extras:
    """The backbone and the fold curve ``frf`` was asked for (None when not)."""

    backbone: Backbone | None
    fold_curve: FoldCurve | None


def force_range(text: str) -> tuple[float, float]:
    """``--fold-curve F_LO:F_HI``: two forces (checked by the library)."""
    parts = text.split(":")
    try:
        if len(parts) != 2:
            raise ValueError
        return float(parts[0]), float(parts[1])
    except ValueError:
        raise CliError(f"--fold-curve must be F_LO:F_HI (two forces), got {text!r}") from None


def extras(model: Isolator, curve: FrequencyResponse, harmonics: int | str, with_backbone: bool,
           fold_text: str | None, progress: bool | None = None) -> Extras:
    """The backbone (up to the linkage limit, or twice the curve's largest ``u`` for a model
    without one) and the fold curve over ``--fold-curve`` in the curve's frequency window."""
    bb = folds = None
    if with_backbone:
        lo, hi = model.bounds()
        amplitude_max = None
        if not (np.isfinite(lo) and np.isfinite(hi)):
            n = curve.coefficients.shape[1] // 2
            cu = curve.coefficients[:, :n] - curve.coefficients[:, n:]
            amplitude_max = 2.0 * float(np.max(np.hypot(cu[:, 1], cu[:, 2])))
        bb = backbone(model, amplitude_max, harmonics)
    if fold_text is not None:
        folds = fold_curve(model, force_range(fold_text),
                           (float(curve.omega.min()), float(curve.omega.max())), harmonics,
                           progress=progress)
    return Extras(bb, folds)


def extra_lines(found: Extras) -> list[str]:
    """The text lines of the extras."""
    lines: list[str] = []
    if found.backbone is not None:
        lines += found.backbone.summary_lines()
    if found.fold_curve is not None:
        lines += found.fold_curve.summary_lines()
    return lines


def extra_json(found: Extras) -> dict:
    """The JSON entries of the extras (``backbone``, ``fold_curve``; only those asked for)."""
    out = {}
    if found.backbone is not None:
        out["backbone"] = found.backbone.summary()
    if found.fold_curve is not None:
        out["fold_curve"] = found.fold_curve.summary()
    return out


def draw_extras(axes, found: Extras):
    """The backbone over the frequency-response panels; the fold curve's own figure (or None)."""
    from .. import plotting

    if found.backbone is not None:
        plotting.backbone_lines(axes, found.backbone)
    if found.fold_curve is None:
        return None
    return plotting.fold_curve_panel(found.fold_curve,
                                     title=f"folds in (ω, F), HB{found.fold_curve.harmonics}").figure
