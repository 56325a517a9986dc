"""Tunable parameters: a damper rate changed between two steps of a running
co-simulation gives the trajectory of a netlist that switches it at that
time (a behavioural source adding the difference from then on)."""

import numpy as np
import pytest

from conftest import ROOT

pytest.importorskip("fmpy", reason="FMPy is not installed (tools/python-env installs it)")
from fmpy import read_model_description, simulate_fmu  # noqa: E402
from fmu_support import drive, export, run_table, with_reltol  # noqa: E402

NETLIST = ROOT / "tests" / "netlists" / "fmu" / "quarter_car_smooth_road.net"
BS, BS_LATER, SWITCH = 1000.0, 3000.0, 0.5
STEP, STOP, RELTOL = 1e-3, 1.5, 1e-7


@pytest.fixture(scope="module")
def switched(cli, tmp_path_factory):
    """The netlist with the damper's rate switched from BS to BS_LATER at SWITCH."""
    tmp = tmp_path_factory.mktemp("switched")
    text = NETLIST.read_text()
    card = f"Bswitch body wheel I={{{BS_LATER - BS}*(v(body)-v(wheel))*(time >= {SWITCH})}}\n"
    netlist = tmp / "switched.net"
    netlist.write_text(text.replace("\n.tran", "\n" + card + ".tran", 1))
    header, data = run_table(cli, with_reltol(netlist, tmp, RELTOL), tmp)
    return {name: data[:, header.index(name)] for name in ("time", "zs", "zu")}


@pytest.fixture(scope="module")
def fmu(cli, tmp_path_factory):
    if not (cli.parent / "libgravelsim_fmi2.so").exists():
        pytest.skip("the FMU runtime is not built")
    return export(cli, NETLIST, tmp_path_factory.mktemp("fmu") / "tunable.fmu")


def assert_same_trajectory(result, reference, within):
    n = len(reference["time"])
    assert np.allclose(result["time"][:n], reference["time"], atol=1e-9)
    for name in ("zs", "zu"):
        peak = np.max(np.abs(reference[name]))
        error = np.max(np.abs(result[name][:n] - reference[name]))
        assert error <= within * peak, (name, error / peak)


def test_the_damper_rate_is_tunable_and_the_run_length_fixed(fmu, cli, tmp_path):
    variables = {v.name: v for v in read_model_description(str(fmu)).modelVariables}
    assert variables["bs"].variability == "tunable" and variables["ks"].variability == "tunable"
    other = export(cli, ROOT / "tests" / "netlists" / "fmu" / "mass_damper.net", tmp_path / "md.fmu")
    variables = {v.name: v for v in read_model_description(str(other)).modelVariables}
    assert variables["tend"].variability == "fixed"  # it is the .tran card's stop time
    assert variables["m"].variability == "tunable"


def test_damper_rate_set_between_steps_equals_the_switched_netlist(fmu, switched):
    def retune(slave, t):
        if abs(t - SWITCH) < STEP / 2:
            slave.fmu.setReal([slave.vr["bs"]], [BS_LATER])

    result = drive(fmu, STEP, STOP, ["zs", "zu", "bs"], tolerance=RELTOL, before_step=retune)
    assert result["bs"][-1] == BS_LATER
    assert_same_trajectory(result, switched, within=1e-4)


def test_damper_rate_from_fmpys_input_table_equals_the_switched_netlist(fmu, switched):
    """FMPy sets a tunable parameter that is a column of its input table at
    the times the column changes."""
    table = np.array([(0.0, BS), (SWITCH, BS), (SWITCH, BS_LATER), (STOP, BS_LATER)],
                     dtype=[("time", float), ("bs", float)])
    result = simulate_fmu(str(fmu), input=table, output_interval=STEP, stop_time=STOP, relative_tolerance=RELTOL,
                          output=["zs", "zu"])
    # A row at the switch comes twice (before and after the event): keep the first of each time.
    _, first = np.unique(np.round(result["time"], 9), return_index=True)
    assert_same_trajectory(result[first], switched, within=1e-4)


def test_a_structural_parameter_stays_fixed_while_running(cli, tmp_path, capsys):
    from fmpy import extract
    from fmu_support import Slave

    fmu = export(cli, ROOT / "tests" / "netlists" / "fmu" / "mass_damper.net", tmp_path / "md.fmu")
    slave = Slave(extract(str(fmu)), read_model_description(str(fmu)), "fixed")
    slave.start()
    slave.fmu.doStep(currentCommunicationPoint=0.0, communicationStepSize=0.1)
    with pytest.raises(Exception):
        slave.fmu.setReal([slave.vr["tend"]], [2.0])
    assert "is fixed" in capsys.readouterr().out
    slave.fmu.setReal([slave.vr["m"]], [3.0])  # tunable: taken, and the run goes on
    slave.fmu.doStep(currentCommunicationPoint=0.1, communicationStepSize=0.1)
    assert slave.get("m") == 3.0
    slave.fmu.terminate()
    slave.fmu.freeInstance()


def test_fmi3_damper_rate_set_in_step_mode_equals_the_switched_netlist(cli, switched, tmp_path):
    from fmpy import extract
    from fmpy.fmi3 import FMU3Slave

    fmu = export(cli, NETLIST, tmp_path / "tunable3.fmu", "--fmi", "3")
    md = read_model_description(str(fmu))
    assert {v.name: v.variability for v in md.modelVariables}["bs"] == "tunable"
    vr = {v.name: v.valueReference for v in md.modelVariables}
    slave = FMU3Slave(guid=md.guid, unzipDirectory=extract(str(fmu)),
                      modelIdentifier=md.coSimulation.modelIdentifier, instanceName="tunable3")
    slave.instantiate()
    slave.enterInitializationMode(tolerance=RELTOL, startTime=0.0)
    slave.exitInitializationMode()
    rows = [(0.0, *slave.getFloat64([vr["zs"], vr["zu"]]))]
    for k in range(int(round(STOP / STEP))):
        t = k * STEP
        if k == int(round(SWITCH / STEP)):
            slave.setFloat64([vr["bs"]], [BS_LATER])
        slave.doStep(currentCommunicationPoint=t, communicationStepSize=STEP)
        rows.append(((k + 1) * STEP, *slave.getFloat64([vr["zs"], vr["zu"]])))
    slave.terminate()
    slave.freeInstance()
    result = np.array(rows, dtype=[("time", float), ("zs", float), ("zu", float)])
    assert_same_trajectory(result, switched, within=1e-4)
