"""The help of the design flags, read from the concepts' declared parameters.

Every design flag (``--m1 --k --n --theta0-deg ... --kv --ko --l0 ...``) is
documented from the :class:`~biqs.models.parameters.Parameter` declarations of
the concepts of :data:`~biqs.models.concepts.CONCEPTS` (its description, units,
default), never from text of its own.  ``biqs COMMAND --help`` lists every flag
with the concepts that take it (and each concept's default where they differ);
``biqs COMMAND --isolator NAME --help`` lists only that concept's flags, with
its own defaults (:class:`ConceptCommand`).
"""

from __future__ import annotations

from functools import lru_cache
from typing import Any

import click

from ..models.concepts import CONCEPTS, concept_class
from ..models.parameters import Parameter

__all__ = ["DESIGN_FLAGS", "ConceptCommand", "concept_parameters", "design_option",
           "flag_help", "concept_flag_help", "chosen_isolator"]

#: The design flags, by option destination: the flags of the concepts' declared parameters
#: (``theta0`` in degrees, as ``--theta0-deg``).
DESIGN_FLAGS = {"m1": "--m1", "m2": "--m2", "k": "--k", "n": "--n", "theta0_deg": "--theta0-deg",
                "l": "--l", "c": "--c", "Cd": "--cd", "kb": "--kb", "inerter": "--inerter",
                "kv": "--kv", "ko": "--ko", "l0": "--l0", "a": "--a", "ch": "--ch",
                "lh": "--lh", "c0": "--c0", "k1": "--k1"}
#: The options of one concept alone, by destination: the BIQS form, the custom force.
CONCEPT_ONLY = {"form": "biqs", "force_law": "custom"}
#: The ``ctx.meta`` key of the concept named by ``--isolator`` on the command line.
META_KEY = "biqs.isolator"


@lru_cache(maxsize=None)
def concept_parameters(isolator: str) -> tuple[Parameter, ...]:
    """The parameters the flags give for ``isolator``: for ``"smd"`` its own, then the BIQS
    ones it also takes (a BIQS design, whose equivalent SMD it is)."""
    own = _declared(isolator)
    if isolator != "smd":
        return own
    names = {p.name for p in own}
    return own + tuple(p for p in _declared("biqs") if p.name not in names)


def _declared(isolator: str) -> tuple[Parameter, ...]:
    """The parameters ``isolator`` declares without options (a custom force's: the masses')."""
    return concept_class(isolator).design_parameters(())


def _parameter(parameters: tuple[Parameter, ...], flag: str) -> tuple[Parameter, str, float] | None:
    """The parameter of ``flag`` among ``parameters``, with the flag's units and default
    (an alias's: ``--theta0-deg`` in deg)."""
    for p in parameters:
        if flag == p.flag:
            return p, p.units, p.default
        for alias in p.aliases:
            if flag == "--" + alias.name.lower().replace("_", "-"):
                default = None if p.default is None else p.default / alias.scale
                return p, alias.units, default
    return None


def _describe(p: Parameter, units: str) -> str:
    unit = "" if units in ("", "1") else f" ({units})"
    return f"{p.description[0].upper()}{p.description[1:]}, {p.name}{unit}"


def _default(value: float | None) -> str:
    return "required" if value is None else f"{value:.4g}"


def flag_help(flag: str) -> str:
    """The help of ``flag`` for every concept: what it is, which concepts take it, their
    defaults (one value when they agree)."""
    found = {name: hit for name in CONCEPTS
             if (hit := _parameter(concept_parameters(name), flag)) is not None}
    first, units, _ = next(iter(found.values()))
    defaults = {name: _default(d) for name, (_, _, d) in found.items()}
    if len({p.description for p, _, _ in found.values()}) > 1:   # e.g. k: a BIQS layer's spring
        unit = "" if units in ("", "1") else f" ({units})"
        each = ", ".join(f"{name} {value}" for name, value in defaults.items())
        return (f"{first.name}{unit} of {', '.join(found)}, for each its own (--isolator NAME "
                f"--help) [{each}].")
    if set(found) == set(CONCEPTS) and len(set(defaults.values())) == 1:
        return f"{_describe(first, units)}; every concept [{next(iter(defaults.values()))}]."
    if len(set(defaults.values())) == 1:
        return (f"{_describe(first, units)}; {', '.join(found)} only "
                f"[{next(iter(defaults.values()))}].")
    each = ", ".join(f"{name} {value}" for name, value in defaults.items())
    return f"{_describe(first, units)}; {', '.join(found)} only [{each}]."


def concept_flag_help(isolator: str, flag: str) -> str | None:
    """The help of ``flag`` for ``isolator`` alone (None: not one of its parameters)."""
    hit = _parameter(concept_parameters(isolator), flag)
    if hit is None:
        return None
    p, units, default = hit
    text = f"{_describe(p, units)} [{_default(default)}]."
    if isolator == "smd" and _parameter(_declared("smd"), flag) is None:
        text += (" A BIQS flag: with one, the SMD is the equivalent of that BIQS design "
                 "(and --k, --Cd are the BIQS's).")
    return text


def design_option(dest: str, kind: type = float) -> Any:
    """The click option of the design flag of ``dest`` (:data:`DESIGN_FLAGS`)."""
    flag = DESIGN_FLAGS[dest]
    names = ("--Cd", "--cd") if dest == "Cd" else (flag,)
    return click.option(*names, dest, type=kind, default=None, help=flag_help(flag))


def chosen_isolator(args: list[str]) -> str | None:
    """The concept ``--isolator NAME`` (or ``--isolator=NAME``) names in ``args``, if any."""
    for i, arg in enumerate(args):
        if arg == "--":
            break
        if arg.startswith("--isolator="):
            value = arg.partition("=")[2]
        elif arg == "--isolator" and i + 1 < len(args):
            value = args[i + 1]
        else:
            continue
        return value if value in CONCEPTS else None
    return None


class ConceptCommand(click.Command):
    """A command whose ``--help`` with ``--isolator NAME`` documents that concept's flags.

    The design flags of other concepts are left out, and each flag of the
    concept is described by its declaration with the concept's own default.
    """

    def parse_args(self, ctx: click.Context, args: list[str]) -> list[str]:
        """Note the ``--isolator`` of ``args`` (for the help), then parse them as click does."""
        ctx.meta[META_KEY] = chosen_isolator(args)
        return super().parse_args(ctx, args)

    def format_options(self, ctx: click.Context, formatter: click.HelpFormatter) -> None:
        isolator = ctx.meta.get(META_KEY)
        if isolator is None:
            return super().format_options(ctx, formatter)
        rows, left_out = [], []
        for param in self.get_params(ctx):
            record = param.get_help_record(ctx)
            if record is None:
                continue
            only = CONCEPT_ONLY.get(param.name)
            if only is not None and isolator != only:
                left_out.append(record[0].split(" ")[0])
                continue
            if param.name in DESIGN_FLAGS:
                text = concept_flag_help(isolator, DESIGN_FLAGS[param.name])
                if text is None:
                    left_out.append(DESIGN_FLAGS[param.name])
                    continue
                record = (record[0], text)
            rows.append(record)
        with formatter.section(f"Options (--isolator {isolator})"):
            formatter.write_dl(rows)
        if left_out:
            formatter.write_paragraph()
            formatter.write_text(f"Not options of {isolator} (left out): "
                                 f"{' '.join(left_out)}.  Without --isolator, --help lists "
                                 "every concept's flags.")
