"""A displacement input as importers drive it: the road sampled at 1 kHz,
held (values only) and linearly interpolated (values and the slope to the
next sample), against `gravelsim run` on the exact road, within the error
bound the sampling implies.

The bound. The FMU's road height differs from the true road y by e(t); the
network is linear, so an output differs from the CLI's by the convolution
of e with the impulse response g from road height to that output, at most
||g||_1 max|e|. Interpolating samples h apart errs by at most
h^2/8 max|y''|; holding them (the FMU ramps to each value over the step it
is set for) delays that interpolant by h, which adds at most h max|y'|.
For y = A (1 - cos wt): max|y'| = A w, max|y''| = A w^2. ||g||_1 comes from
the quarter car's state-space form, integrated here (numpy)."""

import numpy as np
import pytest

from conftest import ROOT

pytest.importorskip("fmpy", reason="FMPy is not installed (tools/python-env installs it)")
from fmpy import simulate_fmu  # noqa: E402
from fmu_support import drive, export, run_table, with_reltol  # noqa: E402

NETLIST = ROOT / "tests" / "netlists" / "fmu" / "quarter_car_smooth_road.net"
MB, MW, KS, BS, KT = 300.0, 60.0, 16000.0, 1000.0, 190000.0  # the netlist's
AMP, OMEGA = 5e-3, 2 * np.pi * 2.0
H = 1e-3        # 1 kHz
RELTOL = 1e-7   # both runs, so that their own errors stay far below the bound
STOP = 1.5


def road(t):
    return AMP * (1 - np.cos(OMEGA * t))


def impulse_response_l1(output):
    """||g||_1 from the road height to zs (output 0) or zu (output 2):
    x = (zs, vs, zu, vu), y the road."""
    a = np.array([[0, 1, 0, 0],
                  [-KS / MB, -BS / MB, KS / MB, BS / MB],
                  [0, 0, 0, 1],
                  [KS / MW, BS / MW, -(KS + KT) / MW, -BS / MW]])
    b = np.array([0, 0, 0, KT / MW])
    lam, v = np.linalg.eig(a)
    weights = v[output, :] * np.linalg.solve(v, b)
    t = np.linspace(0.0, 20.0, 400_001)
    g = np.real(np.exp(np.outer(t, lam)) @ weights)
    assert abs(g[-1]) < 1e-9 * np.max(np.abs(g))  # it has died out
    return np.trapezoid(np.abs(g), t) * 1.001  # trapezoid rule on 5e-5 s: 0.1 % margin


@pytest.fixture(scope="module")
def reference(cli, tmp_path_factory):
    tmp = tmp_path_factory.mktemp("road")
    header, data = run_table(cli, with_reltol(NETLIST, tmp, RELTOL), tmp)
    return {name: data[:, header.index(name)] for name in ("time", "zs", "zu")}


@pytest.fixture(scope="module")
def fmu(cli, tmp_path_factory):
    if not (cli.parent / "libgravelsim_fmi2.so").exists():
        pytest.skip("the FMU runtime is not built")
    return export(cli, NETLIST, tmp_path_factory.mktemp("fmu") / "road.fmu", "--input", "yroad")


def errors(result, reference, lag=0):
    """max |FMU - CLI| per output, the CLI read `lag` rows (of 1 ms) earlier."""
    assert np.allclose(result["time"][: len(reference["time"])], reference["time"], atol=1e-9)
    n = len(reference["time"])
    out = {}
    for name in ("zs", "zu"):
        expected = np.concatenate([np.zeros(lag), reference[name][: n - lag]])
        out[name] = np.max(np.abs(result[name][:n] - expected))
    return out


def test_held_road_at_1khz_within_the_sampling_bound(fmu, reference):
    """FMPy's own master: the sample at each point, no derivative."""
    samples = np.arange(0.0, STOP + H / 2, H)
    table = np.array(list(zip(samples, road(samples))), dtype=[("time", float), ("yroad", float)])
    result = simulate_fmu(str(fmu), input=table, output_interval=H, stop_time=STOP, relative_tolerance=RELTOL,
                          output=["zs", "zu"])
    interpolation = H**2 / 8 * AMP * OMEGA**2
    lag = H * AMP * OMEGA
    for name, error in errors(result, reference).items():
        gain = impulse_response_l1(0 if name == "zs" else 2)
        bound = gain * (interpolation + lag)
        peak = np.max(np.abs(reference[name]))
        assert error <= bound + 1e-6 * peak, (name, error, bound)
        # Most of the error is the one-step lag the held scheme implies: read
        # one row late, the CLI agrees within the interpolation's share.
    for name, error in errors(result, reference, lag=1).items():
        gain = impulse_response_l1(0 if name == "zs" else 2)
        assert error <= gain * interpolation + 1e-6 * np.max(np.abs(reference[name])), (name, error)


def test_interpolated_road_at_1khz_within_the_interpolation_bound(fmu, reference):
    """A master giving each sample and the slope to the next one."""
    def inputs(t):
        return {"yroad": (road(t), (road(t + H) - road(t)) / H)}

    result = drive(fmu, H, STOP, ["zs", "zu"], inputs=inputs, tolerance=RELTOL)
    interpolation = H**2 / 8 * AMP * OMEGA**2
    for name, error in errors(result, reference).items():
        bound = impulse_response_l1(0 if name == "zs" else 2) * interpolation
        assert error <= bound + 1e-6 * np.max(np.abs(reference[name])), (name, error, bound)


def test_true_derivative_is_followed_without_error(fmu, reference):
    """An importer passing the road's own derivative y'(t): each step ends at
    the first-order prediction, the next makes up the difference; nothing is
    refused and the error stays within h^2/2 max|y''| times the gain."""
    def inputs(t):
        return {"yroad": (road(t), AMP * OMEGA * np.sin(OMEGA * t))}

    result = drive(fmu, H, STOP, ["zs", "zu"], inputs=inputs, tolerance=RELTOL)
    prediction = H**2 / 2 * AMP * OMEGA**2
    for name, error in errors(result, reference).items():
        bound = impulse_response_l1(0 if name == "zs" else 2) * prediction
        assert error <= bound + 1e-6 * np.max(np.abs(reference[name])), (name, error, bound)
