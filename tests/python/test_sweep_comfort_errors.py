"""sweep() against the CLI's summary, comfort() against the ISO 2631-1
closed form of a sine, and every error type with its fields."""

import math

import numpy as np
import pytest

import gravelsim
from conftest import read_csv, run_cli


def test_sweep_equals_the_cli_summary_bit_for_bit(root, cli, tmp_path):
    netlist = root / "netlists/halfcar_passive.net"
    summary = tmp_path / "summary.csv"
    run_cli(cli, "sweep", netlist, "--param", "speed=5,10,20", "--param", "kf=9000,11000", "--quiet", "-o", summary)
    header, data = read_csv(summary)
    frame = gravelsim.sweep(netlist, {"speed": [5, 10, 20], "kf": np.array([9000.0, 11000.0])}, jobs=2)
    assert list(frame.columns) == header
    assert np.array_equal(frame.to_numpy(dtype=float), data)


# ISO 2631-1's Wk (standards.md: f1 0.4, f2 100, f3 = f4 12.5, Q4 0.63,
# f5 2.37, Q5 0.91, f6 3.35, Q6 0.91, Q1 = Q2 = 1/sqrt 2), evaluated at s = j 2 pi f.
def wk_magnitude(f):
    s = 2j * math.pi * f
    w = lambda hz: 2 * math.pi * hz
    q = 1 / math.sqrt(2)
    high = s * s / (s * s + w(0.4) * s / q + w(0.4) ** 2)
    low = w(100) ** 2 / (s * s + w(100) * s / q + w(100) ** 2)
    transition = (1 + s / w(12.5)) / (1 + s / (0.63 * w(12.5)) + (s / w(12.5)) ** 2)
    step = (w(2.37) / w(3.35)) ** 2 * (1 + s / (0.91 * w(2.37)) + (s / w(2.37)) ** 2) / (
        1 + s / (0.91 * w(3.35)) + (s / w(3.35)) ** 2)
    return abs(high * low * transition * step)


@pytest.mark.parametrize("frequency", [1.0, 5.0, 16.0])
def test_comfort_of_a_sine_matches_the_weighting_closed_form(frequency):
    fs, amplitude = 2000.0, 0.8
    t = np.arange(int(40 * fs)) / fs
    a = amplitude * np.sin(2 * math.pi * frequency * t)
    c = gravelsim.comfort(a, fs=fs, start=10.0)
    expected = amplitude / math.sqrt(2) * wk_magnitude(frequency)
    assert c.aw == pytest.approx(expected, rel=2e-3)
    assert c.crest == pytest.approx(math.sqrt(2), rel=2e-3)  # a sine's peak over its RMS
    assert c.mtvv == pytest.approx(expected, rel=5e-3)
    # VDV of a sine over T: (3/8 T)^(1/4) * peak
    assert c.vdv == pytest.approx((3 / 8 * 30.0) ** 0.25 * expected * math.sqrt(2), rel=5e-3)
    assert c.sample_rate == pytest.approx(fs)
    assert c.band is not None
    same = gravelsim.comfort(a, time=t, start=10.0)
    assert same == c


def test_comfort_refuses_what_the_method_cannot_take():
    with pytest.raises(ValueError, match="weighting"):
        gravelsim.comfort(np.zeros(100), fs=1000.0, weighting="wx")
    with pytest.raises(ValueError):
        gravelsim.comfort(np.zeros(1000), fs=50.0)  # below the Wk minimum of 400 Hz


def test_netlist_error_carries_every_diagnostic():
    text = "bad deck\nR1 a 0\nC1 a 0 1u\nV1 a 0 SINX(0 1 1k)\n.tran 1u 1m\n.end\n"
    with pytest.raises(gravelsim.NetlistError) as caught:
        gravelsim.loads(text, name="deck.cir")
    error = caught.value
    assert isinstance(error, ValueError)
    assert "deck.cir:2:1: error: R1: missing resistance" in str(error)
    assert "^" in str(error)
    first = error.diagnostics[0]
    assert (first.file, first.line, first.column, first.severity) == ("deck.cir", 2, 1, "error")
    assert first.message == "R1: missing resistance"
    assert any("SINX" in d.message and d.line == 4 for d in error.diagnostics)


def test_bad_parameters_are_netlist_errors_naming_them(root):
    car = gravelsim.load(root / "netlists/halfcar_passive.net")
    with pytest.raises(gravelsim.NetlistError, match="matches no top-level .param"):
        car.run({"sped": 10})


def test_simulation_error_says_when_and_why():
    text = ("Overflowing drive\nV1 a 0 PWL(0 0 5m 0 6m 1e308)\nV2 s a SIN(0 1 1k)\nR1 s 0 1k\nE1 b 0 s 0 10\n"
            "R2 b c 1k\nC1 c 0 1u\n.tran 10u 10m\n.print tran v(c)\n.end\n")
    with pytest.raises(gravelsim.SimulationError) as caught:
        gravelsim.loads(text).run()
    assert caught.value.time == pytest.approx(5e-3)
    assert "IDA" in caught.value.reason


def test_warnings_go_through_python_warnings():
    text = "warned\n.options method=gear\nV1 a 0 DC 1\nR1 a 0 1\n.op\n.end\n"
    with pytest.warns(gravelsim.GravelsimWarning, match="option 'method' is not used"):
        gravelsim.loads(text).run()
