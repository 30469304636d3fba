"""``biqs.compare``: each concept's optimum against a brute-force grid, the metrics of its best
design against the reference integrator, TOML = Python, and the winner's sentence."""

import math

import numpy as np
import pytest

import biqs
from biqs.design import compare, impulse_metrics, load_compare_config, parse_compare_config
from biqs.errors import ParameterError

IMPULSE = {"impulse": 0.6, "t_end": 6.0, "dt": 0.01}
STROKE = 0.035


def document(concepts, population=16, generations=15):
    return {"impulse": dict(IMPULSE), "objective": {"minimize": ["max_abs_a2"]},
            "constraints": {"max_abs_u": {"max": STROKE}},
            "optimizer": {"population": population, "generations": generations, "seed": 3},
            "concepts": concepts}


def grid_optimum(isolator, ranges, points):
    """The best feasible max_abs_a2 of a full grid over ``ranges`` (brute force)."""
    (a, (a0, a1)), (b, (b0, b1)) = ranges.items()
    A, B = np.meshgrid(np.linspace(a0, a1, points), np.linspace(b0, b1, points))
    batch = impulse_metrics({a: A.ravel(), b: B.ravel()}, isolator=isolator, backend="numpy",
                            **{k: v for k, v in IMPULSE.items()})
    a2, u = batch.values["max_abs_a2"], batch.values["max_abs_u"]
    feasible = np.isfinite(a2) & (u <= STROKE)
    return float(np.min(a2[feasible]))


@pytest.fixture(scope="module")
def smd_and_biqs():
    ranges = {"smd": {"k": [20.0, 400.0], "Cd": [0.5, 30.0]},
              "biqs": {"k": [600.0, 2000.0], "c": [0.05, 0.5]}}
    result = compare(document({name: {"ranges": r} for name, r in ranges.items()}),
                     progress=False)
    return ranges, result


@pytest.mark.parametrize("name, points", [("smd", 41), ("biqs", 21)])
def test_the_optimum_of_each_concept_matches_a_brute_force_grid(smd_and_biqs, name, points):
    ranges, result = smd_and_biqs
    best = result.outcomes[name]
    grid = grid_optimum(name, ranges[name], points)
    assert best.feasible and best.metrics["max_abs_u"] <= STROKE
    # no grid point beats the optimiser by more than 1 %; the optimiser, searching between
    # the grid's points, may beat the grid only by what the grid's spacing allows
    assert grid * (1 - 0.05) <= best.metrics["max_abs_a2"] <= grid * (1 + 0.01)


def test_the_best_designs_metrics_are_those_of_the_reference_integrator(smd_and_biqs):
    _, result = smd_and_biqs
    smd, biqs_best = result.outcomes["smd"], result.outcomes["biqs"]
    models = {"smd": biqs.SMD(2.0, 100.0, smd.parameters["k"], smd.parameters["Cd"]),
              "biqs": biqs.BIQS(biqs.Params().replace(k=biqs_best.parameters["k"],
                                                      c=biqs_best.parameters["c"]))}
    for name, model in models.items():
        r = biqs.impulse_response(model, **IMPULSE, progress=False)
        o = result.outcomes[name]
        assert o.metrics["max_abs_a2"] == pytest.approx(r.metrics.max_abs_a2, rel=1e-9)
        assert o.metrics["max_abs_u"] == pytest.approx(np.max(np.abs(r.y1 - r.y2)), rel=1e-9)
        assert o.evaluations == 16 * 16


def test_the_winner_and_its_margin_are_the_metrics(smd_and_biqs):
    _, result = smd_and_biqs
    a = {k: o.metrics["max_abs_a2"] for k, o in result.outcomes.items()}
    winner = min(a, key=a.get)
    other = max(a, key=a.get)
    assert result.winner == winner
    margin = 100 * (a[other] - a[winner]) / a[other]
    assert result.sentence.startswith(f"{winner} wins: max_abs_a2 = {a[winner]:.4g} m/s2, "
                                      f"{margin:.1f} % lower than {other}")
    ds = result.to_xarray()
    assert list(ds.concept.values) == ["smd", "biqs"] and ds.max_abs_a2.attrs["units"] == "m/s2"
    assert ds.k.values.tolist() == [result.outcomes["smd"].parameters["k"],
                                    result.outcomes["biqs"].parameters["k"]]
    assert math.isnan(float(ds.n.sel(concept="smd"))) and int(ds.n.sel(concept="biqs")) == 2
    frame = result.to_dataframe()
    assert frame.loc["biqs", "feasible"] and frame.loc["smd", "evaluations"] == 256
    assert winner in result.summary().splitlines()[-1]


def test_no_feasible_concept_wins_nothing():
    data = document({"smd": {"ranges": {"k": [20.0, 40.0]}}}, population=4, generations=1)
    data["constraints"] = {"max_abs_u": {"max": 1e-4}}
    result = compare(data, progress=False)
    assert result.winner is None and not result.outcomes["smd"].feasible
    assert result.sentence.startswith("No concept meets the constraints (max_abs_u <= 0.0001)")


TOML = """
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
seed = 2
[concepts.duffing]
isolator = "custom"
custom = { force = "k*u + k3*u**3 + c*du" }
fixed = { k3 = 1e4 }
[concepts.duffing.ranges]
k = [50.0, 400.0]
c = [1.0, 20.0]
[concepts.qzs]
fixed = { ko = 300.0 }
[concepts.qzs.ranges]
kv = [420.0, 900.0]
"""


def test_toml_and_python_are_the_same_comparison(tmp_path):
    import tomllib

    path = tmp_path / "compare.toml"
    path.write_text(TOML)
    from_file = load_compare_config(path)
    from_dict = parse_compare_config(tomllib.loads(TOML))
    assert from_file.as_dict() == from_dict.as_dict()
    a, b = compare(path, progress=False), compare(tomllib.loads(TOML), progress=False)
    for label in ("duffing", "qzs"):
        assert a.outcomes[label].parameters == b.outcomes[label].parameters
        x, y = a.outcomes[label].metrics, b.outcomes[label].metrics
        assert x.keys() == y.keys()
        assert all(x[k] == y[k] or (math.isnan(x[k]) and math.isnan(y[k])) for k in x)
    custom = a.outcomes["duffing"]
    model = biqs.CustomIsolator(force="k*u + k3*u**3 + c*du",
                                parameters={k: custom.parameters[k] for k in ("k", "k3", "c")})
    r = biqs.impulse_response(model, impulse=0.6, t_end=3.0, progress=False)
    assert custom.metrics["max_abs_a2"] == pytest.approx(r.metrics.max_abs_a2, rel=1e-9)


@pytest.mark.parametrize("change, match", [
    ({"concepts": {}}, "has no \\[concepts\\]"),
    ({"concepts": {"mine": {"ranges": {"k": [1.0, 2.0]}}}}, "concept 'mine' .* is not an "
                                                            "isolator's name"),
    ({"concepts": {"smd": {"ranges": {"kv": [1.0, 2.0]}}}}, "unknown parameter 'kv'"),
    ({"concepts": {"smd": {"range": {"k": [1.0, 2.0]}}}}, "unknown key concepts.smd.range"),
    ({"concepts": {"c": {"isolator": "custom", "ranges": {"k": [1.0, 2.0]}}}},
     "needs its force law"),
    ({"space": {"ranges": {"k": [1.0, 2.0]}}}, "each concept has its own"),
    ({"objective": {"minimize": ["max_abs_q"]}}, "unknown metric 'max_abs_q'"),
])
def test_bad_comparisons_are_refused_before_any_work(change, match):
    data = document({"smd": {"ranges": {"k": [20.0, 400.0]}}}) | change
    with pytest.raises(ParameterError, match=match):
        parse_compare_config(data, source="c.toml")


def test_a_best_design_on_a_bound_or_not_decayed_is_flagged():
    """The stroke of an impulse falls as the SMD stiffens: on k in [20, 40] the optimum is k = 40
    (a brute-force line says so), and a 1 s run of a lightly damped SMD has not decayed."""
    ks = np.linspace(20.0, 40.0, 21)
    line = impulse_metrics({"k": ks, "Cd": np.full(ks.size, 0.5)}, isolator="smd",
                           backend="numpy", impulse=0.6, t_end=1.0, dt=0.01)
    assert np.argmin(line.values["max_abs_u"]) == ks.size - 1
    data = document({"smd": {"ranges": {"k": [20.0, 40.0]}, "fixed": {"Cd": 0.5}}},
                    population=6, generations=6)
    data["impulse"]["t_end"] = 1.0
    data["objective"] = {"minimize": ["max_abs_u"]}
    data["constraints"] = {}
    result = compare(data, progress=False)
    o = result.outcomes["smd"]
    assert [(name, end) for name, _, end, _ in o.at_bounds] == [("k", "high")]
    r = biqs.impulse_response(o.model, impulse=0.6, t_end=1.0, dt=0.01, progress=False)
    assert not r.metrics.decayed and o.status == biqs.status.Status.NOT_DECAYED
    for text in (result.sentence, result.summary()):
        assert "on the high end of its range [20, 40]" in text
        assert "not decayed by t_end" in text
    assert compare_json_cautions(o) == list(o.cautions) and len(o.cautions) == 2


def compare_json_cautions(outcome):
    return outcome.as_dict()["cautions"]
