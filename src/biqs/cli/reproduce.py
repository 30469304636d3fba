"""``biqs reproduce``: the paper's figures and the claims report."""

from __future__ import annotations

from pathlib import Path

import click

from .messages import CliError, handle_errors

__all__ = ["reproduce", "figure_list"]


def figure_list(text: str | None) -> list[int] | None:
    """``5,8,19-29`` as figure numbers; None (all figures) for None."""
    if text is None:
        return None
    numbers = []
    for part in text.split(","):
        part = part.strip()
        try:
            if "-" in part:
                lo, hi = (int(x) for x in part.split("-"))
                numbers += list(range(lo, hi + 1))
            elif part:
                numbers.append(int(part))
        except ValueError:
            raise CliError(f"--figures must be numbers or ranges like 5,8,19-29, got {text!r}") from None
    return numbers


@click.command()
@click.option("--out", "out", type=click.Path(file_okay=False), default="results", show_default=True,
              help="Folder for figNN.png, data/ and the claims report.")
@click.option("--figures", "figures", help="Figures to make, e.g. 5,8,19-29 (default: all).")
@click.option("--quick", is_flag=True, help="Low resolution (for a fast look; not the paper's).")
@click.option("--no-progress", is_flag=True, help="Do not show a progress bar.")
@click.option("--claims/--no-claims", default=None,
              help="Write the claims report (default: when all figures are made).")
@handle_errors
def reproduce(out: str, figures: str | None, quick: bool, no_progress: bool,
              claims: bool | None) -> None:
    """Reproduce the paper's figures (PNG + CSV) and the claims report under OUT."""
    from ..paper import reproduce as run

    summary = run(out, figure_list(figures), quick=quick, progress=not no_progress, claims=claims)
    total = sum(item["seconds"] for item in summary.values())
    for number, item in summary.items():
        name = "claims " if number == 0 else f"Fig. {number:2d}"
        click.echo(f"{name}  {item['seconds']:6.2f} s  {item['png']}")
    count = sum(1 for number in summary if number)
    click.echo(f"{count} figures in {total:.1f} s; data in {Path(out) / 'data'}")
