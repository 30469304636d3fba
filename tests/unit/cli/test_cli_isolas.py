"""``biqs frf --isolas`` (issue 11): the isolas of the search, in JSON, text and plot.

Independent truths: the API's search (:func:`biqs.find_isolas`, itself tested
against the closed-form HB1 amplitude equation in tests/validation/test_isolas.py)
on the Duffing isolator with the dipping damping ``D = 0.13 - u^2 + u^4``
(``--isolator polynomial`` with its coefficients as flags), and the BIQS, whose
damping rises along its backbone: no isola.
"""

import json

import numpy as np
import pytest

import biqs
from biqs.analysis.modes.isolas import find_isolas
from biqs.cli import main
from biqs.models.polynomial import Polynomial

DUFFING = Polynomial(2.0, 2.0, damping=(0.13, 0.0, -1.0, 0.0, 1.0),
                             elastic=(0.0, 1.0, 0.0, 1.0))
#: The polynomial flags of DUFFING.
DUFFING_FLAGS = ["--isolator", "polynomial", "--m1", "2", "--m2", "2", "--c0", "0.13",
                 "--param", "c2=-1", "--param", "c4=1", "--k1", "1", "--param", "k3=1"]
ARGS = ["frf", "--omega", "0.5:3:100", "--force", "0.04", "--harmonics", "1", "--isolas",
        *DUFFING_FLAGS]


def run(args, capsys):
    code = main(args)
    out = capsys.readouterr()
    return code, out.out, out.err


@pytest.fixture
def duffing():
    """The flags of ARGS build DUFFING: the same force at every state."""
    from biqs.cli.design import build_design

    design = build_design(None, "polynomial", None, m1=2.0, m2=2.0, c0=0.13, k1=1.0,
                          extra=("c2=-1", "c4=1", "k3=1"))
    u, du = np.meshgrid(np.linspace(-1.5, 1.5, 7), np.linspace(-2.0, 2.0, 5))
    assert np.allclose(design.model.force(u, du), DUFFING.force(u, du), rtol=1e-14, atol=0)
    assert (design.model.m1, design.model.m2) == (DUFFING.m1, DUFFING.m2)


def test_the_duffing_isola_in_the_json_is_the_api_search(duffing, capsys):
    code, out, _ = run([*ARGS, "--json"], capsys)
    assert code == 0
    data = json.loads(out)
    api = find_isolas(DUFFING, 0.04, (0.5, 3.0), harmonics=1, amplitude_max=2.0)
    assert len(data["isolas"]) == len(api.isolas) == 1
    got, ref = data["isolas"][0], api.isolas[0].as_dict()
    for key in ("omega_min", "omega_max", "max_amplitude_y1"):
        assert got[key] == pytest.approx(ref[key], rel=1e-6)
    search = data["isola_search"]
    assert search["omega_range"] == [0.5, 3.0] and search["force"] == 0.04
    assert search["harmonics"] == 1 and search["backbone_amplitude_max"] > 1.12


def test_text_and_plot(duffing, capsys, tmp_path):
    plot = tmp_path / "f.png"
    code, out, _ = run([*ARGS, "--plot", str(plot)], capsys)
    assert code == 0 and plot.stat().st_size > 0
    assert "ISOLAS: 1 found (F = 0.04, omega 0.5 to 3 rad/s, HB1" in out
    assert "isola 0: omega 1.2" in out


def test_above_the_isola_force_range_there_is_none(duffing, capsys):
    # at F = 0.1 (P = 0.05 > 0.041, the resonance force's local maximum) the isola has merged
    # with the primary branch: a single root of F_b = F, nothing detached
    code, out, _ = run(["frf", "--omega", "0.5:3:100", "--force", "0.1", "--harmonics", "1",
                        "--isolas", *DUFFING_FLAGS], capsys)
    assert code == 0 and "ISOLAS: no isola found (F = 0.1, omega 0.5 to 3 rad/s" in out


def test_the_biqs_has_none(capsys):
    code, out, _ = run(["frf", "--omega", "3:9:60", "--harmonics", "1", "--force", "0.5",
                        "--isolas", "--json"], capsys)
    assert code == 0
    data = json.loads(out)
    assert data["isolas"] == [] and data["isola_search"]["omega_range"] == [3.0, 9.0]
    bounds = biqs.BIQS(biqs.Params()).bounds()
    assert data["isola_search"]["backbone_amplitude_max"] < (bounds[1] - bounds[0])


def test_isolas_refuse_a_multitone_force(capsys):
    code, _, err = run(["frf", "--omega", "3:9:20", "--tones", "0.5,0.1", "--harmonics", "3",
                        "--isolas"], capsys)
    assert code == 2 and "--isolas" in err and "--tones" in err
