"""Every concept on the command line: --isolator with its parameters as flags, a design file,
``biqs compare`` and its best designs run again by ``--config``; bad input is one line, exit 2."""

import json

import numpy as np
import pytest

import biqs
from biqs.cli import main



def run(args, capsys):
    code = main(args)
    out = capsys.readouterr()
    return code, out.out, out.err


def metrics(args, capsys):
    code, out, err = run(["impulse", "--t-end", "3", "--json", *args], capsys)
    assert code == 0, err
    return json.loads(out)


@pytest.mark.parametrize("args, model", [
    (["--isolator", "qzs", "--kv", "1100", "--ko", "500", "--l0", "0.12"],
     biqs.QZS(kv=1100.0, ko=500.0, L0=0.12)),
    (["--isolator", "geometric-damping", "--ch", "5", "--lh", "0.02"],
     biqs.GeometricDamping(ch=5.0, lh=0.02)),
    (["--isolator", "polynomial", "--k1", "300", "--param", "k3=2e5", "--c0", "2"],
     biqs.Polynomial(2.0, 100.0, damping=(2.0,), elastic=(0.0, 300.0, 0.0, 2e5))),
    (["--isolator", "custom", "--force-law", "k*u + c*du*(1 + (u/a)**2)", "--param", "k=250",
      "--param", "c=1.5", "--param", "a=0.02"],
     biqs.CustomIsolator(force="k*u + c*du*(1 + (u/a)**2)",
                         parameters={"k": 250.0, "c": 1.5, "a": 0.02})),
    (["--isolator", "smd", "--k", "80", "--cd", "3"], biqs.SMD(2.0, 100.0, 80.0, 3.0)),
])
def test_a_concepts_flags_are_its_constructors_keywords(args, model, capsys):
    printed = metrics(args, capsys)
    r = biqs.impulse_response(model, impulse=0.6, t_end=3.0, progress=False)
    assert printed["metrics"]["max_abs_a2"] == pytest.approx(float(r.metrics.max_abs_a2),
                                                             rel=1e-12)
    assert printed["isolator"] == args[1]


def test_a_design_file_names_the_concept(tmp_path, capsys):
    path = tmp_path / "qzs.toml"
    path.write_text('isolator = "qzs"\nkv = 900.0\nCd = 2.0\nu_range = [-0.05, 0.05]\n')
    printed = metrics(["--config", str(path)], capsys)
    assert printed["isolator"] == "qzs" and printed["params"]["kv"] == 900.0
    flagged = metrics(["--isolator", "qzs", "--kv", "900", "--cd", "2", "--u-range",
                       "-0.05:0.05"], capsys)
    assert flagged["metrics"] == printed["metrics"]
    code, out, err = run(["info", "--config", str(path), "--json"], capsys)
    assert code == 0 and json.loads(out)["u_range"] == [-0.05, 0.05]
    assert json.loads(out)["linear_stiffness"] == pytest.approx(float(
        biqs.QZS(kv=900.0).linear_stiffness))


@pytest.mark.parametrize("args, words", [
    (["impulse", "--isolator", "qzs", "--n", "3"], "--n is not a parameter of isolator qzs"),
    (["impulse", "--isolator", "biqs", "--kv", "3"], "--kv is not a parameter of isolator biqs"),
    (["impulse", "--isolator", "qzs", "--form", "taylor"], "--form taylor applies to the BIQS"),
    (["impulse", "--isolator", "custom"], "needs its force law: --force-law"),
    (["impulse", "--isolator", "custom", "--force-law", "k*u + exp(q)", "--param", "k=1"],
     "q"),
    (["impulse", "--isolator", "qzs", "--kv", "500"], "unstable at rest"),
    (["impulse", "--isolator", "qzs", "--param", "k3"], "--param must be NAME=VALUE"),
    (["impulse", "--isolator", "polynomial", "--param", "k3=abc"],
     "the value of k3 must be a number, got 'abc'"),
    (["frf", "--isolator", "qzs", "--compare-smd"], "isolator qzs has none"),
])
def test_wrong_concept_input_is_one_line(args, words, capsys):
    code, _, err = run(args, capsys)
    assert code == 2 and err.count("\n") == 1 and words in err, err


COMPARE = """
[impulse]
impulse = 0.6
t_end = 3.0
[objective]
minimize = ["max_abs_a2"]
[constraints]
max_abs_u = { max = 0.035 }
[optimizer]
population = 8
generations = 2
[concepts.smd.ranges]
k = [20.0, 400.0]
[concepts.soft-qzs]
isolator = "qzs"
[concepts.soft-qzs.ranges]
kv = [800.0, 1500.0]
"""


def test_compare_writes_its_files_and_its_best_designs_run_again(tmp_path, capsys):
    (tmp_path / "c.toml").write_text(COMPARE)
    out = tmp_path / "out"
    code, printed, err = run(["compare", str(tmp_path / "c.toml"), "--out", str(out),
                              "--no-progress"], capsys)
    assert code == 0, err
    names = sorted(p.name for p in out.iterdir())
    assert names == ["best-smd.toml", "best-soft-qzs.toml", "compare.csv", "compare.json",
                     "frf.png", "histories.png", "metrics.png"]
    document = _strict((out / "compare.json").read_text())
    assert document["sentence"] in printed and document["winner"] in ("smd", "soft-qzs")
    for label in ("smd", "soft-qzs"):
        entry = document["concepts"][label]
        again = metrics(["--config", str(out / f"best-{label}.toml")], capsys)
        assert again["metrics"]["max_abs_a2"] == pytest.approx(entry["metrics"]["max_abs_a2"],
                                                               rel=1e-9)
        assert entry["evaluations"] == 8 * 3 and set(entry) >= {"parameters", "feasible"}
    code, out_frf, err = run(["frf", "--config", str(out / "best-soft-qzs.toml"), "--omega",
                              "2:12:20", "--harmonics", "1", "--json", "--stability", "none"],
                             capsys)
    assert code == 0, err
    assert json.loads(out_frf)["params"]["kv"] == document["concepts"]["soft-qzs"][
        "parameters"]["kv"]
    rows = np.genfromtxt(out / "compare.csv", delimiter=",", names=True, dtype=None,
                         encoding="utf-8")
    assert list(rows["concept"]) == ["smd", "soft-qzs"]
    code, _, err = run(["compare", str(tmp_path / "c.toml"), "--out", str(out)], capsys)
    assert code == 2 and "--overwrite" in err and err.count("\n") == 1


def test_a_bad_comparison_is_one_line_before_any_work(tmp_path, capsys):
    (tmp_path / "c.toml").write_text(COMPARE.replace("kv = [800.0", "k = [800.0"))
    code, _, err = run(["compare", str(tmp_path / "c.toml"), "--out", str(tmp_path / "o")],
                       capsys)
    assert code == 2 and err.count("\n") == 1 and "unknown parameter 'k'" in err
    assert not (tmp_path / "o").exists()


def test_a_study_of_another_concept_is_shown_by_its_own_parameters(tmp_path, capsys):
    (tmp_path / "s.toml").write_text('isolator = "qzs"\n[space]\nsampling = "grid"\nsamples = 3\n'
                                     '[space.ranges]\nkv = [820.0, 1300.0]\n[impulse]\n'
                                     't_end = 2.0\n')
    store = str(tmp_path / "s.zarr")
    assert run(["study", "run", str(tmp_path / "s.toml"), "--out", store, "--no-progress"],
               capsys)[0] == 0
    code, out, err = run(["study", "show", store, "--best", "max_abs_a2", "--json"], capsys)
    assert code == 0, err
    best = json.loads(out)["best"]["designs"]
    assert [round(d["kv"]) for d in best] == [820, 1060, 1300]      # the softest first
    assert set(best[0]) >= {"kv", "ko", "L0", "a", "Cd"} and "n" not in best[0]
    code, out, _ = run(["study", "show", store, "--best", "max_abs_a2"], capsys)
    assert code == 0 and out.splitlines()[0].endswith("designs (grid), qzs")


def _strict(text: str):
    """``json.loads`` that refuses the non-standard constants Infinity, -Infinity and NaN."""
    def refuse(name: str):
        raise ValueError(f"{name} is not JSON")
    return json.loads(text, parse_constant=refuse)


@pytest.mark.parametrize("args", [["--isolator", "smd"], ["--isolator", "polynomial"],
                                  ["--isolator", "qzs", "--u-range", "-0.05:0.05"], []])
def test_info_json_is_standard_json_with_null_for_an_unbounded_end(args, capsys):
    code, out, err = run(["info", "--json", *args], capsys)
    assert code == 0, err
    lo, hi = _strict(out)["u_range"]
    if args[:2] in (["--isolator", "smd"], ["--isolator", "polynomial"]):
        assert (lo, hi) == (None, None)
    else:
        assert lo < 0 < hi


def test_info_of_an_equivalent_smd_shows_the_smd_it_solves_and_the_biqs_it_stands_for(capsys):
    code, out, _ = run(["info", "--json", "--isolator", "smd", "--k", "1200", "--n", "2"],
                       capsys)
    data = _strict(out)
    smd = biqs.SMD.equivalent(biqs.Params(k=1200.0, n=2))
    assert code == 0 and data["params"]["k"] == pytest.approx(smd.k)
    assert data["params"]["Cd"] == pytest.approx(smd.Cd) and "n" not in data["params"]
    assert data["equivalent_of"]["k"] == 1200.0 and data["equivalent_of"]["n"] == 2
    code, out, _ = run(["info", "--isolator", "smd", "--k", "1200", "--n", "2"], capsys)
    assert out.startswith(f"smd design: m1=2, m2=100, k={smd.k:g}")
    assert "(the equivalent of the BIQS design m1=2, m2=100, k=1200, n=2" in out


@pytest.mark.parametrize("args, words", [
    (["--isolator", "polynomial", "--param", "BAD=1"],
     "unknown parameter 'BAD' of isolator 'polynomial'; its parameters are m1, m2, kb, inerter"),
    (["--isolator", "polynomial", "--param", "BAD=1"], "and c<i> and k<i> (the coefficients"),
    (["--isolator", "custom", "--force-law", "k*u + k3*u**3 + c*du"],
     "parameters c, k, k3 of isolator 'custom' have no default"),
])
def test_a_parameter_error_says_each_thing_once(args, words, capsys):
    code, out, err = run(["impulse", *args], capsys)
    assert code == 2 and err.startswith("biqs: error: ") and err.count("\n") == 1
    assert words in err and err.count("its parameters are") <= 1
