"""``--help`` of the design flags: read from the concepts' declarations, per concept with
``--isolator NAME``, units as declared (``N/m``, never ``n/m``)."""

import re

import pytest

import biqs
from biqs.cli import main
from biqs.cli.concept_help import chosen_isolator

COMMANDS = ["impulse", "frf", "srs", "info", "random"]


def help_text(args, capsys) -> str:
    assert main([*args, "--help"]) == 0
    return " ".join(capsys.readouterr().out.split())      # unwrapped


def row(text: str, flag: str) -> str:
    """The help row of ``flag`` (up to the next flag's row)."""
    found = re.search(re.escape(flag) + r" (?:FLOAT|INTEGER) (.*?)(?= --[\w-]+(?:, --\w+)? "
                      r"(?:FLOAT|INTEGER|NAME=VALUE|EXPR|LO:HI|FILE|\[))", text)
    assert found, flag
    return found.group(1)


@pytest.mark.parametrize("command", COMMANDS)
@pytest.mark.parametrize("isolator", [None, "qzs", "geometric-damping", "polynomial", "smd"])
def test_units_are_written_as_declared(command, isolator, capsys):
    args = [command] + ([] if isolator is None else ["--isolator", isolator])
    text = help_text(args, capsys)
    assert "N/m" in text
    assert not re.search(r"\bn/m\b|\bn s/m\b", text)


def test_a_chosen_concept_lists_its_own_flags_and_defaults(capsys):
    text = help_text(["impulse", "--isolator", "qzs"], capsys)
    declared = {p.name: p for p in biqs.QZS.DESIGN_PARAMETERS}
    assert f"[{declared['kv'].default:g}]" in row(text, "--kv")
    assert f"({declared['kv'].units})" in row(text, "--kv")
    assert f"[{declared['Cd'].default:g}]" in row(text, "--Cd, --cd")   # the QZS's, not 0.1
    options = text.split("Not options of qzs")[0]
    for other in ("--theta0-deg FLOAT", "--n INTEGER", "--ch FLOAT", "--c0 FLOAT", "--form"):
        assert other not in options
    assert "--theta0-deg" in text.split("Not options of qzs")[1]


def test_the_isolator_may_follow_help(capsys):
    assert main(["frf", "--help", "--isolator=geometric-damping"]) == 0
    text = " ".join(capsys.readouterr().out.split())
    declared = {p.name: p for p in biqs.GeometricDamping.DESIGN_PARAMETERS}
    assert f"[{declared['lh'].default:g}]" in row(text, "--lh")
    assert "--kv FLOAT" not in text


def test_without_a_concept_each_flag_says_which_concepts_take_it(capsys):
    text = help_text(["frf"], capsys)
    assert "qzs only" in row(text, "--kv")
    assert "biqs, smd only" in row(text, "--n")
    k = row(text, "--k")
    for name in ("biqs", "smd", "geometric-damping"):
        assert name in k
    assert "qzs" not in k and "[" in k


def test_the_smd_marks_the_biqs_flags(capsys):
    text = help_text(["impulse", "--isolator", "smd"], capsys)
    assert "BIQS flag" in row(text, "--n") and "BIQS flag" not in row(text, "--k")


@pytest.mark.parametrize("args, found", [
    (["--isolator", "qzs"], "qzs"), (["--isolator=polynomial"], "polynomial"),
    (["--k", "3"], None), (["--isolator", "nonsense"], None), (["--", "--isolator", "qzs"], None),
])
def test_the_chosen_isolator_is_read_from_the_arguments(args, found):
    assert chosen_isolator(args) == found
