import math

import pytest
from hypothesis import given

import biqs
from biqs.errors import ParameterError
from tests.conftest import valid_params


def test_reference_values():
    p = biqs.Params()
    assert (p.m1, p.m2, p.k, p.n, p.l, p.c, p.Cd, p.kb) == (2.0, 100.0, 1200.0, 2, 0.2, 0.2, 0.1, 0.0)
    assert p.theta0 == pytest.approx(math.pi / 6)
    assert p.theta0_deg == pytest.approx(30.0)
    assert p.n_joints == 7


def test_replace_validates_and_is_frozen():
    p = biqs.Params()
    q = p.replace(n=3, k=1500)
    assert (q.n, q.k, p.n) == (3, 1500.0, 2)
    with pytest.raises(AttributeError):
        p.n = 4  # type: ignore[misc]
    with pytest.raises(ParameterError, match="unknown parameter.*bogus"):
        p.replace(bogus=1)
    with pytest.raises(ParameterError, match="k must be > 0"):
        p.replace(k=-1)


@pytest.mark.parametrize("field,value,pattern", [
    ("m1", 0.0, r"m1 must be > 0, got 0.0"),
    ("m2", -5.0, r"m2 must be > 0, got -5.0"),
    ("k", float("nan"), r"k must be finite"),
    ("l", float("inf"), r"l must be finite"),
    ("l", 0.0, r"l must be > 0"),
    ("n", 0, r"n must be a positive integer \(>= 1\), got 0"),
    ("n", 2.5, r"n must be a positive integer, got 2.5"),
    ("n", True, r"n must be a positive integer"),
    ("theta0", 0.0, r"theta0 must satisfy 0 < theta0 < pi/2.*got 0.0"),
    ("theta0", math.pi / 2, r"theta0 must satisfy 0 < theta0 < pi/2"),
    ("theta0", -0.1, r"theta0 must satisfy"),
    ("c", -0.1, r"c must be >= 0, got -0.1"),
    ("Cd", -1.0, r"Cd must be >= 0, got -1.0"),
    ("kb", -1.0, r"kb must be >= 0, got -1.0"),
    ("m1", "2", r"m1 must be a real number, got '2'"),
])
def test_bad_values_name_field_value_and_range(field, value, pattern):
    with pytest.raises(ParameterError, match=pattern):
        biqs.Params(**{field: value})
    assert issubclass(ParameterError, ValueError)


def test_integral_float_n_is_accepted():
    assert biqs.Params(n=3.0).n == 3
    assert isinstance(biqs.Params(n=3.0).n, int)


@given(valid_params())
def test_random_valid_params_round_trip(p):
    assert p.replace() == p
    assert biqs.Params(**p.as_dict()) == p


@pytest.mark.parametrize("field,value,limit", [
    ("m1", 0.0, 0.0), ("c", -0.1, 0.0), ("n", 0, 1), ("theta0", 2.0, math.pi / 2), ("k", "x", None),
])
def test_parameter_errors_carry_field_value_and_limit(field, value, limit):
    with pytest.raises(ParameterError) as info:
        biqs.Params(**{field: value})
    e = info.value
    assert (e.field, e.value) == (field, value)
    assert e.limit == (pytest.approx(limit) if limit is not None else None)
    with pytest.raises(ParameterError) as unknown:
        biqs.Params().replace(bogus=3)
    assert (unknown.value.field, unknown.value.value) == ("bogus", 3)


def test_messages_show_plain_numbers_for_numpy_scalars():
    import numpy as np

    for kwargs, text in ((dict(m1=np.float64(0.0)), "m1 must be > 0, got 0.0"),
                         (dict(n=np.float64(2.5)), "n must be a positive integer, got 2.5"),
                         (dict(theta0=np.float32(0.0)), "got 0.0")):
        with pytest.raises(ParameterError) as info:
            biqs.Params(**kwargs)
        assert text in str(info.value) and "np." not in str(info.value)
        assert type(info.value.value) in (float, int)
