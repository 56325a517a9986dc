"""gravelsim fmu: FMI 2.0 Co-Simulation FMUs checked with FMPy against
closed forms and against `gravelsim run` of the same netlist."""

import ctypes
import math
import shutil
import zipfile

import numpy as np
import pytest

from conftest import ROOT

fmpy = pytest.importorskip("fmpy", reason="FMPy is not installed (tools/python-env installs it)")
from fmpy import read_model_description, simulate_fmu  # noqa: E402
from fmpy.fmi2 import FMU2Slave  # noqa: E402
from fmpy.validation import validate_fmu  # noqa: E402
from fmu_support import (Slave, assert_close_to_cli, drive, export, pwl_inputs, run_table,  # noqa: E402
                         tight_table)

FMU_NETLISTS = ROOT / "tests" / "netlists" / "fmu"


@pytest.fixture(scope="module")
def runtime(cli):
    path = cli.parent / "libgravelsim_fmi2.so"
    if not path.exists() or not (cli.parent / "libgravelsim_fmi3.so").exists():
        pytest.skip(f"the FMU runtimes beside {cli} are not built (its configuration found no FMI headers)")
    return path


def test_validates_and_declares_the_netlist(cli, runtime, tmp_path):
    fmu = export(cli, ROOT / "netlists" / "halfcar_active.net", tmp_path / "car.fmu")
    assert validate_fmu(str(fmu)) == []
    md = read_model_description(str(fmu))
    assert md.fmiVersion == "2.0"
    assert md.coSimulation.modelIdentifier == "halfcar_active"
    assert md.defaultExperiment.stopTime == "10"
    variables = {v.name: v for v in md.modelVariables}
    assert variables["speed"].causality == "parameter" and float(variables["speed"].start) == 20
    assert variables["l"].causality == "calculatedParameter"  # l={af+ar}
    for column in ["zc", "theta", "azc", "i(ff)", "i(fr)", "i(af)", "i(ar)"]:
        assert variables[column].causality == "output"
    with zipfile.ZipFile(fmu) as z:
        names = z.namelist()
    assert "binaries/linux64/halfcar_active.so" in names
    assert "resources/halfcar_active.net" in names


def test_runtime_needs_only_the_c_and_cpp_runtime(runtime):
    import subprocess

    if shutil.which("ldd") is None:
        pytest.skip("no ldd")
    needed = subprocess.run(["ldd", str(runtime)], capture_output=True, text=True, check=True).stdout
    libraries = [line.split()[0] for line in needed.splitlines() if "=>" in line or line.strip().startswith("/")]
    allowed = ("libstdc++", "libm.", "libgcc_s", "libc.", "ld-linux", "linux-vdso")
    assert [lib for lib in libraries if not lib.startswith(allowed) and "ld-linux" not in lib] == []


@pytest.mark.parametrize("netlist,columns", [
    (ROOT / "netlists" / "halfcar_active.net", ["zc", "theta", "azc", "i(af)"]),
    (ROOT / "netlists" / "quarter_car.net", ["zs", "zu", "azs", "defl", "f_tyre", "e(bs)"]),
    # Nonlinear: the tyre leaves the road (a contact, its events located).
    (ROOT / "netlists" / "quarter_car_liftoff.net", ["zs", "zu", "f_tyre", "contact", "airtime"]),
])
def test_equals_gravelsim_run(cli, runtime, tmp_path, netlist, columns):
    fmu = export(cli, netlist, tmp_path / "model.fmu")
    header, data = run_table(cli, netlist, tmp_path)
    step = data[1, 0] - data[0, 0]
    result = simulate_fmu(str(fmu), output_interval=step, output=columns)
    assert_close_to_cli(result, header, data, columns, within=1e-6)


def test_start_value_changes_the_result_as_param_does(cli, runtime, tmp_path):
    netlist = ROOT / "netlists" / "quarter_car.net"
    fmu = export(cli, netlist, tmp_path / "q.fmu")
    header, data = run_table(cli, netlist, tmp_path, "--param", "speed=7", "--param", "bs=1500")
    result = simulate_fmu(str(fmu), output_interval=0.5e-3, start_values={"speed": 7, "bs": 1500},
                          output=["zs", "f_tyre"])
    assert_close_to_cli(result, header, data, ["zs", "f_tyre"], within=1e-6)
    # ... and the exported start value is --param's.
    fmu7 = export(cli, netlist, tmp_path / "q7.fmu", "--param", "speed=7", "--param", "bs=1500")
    result7 = simulate_fmu(str(fmu7), output_interval=0.5e-3, output=["zs", "f_tyre"])
    assert_close_to_cli(result7, header, data, ["zs", "f_tyre"], within=1e-6)


def test_held_force_input_against_the_closed_form(cli, runtime, tmp_path):
    """m v' + b v = F, F = 10 N from t = 0 and -5 N from t = 1 s, from rest."""
    fmu = export(cli, FMU_NETLISTS / "mass_damper.net", tmp_path / "md.fmu", "--input", "fin")
    signal = np.array([(0.0, 10.0), (1.0, 10.0), (1.0, -5.0), (3.0, -5.0)], dtype=[("time", float), ("fin", float)])
    result = simulate_fmu(str(fmu), output_interval=0.01, input=signal, output=["v", "x"])
    m, b = 2.0, 4.0
    t = result["time"]

    def held(t, f, v0, x0):
        e = np.exp(-b * t / m)
        v = f / b + (v0 - f / b) * e
        x = x0 + f / b * t + (v0 - f / b) * m / b * (1 - e)
        return v, x

    v1, x1 = held(1.0, 10.0, 0.0, 0.0)
    v_exact, x_exact = np.where(t <= 1.0, held(t, 10.0, 0.0, 0.0), held(t - 1.0, -5.0, v1, x1))
    # The row at t = 1 is the left limit there, as gravelsim run's corner rows.
    assert np.max(np.abs(result["v"] - v_exact)) <= 1e-6 * np.max(np.abs(v_exact))
    assert np.max(np.abs(result["x"] - x_exact)) <= 1e-6 * np.max(np.abs(x_exact))


def test_interpolated_input_against_the_closed_form(cli, runtime, tmp_path):
    """A ramp F = c t given as values and derivatives: v = c/b (t - m/b (1 - exp(-b t/m)))."""
    fmu = export(cli, FMU_NETLISTS / "mass_damper.net", tmp_path / "md.fmu", "--input", "fin")
    c = 6.0
    result = drive(fmu, 0.05, 3.0, ["v"], inputs=pwl_inputs("fin", [(0.0, 0.0), (3.0, 3.0 * c)]))
    m, b = 2.0, 4.0
    t = result["time"]
    exact = c / b * (t - m / b * (1 - np.exp(-b * t / m)))
    assert np.max(np.abs(result["v"] - exact)) <= 1e-6 * np.max(np.abs(exact))


def test_force_table_from_fmpy_equals_the_pwl_netlist(cli, runtime, tmp_path):
    """The FMU stops at every communication point (its input may change there)
    where the plain run does not: both are held to the same tight reference."""
    netlist = FMU_NETLISTS / "quarter_car_force.net"
    fmu = export(cli, netlist, tmp_path / "qf.fmu", "--input", "fin")
    header, data = tight_table(cli, netlist, tmp_path)
    points = [(0, 0), (0.2, 0), (0.2, 500), (0.45, 500), (0.45, -300), (0.7, -300), (0.7, 800), (1.0, 800),
              (1.0, 0), (2.0, 0)]
    signal = np.array(points, dtype=[("time", float), ("fin", float)])
    result = simulate_fmu(str(fmu), output_interval=1e-3, input=signal, output=["zs", "zu"])
    assert_close_to_cli(result, header, data, ["zs", "zu"], within=1e-5)
    plain_header, plain = run_table(cli, netlist, tmp_path)
    assert_close_to_cli(result, plain_header, plain, ["zs", "zu"], within=1e-5)


def test_road_from_fmpy_equals_the_pwl_road(cli, runtime, tmp_path):
    netlist = FMU_NETLISTS / "quarter_car_road.net"
    fmu = export(cli, netlist, tmp_path / "qr.fmu", "--input", "yroad")
    header, data = tight_table(cli, netlist, tmp_path)
    points = [(0, 0), (0.1, 0), (0.12, 0.02), (0.3, 0.02), (0.34, -0.01), (0.6, -0.01), (0.64, 0), (2, 0)]
    result = drive(fmu, 1e-3, 1.5, ["zs", "zu", "f_tyre"], inputs=pwl_inputs("yroad", points))
    assert_close_to_cli(result, header, data, ["zs", "zu", "f_tyre"], within=1e-5)
    plain_header, plain = run_table(cli, netlist, tmp_path)
    assert_close_to_cli(result, plain_header, plain, ["zs", "zu", "f_tyre"], within=1e-5)


def test_two_instances_in_one_process(cli, runtime, tmp_path):
    netlist = ROOT / "netlists" / "quarter_car.net"
    fmu = export(cli, netlist, tmp_path / "q.fmu")
    unzipped = fmpy.extract(str(fmu))
    md = read_model_description(str(fmu))
    slow, fast = Slave(unzipped, md, "slow"), Slave(unzipped, md, "fast")
    slow.start(speed=5.0)
    fast.start(speed=20.0)
    rows = {"slow": [], "fast": []}
    h = 0.5e-3
    for k in range(2000):  # 1 s, the two interleaved step by step
        for slave, key in ((slow, "slow"), (fast, "fast")):
            slave.fmu.doStep(currentCommunicationPoint=k * h, communicationStepSize=h)
            rows[key].append(slave.get("zs"))
    for slave in (slow, fast):
        slave.fmu.terminate()
        slave.fmu.freeInstance()
    for key, speed in (("slow", 5), ("fast", 20)):
        header, data = run_table(cli, netlist, tmp_path, "--param", f"speed={speed}")
        expected = data[1:2001, header.index("zs")]
        got = np.array(rows[key])
        assert np.max(np.abs(got - expected)) <= 1e-6 * np.max(np.abs(expected)), key


def test_errors_are_fmi2error_with_a_message(cli, runtime, tmp_path, capsys):
    fmu = export(cli, FMU_NETLISTS / "mass_damper.net", tmp_path / "md.fmu", "--input", "fin")
    unzipped = fmpy.extract(str(fmu))
    md = read_model_description(str(fmu))

    wrong = FMU2Slave(guid="{00000000-0000-0000-0000-000000000000}", unzipDirectory=unzipped,
                      modelIdentifier=md.coSimulation.modelIdentifier, instanceName="wrong")
    with pytest.raises(Exception, match="instantiate"):
        wrong.instantiate()
    assert "does not match this FMU's" in capsys.readouterr().out

    slave = Slave(unzipped, md, "checked")
    slave.fmu.instantiate()
    with pytest.raises(Exception):  # out of order: no step before initialisation
        slave.fmu.doStep(currentCommunicationPoint=0.0, communicationStepSize=0.01)
    assert "not allowed after instantiation" in capsys.readouterr().out
    slave.fmu.setupExperiment(startTime=0.0, stopTime=1.0)
    slave.fmu.enterInitializationMode()
    slave.fmu.exitInitializationMode()
    with pytest.raises(Exception):
        slave.fmu.setReal([slave.vr["fin"]], [math.nan])
    assert "not a finite number" in capsys.readouterr().out
    with pytest.raises(Exception):  # fixed parameters are set before initialisation ends
        slave.fmu.setReal([slave.vr["tend"]], [2.0])
    assert "is fixed" in capsys.readouterr().out
    with pytest.raises(Exception):
        slave.fmu.doStep(currentCommunicationPoint=0.0, communicationStepSize=2.0)
    assert "past the stop time" in capsys.readouterr().out
    slave.fmu.doStep(currentCommunicationPoint=0.0, communicationStepSize=0.5)  # still usable
    assert slave.get("v") > 0 or slave.get("v") == 0
    slave.fmu.terminate()
    slave.fmu.freeInstance()


def test_bad_exports_exit_2_and_leave_nothing(cli, runtime, tmp_path):
    import subprocess

    target = tmp_path / "none.fmu"
    done = subprocess.run([str(cli), "fmu", str(FMU_NETLISTS / "mass_damper.net"), "-o", str(target), "--input",
                           "fni"], capture_output=True, text=True)
    assert done.returncode == 2
    assert "input 'fni' is no independent source" in done.stderr and "fin" in done.stderr
    assert not target.exists() and not (tmp_path / "none.fmu.partial").exists()
    done = subprocess.run([str(cli), "fmu", str(FMU_NETLISTS / "mass_damper.net"), "-o", str(target), "--fmi", "4"],
                          capture_output=True, text=True)
    assert done.returncode == 2 and "FMI 4 does not exist" in done.stderr


# ---------------------------------------------------------------- FMI 3.0

def test_fmi3_validates_and_equals_gravelsim_run(cli, runtime, tmp_path):
    netlist = ROOT / "netlists" / "halfcar_active.net"
    fmu = export(cli, netlist, tmp_path / "car3.fmu", "--fmi", "3")
    assert validate_fmu(str(fmu)) == []
    md = read_model_description(str(fmu))
    assert md.fmiVersion == "3.0"
    variables = {v.name: v for v in md.modelVariables}
    assert variables["time"].causality == "independent"
    assert variables["speed"].causality == "parameter" and variables["l"].causality == "calculatedParameter"
    with zipfile.ZipFile(fmu) as z:
        assert "binaries/x86_64-linux/halfcar_active.so" in z.namelist()
    header, data = run_table(cli, netlist, tmp_path, "--param", "speed=10")
    result = simulate_fmu(str(fmu), output_interval=0.5e-3, start_values={"speed": 10}, output=["zc", "azc", "i(af)"])
    assert_close_to_cli(result, header, data, ["zc", "azc", "i(af)"], within=1e-6)


def test_fmi3_held_force_input_against_the_closed_form(cli, runtime, tmp_path):
    fmu = export(cli, FMU_NETLISTS / "mass_damper.net", tmp_path / "md3.fmu", "--input", "fin", "--fmi", "3")
    signal = np.array([(0.0, 10.0), (3.0, 10.0)], dtype=[("time", float), ("fin", float)])
    result = simulate_fmu(str(fmu), output_interval=0.01, input=signal, output=["v"])
    m, b = 2.0, 4.0
    exact = 10.0 / b * (1 - np.exp(-b * result["time"] / m))
    assert np.max(np.abs(result["v"] - exact)) <= 1e-6 * np.max(np.abs(exact))


def test_fmi3_wrong_token_and_late_parameter_are_errors(cli, runtime, tmp_path, capsys):
    from fmpy.fmi3 import FMU3Slave

    fmu = export(cli, FMU_NETLISTS / "mass_damper.net", tmp_path / "md3.fmu", "--fmi", "3")
    unzipped = fmpy.extract(str(fmu))
    md = read_model_description(str(fmu))
    wrong = FMU3Slave(guid="{00000000-0000-0000-0000-000000000000}", unzipDirectory=unzipped,
                      modelIdentifier=md.coSimulation.modelIdentifier, instanceName="wrong")
    with pytest.raises(Exception):
        wrong.instantiate()
    assert "does not match this FMU's" in capsys.readouterr().out
    slave = FMU3Slave(guid=md.guid, unzipDirectory=unzipped, modelIdentifier=md.coSimulation.modelIdentifier,
                      instanceName="checked")
    slave.instantiate()
    vr = {v.name: v.valueReference for v in md.modelVariables}
    slave.enterInitializationMode(startTime=0.0)
    slave.exitInitializationMode()
    with pytest.raises(Exception):
        slave.setFloat64([vr["tend"]], [2.0])
    assert "is fixed" in capsys.readouterr().out
    slave.doStep(currentCommunicationPoint=0.0, communicationStepSize=0.5)
    assert slave.getFloat64([vr["time"]])[0] == pytest.approx(0.5)
    slave.terminate()
    slave.freeInstance()


def test_the_guid_follows_the_netlist_and_its_start_values(cli, runtime, tmp_path):
    netlist = FMU_NETLISTS / "mass_damper.net"
    guid = lambda fmu: read_model_description(str(fmu)).guid  # noqa: E731
    first = guid(export(cli, netlist, tmp_path / "a.fmu"))
    assert guid(export(cli, netlist, tmp_path / "b.fmu")) == first  # the same netlist, the same GUID
    assert guid(export(cli, netlist, tmp_path / "c.fmu", "--param", "m=3")) != first
    assert guid(export(cli, netlist, tmp_path / "d.fmu", "--input", "fin")) != first
    changed = tmp_path / "mass_damper.net"
    changed.write_text(netlist.read_text().replace("b=4", "b=5"))
    assert guid(export(cli, changed, tmp_path / "e.fmu")) != first
