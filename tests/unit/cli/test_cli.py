import json

import numpy as np
import pytest
from click.testing import CliRunner

import biqs
from biqs.cli import cli, main


def run(args, capsys):
    code = main(args)
    out, err = capsys.readouterr()
    return code, out, err


def test_info_json(capsys):
    code, out, err = run(["info", "--json"], capsys)
    assert code == 0 and err == ""
    data = json.loads(out)
    assert data["natural_frequencies"][1] == pytest.approx(7.1414, abs=1e-4)
    assert data["u_range"] == pytest.approx([-0.4, 0.4])
    assert data["alphas"][0] == pytest.approx(100.0)


def test_info_text_and_flags(capsys):
    code, out, _ = run(["info", "--n", "3"], capsys)
    assert code == 0
    assert "Omega2 = 4.76095" in out


def test_impulse_json_metrics_reference(capsys):
    code, out, _ = run(["impulse", "--impulse", "0.6", "--json"], capsys)
    assert code == 0
    m = json.loads(out)["metrics"]
    expected = biqs.impulse_response(biqs.BIQS(), 0.6).metrics.as_dict()
    assert m == pytest.approx(expected, rel=1e-12)
    assert m["max_abs_a1"] == pytest.approx(1.5652, abs=1e-4)


def test_impulse_smd_csv_and_plot(tmp_path, capsys):
    csv_path, png = tmp_path / "r.csv", tmp_path / "fig.png"
    code, out, _ = run(["impulse", "--isolator", "smd", "--t-end", "2", "--csv", str(csv_path),
                        "--plot", str(png)], capsys)
    assert code == 0
    data = np.genfromtxt(csv_path, delimiter=",", names=True)
    assert data.shape == (401,)                 # 2 s in steps of the default dt, 0.005 s
    assert data["v1"][0] == pytest.approx(0.3)
    assert png.stat().st_size > 10_000
    assert "max_abs_a1" in out


def test_config_file_and_override(tmp_path, capsys):
    cfg = tmp_path / "design.toml"
    cfg.write_text("n = 3\nk = 1500.0\ntheta0_deg = 30\n")
    code, out, _ = run(["info", "--json", "--config", str(cfg), "--k", "2000"], capsys)
    p = json.loads(out)["params"]
    assert code == 0 and p["n"] == 3 and p["k"] == 2000.0


@pytest.mark.parametrize("args,pattern", [
    (["impulse", "--n", "0"], "n must be a positive integer"),
    (["impulse", "--m1", "-2"], "m1 must be > 0, got -2.0"),
    (["impulse", "--theta0-deg", "95"], "theta0-deg must satisfy 0 < theta0-deg < 90"),
    (["impulse", "--bogus"], "No such option"),
    (["impulse", "--dt", "0.5"], "dt = 0.5 is too large"),
    (["impulse", "--impulse", "20"], "left its valid range"),
    (["impulse", "--form", "cubic"], "Invalid value for '--form'"),
    (["impulse", "--config", "/nonexistent.toml"], "cannot read config file"),
    (["frobnicate"], "No such command"),
])
def test_bad_input_gives_one_line_and_status_2(args, pattern, capsys):
    code, out, err = run(args, capsys)
    assert code == 2
    assert err.count("\n") == 1 and pattern in err and "Traceback" not in err
    assert err.startswith("biqs: error: ")


def test_unknown_config_key(tmp_path, capsys):
    cfg = tmp_path / "bad.toml"
    cfg.write_text("n = 3\nlayers = 4\n")
    code, _, err = run(["info", "--config", str(cfg)], capsys)
    assert code == 2 and "unknown key(s) layers" in err and err.count("\n") == 1
    cfg.write_text("n = 'three'\n")
    code, _, err = run(["info", "--config", str(cfg)], capsys)
    assert code == 2 and f"n in config file {cfg} must be a finite number (n integer >= 1), " \
        "got 'three'" in err


def test_help_and_version(capsys):
    assert run([], capsys)[0] == 0
    code, out, _ = run(["--version"], capsys)
    assert code == 0 and biqs.__version__ in out
    assert CliRunner().invoke(cli, ["impulse", "--help"]).exit_code == 0


def test_frf_json_csv_plot(tmp_path, capsys):
    csv_path, png = tmp_path / "frf.csv", tmp_path / "frf.png"
    code, out, err = run(["frf", "--omega", "0.3:30:300", "--force", "2", "--compare-smd",
                          "--harmonics", "1", "--json", "--csv", str(csv_path), "--plot",
                          str(png)], capsys)
    assert code == 0, err
    data = json.loads(out)
    peak = data["curves"]["biqs"]["peaks_y1"][0]
    assert peak["omega"] == pytest.approx(6.685, abs=0.01)
    assert peak["amplitude"] == pytest.approx(0.0476, abs=2e-4)
    assert data["curves"]["smd"]["max_residual"] < 1e-12
    table = np.genfromtxt(csv_path, delimiter=",", names=True)
    assert table.shape == (300,)
    assert {"omega", "amplitude_y1", "transmissibility", "stable", "smd_amplitude_y1"} <= set(table.dtype.names)
    assert png.stat().st_size > 10_000


def test_frf_continuation_text(capsys):
    code, out, _ = run(["frf", "--c", "0.02", "--cd", "0", "--omega", "8:5:2", "--force", "0.5",
                        "--harmonics", "3", "--strategy", "continuation"], capsys)
    assert code == 0
    assert out.count("fold (") == 2


@pytest.mark.parametrize("args,pattern", [
    (["frf", "--omega", "1:2"], "--omega must be START:STOP:COUNT"),
    (["frf", "--omega", "0:10:5"], "omega must be finite and > 0"),
    (["frf", "--harmonics", "0"], "harmonics must be a positive integer"),
    (["frf", "--omega", "4.5", "--force", "12", "--harmonics", "3"], "omega = 4.5"),
])
def test_frf_bad_input(args, pattern, capsys):
    code, _, err = run(args, capsys)
    assert code == 2 and pattern in err and err.count("\n") == 1


def test_frf_rk4_check(tmp_path, capsys):
    csv_path = tmp_path / "f.csv"
    code, out, err = run(["frf", "--omega", "2:20:60", "--harmonics", "3", "--rk4-points", "4",
                          "--json", "--csv", str(csv_path)], capsys)
    assert code == 0, err
    check = json.loads(out)["rk4_check"]
    assert check["points"] == 4 and check["max_relative_difference_y1"] < 0.01
    assert np.genfromtxt(tmp_path / "f_rk4.csv", delimiter=",", names=True).shape == (4,)


def test_impulse_on_the_platform(capsys):
    code, out, _ = run(["impulse", "--impulse", "1.0", "--on", "m2", "--json"], capsys)
    assert code == 0
    m = json.loads(out)["metrics"]
    assert m["max_abs_v2"] == pytest.approx(0.01)          # I / m2
    assert m["drift_velocity"] == pytest.approx(1.0 / 102)


@pytest.mark.filterwarnings("default::biqs.errors.StepSizeWarning")
def test_warning_is_one_line_in_process(capsys):
    code, out, err = run(["impulse", "--dt", "0.2"], capsys)
    assert code == 0 and "max_abs_a1" in out
    assert err.startswith("biqs: warning: dt = 0.2") and err.count("\n") == 1
    assert "StepSizeWarning" not in err and ".py:" not in err


def test_warning_as_error_is_one_line(capsys):
    # make test turns StepSizeWarning into an error (pyproject filterwarnings), as -W error does
    code, _, err = run(["impulse", "--dt", "0.2"], capsys)
    assert code == 2 and err.startswith("biqs: error: dt = 0.2") and err.count("\n") == 1


@pytest.mark.slow
def test_frf_reports_refined_maxima(capsys):
    """Defect 5: the printed max T_d is refined between the grid points (16.85 / 16.89)."""
    code, out, err = run(["frf", "--omega", "0.3:30:1000", "--force", "2", "--compare-smd",
                          "--harmonics", "1", "--json"], capsys)
    assert code == 0, err
    curves = json.loads(out)["curves"]
    assert curves["biqs"]["max_transmissibility"]["refined"] is True
    assert curves["biqs"]["max_transmissibility"]["value"] == pytest.approx(16.854, abs=2e-3)
    assert curves["smd"]["max_transmissibility"]["value"] == pytest.approx(16.891, abs=2e-3)
    code, text, _ = run(["frf", "--omega", "0.3:30:1000", "--force", "2", "--harmonics", "1"],
                        capsys)
    assert "max T_d: 16.85" in text and "(refined" in text


def test_frf_method_is_a_deprecated_name_of_strategy(capsys):
    code, out, err = run(["frf", "--omega", "8:5:2", "--force", "0.5", "--c", "0.02", "--cd", "0",
                          "--harmonics", "3", "--method", "continuation"], capsys)
    assert code == 0 and "biqs: warning: --method is deprecated" in err
    assert out.count("fold (") == 2
    code, _, err = run(["frf", "--method", "sweep", "--strategy", "continuation"], capsys)
    assert code == 2 and "contradicts" in err
