"""``biqs info``: the design's Taylor coefficients, natural frequencies and valid range.

For another concept than the BIQS (``--isolator``): its parameters, the linear
stiffness and damping at rest, the natural frequencies of the linearisation
(Eq. 21) and its valid range of ``u``.

``--json`` prints standard JSON: an unbounded end of the valid range (a
concept without a stroke limit, such as the SMD or a polynomial) is ``null``.
"""

from __future__ import annotations

import math
from typing import Any

import click

from ..models import BIQS, natural_frequencies, true_alpha4
from ..models.concept_spec import Concept
from ..models.concepts import CONCEPTS
from .messages import fmt, handle_errors
from .output import json_text
from .design import build_design
from .options import ConceptCommand, params_options

__all__ = ["info"]


def _ends(lo: float, hi: float) -> list[float | None]:
    """The valid range of ``u`` for JSON: a finite end as a number, an unbounded one as None."""
    return [float(x) if math.isfinite(x) else None for x in (lo, hi)]


def _echo_json(data: dict[str, Any]) -> None:
    """``data`` as standard JSON (``allow_nan=False``: no ``Infinity`` or ``NaN``)."""
    click.echo(json_text(data))


def _concept_info(design, as_json: bool) -> None:
    """``biqs info`` of a concept other than the BIQS."""
    model = design.model
    om1, om2 = natural_frequencies(model)
    lo, hi = model.bounds()
    data = {"isolator": design.isolator, "params": design.as_dict(),
            "linear_stiffness": float(model.linear_stiffness),
            "natural_frequencies": [om1, om2], "u_range": _ends(lo, hi)}
    if design.concept.equivalent:         # params is the BIQS design; the model is its SMD
        data["equivalent_of"] = data.pop("params")
        data["params"] = {name: float(getattr(model, name))
                          for name in Concept("smd", equivalent=False).names}
    if as_json:
        _echo_json(data)
        return
    text = ", ".join(f"{k}={fmt(v)}" for k, v in data["params"].items())
    if "equivalent_of" in data:
        text += " (the equivalent of the BIQS design " + ", ".join(
            f"{k}={fmt(v)}" for k, v in data["equivalent_of"].items()) + ")"
    click.echo(f"{design.isolator} design: {text}")
    click.echo(f"linear stiffness at rest: {fmt(data['linear_stiffness'])} N/m")
    click.echo(f"natural frequencies (Eq. 21): Omega1 = {fmt(om1)}, Omega2 = {fmt(om2)} rad/s")
    click.echo(f"valid range of u = y1 - y2: {fmt(lo)} < u < {fmt(hi)} m")


@click.command(cls=ConceptCommand)
@params_options
@click.option("--isolator", type=click.Choice(list(CONCEPTS)), default=None,
              help="The isolator concept (its parameters are the PARAMS flags); the BIQS by "
                   "default.")
@click.option("--json", "as_json", is_flag=True,
              help="Print JSON (an unbounded end of the valid range of u is null).")
@handle_errors
def info(config: str | None, isolator: str | None, as_json: bool, **flags: Any) -> None:
    """Taylor coefficients, natural frequencies and the valid range of u."""
    design = build_design(config, isolator, None, **flags)
    if design.isolator != "biqs":
        _concept_info(design, as_json)
        return
    p = design.params
    iso = BIQS(p)
    om1, om2 = natural_frequencies(iso)
    data = {
        "params": p.as_dict() | {"theta0_deg": p.theta0_deg},
        "gammas": [float(g) for g in iso.gammas],
        "alphas": [float(a) for a in iso.alphas],
        "alpha4_exact": float(true_alpha4(p.n, p.theta0, p.l, p.k)),
        "natural_frequencies": [om1, om2],
        "natural_frequencies_hz": [om1 / (2 * math.pi), om2 / (2 * math.pi)],
        "u_range": _ends(iso.u_min, iso.u_max),
        "smd_equivalent": {"k": float(iso.alphas[0]), "Cd": float(iso.gammas[0])},
    }
    if as_json:
        _echo_json(data)
        return
    click.echo("BIQS design: " + ", ".join(f"{k}={fmt(v)}" for k, v in p.as_dict().items())
               + f" (theta0 = {fmt(p.theta0_deg)} deg)")
    click.echo("damping  g0..g3 (Eq. 24): " + "  ".join(fmt(g) for g in data["gammas"]))
    click.echo("stiffness a1..a4 (Eq. 20): " + "  ".join(fmt(a) for a in data["alphas"])
               + f"   (exact a4 = {fmt(data['alpha4_exact'])})")
    click.echo(f"natural frequencies (Eq. 22): Omega1 = {fmt(om1)} rad/s, Omega2 = {fmt(om2)} "
               f"rad/s ({fmt(om2 / (2 * math.pi))} Hz)")
    click.echo(f"valid range of u = y1 - y2: {fmt(iso.u_min)} < u < {fmt(iso.u_max)} m")
    click.echo(f"equivalent SMD: k = {fmt(iso.alphas[0])} N/m, Cd = {fmt(iso.gammas[0])} N s/m")
