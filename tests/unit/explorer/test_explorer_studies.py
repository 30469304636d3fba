"""Studies of every concept in the explorer: the study's concept and options read from its
store, its own coordinates as columns, a clicked design loaded as a design of that concept
whose response (computed by the explorer's own path) equals the study's metrics; a study
the explorer cannot show is refused in one line."""

import tomllib

import numpy as np
import pytest

import biqs
from biqs.design import FrequencySettings, open_study, parse_config, run_study
from biqs.errors import ParameterError
from biqs.explorer.app import Explorer
from biqs.explorer.design import ExplorerDesign
from biqs.explorer.study_data import StudyData, load_study
from biqs.status import Status

pytest.importorskip("panel")
SPACE = '[space]\nsampling = "grid"\nsamples = 3\n'
IMPULSE = "[impulse]\nimpulse = 0.6\nt_end = 1.0\ndt = 0.005\n"
#: The explorer's own settings before a click (its load and times differ from the studies').
BASE = ExplorerDesign(harmonics=3, omega=(0.5, 20.0, 40), t_end=2.0, dt=0.01, impulse=0.4)
IMPULSE_METRICS = ("max_abs_y1", "max_abs_y2", "max_abs_v2", "max_abs_a2", "max_abs_u")


def _study(tmp_path, text):
    out = tmp_path / "s.zarr"
    run_study(parse_config(tomllib.loads(text)), out, progress=False)
    return out


def _stored(path, names, index):
    """The design ``index`` as the store holds it (read with xarray, not with StudyData)."""
    ds = open_study(path).load()
    return {name: float(ds[name][index]) for name in names}


def _click(page, index):
    page.study_panel.source.selected.indices = [index]
    return page.study_panel.loaded.object


def _assert_metrics_equal(page, study, index):
    shown = page.views.response.metrics.as_dict()
    for name in IMPULSE_METRICS:
        assert float(shown[name]) == pytest.approx(study.metrics[name][index], rel=1e-9), name


def test_a_qzs_study_shows_its_coordinates_and_a_click_loads_that_qzs(tmp_path):
    path = _study(tmp_path, 'isolator = "qzs"\nu_range = [-0.05, 0.05]\n' + SPACE +
                  "[space.ranges]\nkv = [700.0, 1200.0]\n" + IMPULSE)
    study = load_study(path)
    assert study.concept == biqs.models.concept_spec.Concept("qzs", u_range=(-0.05, 0.05))
    assert study.names == biqs.models.concept_spec.Concept("qzs").names
    page = Explorer(study, design=BASE)
    panel = page.study_panel
    assert panel.colour.value == "kv" and "k" not in panel.colour.options
    assert set(study.names) <= set(panel.colour.options)
    assert "qzs designs" in page.study_panel.figure.title.text
    names = [c.key for c in ExplorerDesign(isolator="qzs").controls]
    for index in (1, 2):                       # 950 and 1200 N/m: above the QZS condition
        line = _click(page, index)
        assert f"Loaded design {index}" in line and "qzs design" in line
        design = page.views.design
        assert design.isolator == "qzs" and design.u_range == (-0.05, 0.05)
        assert design.values == pytest.approx(_stored(path, names, index), rel=1e-12)
        assert page.inputs["kv"].value == pytest.approx(design.values["kv"])
        assert (design.impulse, design.t_end, design.dt) == (0.6, 1.0, 0.005)
        _assert_metrics_equal(page, study, index)
    assert "<th>kv</th>" in (panel._listing(np.array([0, 1])))
    # design 0 (kv = 700 N/m) is below the QZS condition: the study says so, and so does the page
    assert study.status[0] == Status.INVALID_DESIGN
    views = page.views
    _click(page, 0)
    assert page.views is views and "Invalid input" in page.status.object
    assert any("kv" in m.object or "ko" in m.object for m in page.messages.values())
    with pytest.raises(ParameterError, match="qzs designs, not BIQS"):
        study.params(1)


def test_an_equivalent_smd_study_loads_each_design_as_its_smd(tmp_path):
    path = _study(tmp_path, 'isolator = "smd"\n[fixed]\nn = 3\n' + SPACE +
                  "[space.ranges]\nk = [800.0, 1600.0]\n" + IMPULSE)
    study = load_study(path)
    assert "theta0_deg" in study.parameters and study.concept.equivalent
    page = Explorer(study, design=BASE)
    line = _click(page, 2)
    assert "equivalent SMD" in line
    smd = biqs.SMD.equivalent(biqs.Params(k=_stored(path, ["k"], 2)["k"], n=3))
    design = page.views.design
    assert design.isolator == "smd"
    assert design.values["k"] == pytest.approx(float(smd.k), rel=1e-12)
    assert design.values["Cd"] == pytest.approx(float(smd.Cd), rel=1e-12)
    _assert_metrics_equal(page, study, 2)


def test_a_pulse_study_loads_each_design_with_its_own_duration(tmp_path):
    path = _study(tmp_path, 'isolator = "polynomial"\n[fixed]\nk3 = 1e5\n'
                  '[space]\nsampling = "grid"\nsamples = 2\n[space.ranges]\n'
                  "k1 = [400.0, 1200.0]\nduration = [0.02, 0.05]\n"
                  "[impulse]\nt_end = 1.0\ndt = 0.002\n"
                  '[load]\nkind = "half-sine"\nimpulse = 0.5\n'
                  "[frequency]\nomega = [1.0, 10.0, 5]\nforce_amplitude = 1.5\nharmonics = 3\n")
    study = load_study(path)
    page = Explorer(study, design=BASE)
    assert "duration" in page.study_panel.colour.options
    for index in range(4):
        _click(page, index)
        design = page.views.design
        assert (design.isolator, design.load, design.impulse) == ("polynomial", "half-sine", 0.5)
        assert design.duration == _stored(path, ["duration"], index)["duration"]
        assert design.values["k1"] == _stored(path, ["k1"], index)["k1"]
        assert (design.omega, design.force_amplitude, design.harmonics) == \
            ((1.0, 10.0, 5), 1.5, 3)
        assert page.inputs["load"].value == "half-sine"
        _assert_metrics_equal(page, study, index)


def test_a_custom_study_loads_its_force_and_a_load_the_explorer_lacks_is_said(tmp_path):
    force = "k*u + c*du*(1 + u**2)"
    path = _study(tmp_path, f'isolator = "custom"\n[custom]\nforce = "{force}"\n[fixed]\n'
                  "c = 2.0\n" + SPACE + "[space.ranges]\nk = [100.0, 1200.0]\n" +
                  IMPULSE.replace("dt = 0.005", 'dt = 0.005\non = "m2"'))
    page = Explorer(load_study(path), design=BASE)
    line = _click(page, 1)
    design = page.views.design
    assert (design.isolator, design.force, page.inputs["force"].value) == ("custom", force, force)
    assert design.values["k"] == _stored(path, ["k"], 1)["k"]
    assert "(impulse on m2)" in line and "load is kept" in line
    assert (design.load, design.impulse) == ("impulse", BASE.impulse)


def test_a_design_the_explorer_refuses_is_one_line(tmp_path, monkeypatch):
    path = _study(tmp_path, 'isolator = "qzs"\n' + SPACE + "[space.ranges]\nkv = [900.0, 1200.0]\n"
                  + IMPULSE)
    page = Explorer(load_study(path), design=BASE)
    views = page.views

    def refuse(self, index, base=None):
        raise ParameterError("kv must be <= 1000, got 1200")

    monkeypatch.setattr(StudyData, "design", refuse)
    line = _click(page, 2)
    assert line.count("⚠") == 1 and "cannot be shown: kv must be &lt;= 1000" in line
    assert page.views is views


def test_a_study_the_explorer_cannot_show_is_refused_in_one_line(tmp_path, capsys):
    path = _study(tmp_path, 'isolator = "custom"\n[custom]\nforce = "strategy*u + c*du"\n'
                  "[fixed]\nc = 2.0\n" + SPACE + "[space.ranges]\nstrategy = [100.0, 1200.0]\n"
                  + IMPULSE)
    with pytest.raises(ParameterError, match="cannot show study .*'strategy'"):
        load_study(path)
    from biqs.cli import main

    assert main(["explore", "--no-browser", "--study", str(path)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "cannot show study" in err and "Traceback" not in err


@pytest.mark.parametrize("text", [
    SPACE + "[space.ranges]\nk = [800.0, 1200.0]\n" + IMPULSE,
    SPACE + "[space.ranges]\nk = [800.0, 1200.0]\n[impulse]\nt_end = 1.0\ndt = 0.002\n"
    '[load]\nkind = "half-sine"\nimpulse = 0.5\nduration = 0.04\n'
    "[frequency]\nomega = [1.0, 10.0, 5]\nforce_amplitude = 1.5\nharmonics = 3\n"])
def test_a_study_is_read_back_with_the_settings_it_ran_with(text, tmp_path):
    from biqs.design.config.study import stored_settings
    config = parse_config(tomllib.loads(text))
    assert stored_settings(config.as_dict()) == (config.impulse, config.frequency)
    path = _study(tmp_path, text)
    design = load_study(path).design(1, BASE)
    impulse, frequency = config.impulse, config.frequency or FrequencySettings(
        omega=BASE.omega, force_amplitude=BASE.force_amplitude, harmonics=BASE.harmonics)
    kind = impulse.load.kind if impulse.load is not None else "impulse"
    assert (design.load, design.impulse, design.t_end, design.dt) == \
        (kind, impulse.impulse, impulse.t_end, impulse.dt)
    assert (design.omega, design.force_amplitude, design.harmonics) == \
        (frequency.omega, frequency.force_amplitude, frequency.harmonics)


def test_an_equivalent_smd_is_shown_with_the_parameters_the_smd_declares(tmp_path):
    path = _study(tmp_path, 'isolator = "smd"\n' + SPACE + "[space.ranges]\nk = [800.0, 1200.0]\n"
                  "[space.choices]\nn = [2, 3]\n" + IMPULSE)
    study = load_study(path)
    own = biqs.models.concept_spec.Concept("smd", equivalent=False).names
    assert tuple(study.design(0, BASE).values) == own
