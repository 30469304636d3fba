"""One dialect and complete outputs (issue 20, items 3, 4, 7, 8, 9): Cd and theta0_deg
everywhere, cd accepted, best.toml read by impulse, frf and robustness, units on every line."""

import json
import math

import numpy as np
import pytest

import biqs
from biqs.design import DesignSpace
from biqs.errors import ConvergenceError, ParameterError
from biqs.models.concepts import build_models
from biqs.params import canonical_keys
from tests.unit.cli.test_cli import run

OPTIMISATION = """
[space.ranges]
k = [800.0, 2000.0]
[fixed]
cd = 0.3
[impulse]
impulse = 0.6
t_end = 3.0
dt = 0.004
[objective]
minimize = ["max_abs_a2"]
[constraints]
max_abs_u = { max = 0.05 }
[optimizer]
population = 6
generations = 2
seed = 1
"""


@pytest.fixture(scope="module")
def best(tmp_path_factory):
    """The best.toml and result.json of a small optimisation (its [fixed] says cd)."""
    folder = tmp_path_factory.mktemp("opt")
    (folder / "opt.toml").write_text(OPTIMISATION)
    assert biqs.cli.main(["optimize", str(folder / "opt.toml"), "--out", str(folder / "out"),
                          "--no-progress"]) == 0
    return folder / "out"


def test_cd_and_Cd_are_one_key_everywhere():
    assert canonical_keys({"cd": 1.0, "k": 2.0}, "x") == {"Cd": 1.0, "k": 2.0}
    with pytest.raises(ParameterError, match="Cd is given twice in fixed \\(as Cd and cd\\)"):
        DesignSpace(sampling="grid", samples=1, fixed={"Cd": 1.0, "cd": 2.0})
    by_cd = DesignSpace(sampling="grid", samples=1, fixed={"cd": 0.7}).designs()
    by_Cd = DesignSpace(sampling="grid", samples=1, fixed={"Cd": 0.7}).designs()
    assert by_cd["Cd"][0] == by_Cd["Cd"][0] == 0.7
    assert set(DesignSpace(ranges={"cd": (0.1, 0.2)}, samples=4).ranges) == {"Cd"}
    assert float(build_models("qzs", {"cd": 1.0}).table["Cd"][0]) == 1.0


def test_best_toml_is_written_in_the_one_dialect(best):
    import tomllib

    data = tomllib.loads((best / "best.toml").read_text())
    assert "Cd" in data and "cd" not in data and "theta0_deg" in data and data["Cd"] == 0.3
    assert data["isolator"] == "biqs" and data["form"] == "exact"
    assert data["impulse"] == {"impulse": 0.6, "on": "m1", "t_end": 3.0, "dt": 0.004}
    # its parameter lines paste into a study's [fixed] as they are
    fixed = {k: v for k, v in data.items() if k not in ("isolator", "form", "impulse")}
    space = DesignSpace(sampling="grid", samples=1, fixed=fixed)
    assert space.designs()["k"][0] == pytest.approx(data["k"])


def test_impulse_scores_best_toml_as_the_optimisation_did(best, capsys):
    """The optimisation's dt and t_end come from best.toml: no flag needed (item 8)."""
    document = json.loads((best / "result.json").read_text(),
                          parse_constant=lambda c: pytest.fail(f"not standard JSON: {c}"))
    code, out, err = run(["impulse", "--config", str(best / "best.toml"), "--json"], capsys)
    assert code == 0, err
    printed = json.loads(out)
    assert printed["dt"] == 0.004 and printed["t_end"] == 3.0
    assert printed["metrics"]["max_abs_a2"] == pytest.approx(document["objectives"]["max_abs_a2"],
                                                             rel=1e-9)
    assert printed["metrics"]["max_abs_u"] == pytest.approx(
        document["constraints"]["max_abs_u"], rel=1e-9)
    # a flag still overrides the file
    code, out, _ = run(["impulse", "--config", str(best / "best.toml"), "--dt", "0.002",
                        "--json"], capsys)
    assert code == 0 and json.loads(out)["dt"] == 0.002


def test_frf_and_robustness_read_best_toml(best, tmp_path, capsys):
    code, out, err = run(["frf", "--config", str(best / "best.toml"), "--omega", "2:9:8",
                          "--harmonics", "1", "--stability", "none", "--json"], capsys)
    assert code == 0, err
    import tomllib

    design = tomllib.loads((best / "best.toml").read_text())
    assert json.loads(out)["params"]["k"] == design["k"]
    (tmp_path / "unc.toml").write_text(
        '[uncertainty]\nsamples = 8\nk = { distribution = "normal", sigma = 0.02, '
        'relative = true }\n[constraints]\nmax_abs_u = { max = 0.05 }\n')
    code, out, err = run(["robustness", str(tmp_path / "unc.toml"), "--config",
                          str(best / "best.toml"), "--out", str(tmp_path / "r"),
                          "--no-progress"], capsys)
    assert code == 0, err
    table = np.genfromtxt(tmp_path / "r" / "robustness.csv", delimiter=",", names=True)
    # the samples scatter around the best design's k with its load (no [impulse] in unc.toml)
    assert abs(np.mean(table["k"]) / design["k"] - 1) < 0.05
    assert np.all(table["impulse"] == 0.6) or "impulse" not in table.dtype.names


def test_a_design_file_with_model_and_load_tables(tmp_path, capsys):
    path = tmp_path / "d.toml"
    # a BIQS key (n) makes the SMD the BIQS design's equivalent; cd is accepted for Cd
    path.write_text('n = 2\ncd = 0.4\nisolator = "smd"\n[load]\nkind = "half-sine"\nimpulse = 0.5\n'
                    'duration = 0.05\nt_end = 4.0\ndt = 0.001\n')
    code, out, err = run(["impulse", "--config", str(path), "--json"], capsys)
    assert code == 0, err
    printed = json.loads(out)
    assert printed["isolator"] == "smd" and printed["load"]["kind"] == "half-sine"
    assert printed["load"]["impulse"] == 0.5 and printed["dt"] == 0.001
    direct = biqs.transient_response(biqs.SMD.equivalent(biqs.Params(Cd=0.4)),
                                     biqs.loads.HalfSine(impulse=0.5, duration=0.05),
                                     t_end=4.0, dt=0.001)
    assert printed["metrics"]["max_abs_a2"] == pytest.approx(direct.metrics.max_abs_a2, rel=1e-12)
    path.write_text("Cd = 0.4\ncd = 0.5\n")
    code, _, err = run(["info", "--config", str(path)], capsys)
    assert code == 2 and "Cd is given twice" in err and err.count("\n") == 1
    path.write_text('[impulse]\nkind = "half-sine"\n')
    code, _, err = run(["impulse", "--config", str(path)], capsys)
    assert code == 2 and "unknown key(s) kind in [impulse]" in err


def test_impulse_text_has_units_stroke_and_natural_frequency(capsys):
    code, out, err = run(["impulse", "--t-end", "4"], capsys)
    assert code == 0, err
    lines = dict(line.split(None, 1) for line in out.splitlines())
    r = biqs.impulse_response(biqs.BIQS(biqs.Params()), 0.6, 4.0)
    u = r.y1 - r.y2
    assert lines["max_abs_u"] == f"{np.max(np.abs(u)):.6g} m"
    margin = 1 - max(u.max() / r.model.u_max, u.min() / r.model.u_min)
    assert lines["stroke_margin"].startswith(f"{margin:.6g} ")
    assert lines["max_abs_a2"].endswith(" m/s2") and lines["decay_time"].endswith(" s")
    w2 = biqs.natural_frequencies(biqs.BIQS(biqs.Params()))[1]
    assert lines["natural_frequency"].startswith(f"{w2:.6g} rad/s = {w2 / (2 * math.pi):.6g} Hz")
    code, out, _ = run(["impulse", "--t-end", "4", "--json"], capsys)
    data = json.loads(out)
    assert data["metrics"]["stroke_margin"] == pytest.approx(margin, rel=1e-12)
    assert data["units"]["max_abs_u"] == "m" and data["natural_frequencies_hz"][1] == \
        pytest.approx(w2 / (2 * math.pi))


def test_info_gives_hertz_too(capsys):
    code, out, _ = run(["info", "--json"], capsys)
    data = json.loads(out)
    assert data["natural_frequencies_hz"][1] == pytest.approx(data["natural_frequencies"][1]
                                                              / (2 * math.pi))


def test_a_descending_grid_works_without_a_numpy_warning(capsys):
    code, out, err = run(["frf", "--omega", "9:3:13", "--harmonics", "1", "--json"], capsys)
    assert code == 0 and err == ""
    down = json.loads(out)["curves"]["biqs"]
    code, out, err = run(["frf", "--omega", "3:9:13", "--harmonics", "1", "--json"], capsys)
    up = json.loads(out)["curves"]["biqs"]
    assert down["peaks_y1"][0]["omega"] == pytest.approx(up["peaks_y1"][0]["omega"], rel=1e-6)


def test_a_failed_first_point_of_a_higher_order_says_what_to_try():
    """Item 3: HB3 from 0.3 rad/s said only "newton did not converge"; the order-1 response
    there converges, its harmonics 3 w meet the resonance near 1 rad/s."""
    iso = biqs.BIQS(biqs.Params(k=924.857, theta0_deg=21.16))
    with pytest.raises(ConvergenceError) as info:
        biqs.frequency_response(iso, np.array([0.3, 0.31]), 2.0, harmonics=3, stability=None)
    message = str(info.value)
    assert "inside the linkage's range (u from" in message and "limits -0.5112 and 0.2888" in message
    assert "try harmonics='auto'" in message
    assert biqs.frequency_response(iso, np.array([0.3, 0.31]), 2.0, harmonics=1,
                                   stability=None).amplitude_y1[0] > 0


def test_a_huge_srs_grid_is_refused_before_work(capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    code, out, err = run(["srs", "--freq-range", "0.1:20:100000000"], capsys)
    assert code == 2 and out == "" and err.count("\n") == 1
    assert "an SRS at 100000000 natural frequencies" in err and "GB of memory" in err
    monkeypatch.setattr("biqs._validation.MAX_MEMORY_BYTES", 1e5)   # the API checks too
    with pytest.raises(ParameterError, match="an SRS at 2000 natural frequencies of 1 history"):
        biqs.srs(np.zeros(10), 0.01, np.ones(2000))
