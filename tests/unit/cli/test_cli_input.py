"""Input the CLI used to accept silently or report badly (defect 9)."""

import numpy as np
import pytest

from tests.unit.cli.test_cli import run


@pytest.mark.parametrize("args,pattern", [
    (["reproduce", "--figures", "5-3"], "--figures range 5-3 is empty"),
    (["reproduce", "--figures", ""], "--figures must be numbers or ranges"),
    (["reproduce", "--figures", "5,,8"], "--figures must be numbers or ranges"),
    (["reproduce", "--figures", "5-"], "--figures must be numbers or ranges"),
    (["frf", "--omega", "0,1"], "omega must be finite and > 0, got 0.0 at index 0"),
    (["frf", "--omega", "1,2,3", "--strategy", "continuation"], "would ignore the 1 value(s)"),
    (["frf", "--isolator", "smd", "--form", "taylor"], "--form taylor applies to the BIQS only"),
    (["impulse", "--isolator", "smd", "--form", "exact"], "--form exact applies to the BIQS only"),
    (["frf", "--isolator", "smd", "--compare-smd"], "nothing to compare"),
    (["frf", "--rk4-points", "5000", "--omega", "0.3:30:5"],
     "use fewer --rk4-points or a higher lowest --omega"),
])
def test_bad_input_is_an_error(args, pattern, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    code, out, err = run(args, capsys)
    assert code == 2, out
    assert err.startswith("biqs: error: ") and err.count("\n") == 1 and pattern in err
    assert "np.float64" not in err
    assert "larger dt" not in err and "fewer designs" not in err    # options frf does not have
    assert list(tmp_path.iterdir()) == []          # nothing written


def test_smd_without_form_still_runs(capsys):
    code, out, err = run(["impulse", "--isolator", "smd", "--t-end", "1"], capsys)
    assert code == 0 and "max_abs_a1" in out
    assert err.startswith("biqs: warning: the response has not decayed") and err.count("\n") == 1


def test_continuation_with_two_values_or_a_range(capsys):
    code, out, err = run(["frf", "--c", "0.02", "--cd", "0", "--omega", "8,5", "--force", "0.5",
                          "--harmonics", "3", "--strategy", "continuation"], capsys)
    assert code == 0, err
    assert out.count("fold (") == 2


def test_csv_dash_writes_the_table_to_stdout(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    code, out, err = run(["impulse", "--t-end", "1", "--csv", "-"], capsys)
    assert code == 0, err
    assert not (tmp_path / "-").exists()
    lines = out.splitlines()
    assert lines[0] == "t,y1,y2,v1,v2,a1,a2,y1_vibration,y2_vibration,a1_mg,a2_mg"
    assert len(lines) == 202                          # 1 s in steps of 0.005 s, and the header
    assert np.loadtxt(lines[1:], delimiter=",").shape == (201, 11)
    code, _, err = run(["impulse", "--csv", "-", "--json"], capsys)
    assert code == 2 and "both write to standard output" in err
    code, _, err = run(["frf", "--csv", "-", "--rk4-points", "3"], capsys)
    assert code == 2 and "give --csv a file name" in err


def test_binary_config_error_names_the_file(tmp_path, capsys):
    cfg = tmp_path / "design.toml"
    cfg.write_bytes(b"\x89PNG\r\n\x1a\n\x00\xff")
    code, _, err = run(["info", "--config", str(cfg)], capsys)
    assert code == 2 and err.count("\n") == 1
    assert f"config file {cfg} is not TOML text" in err


@pytest.mark.parametrize("text, words", [
    ('k = "abc"\n', "k in config file {} must be a finite number (k > 0), got 'abc'"),
    ('isolator = "smd"\nk = "abc"\n', "k in config file {} must be a finite number (k > 0), got 'abc'"),
    ('isolator = "polynomial"\nk3 = "abc"\n', "k3 in config file {} must be a finite number, got 'abc'"),
    ('k = -1.0\n', "k in config file {} must be > 0, got -1.0"),
    ('isolator = "smd"\nk = -1.0\n', "k in config file {} must be > 0, got -1.0"),
    ('theta0_deg = 95\n', "theta0_deg in config file {} must satisfy 0 < theta0_deg < 90"),
    ('n = 2.5\n', "n in config file {} must be a positive integer, got 2.5"),
])
def test_a_bad_value_in_a_design_file_names_the_file(text, words, tmp_path, capsys):
    cfg = tmp_path / "design.toml"
    cfg.write_text(text)
    code, out, err = run(["impulse", "--config", str(cfg), "--t-end", "1"], capsys)
    assert code == 2 and err.startswith("biqs: error: ") and err.count("\n") == 1
    assert words.format(cfg) in err


def test_a_flag_overrides_a_bad_value_of_the_design_file(tmp_path, capsys):
    cfg = tmp_path / "design.toml"
    cfg.write_text('k = -1.0\n')
    code, out, err = run(["info", "--config", str(cfg), "--k", "1200"], capsys)
    assert code == 0, err
