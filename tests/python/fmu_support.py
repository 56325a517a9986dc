"""What the FMU tests share: exporting, the CLI's table to compare with, and
a master that drives an FMI 2.0 instance by hand through FMPy's wrapper."""

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

from conftest import read_csv, run_cli


def export(cli, netlist, target, *args):
    run_cli(cli, "fmu", netlist, "-o", target, *args)
    return target


def run_table(cli, netlist, tmp_path, *args):
    out = tmp_path / (netlist.stem + ".csv")
    run_cli(cli, "run", netlist, "-o", out, *args)
    return read_csv(out)


def with_reltol(netlist, tmp_path, reltol, name=None):
    """A copy of the netlist with `.options reltol=...` before its .tran card."""
    text = netlist.read_text().replace("\n.tran", f"\n.options reltol={reltol}\n.tran", 1)
    copy = tmp_path / ((name or netlist.stem + "_tight") + ".net")
    copy.write_text(text)
    return copy


def tight_table(cli, netlist, tmp_path):
    """The netlist at reltol = 1e-7 (10^4 times tighter than its own): the reference."""
    return run_table(cli, with_reltol(netlist, tmp_path, 1e-7), tmp_path)


def on_grid(result, times):
    """The FMU's rows at the CLI's output times (the first where a time repeats)."""
    fmu_times = result["time"]
    index = np.searchsorted(fmu_times, times - 1e-12)
    assert np.all(np.abs(fmu_times[index] - times) < 1e-9), "the FMU was not sampled on the CLI's grid"
    return index


def assert_close_to_cli(result, header, data, columns, within):
    index = on_grid(result, data[:, 0])
    for name in columns:
        expected = data[:, header.index(name)]
        got = result[name][index]
        peak = np.max(np.abs(expected))
        assert np.max(np.abs(got - expected)) <= within * peak, (name, np.max(np.abs(got - expected)) / peak)


class Slave:
    """One FMU instance driven by hand through FMPy's FMI 2.0 wrapper."""

    def __init__(self, unzipped, md, name):
        self.md = md
        self.vr = {v.name: v.valueReference for v in md.modelVariables}
        self.fmu = FMU2Slave(guid=md.guid, unzipDirectory=unzipped, modelIdentifier=md.coSimulation.modelIdentifier,
                             instanceName=name)

    def start(self, tolerance=None, **parameters):
        self.fmu.instantiate()
        if tolerance is None:
            self.fmu.setupExperiment(startTime=0.0)
        else:
            self.fmu.setupExperiment(tolerance=tolerance, startTime=0.0)
        self.fmu.enterInitializationMode()
        for name, value in parameters.items():
            self.fmu.setReal([self.vr[name]], [value])
        self.fmu.exitInitializationMode()

    def get(self, name):
        return self.fmu.getReal([self.vr[name]])[0]


def drive(fmu, step, stop, outputs, inputs=None, tolerance=None, before_step=None):
    """A master stepping the FMU by `step` to `stop`. `inputs(t)` gives
    {name: (value, slope or None)} to set at each point t (the slope with
    fmi2SetRealInputDerivatives); `before_step(slave, t)` may set anything
    else there. Returns the outputs at 0, step, 2 step, ... as a record array."""
    slave = Slave(extract(str(fmu)), read_model_description(str(fmu)), "driven")
    slave.start(tolerance=tolerance)
    rows = [(0.0, *[slave.get(n) for n in outputs])]
    for k in range(int(round(stop / step))):
        t = k * step
        for name, (value, slope) in (inputs(t) if inputs else {}).items():
            slave.fmu.setReal([slave.vr[name]], [value])
            if slope is not None:
                slave.fmu.setRealInputDerivatives([slave.vr[name]], [1], [slope])
        if before_step:
            before_step(slave, t)
        slave.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=step)
        rows.append(((k + 1) * step, *[slave.get(n) for n in outputs]))
    slave.fmu.terminate()
    slave.fmu.freeInstance()
    return np.array(rows, dtype=[("time", float)] + [(n, float) for n in outputs])


def pwl_inputs(name, points):
    """The input `name` along the table `points` [(t, value), ...]: its value and
    the slope of the segment it is on (the secant to the next point)."""
    times, values = np.array([p[0] for p in points], float), np.array([p[1] for p in points], float)

    def at(t):
        i = min(np.searchsorted(times, t, side="right") - 1, len(times) - 2)
        slope = (values[i + 1] - values[i]) / (times[i + 1] - times[i])
        return {name: (values[i] + slope * (t - times[i]), slope)}

    return at
