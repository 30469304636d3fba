"""The explorer's compute layer (no Panel): views equal the library's own results, invalid
input names its control, the linkage drawing follows Eqs. (1), (4), the TOML round-trips
through the CLI's strict reader, the study's data and the downloads."""

import math

import numpy as np
import pytest

import biqs
from biqs.design import DesignSpace, ImpulseSettings, StudyConfig, run_study
from biqs.explorer import ExplorerDesign, ViewError, compute_views, design_toml, read_design_toml
from biqs.explorer.compute import ViewCache, damping_curve, design_from_controls
from biqs.explorer.export import frf_csv, srs_csv, time_csv
from biqs.explorer.linkage import linkage_shape
from biqs.explorer.study_data import load_study
from biqs.models.geometry import rise

FAST = dict(harmonics=3, omega=(0.5, 20.0, 60), t_end=2.0)


def controls(design=ExplorerDesign(), **changes):
    values = {c.key: c.value(design.values) for c in design.controls}
    values.update(isolator=design.isolator, form=design.form, force=design.force,
                  load=design.load, impulse=design.impulse,
                  duration=design.duration, force_amplitude=design.force_amplitude,
                  harmonics=design.harmonics, strategy=design.strategy)
    values.update(changes)
    return values


def test_views_are_the_library_results():
    d = ExplorerDesign(**FAST)
    v = compute_views(d)
    iso = biqs.BIQS(d.params)
    f = biqs.frequency_response(iso, np.linspace(0.5, 20.0, 60), 2.0, harmonics=3)
    np.testing.assert_array_equal(v.frf.amplitude_y1, f.amplitude_y1)
    r = biqs.impulse_response(iso, 0.6, 2.0, 0.01)
    np.testing.assert_array_equal(v.response.a2, r.a2)
    assert v.natural_frequency == pytest.approx(7.1414, abs=1e-4)
    assert v.u_range == pytest.approx((-0.4, 0.4))
    np.testing.assert_allclose(v.smd_frf.transmissibility,
                               biqs.frequency_response(biqs.SMD.equivalent(d.params),
                                                       f.omega, 2.0, harmonics=1).transmissibility)
    s = biqs.response_srs(r, v.srs.frequency_hz)
    np.testing.assert_array_equal(v.srs.srs, s.srs)


def test_natural_frequency_of_n3_and_the_equivalent_smd():
    assert compute_views(ExplorerDesign.of_params(biqs.Params(n=3), **FAST)
                         ).natural_frequency == pytest.approx(4.76, abs=5e-3)
    k, cd = biqs.SMD.equivalent(biqs.Params()).k, biqs.SMD.equivalent(biqs.Params()).Cd
    smd = compute_views(ExplorerDesign(isolator="smd", values={"k": k, "Cd": cd}, **FAST))
    assert isinstance(smd.model, biqs.SMD) and smd.natural_frequency == pytest.approx(7.1414,
                                                                                         abs=1e-4)


def test_a_pulse_uses_a_step_with_its_end_on_the_grid():
    d = ExplorerDesign(load="half-sine", duration=0.05, **FAST)
    assert d.step == pytest.approx(0.005)
    v = compute_views(d)
    r = biqs.transient_response(biqs.BIQS(d.params), biqs.loads.HalfSine(0.6, 0.05), 2.0, 0.005)
    np.testing.assert_array_equal(v.response.a1, r.a1)


def test_a_large_impulse_is_the_linkage_limit_beside_the_impulse():
    with pytest.raises(ViewError) as info:
        compute_views(ExplorerDesign(impulse=5.0, **FAST))
    assert info.value.control == "impulse" and "u_max" in info.value.message


def test_a_large_force_is_the_linkage_limit_beside_the_force_amplitude():
    with pytest.raises(ViewError) as info:
        compute_views(ExplorerDesign(force_amplitude=500.0, **FAST))
    assert info.value.control == "force_amplitude"


@pytest.mark.parametrize("key, value", [("k", -1.0), ("n", 0), ("theta0_deg", 95.0),
                                        ("c", -0.1), ("m1", None)])
def test_an_out_of_range_parameter_is_named_beside_its_control(key, value):
    with pytest.raises(ViewError) as info:
        design_from_controls(controls(**{key: value}))
    assert info.value.control == key


def test_controls_give_the_design():
    d = design_from_controls(controls(n=3, theta0_deg=45.0, harmonics=5))
    assert d.params == biqs.Params(n=3, theta0=math.radians(45.0)) and d.harmonics == 5
    assert d.isolator == "biqs" and d.values["theta0"] == pytest.approx(math.pi / 4)
    base = ExplorerDesign(**FAST)
    assert design_from_controls(controls(base, load="haversine"), base) == base.replace(
        load="haversine")                            # what has no control comes from base
    with pytest.raises(ViewError) as info:
        design_from_controls(controls(impulse=-1.0))
    assert info.value.control == "impulse"


def test_the_cache_reuses_the_frequency_response_when_only_the_load_changes():
    cache = ViewCache()
    a = compute_views(ExplorerDesign(**FAST), cache)
    b = compute_views(ExplorerDesign(impulse=0.8, **FAST), cache)
    assert b.frf is a.frf and b.response is not a.response
    c = compute_views(ExplorerDesign(force_amplitude=1.0, **FAST), cache)
    assert c.response is a.response and c.frf is not a.frf


def test_damping_curve_is_eq23_inside_the_valid_range():
    iso = biqs.BIQS(biqs.Params())
    u, d = damping_curve(iso)
    low, high = iso.bounds()
    assert low < u[0] and u[-1] < high and d.shape == u.shape
    np.testing.assert_allclose(d, iso.damping(u))


@pytest.mark.parametrize("y1, y2", [(0.03, 0.001), (-0.05, 0.02), (0.1, 0.1)])
def test_linkage_follows_the_geometry(y1, y2):
    p = biqs.Params()
    shape = linkage_shape(p, y1, y2)
    u = y1 - y2
    assert shape.rods.shape == (4 * p.n, 2, 2) and shape.joints.shape == (3 * p.n + 1, 2)
    lengths = np.linalg.norm(shape.rods[:, 1] - shape.rods[:, 0], axis=1)
    np.testing.assert_allclose(lengths, p.l)                      # rigid rods
    np.testing.assert_allclose(shape.stretch, 2 * rise(u, p.n, p.l, p.theta0))   # Eq. (4)
    gap = shape.masses[1, 0] - shape.masses[0, 2]
    assert gap == pytest.approx(2 * p.n * p.l * math.sin(p.theta0) - u)     # u > 0 closes it
    # each mass is drawn where its own displacement puts it (positive y towards m2)
    span0 = p.n * p.l * math.sin(p.theta0)
    assert shape.masses[0, 2] == pytest.approx(-span0 + y1)
    assert shape.masses[1, 0] == pytest.approx(span0 + y2)
    rest = linkage_shape(p, 0.0, 0.0)
    moved = shape.masses - rest.masses
    np.testing.assert_allclose(moved[0, [0, 2]], y1, atol=1e-15)
    np.testing.assert_allclose(moved[1, [0, 2]], y2, atol=1e-15)


def test_toml_round_trips(tmp_path):
    p = biqs.Params(m1=2.5, k=1500.0, n=3, theta0=math.radians(35.0), c=0.15, kb=2.0,
                    inerter=0.5)
    design = ExplorerDesign.of_params(p, form="taylor")
    fields = read_design_toml(design_toml(design).encode())
    assert fields["isolator"] == "biqs" and fields["form"] == "taylor"
    assert ExplorerDesign(**fields).params == p
    import tomllib
    text = tomllib.loads(design_toml(design))
    assert text["theta0_deg"] == pytest.approx(35.0) and text["n"] == 3 and text["Cd"] == 0.1


@pytest.mark.parametrize("text, words", [(b"k = -1\n", "k must be > 0"),
                                         (b"speed = 3\n", "unknown parameter 'speed'"),
                                         (b'isolator = "qzs"\nn = 3\n',
                                          "unknown parameter 'n' of isolator 'qzs'"),
                                         (b'isolator = "qzs"\na = 0.5\n', "a must be <= L0"),
                                         (b'isolator = "maglev"\n', "isolator must be one of biqs, smd"),
                                         (b'isolator = "custom"\nk = 1.0\n', "needs its force"),
                                         (b'isolator = "smd"\nform = "exact"\n', "form"),
                                         (b"k = true\n", "k must be a finite number"),
                                         (b"k = [\n", "not valid TOML"),
                                         (b"\xff\xfe", "not UTF-8")])
def test_an_imported_toml_is_validated_strictly(text, words):
    with pytest.raises(biqs.ParameterError, match=words) as info:
        read_design_toml(text, "/somewhere/bad.toml")
    assert "design file bad.toml" in str(info.value) and "/somewhere" not in str(info.value)


def test_downloads_are_csv_of_the_views():
    v = compute_views(ExplorerDesign(**FAST))
    lines = frf_csv(v).decode().splitlines()
    assert lines[0].startswith("omega,amplitude_y1") and "smd_transmissibility" in lines[0]
    assert len(lines) == 61
    header = time_csv(v).decode().splitlines()[0]
    assert header.split(",")[:3] == ["t", "y1", "y2"]
    rows = np.loadtxt(srs_csv(v).decode().splitlines()[1:], delimiter=",")
    np.testing.assert_allclose(rows[:, 1], v.srs.srs, rtol=1e-9)


def test_study_data(tmp_path):
    space = DesignSpace(ranges={"k": (800.0, 1600.0)}, choices={"n": [2, 3]}, samples=6,
                        sampling="random", seed=2)
    run_study(StudyConfig(space=space, impulse=ImpulseSettings(t_end=1.0)), tmp_path / "s.zarr")
    study = load_study(tmp_path / "s.zarr")
    designs = space.designs()
    assert study.size == 6 and "max_abs_a2" in study.metrics
    assert study.params(4) == biqs.Params(k=float(designs["k"][4]), n=int(designs["n"][4]))
    box = (800.0, 1200.0, -1.0, 10.0)
    inside = study.inside("k", "max_abs_a2", box)
    np.testing.assert_array_equal(inside, np.flatnonzero(designs["k"] <= 1200.0))
    with pytest.raises(biqs.ParameterError):
        load_study(tmp_path)
