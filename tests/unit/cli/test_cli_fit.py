"""``biqs fit``: the files it writes, a fitted design every command reads, bad input in one line."""

from __future__ import annotations

import json
import math
import tomllib
from pathlib import Path

import numpy as np
import pytest

from biqs.cli.design import build_design
from tests.unit.cli.test_cli import run
from tests.unit.identify.synthetic import biqs_force, impulse_history

OUT = ("fit.json", "fitted.toml", "residuals.csv", "fit.png", "rfs.png")


@pytest.fixture(scope="module")
def record(tmp_path_factory) -> Path:
    """An impact test of a BIQS with k = 1100 (DOP853 of the force written in the test)."""
    t = np.arange(-0.05, 4.0, 0.004)
    truth = impulse_history(biqs_force(1100.0, 0.2, 0.1), t, 0.6)
    rng = np.random.default_rng(3)
    a1 = truth["a1"] + 0.02 * rng.standard_normal(t.size)
    u = truth["u"] + 5e-5 * rng.standard_normal(t.size)
    path = tmp_path_factory.mktemp("fit") / "impact.csv"
    np.savetxt(path, np.c_[t, a1, u], delimiter=",", header="t,a1,u", comments="")
    return path


def test_fit_writes_its_files_and_the_fitted_design_runs(record, tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    code, out, err = run(["fit", str(record), "--free", "k", "--impulse", "0.6", "--out", "res",
                          "--multistart", "8"], capsys)
    assert code == 0, err
    assert sorted(p.name for p in (tmp_path / "res").iterdir()) == sorted(OUT)
    document = json.loads((tmp_path / "res" / "fit.json").read_text())
    k = document["parameters"]["k"]
    assert k["ci95"][0] < 1100.0 < k["ci95"][1] and document["status"] == "ok"
    assert document["correlation"] == [[1.0]]
    rows = (tmp_path / "res" / "residuals.csv").read_text().splitlines()
    assert rows[0] == "record,channel,x,measured,model,residual,weighted"
    assert len(rows) == 1 + 2 * 1013
    assert "k " in out and "wrote" in out
    assert "ok (converged: " in out and "ftol" not in out + json.dumps(document)
    assert "m/s2 (smoother)" in out                     # the units of biqs.quantities
    fitted = tomllib.loads((tmp_path / "res" / "fitted.toml").read_text())
    assert fitted["isolator"] == "biqs" and fitted["form"] == "exact"
    assert fitted["theta0_deg"] == 30.0                 # the start's angle (fixed), not 29.99..
    back = build_design(str(tmp_path / "res" / "fitted.toml"), None, None)
    design = document["design"]
    assert back.isolator == "biqs" and back.values["k"] == k["value"]
    assert back.values["theta0"] == pytest.approx(math.radians(design["theta0_deg"]), rel=1e-15)
    assert {n: back.values[n] for n in design if n not in ("isolator", "form", "theta0_deg")} \
        == {n: v for n, v in design.items() if n not in ("isolator", "form", "theta0_deg")}
    code, out, err = run(["impulse", "--config", "res/fitted.toml", "--t-end", "2"], capsys)
    assert code == 0, err
    code, again, _ = run(["impulse", "--k", repr(k["value"]), "--t-end", "2"], capsys)
    assert out == again                         # the fitted design is the design file's
    code, out, err = run(["fit", str(record), "--free", "k", "--impulse", "0.6", "--out", "res"],
                         capsys)
    assert code == 2 and "--overwrite" in err


@pytest.mark.parametrize("args, words", [
    (["--free", "kv", "--impulse", "0.6"], "unknown free parameter 'kv'"),
    (["--free", "k"], "give one load"),
    (["--free", "k", "--impulse", "0.6,1.2"], "--impulse gives 2 values for 1 record"),
    (["--free", "k", "--impulse", "0.6", "--bounds", "k=1"], "--bounds takes NAME=LOW:HIGH"),
    (["--free", "k", "--impulse", "0.6", "--force", "2"], "--force A is the amplitude"),
    (["--free", "k", "--impulse", "0.6", "--multistart", "-1"], "--multistart must be >= 0"),
    (["--free", "k", "--impulse", "0.6", "--noise", "a2=0.01"],
     "--noise a2=0.01: no record has a channel a2 (the channels of the record: "),
    (["--free", "k", "--impulse", "0.6", "--noise", "t=0.01"], "no record has a channel t"),
])
def test_bad_input_is_one_line_and_writes_nothing(record, tmp_path, capsys, monkeypatch, args,
                                                  words):
    monkeypatch.chdir(tmp_path)
    code, out, err = run(["fit", str(record), *args, "--out", "res"], capsys)
    assert code == 2 and err.startswith("biqs: error: ") and err.count("\n") == 1
    assert words in err
    assert not (tmp_path / "res").exists()


def test_a_record_with_nan_is_refused_naming_its_row(tmp_path, capsys):
    bad = tmp_path / "bad.csv"
    bad.write_text("t,a1\n0,1\n0.1,nan\n")
    code, out, err = run(["fit", str(bad), "--free", "k", "--impulse", "0.6", "--out",
                          str(tmp_path / "res")], capsys)
    assert code == 2 and "row 3: a1 = 'nan' is not a finite number" in err


def test_a_design_file_given_as_a_record_says_what_a_record_is(tmp_path, capsys):
    design = tmp_path / "fitted.toml"
    design.write_text('# a design\nisolator = "biqs"\nk = 1100.0\n')
    code, out, err = run(["fit", str(design), "--free", "k", "--impulse", "0.6", "--out",
                          str(tmp_path / "res")], capsys)
    assert code == 2 and err.count("\n") == 1
    assert f"record {design}: it looks like a TOML design file, not a record: a record is a " \
        "CSV file whose header row names its columns" in err
    assert not (tmp_path / "res").exists()


@pytest.mark.parametrize("flag, bar", [("--progress", True), ("--no-progress", False)])
def test_fit_shows_or_hides_its_progress_bar(record, tmp_path, capsys, flag, bar):
    code, out, err = run(["fit", str(record), "--free", "k", "--impulse", "0.6", "--multistart",
                          "0", "--starts", "1", "--out", str(tmp_path / "res"), flag], capsys)
    assert code == 0, err
    assert ("fit: " in err and "design" in err) is bar


def test_a_noise_level_is_checked_against_the_header_the_record_reader_reads(record, tmp_path,
                                                                              capsys):
    indented = tmp_path / "indented.csv"
    indented.write_text("  # an impact test, its comment indented\n" + record.read_text())
    code, out, err = run(["fit", str(indented), "--free", "k", "--impulse", "0.6", "--noise",
                          "a1=0.02", "--multistart", "0", "--starts", "1", "--out",
                          str(tmp_path / "res")], capsys)
    assert code == 0, err
    assert "a1 noise 0.02 m/s2 (given)" in out


def test_a_fit_on_its_bound_says_so_in_the_summary_and_the_fitted_design(record, tmp_path,
                                                                          capsys):
    code, out, err = run(["fit", str(record), "--free", "k", "--impulse", "0.6", "--bounds",
                          "k=1200:3000", "--multistart", "0", "--starts", "1", "--out",
                          str(tmp_path / "res")], capsys)        # the truth: k = 1100
    assert code == 0, err
    assert "(1,013 samples of 2 channels): not converged (the search ended with k on its " \
        "lower bound" in out
    head = (tmp_path / "res" / "fitted.toml").read_text().splitlines()[0]
    assert "(not converged: the search ended with k on its lower bound" in head
    assert json.loads((tmp_path / "res" / "fit.json").read_text())["status"] == "not converged"
