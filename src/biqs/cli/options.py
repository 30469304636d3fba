"""Options shared by the commands, and the design they describe.

The PARAMS flags (and ``--config FILE``) give the design: the concept's
defaults (for the BIQS the paper's reference values) first, then the TOML
file, then the flags (:mod:`biqs.cli.design`).  ``--isolator`` and ``--form``
choose the model, ``--json/--csv/--plot`` the outputs.
"""

from __future__ import annotations

from typing import Callable

import click

from ..models import FORMS
from ..models.concepts import CONCEPTS
from .concept_help import ConceptCommand, design_option
from .design import concept_options

__all__ = ["ConceptCommand", "PARAM_KEYS", "params_options", "model_options", "output_options",
           "overwrite_option"]

#: Config-file keys and flags, mapped to Params fields.
PARAM_KEYS = {"m1": "m1", "m2": "m2", "k": "k", "n": "n", "theta0_deg": "theta0",
              "l": "l", "c": "c", "Cd": "Cd", "kb": "kb", "inerter": "inerter"}


def params_options(func: Callable) -> Callable:
    """The PARAMS flags shared by every command."""
    opts = [
        click.option("--config", "config", type=click.Path(dir_okay=False),
                     help="A design file (TOML): isolator, form, u_range, [custom] force and the "
                          "concept's parameters, e.g. " + ", ".join(PARAM_KEYS)
                          + " (flags override it)."),
        *(design_option(dest, int if dest == "n" else float) for dest in PARAM_KEYS),
    ]
    func = concept_options(func)
    for opt in reversed(opts):
        func = opt(func)
    return func


def model_options(func: Callable) -> Callable:
    """``--isolator`` and ``--form``, shared by the analysis commands."""
    func = click.option("--form", type=click.Choice(FORMS), default=None,
                        help="BIQS model: exact Eqs. (13)-(14) or a Taylor form "
                             f"(not with --isolator smd).  [default: {FORMS[0]}]")(func)
    return click.option("--isolator", type=click.Choice(list(CONCEPTS)), default=None,
                        help="The isolator concept (its parameters are the PARAMS flags): the "
                             "BIQS (default), an SMD (of a BIQS design: its equivalent SMD), "
                             "qzs, geometric-damping, polynomial, or custom (--force-law).  With "
                             "--help, the help of that concept's flags alone.")(func)


def overwrite_option(func: Callable) -> Callable:
    """``--overwrite``: allow replacing existing output files (see :mod:`biqs.cli.output`)."""
    return click.option("--overwrite", is_flag=True,
                        help="Replace output files that exist (refused otherwise).")(func)


def output_options(json_help: str, csv_help: str, plot_help: str) -> Callable:
    """``--json``, ``--csv FILE|-``, ``--plot FILE`` and ``--overwrite`` (command-specific help)."""
    def decorate(func: Callable) -> Callable:
        func = overwrite_option(func)
        func = click.option("--plot", "plot_path", type=click.Path(dir_okay=False),
                            help=plot_help)(func)
        func = click.option("--csv", "csv_path", type=click.Path(dir_okay=False, allow_dash=True),
                            help=csv_help + " '-' writes it to standard output (alone).")(func)
        return click.option("--json", "as_json", is_flag=True, help=json_help)(func)
    return decorate
