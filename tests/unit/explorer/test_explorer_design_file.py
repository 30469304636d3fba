"""The explorer's design file is the design file of the command line: one writer, and one
reader of its keys (names case-insensitive, as ``biqs info --config`` reads them)."""

import json
import math
import tomllib

import pytest
from click.testing import CliRunner

import biqs
from biqs.cli import cli
from biqs.cli.design import build_design, design_toml as cli_design_toml
from biqs.explorer import ExplorerDesign, design_toml, read_design_toml
from biqs.models.concept_spec import Concept


def test_the_angle_is_written_as_the_command_line_writes_it():
    design = ExplorerDesign.of_params(biqs.Params(theta0=math.radians(30.0)))
    text = design_toml(design)
    assert tomllib.loads(text)["theta0_deg"] == 30.0           # not 29.999999999999996
    cli = cli_design_toml(Concept("biqs", form=design.form), dict(design.values))
    strip = [line.split("  #")[0] for line in text.splitlines() if not line.startswith("#")]
    assert strip == [line for line in cli.splitlines() if not line.startswith("#")]
    assert "theta0_deg = 30.0  # deg" in text and "m1 = 2.0  # kg" in text


@pytest.mark.parametrize("design", [
    ExplorerDesign.of_params(biqs.Params(m1=2.5, k=1500.0, n=3, theta0=math.radians(35.0),
                                         c=0.15, kb=2.0, inerter=0.5), form="taylor"),
    ExplorerDesign(isolator="qzs", values={"L0": 0.12, "a": 0.05, "kv": 2000.0}),
    ExplorerDesign(isolator="polynomial", values={"c0": 1.5, "k1": 800.0, "k3": 1e6},
                   u_range=(-0.05, 0.05))])
def test_an_explorer_design_file_reads_back_in_both_readers(design, tmp_path):
    path = tmp_path / "design.toml"
    path.write_text(design_toml(design))
    fields = read_design_toml(path.read_bytes())
    cli = build_design(str(path), None, None)
    assert cli.isolator == fields["isolator"] == design.isolator
    assert cli.values == pytest.approx(fields["values"], rel=1e-12)
    assert fields["values"] == pytest.approx(design.values, rel=1e-12)
    result = CliRunner().invoke(cli_main(), ["info", "--config", str(path), "--json"])
    assert result.exit_code == 0, result.output
    shown = json.loads(result.output)["params"]
    assert {k: v for k, v in shown.items() if k in fields["values"]} == \
        pytest.approx({k: v for k, v in fields["values"].items() if k in shown}, rel=1e-12)
    result = CliRunner().invoke(cli_main(), ["impulse", "--config", str(path), "--t-end", "0.5",
                                             "--json"])
    assert result.exit_code == 0, result.output


def cli_main():
    return cli


@pytest.mark.parametrize("text, key, value", [(b'isolator = "qzs"\nl0 = 0.1\n', "L0", 0.1),
                                              (b'isolator = "qzs"\ncd = 2.5\n', "Cd", 2.5),
                                              (b'isolator = "qzs"\nKV = 800.0\n', "kv", 800.0),
                                              (b"CD = 0.3\n", "Cd", 0.3)])
def test_keys_are_read_case_insensitively_as_the_command_line_reads_them(text, key, value,
                                                                        tmp_path):
    assert read_design_toml(text)["values"][key] == value
    path = tmp_path / "d.toml"
    path.write_bytes(text)
    assert build_design(str(path), None, None).values[key] == value
