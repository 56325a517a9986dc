"""Units and descriptions in the modelDescription (FMI 2.0 and 3.0): each
variable's SI unit from what it measures, each unit declared once by its
base-unit exponents (checked against the SI definitions), descriptions from
the comments on the cards' lines; `fmpy validate` clean."""

import pytest

from conftest import ROOT

pytest.importorskip("fmpy", reason="FMPy is not installed (tools/python-env installs it)")
from fmpy import read_model_description  # noqa: E402
from fmpy.validation import validate_fmu  # noqa: E402
from fmu_support import export  # noqa: E402

# The SI definitions: N = kg m s^-2, J = N m, W = J/s.
SI = {
    "m": {"m": 1}, "m/s": {"m": 1, "s": -1}, "m/s2": {"m": 1, "s": -2}, "kg": {"kg": 1},
    "N": {"kg": 1, "m": 1, "s": -2}, "N/m": {"kg": 1, "s": -2}, "N*s/m": {"kg": 1, "s": -1},
    "J": {"kg": 1, "m": 2, "s": -2}, "W": {"kg": 1, "m": 2, "s": -3}, "s": {"s": 1},
}


def declared(md):
    """{unit name: {base unit: exponent}}, asserting each is declared once."""
    names = [u.name for u in md.unitDefinitions]
    assert len(names) == len(set(names)), names
    out = {}
    for unit in md.unitDefinitions:
        base = unit.baseUnit
        out[unit.name] = {k: getattr(base, k) for k in ("kg", "m", "s", "A", "rad") if base and getattr(base, k)}
    return out


@pytest.fixture(scope="module")
def exported(cli, tmp_path_factory):
    if not (cli.parent / "libgravelsim_fmi2.so").exists():
        pytest.skip("the FMU runtime is not built")
    tmp = tmp_path_factory.mktemp("units")
    return {version: export(cli, ROOT / "netlists" / "quarter_car.net", tmp / f"q{version}.fmu", "--fmi", version)
            for version in ("2", "3")}


@pytest.mark.parametrize("version", ["2", "3"])
def test_every_quarter_car_variable_has_its_unit(exported, version):
    fmu = exported[version]
    assert validate_fmu(str(fmu)) == []
    md = read_model_description(str(fmu))
    units = {v.name: v.unit for v in md.modelVariables}
    expected = {"speed": "m/s", "mb": "kg", "mw": "kg", "ks": "N/m", "bs": "N*s/m", "kt": "N/m",
                "zs": "m", "zu": "m", "azs": "m/s2", "defl": "m", "f_tyre": "N", "e(bs)": "J", "e(yroad)": "J"}
    if version == "3":
        expected["time"] = "s"
    assert {name: units[name] for name in expected} == expected
    definitions = declared(md)
    assert set(definitions) == set(expected.values())
    for name, exponents in definitions.items():
        assert exponents == SI[name], name


def test_descriptions_are_the_comments_on_the_cards_lines(exported):
    md = read_model_description(str(exported["2"]))
    described = {v.name: v.description for v in md.modelVariables}
    assert described["speed"] == "vehicle speed, m/s (the study: 5, 10, 20)"
    assert described["bs"] == "suspension spring N/m, damper N*s/m, tyre N/m"  # the comment of its .param line
    assert described["zs"] == ".print tran column"  # no comment on that line


def test_inputs_and_lines_of_their_own(cli, tmp_path):
    fmu = export(cli, ROOT / "tests" / "netlists" / "fmu" / "quarter_car_smooth_road.net", tmp_path / "r.fmu",
                 "--input", "yroad")
    assert validate_fmu(str(fmu)) == []
    variables = {v.name: v for v in read_model_description(str(fmu)).modelVariables}
    assert variables["yroad"].unit == "m" and variables["yroad"].description == "road height under the tyre"
    assert variables["zs"].description == "body and wheel heights"


def test_an_expression_that_scales_gets_no_unit_rather_than_a_wrong_one(cli, tmp_path):
    fmu = export(cli, ROOT / "netlists" / "halfcar_active.net", tmp_path / "car.fmu")
    assert validate_fmu(str(fmu)) == []
    units = {v.name: v.unit for v in read_model_description(str(fmu)).modelVariables}
    assert units["theta"] is None  # (x(rear)-x(front))/l is rad, which the FMU cannot tell from m
    assert units["i(ff)"] == "N" and units["i(af)"] == "N"
