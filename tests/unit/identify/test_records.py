"""Every bad record is refused with one line naming the problem; good ones read as written."""

from __future__ import annotations

import numpy as np
import pytest

import biqs
from biqs.errors import ParameterError, RecordError
from biqs.identify import FrequencyRecord, TimeRecord, fit, read_record


def write(tmp_path, text, name="rec.csv"):
    path = tmp_path / name
    path.write_text(text)
    return path


def test_a_time_record_reads_its_columns_and_load(tmp_path):
    path = write(tmp_path, "# impact test\nt,a1,u\n-0.01,0,0\n0,0.5,0\n0.01,0.2,0.001\n")
    r = read_record(path, impulse=0.6)
    assert isinstance(r, TimeRecord) and r.channel_names == ("a1", "u")
    assert r.t.tolist() == [-0.01, 0.0, 0.01] and r.impulse == 0.6 and r.origin == 0.0


def test_a_force_column_is_the_load_on_the_records_clock(tmp_path):
    path = write(tmp_path, "t,a1,F\n0.1,0,0\n0.2,0.5,3\n0.3,0.2,0\n")
    r = read_record(path)
    assert r.impulse is None and r.origin == 0.1
    assert r.load_history().impulse == pytest.approx(0.3)


def test_a_frequency_record_infers_its_sweep_direction(tmp_path):
    up = read_record(write(tmp_path, "omega,amplitude_y1\n1,0.1\n2,0.2\n"), force=2.0)
    down = read_record(write(tmp_path, "omega,amplitude_y1\n2,0.2\n1,0.1\n", "d.csv"), force=2.0)
    assert isinstance(up, FrequencyRecord) and (up.direction, down.direction) == ("up", "down")
    assert down.sweep_order.tolist() == [0, 1]
    given = read_record(write(tmp_path, "omega,amplitude_y1\n1,0.1\n2,0.2\n", "g.csv"),
                        force=2.0, direction="down")
    assert given.sweep_order.tolist() == [1, 0]


BAD = [
    ("t,a1\n0,1\n0.1,nan\n", {"impulse": 0.6}, "row 3: a1 = 'nan' is not a finite number"),
    ("t,a1\n0,1\n0.1,x\n", {"impulse": 0.6}, "row 3: a1 = 'x'"),
    ("t,a1\n0,1\n0.1,2\n0.1,3\n", {"impulse": 0.6}, "t must increase strictly"),
    ("t,a1,v9\n0,1,1\n0.1,2,2\n", {"impulse": 0.6}, "unknown column(s) v9"),
    ("x,a1\n0,1\n", {"impulse": 0.6}, "neither t"),
    ("t,a1\n0,1\n0.1\n", {"impulse": 0.6}, "row 3 has 1 values"),
    ("t\n0\n0.1\n", {"impulse": 0.6}, "no channel to fit"),
    ("t,a1\n0,1\n0.1,2\n", {}, "give one load"),
    ("t,a1,F\n0,1,1\n0.1,2,0\n", {"impulse": 0.6}, "two loads"),
    ("t,a1\n0,1\n0.1,2\n", {"impulse": 0.6, "force": 2.0}, "--force A is the amplitude"),
    ("t,a1\n0,1\n0.1,2\n", {"impulse": 0.6, "trigger": 5.0}, "outside the record"),
    ("t,a1\n0,1\n0.1,2\n", {"impulse": 0.0}, "finite non-zero"),
    ("t,a1,F\n0,1,0\n0.1,2,0\n", {}, "zero everywhere"),
    ("omega,amplitude_y1\n1,1\n2,2\n", {}, "force amplitude"),
    ("omega,amplitude_y1\n1,1\n2,2\n", {"force": 1.0, "impulse": 0.6}, "F = A cos"),
    ("omega,amplitude_y1\n1,1\n3,2\n2,2\n", {"force": 1.0}, "neither increases nor decreases"),
    ("omega,amplitude_y1\n0,1\n2,2\n", {"force": 1.0}, "must be > 0"),
    ("omega,a1\n1,1\n2,2\n", {"force": 1.0}, "unknown column(s) a1"),
    ("", {}, "empty"),
]


@pytest.mark.parametrize("text, options, words", BAD, ids=[b[2] for b in BAD])
def test_every_bad_record_is_refused_in_one_line_naming_the_problem(tmp_path, text, options,
                                                                    words):
    path = write(tmp_path, text)
    with pytest.raises(RecordError) as info:
        read_record(path, **options)
    message = str(info.value)
    assert words in message and str(path) in message and "\n" not in message


def test_a_force_file_that_misses_the_record_is_refused(tmp_path):
    force = write(tmp_path, "t,F\n5,1\n6,0\n", "force.csv")
    with pytest.raises(RecordError, match="does not overlap the record"):
        read_record(write(tmp_path, "t,a1\n0,1\n0.1,2\n"), force_csv=force)


def test_a_noise_level_must_be_of_a_channel_and_positive():
    with pytest.raises(RecordError, match="not a channel"):
        TimeRecord(t=[0, 1, 2], channels={"a1": [0, 1, 2]}, impulse=1.0, noise={"a2": 0.1})
    with pytest.raises(RecordError, match="must be > 0"):
        TimeRecord(t=[0, 1, 2], channels={"a1": [0, 1, 2]}, impulse=1.0, noise={"a1": -1})


def test_the_fit_refuses_unknown_integer_repeated_free_parameters_and_too_few_samples():
    record = TimeRecord(t=np.linspace(0, 1, 50), channels={"a1": np.ones(50)}, impulse=0.6)
    smd = biqs.SMD(2.0, 100.0, 100.0, 0.3)
    with pytest.raises(ParameterError, match="unknown free parameter 'kv'.*its parameters are"):
        fit(smd, record, ["kv"])
    with pytest.raises(ParameterError, match="the damper is 'Cd'"):
        fit(smd, record, ["cd"])
    with pytest.raises(ParameterError, match="whole numbers"):
        fit(biqs.BIQS(), record, ["n"])
    with pytest.raises(ParameterError, match="given twice"):
        fit(smd, record, ["k", "k"])
    with pytest.raises(ParameterError, match="outside its bounds"):
        fit(smd, record, ["k"], {"k": (200.0, 300.0)})
    with pytest.raises(ParameterError, match="k must be > 0"):
        fit(smd, record, ["k"], {"k": (-1.0, 300.0)})
    short = TimeRecord(t=[0.0, 0.1], channels={"a1": [1.0, 2.0]}, impulse=0.6)
    with pytest.raises(RecordError, match="not more than the 2 free parameters"):
        fit(smd, short, ["k", "Cd"])


def test_a_nan_correlation_is_not_a_pair_that_cannot_be_told_apart():
    from biqs.identify.uncertainty import covariance, identifiability_warnings
    rng = np.random.default_rng(0)
    J = np.c_[rng.standard_normal(50), np.zeros(50), rng.standard_normal(50)]  # b: no effect
    cov = covariance(np.ones(3), rng.standard_normal(50), J)
    assert np.isnan(cov.correlation[0, 1]) and not np.isfinite(cov.std[1])
    words = identifiability_warnings(["a", "b", "c"], cov, {"time"})
    assert not any("cannot be told apart" in w for w in words)
    assert any(w.startswith("the uncertainty of b is unknown") for w in words)
    assert identifiability_warnings(["a", "b", "c"], cov, {"time"}, [False, True, False]) == []


def test_read_records_shares_out_loads_and_noise_with_the_records_own_header(tmp_path):
    from biqs.identify import read_records
    a = tmp_path / "a.csv"
    a.write_text("  # an indented comment\nt,a1\n0,0\n0.01,1\n0.02,0.5\n")
    b = tmp_path / "b.csv"
    b.write_text("t,u\n0,0\n0.01,1e-3\n0.02,5e-4\n")
    first, second = read_records([a, b], impulse=[0.6, 1.2], noise={"a1": 0.02, "u": 1e-5})
    assert (first.impulse, second.impulse) == (0.6, 1.2)
    assert dict(first.noise) == {"a1": 0.02} and dict(second.noise) == {"u": 1e-5}
    with pytest.raises(ParameterError, match=r"no record has a channel a2 \(the channels "
                       rf"of the records: {a}: a1; {b}: u\)"):
        read_records([a, b], impulse=0.6, noise={"a2": 0.02})
    with pytest.raises(ParameterError, match="--impulse gives 3 values for 2 record"):
        read_records([a, b], impulse=[0.6, 1.2, 2.0])
