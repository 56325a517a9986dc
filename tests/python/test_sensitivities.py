"""Netlist.sensitivities against a closed form: an RC charging from rest,
v(t) = vs (1 - exp(-t / (r c))), differentiated with respect to r and vs."""

import math

import numpy as np
import pytest

import gravelsim

RC = """RC charging
.param r=1k c=1u vs=2
V1 in 0 {vs}
R1 in out {r}
C1 out 0 {c}
.options reltol=1e-6
.tran 10u 3m uic
.print tran v(out)
.meas tran vend FIND v(out) AT=1m
.end
"""


def test_measurement_gradient_matches_the_closed_form():
    s = gravelsim.loads(RC).sensitivities(["r", "vs"])
    assert s.parameters == {"r": 1000.0, "vs": 2.0}
    e = math.exp(-1.0)
    assert s.meas["vend"] == pytest.approx(2 * (1 - e), rel=1e-5)
    assert s.gradient["vend"]["r"] == pytest.approx(-2 * 1e-3 / (1e6 * 1e-6) * e, rel=1e-4)
    assert s.gradient["vend"]["vs"] == pytest.approx(1 - e, rel=1e-5)
    frame = s.to_pandas()
    assert list(frame.columns) == ["value", "d/d(r)", "d/d(vs)"]


def test_waveforms_hold_each_columns_derivative():
    s = gravelsim.loads(RC).sensitivities("r", waveforms=True)
    t = s.waveforms["time"]
    exact = -2 * t / (1e6 * 1e-6) * np.exp(-t / 1e-3)
    assert np.max(np.abs(s.waveforms["d(v(out))/d(r)"] - exact)) < 1e-4 * np.max(np.abs(exact))


def test_an_unknown_parameter_is_a_value_error():
    with pytest.raises(ValueError, match="its parameters: r, c, vs"):
        gravelsim.loads(RC).sensitivities("q")
