"""The concept catalogue: names, declared parameters, batch models with a status per design."""

import math
import tomllib

import numpy as np
import pytest

import biqs
from biqs import _validation
from biqs.design.metrics.impulse import design_params
from biqs.errors import ParameterError
from biqs.models import concepts
from biqs.models.concepts import CONCEPTS, build_models, concept_name, design_parameters
from biqs.models.parameters import NONNEGATIVE, POSITIVE, POSITIVE_INTEGER, Domain
from biqs.status import Status

OPTIONS = {"custom": {"force": "k*u + k3*u**3 + c*du"}}
CUSTOM_VALUES = {"k": 1200.0, "k3": 2e6, "c": 1.0}


def _defaults(name):
    return CUSTOM_VALUES if name == "custom" else {}


def test_the_catalogue_names_every_concept():
    assert list(CONCEPTS) == ["biqs", "smd", "qzs", "geometric-damping", "polynomial", "custom"]
    assert CONCEPTS["qzs"] is biqs.QZS and CONCEPTS["custom"] is biqs.CustomIsolator
    with pytest.raises(ParameterError, match="unknown isolator 'sdm'; the isolators are biqs, smd"):
        concepts.concept_class("sdm")


@pytest.mark.parametrize("name", list(CONCEPTS))
def test_every_parameter_is_declared_with_units_a_description_and_a_valid_default(name):
    parameters = design_parameters(name, **OPTIONS.get(name, {}))
    names = [p.name for p in parameters]
    assert len(set(names)) == len(names) and {"m1", "m2", "kb"} <= set(names)
    for p in parameters:
        assert p.description and p.flag == "--" + p.name.lower() and p.flags[0] == p.flag
        if p.default is None:
            assert name == "custom"
        else:
            assert p.domain.contains(p.default), p
            assert p.units
        assert p.name in p.describe()


@pytest.mark.parametrize("name", list(CONCEPTS))
def test_the_default_design_of_every_concept_is_a_valid_model(name):
    batch = build_models(name, _defaults(name), **OPTIONS.get(name, {}))
    assert batch.size == 1 and batch.statuses == [Status.OK]
    model = batch.model
    assert model.batch_shape == (1,) and concept_name(model) == name
    assert isinstance(model, biqs.models.Isolator)
    assert np.isfinite(biqs.natural_frequencies(model)[1]).all()
    assert concept_name(model.design(0)) == name


def test_designs_out_of_range_get_a_status_and_the_constructors_message():
    batch = build_models("qzs", {"kv": [700.0, 800.0, 1000.0, 900.0], "a": [0.06, 0.06, 0.06, -1.0],
                                 "Cd": 2.0})
    assert batch.statuses == [Status.INVALID_DESIGN, Status.OK, Status.OK, Status.INVALID_DESIGN]
    with pytest.raises(ParameterError) as refused:
        biqs.QZS(kv=700.0, Cd=2.0)
    assert batch.message[0] == str(refused.value)
    assert batch.message[3] == "a must be > 0, got -1.0"
    assert batch.index.tolist() == [1, 2] and batch.valid.tolist() == [False, True, True, False]
    np.testing.assert_array_equal(batch.model.kv, [800.0, 1000.0])
    np.testing.assert_array_equal(batch.table["kv"], [700.0, 800.0, 1000.0, 900.0])
    np.testing.assert_array_equal(batch.table["L0"], 0.1)             # the default, filled in
    assert build_models("qzs", {"kv": [1.0]}).model is None


def test_a_toml_table_and_a_python_table_give_the_same_model():
    text = """
    isolator = "biqs"
    form = "taylor"
    [fixed]
    m1 = 2.5
    Cd = 0.3
    [designs]
    theta0_deg = [20.0, 30.0, 45.0]
    n = [2, 3, 4]
    """
    data = tomllib.loads(text)
    table = {**data["fixed"], **data["designs"]}
    from_toml = build_models(data["isolator"], table, form=data["form"])
    from_python = build_models("biqs", {"m1": 2.5, "Cd": 0.3, "n": np.array([2, 3, 4]),
                                        "theta0": np.radians([20.0, 30.0, 45.0])}, form="taylor")
    np.testing.assert_allclose(from_toml.model.packed_constants, from_python.model.packed_constants,
                               rtol=1e-15)
    assert from_toml.model.params == from_python.model.params
    np.testing.assert_allclose(from_toml.table["theta0"], np.radians([20.0, 30.0, 45.0]))
    with pytest.raises(ParameterError, match="given twice"):
        build_models("biqs", {"theta0": 0.5, "theta0_deg": 30.0})
    theta0 = {p.name: p for p in design_parameters("biqs")}["theta0"]
    assert theta0.flags == ("--theta0", "--theta0-deg") and theta0.units == "rad"
    bad = build_models("biqs", {"theta0_deg": [95.0]})
    assert bad.message[0] == "theta0_deg must satisfy 0 < theta0_deg < 90, got 95.0"


def test_the_biqs_table_is_the_study_engines_table():
    table = {"k": [1200.0, -1.0, 800.0, 900.0], "n": [2.0, 3.0, 0.0, 2.5],
             "theta0": [0.5, 0.6, 0.7, 0.8], "c": [0.1, 0.2, 0.3, 0.4]}
    params, status, message = design_params(table)
    batch = build_models("biqs", table)
    np.testing.assert_array_equal(batch.status[:3], status[:3])
    assert list(batch.message[:3]) == list(message[:3])
    assert batch.model.params == tuple(p for p in params[:3] if p is not None)
    # design_params rounds n = 2.5 to 2; the catalogue refuses a fractional number of layers
    assert status[3] == Status.OK and batch.message[3] == "n must be a positive integer, got 2.5"


@pytest.mark.parametrize("name, domain", [("m1", POSITIVE), ("k", POSITIVE), ("c", NONNEGATIVE),
                                          ("n", POSITIVE_INTEGER), ("theta0", None)])
def test_the_biqs_domains_are_the_params_checks(name, domain):
    declared = {p.name: p for p in biqs.BIQS.DESIGN_PARAMETERS}[name].domain
    assert domain is None or declared == domain
    for value in (-1.0, 0.0, 1e-9, 0.5, 1.0, 1.5, math.pi / 2, 2.0, 3.0, np.nan):
        try:
            biqs.Params(**{name: int(value) if name == "n" and float(value).is_integer()
                           else value})
            accepted = True
        except ParameterError:
            accepted = False
        assert bool(declared.contains(value)) == accepted, value


@pytest.mark.parametrize("check, domain", [
    (_validation.check_positive, POSITIVE), (_validation.check_nonnegative, NONNEGATIVE),
    (_validation.check_positive_integer, POSITIVE_INTEGER),
    (lambda n, v: _validation.check_open_interval(n, v, 0.0, 2.0), Domain(0.0, 2.0)),
])
def test_domain_messages_are_the_validators_messages(check, domain):
    for value in (-1.0, 0.0, 2.0, 2.5, 7.0):
        try:
            check("x", value)
        except ParameterError as exc:
            assert domain.message("x", value) == str(exc)
        else:
            assert domain.message("x", value) == ""


def test_the_equivalent_smd_of_a_biqs_table():
    table = {"k": [1000.0, 2000.0], "n": [2, 3], "theta0_deg": [30.0, 40.0]}
    smd = build_models("smd", table, equivalent=True).model
    reference = biqs.SMD.equivalent(build_models("biqs", table).model)
    np.testing.assert_allclose(smd.packed_constants, reference.packed_constants, rtol=1e-15)
    own = build_models("smd", {"k": [100.0, 200.0], "Cd": 2.0}).model
    np.testing.assert_array_equal(own.k, [100.0, 200.0])


def test_polynomial_coefficients_are_named_c_i_and_k_i():
    batch = build_models("polynomial", {"k3": [1e6, 2e6], "c2": 5.0, "k1": 300.0},
                         u_range=(-0.1, 0.1))
    model = batch.model
    np.testing.assert_array_equal(model.elastic_coefficients[3], [1e6, 2e6])
    assert float(model.elastic_coefficients[1][0]) == 300.0
    assert float(model.damping_coefficients[2][0]) == 5.0
    assert model.polynomial_degree == 3 and model.bounds(0) == (-0.1, 0.1)
    assert [p.units for p in batch.parameters if p.name in ("c2", "k3")] == ["N s/m^3", "N/m^3"]
    with pytest.raises(ParameterError, match="unknown parameter 'k0'"):
        build_models("polynomial", {"k0": 1.0})


def test_custom_parameters_come_from_the_expression():
    assert [p.name for p in design_parameters("custom", force="k*u + c*du")] == \
        ["m1", "m2", "kb", "inerter", "c", "k"]
    batch = build_models("custom", {"k": [1.0, -2.0, 3.0], "c": 0.5}, force="k*u + c*du",
                         u_range=(-0.1, 0.1))
    assert batch.statuses == [Status.OK, Status.INVALID_DESIGN, Status.OK]
    assert "negative" in batch.message[1]
    assert batch.model.batch_shape == (2,) and batch.model.u_max.tolist() == [0.1, 0.1]
    with pytest.raises(ParameterError, match="parameter k of isolator 'custom' has no default"):
        build_models("custom", {"c": 1.0}, force="k*u + c*du")
    with pytest.raises(ParameterError, match="parameters c, k, k3 of isolator 'custom' have no "
                                             "default: give their values"):
        build_models("custom", {}, force="k*u + k3*u**3 + c*du")
    with pytest.raises(ParameterError, match="needs its force law"):
        build_models("custom", {"k": 1.0})
    with pytest.raises(ParameterError, match="function 'gamma' is not allowed"):
        build_models("custom", {"k": 1.0}, force="k*gamma(u)")


def test_table_errors_stop_the_whole_table():
    with pytest.raises(ParameterError, match="option 'form' .* does not apply to isolator 'qzs'"):
        build_models("qzs", {}, form="taylor")
    with pytest.raises(ParameterError, match="unknown parameter 'kd' of isolator 'qzs'"):
        build_models("qzs", {"kd": 1.0})
    assert float(build_models("qzs", {"cd": 1.0}).table["Cd"][0]) == 1.0      # cd is accepted for Cd
    with pytest.raises(ParameterError, match="different lengths"):
        build_models("qzs", {"kv": [900.0, 1000.0], "ko": [1.0, 2.0, 3.0]})
    with pytest.raises(ParameterError, match="must be numbers"):
        build_models("qzs", {"kv": ["a"]})
    assert build_models("qzs", {"kv": [np.nan]}).message[0] == "kv must be finite, got nan"
