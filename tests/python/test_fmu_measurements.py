"""Running .meas tran statistics as FMU outputs: at the stop time each equals
the CLI's BASE.meas.csv (a different code path: one run over the whole
record), or the closed form; midway each equals the statistic over [0, t]
computed here from the FMU's own output signal, and ISO 2631-1's AW and VDV
of a sine the closed forms of ISO 2631-1's analog Wk; those without a
running value (MAX_AT) are not outputs."""

import math

import numpy as np
import pytest

from conftest import ROOT, run_cli

pytest.importorskip("fmpy", reason="FMPy is not installed (tools/python-env installs it)")
from fmpy import read_model_description, simulate_fmu  # noqa: E402
from fmpy.validation import validate_fmu  # noqa: E402
from fmu_support import export  # noqa: E402

QUARTER = ROOT / "tests" / "netlists" / "fmu" / "quarter_car_meas.net"
SINE = ROOT / "tests" / "netlists" / "fmu" / "sine_velocity.net"
SINE_ACCELERATION = ROOT / "tests" / "netlists" / "fmu" / "sine_acceleration.net"
RUNNING = ["zs_rms", "zs_max", "defl_min", "defl_pp", "vs_avg", "vs_integ", "pb_integ", "tyre_rms", "azs_aw"]
COLUMNS = ["zs", "vs", "defl", "f_tyre", "pb"]


def cli_measurements(cli, netlist, tmp_path):
    out = tmp_path / (netlist.stem + ".csv")
    run_cli(cli, "run", netlist, "-o", out)
    lines = (tmp_path / (netlist.stem + ".meas.csv")).read_text().splitlines()[1:]
    return {line.split(",")[0]: float(line.split(",")[1]) for line in lines}


def simulated(fmu, outputs, step):
    return simulate_fmu(str(fmu), step_size=step, output_interval=step, output=outputs)


@pytest.fixture(scope="module")
def quarter(cli, tmp_path_factory):
    if not (cli.parent / "libgravelsim_fmi2.so").exists():
        pytest.skip("the FMU runtime is not built")
    tmp = tmp_path_factory.mktemp("meas")
    fmu = export(cli, QUARTER, tmp / "q.fmu")
    return {"fmu": fmu, "result": simulated(fmu, COLUMNS + RUNNING, 1e-3), "cli": cli_measurements(cli, QUARTER, tmp)}


def test_running_statistics_are_outputs_and_the_others_are_not(quarter):
    assert validate_fmu(str(quarter["fmu"])) == []
    variables = {v.name: v for v in read_model_description(str(quarter["fmu"])).modelVariables}
    for name in RUNNING:
        assert variables[name].causality == "output", name
    assert "zs_peak_at" not in variables
    # The signal's unit; INTEG's is the integral's (m of a velocity, J of a power).
    units = {"zs_rms": "m", "zs_max": "m", "defl_min": "m", "defl_pp": "m", "vs_avg": "m/s", "vs_integ": "m",
             "pb_integ": "J", "tyre_rms": "N", "azs_aw": "m/s2"}
    assert {name: variables[name].unit for name in units} == units
    assert variables["zs_rms"].description == "body height, RMS so far"


def test_final_values_equal_the_cli_measurements(quarter):
    result, expected = quarter["result"], quarter["cli"]
    assert math.isclose(result["time"][-1], 1.5, abs_tol=1e-9)
    for name in RUNNING:
        got = result[name][-1]
        assert abs(got - expected[name]) <= 1e-6 * abs(expected[name]), (name, got, expected[name])


def trapezoid(t, y):
    return float(np.sum(np.diff(t) * (y[1:] + y[:-1]) / 2))


def quadrature_error(t, y):
    """How far the trapezoid on this grid is from the integral: its
    difference from the trapezoid on every other point (which errs four
    times as much)."""
    return abs(trapezoid(t, y) - trapezoid(t[::2], y[::2])) if len(t) % 2 == 1 else math.inf


@pytest.mark.parametrize("t_mid", [0.25, 0.75, 1.2])
def test_midway_values_are_the_statistics_so_far_of_the_fmus_own_signals(quarter, t_mid):
    r = quarter["result"]
    k = int(np.argmin(np.abs(r["time"] - t_mid)))
    t = r["time"][: k + 1]
    zs, vs, defl, tyre, pb = (r[c][: k + 1] for c in COLUMNS)
    # MAX, MIN, PP are of the samples themselves; AVG is the trapezoidal mean.
    assert r["zs_max"][k] == np.max(zs) and r["defl_min"][k] == np.min(defl) < 0
    assert math.isclose(r["defl_pp"][k], np.max(defl) - np.min(defl), rel_tol=1e-12)
    assert math.isclose(r["vs_avg"][k], trapezoid(t, vs) / t[-1], rel_tol=1e-9, abs_tol=1e-15)
    # RMS and INTEG integrate by Simpson's rules: within the trapezoid's error.
    assert abs(r["zs_rms"][k] ** 2 * t[-1] - trapezoid(t, zs**2)) <= quadrature_error(t, zs**2)
    assert abs(r["vs_integ"][k] - trapezoid(t, vs)) <= quadrature_error(t, vs)
    assert abs(r["pb_integ"][k] - trapezoid(t, pb)) <= quadrature_error(t, pb)
    # The integral of the body's velocity is its height.
    assert abs(r["vs_integ"][k] - zs[-1]) <= 1e-4 * np.max(np.abs(zs))
    # tyre_rms's window is 0.5..1: nothing before it, frozen after it.
    inside = (t >= 0.5 - 1e-12) & (t <= 1.0 + 1e-12)
    if t[-1] < 0.5:
        assert r["tyre_rms"][k] == 0.0
    else:
        tw, yw = t[inside], tyre[inside] ** 2
        ms = r["tyre_rms"][k] ** 2 * (tw[-1] - tw[0])
        assert abs(ms - trapezoid(tw, yw)) <= quadrature_error(tw, yw)


def test_rms_of_a_sine_over_whole_periods_is_its_closed_form(cli, tmp_path):
    if not (cli.parent / "libgravelsim_fmi2.so").exists():
        pytest.skip("the FMU runtime is not built")
    fmu = export(cli, SINE, tmp_path / "sine.fmu")
    r = simulated(fmu, ["v", "v_rms", "v_avg", "v_max", "v_pp"], 0.25e-3)
    assert abs(r["v_rms"][-1] - 1 / math.sqrt(2)) <= 1e-6 / math.sqrt(2)
    assert abs(r["v_avg"][-1]) <= 1e-9
    assert math.isclose(r["v_max"][-1], 1.0, rel_tol=1e-6) and math.isclose(r["v_pp"][-1], 2.0, rel_tol=1e-6)
    # Midway, after 1.125 periods: the mean square of sin(2 pi f t) over
    # [0, T] is 1/2 - sin(4 pi f T) / (8 pi f T), here below 1/2.
    f, T = 2.0, 0.5625
    k = int(np.argmin(np.abs(r["time"] - T)))
    assert abs(r["time"][k] - T) < 1e-9
    closed = 0.5 - math.sin(4 * math.pi * f * T) / (8 * math.pi * f * T)
    assert abs(r["v_rms"][k] ** 2 - closed) <= 1e-6 * closed


def weighting_magnitude(f, f3, f4, q4, step=None):
    """|W(j 2 pi f)| of ISO 2631-1's analog filters (Annex A): band limits
    at 0.4 and 100 Hz, the acceleration-velocity transition (f3, f4, Q4),
    and the upward step (f5, Q5, f6, Q6) where one is given."""
    s, w = 2j * math.pi * f, lambda fi: 2 * math.pi * fi
    q = 1 / math.sqrt(2)
    high = s**2 / (s**2 + w(0.4) * s / q + w(0.4) ** 2)
    low = w(100) ** 2 / (s**2 + w(100) * s / q + w(100) ** 2)
    transition = (1 + s / w(f3)) / (1 + s / (q4 * w(f4)) + (s / w(f4)) ** 2)
    upward = 1
    if step:
        f5, q5, f6, q6 = step
        upward = (w(f5) / w(f6)) ** 2 * (1 + s / (q5 * w(f5)) + (s / w(f5)) ** 2) / (
            1 + s / (q6 * w(f6)) + (s / w(f6)) ** 2)
    return abs(high * low * transition * upward)


def wk_magnitude(f):
    return weighting_magnitude(f, 12.5, 12.5, 0.63, (2.37, 0.91, 3.35, 0.91))


def wd_magnitude(f):
    return weighting_magnitude(f, 2.0, 2.0, 0.63)


def test_weighted_measures_of_a_sine_run_as_the_closed_forms(cli, tmp_path):
    if not (cli.parent / "libgravelsim_fmi2.so").exists():
        pytest.skip("the FMU runtime is not built")
    fmu = export(cli, SINE_ACCELERATION, tmp_path / "acc.fmu")
    variables = {v.name: v for v in read_model_description(str(fmu)).modelVariables}
    assert variables["a_aw"].unit == "m/s2" and variables["a_vdv"].unit is None
    assert variables["a_vtv"].unit == "m/s2" and variables["a_seat"].unit is None
    names = ["a", "a_aw", "a_vdv", "a_mtvv", "a_crest", "a_vtv", "a_seat"]
    r = simulated(fmu, names, 1e-3)
    expected = cli_measurements(cli, SINE_ACCELERATION, tmp_path)
    for name in names[1:]:
        assert math.isclose(r[name][-1], expected[name], rel_tol=1e-9), (name, r[name][-1], expected[name])
    w = wk_magnitude(5.0)
    # Before FROM=4 the window is empty; after it, whole periods of the filtered sine.
    early = int(np.argmin(np.abs(r["time"] - 3.0)))
    assert r["a_aw"][early] == 0.0 and r["a_vdv"][early] == 0.0 and r["a_vtv"][early] == r["a_seat"][early] == 0.0
    for t in (6.0, 8.0):
        k = int(np.argmin(np.abs(r["time"] - t)))
        assert abs(r["time"][k] - t) < 1e-9
        assert abs(r["a_aw"][k] - w / math.sqrt(2)) <= 1e-3 * w, (t, r["a_aw"][k], w / math.sqrt(2))
        vdv = w * (3 / 8 * (t - 4)) ** 0.25
        assert abs(r["a_vdv"][k] - vdv) <= 1e-3 * vdv, (t, r["a_vdv"][k], vdv)
        vtv = math.hypot(w, 0.5 * wd_magnitude(2.0)) / math.sqrt(2)
        assert abs(r["a_vtv"][k] - vtv) <= 1e-3 * vtv, (t, r["a_vtv"][k], vtv)
        seat = 100 * w / (0.5 * wk_magnitude(2.0))
        assert abs(r["a_seat"][k] - seat) <= 1e-3 * seat, (t, r["a_seat"][k], seat)
    # A sine's crest factor is sqrt(2); the running RMS over 1 s of it is its RMS.
    assert abs(r["a_crest"][-1] - math.sqrt(2)) <= 2e-3
    assert abs(r["a_mtvv"][-1] - w / math.sqrt(2)) <= 2e-2 * w
