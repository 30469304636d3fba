"""The README's examples run and print what they say (a doctest of README.md)."""

import doctest
from pathlib import Path

README = Path(__file__).resolve().parents[2] / "README.md"


def test_readme_examples_run_as_written():
    failures, tried = doctest.testfile(str(README), module_relative=False,
                                       optionflags=doctest.NORMALIZE_WHITESPACE)
    assert tried >= 10 and failures == 0
