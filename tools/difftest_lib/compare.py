"""The comparison of one gravelsim run against one ngspice reference.

For each probe both outputs have, the reference is linearly interpolated at
gravelsim's grid times and

    error = max |g - ref| / max(peak, floor)

with peak = max |ref| over the compared samples and over ngspice's own points
after t = 0, except under UIC its first one: ngspice's first step after an
inconsistent UIC start carries an impulse (C dv/h through a capacitor across
a source) that would inflate the scale and hide every later error, while a
signal that decays between t = 0 and the first compared row (a 40 us
discharge under a 4 ms grid) is still judged on its size, not on its
remainder of 1e-42.

The floor is 1e-5 V for v(...) and 1e-9 A for i(...), the issue's
criterion: a signal is judged on its own peak, never on the circuit's
larger ones, so integrator noise on a current that should be zero is an
error.

Trapezoidal ringing: after a slope discontinuity, ngspice's trapezoidal rule
leaves an undamped period-2 oscillation on algebraic quantities (the current
of a capacitor across a source alternates 0.64, 0.24, 0.64 ... around the
true 0.44 for ever, at any step size). The mean of consecutive points, placed
at their mid time, removes it and changes a smooth signal by O(h^2). Each
signal's error is the smaller of the two readings of the reference.

Samples compared: gravelsim's grid times inside the reference's time span,
except t = 0 when the run is UIC or has .ic values (evaluate.skip_t0):
under UIC ngspice writes no t = 0 row at all and its first step resolves an
inconsistent start by an impulse, while gravelsim writes the start after
making it consistent; with .ic both write the held operating point, but
ngspice's 1e10 S hold leaves its rounding in the held nodes' currents.
Everything after t = 0 is compared.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

TOLERANCE = 1e-3
FLOOR = {"v": 1e-5, "i": 1e-9}


@dataclass
class Comparison:
    errors: dict[str, float] = field(default_factory=dict)   # probe -> error
    worst: str = ""
    worst_error: float = 0.0
    worst_time: float = 0.0
    samples: int = 0
    missing: list[str] = field(default_factory=list)         # probes one side lacks

    @property
    def ok(self) -> bool:
        return self.samples > 0 and bool(self.errors) and self.worst_error <= TOLERANCE


def readings(ref, p: str, ts: np.ndarray) -> list[np.ndarray]:
    """The reference at times ts: linear interpolation, and the same through
    the means of consecutive points (ringing removed)."""
    t, y = ref.time, ref.signals[p]
    raw = np.interp(ts, t, y)
    if t.size < 3:
        return [raw]
    return [raw, np.interp(ts, 0.5 * (t[1:] + t[:-1]), 0.5 * (y[1:] + y[:-1]))]


def compare(ref, got, probes: list[str], skip_t0: bool, circuit=None,
            times: np.ndarray | None = None) -> Comparison:
    """ref: an ngspice.NgResult, got: a gravelsim.GsResult (both ok). With
    `times` (gravelsim's grid), got is another ngspice reference, read the
    same two ways: how far two references are apart."""
    out = Comparison()
    t = got.time if times is None else times
    span = ref.time[-1] - ref.time[0]
    eps = 1e-9 * max(span, abs(ref.time[-1]))
    mask = (t >= ref.time[0] - eps) & (t <= ref.time[-1] + eps)
    if skip_t0:
        mask &= t > 0
    ts = t[mask]
    out.samples = int(ts.size)
    if out.samples == 0:
        out.worst, out.worst_error = "(no common samples)", float("inf")
        return out
    for p in probes:
        if p not in ref.signals or p not in got.signals:
            out.missing.append(p)
            continue
        floor = FLOOR.get(p[0], 1e-9)
        rs = readings(ref, p, ts)
        own = np.abs(ref.signals[p][ref.time > 0])
        if circuit is not None and circuit.uic and own.size > 1:
            own = own[1:]
        own_peak = float(np.max(own)) if own.size else 0.0
        if times is None:
            pairs = [(got.signals[p][mask], r) for r in rs]
        else:
            pairs = list(zip(readings(got, p, ts), rs))
        best = None
        for g, r in pairs:
            d = np.abs(g - r)
            if not np.isfinite(d).all():
                cand = (float("inf"), int(np.argmax(~np.isfinite(d))))
            else:
                k = int(np.argmax(d))
                cand = (float(d[k] / max(float(np.max(np.abs(r))), own_peak, floor)), k)
            if best is None or cand[0] < best[0]:
                best = cand
        err, k = best
        out.errors[p] = err
        if err > out.worst_error or not out.worst:
            out.worst, out.worst_error, out.worst_time = p, err, float(ts[k])
    if not out.errors:
        out.worst, out.worst_error = "(no common probes)", float("inf")
    return out

