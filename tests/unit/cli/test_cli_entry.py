"""``python -m biqs`` and the one-line warning format, run as a user would (subprocess)."""

import json
import subprocess
import sys

import pytest

import biqs


def _run(*args):
    return subprocess.run([sys.executable, "-m", "biqs", *args], capture_output=True, text=True,
                          timeout=300)


def test_python_m_biqs_runs_the_cli():
    r = _run("--version")
    assert r.returncode == 0 and biqs.__version__ in r.stdout
    r = _run("info", "--n", "3")
    assert r.returncode == 0 and "Omega2 = 4.76095" in r.stdout
    r = _run("impulse", "--n", "0")
    assert r.returncode == 2 and r.stderr.startswith("biqs: error: ")


def test_a_warning_prints_as_one_line():
    r = _run("impulse", "--dt", "0.2")
    assert r.returncode == 0
    assert r.stderr.startswith("biqs: warning: dt = 0.2 gives only 4.4 RK4 steps")
    assert r.stderr.count("\n") == 1
    assert "StepSizeWarning" not in r.stderr and ".py:" not in r.stderr


def test_json_text_writes_what_is_not_a_finite_number_as_null():
    import numpy as np
    from biqs.cli.output import json_text
    text = json_text({"a": float("nan"), "b": [np.inf, np.float64(-np.inf), 1.5],
                      "c": np.array([np.nan, 2.0]), "n": np.int64(3)})
    assert json.loads(text, parse_constant=lambda c: pytest.fail(c)) == {
        "a": None, "b": [None, None, 1.5], "c": [None, 2.0], "n": 3}
