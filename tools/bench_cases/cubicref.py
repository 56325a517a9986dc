"""Reference for the cubic-spring chains of tools/gen_network (--kind cubic):
an independent fixed-step classical Runge-Kutta solution of the mechanics
the netlist describes, read back from the netlist itself.

Mass j (velocity v_j, displacement x_j) is tied to mass j-1 (the wall for
j = 1) by a spring f = k d + k3 d^3, d = x_j - x_{j-1}, and a damper b; a
force A sin(2 pi f t) drives mass N. From rest (every source is 0 at t = 0,
so that is the operating point both tools start from):

    m v_j' = -f_j - b (v_j - v_{j-1}) + f_{j+1} + b (v_{j+1} - v_j) [+ F(t)],
    x_j'   = v_j.

RK4 with h = 2e-5 s (|h lambda| < 0.02 on the stiffest linearised mode at
the amplitudes reached), values between steps by cubic Hermite
interpolation with the exact derivatives. Needs numpy (the bench itself
does not): Unsupported without it.
"""

from __future__ import annotations

import bisect
import math
import re

__all__ = ["Unsupported", "CubicChainReference"]


class Unsupported(Exception):
    """Not a cubic chain, or numpy is missing."""


_NUMBER = r"([-+0-9.eE]+)"


class CubicChainReference:
    STEP = 2e-5

    def __init__(self, path):
        try:
            import numpy as np
        except ImportError as e:
            raise Unsupported("numpy is not installed") from e
        self.np = np
        text = open(path, encoding="utf-8").read()
        masses = {int(m.group(1)): float(m.group(2)) for m in re.finditer(rf"^C(\d+) n\d+ 0 {_NUMBER}$", text, re.M)}
        springs = re.findall(rf"^B(\d+) \S+ \S+ I={{{_NUMBER}\*.*? \+ {_NUMBER}\*pwr", text, re.M)
        dampers = {int(m.group(1)): float(m.group(2)) for m in re.finditer(rf"^R(\d+) \S+ \S+ {_NUMBER}$", text, re.M)}
        drive = re.search(rf"^Idrive 0 n(\d+) SIN\(0 {_NUMBER} {_NUMBER} 0 0 0\)$", text, re.M)
        tran = re.search(rf"^\.tran {_NUMBER}m? (\S+)$", text, re.M)
        n = len(masses)
        if n == 0 or len(springs) != n or len(dampers) != n or drive is None or int(drive.group(1)) != n:
            raise Unsupported("not a tools/gen_network cubic chain")
        self.n = n
        self.m = np.array([masses[j] for j in range(1, n + 1)])
        self.k = float(springs[0][1])
        self.k3 = float(springs[0][2])
        self.b = 1.0 / dampers[1]
        self.amp, self.freq = float(drive.group(2)), float(drive.group(3))
        self.tstop = float(re.search(r"^\.tran \S+ (\S+)$", text, re.M).group(1))
        self._integrate()

    def _rates(self, t, y):
        np = self.np
        n = self.n
        v, x = y[:n], y[n:]
        d = np.diff(np.concatenate(([0.0], x)))       # spring j: x_j - x_{j-1}
        dv = np.diff(np.concatenate(([0.0], v)))
        f = self.k * d + self.k3 * d ** 3 + self.b * dv  # tension of link j
        force = -f
        force[:-1] += f[1:]
        force[-1] += self.amp * math.sin(2 * math.pi * self.freq * t)
        return np.concatenate((force / self.m, v))

    def _integrate(self):
        np = self.np
        steps = int(math.ceil(self.tstop / self.STEP))
        h = self.tstop / steps
        y = np.zeros(2 * self.n)
        self.h, self.ys, self.fs = h, [y], [self._rates(0.0, y)]
        for s in range(steps):
            t = s * h
            k1 = self.fs[-1]
            k2 = self._rates(t + h / 2, y + h / 2 * k1)
            k3 = self._rates(t + h / 2, y + h / 2 * k2)
            k4 = self._rates(t + h, y + h * k3)
            y = y + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
            self.ys.append(y)
            self.fs.append(self._rates(t + h, y))

    def _index(self, probe):
        m = re.fullmatch(r"v\(([nx])(\d+)\)", probe)
        if not m or not 1 <= int(m.group(2)) <= self.n:
            raise Unsupported(f"no reference for {probe}")
        j = int(m.group(2)) - 1
        return j if m.group(1) == "n" else self.n + j

    def supports(self, probes):
        for p in probes:
            self._index(p)

    def evaluate(self, probes, times):
        out = {p: [] for p in probes}
        idx = {p: self._index(p) for p in probes}
        for t in times:
            s = min(max(int(t / self.h), 0), len(self.ys) - 2)
            u = (t - s * self.h) / self.h
            h00, h10 = 2 * u ** 3 - 3 * u ** 2 + 1, u ** 3 - 2 * u ** 2 + u
            h01, h11 = -2 * u ** 3 + 3 * u ** 2, u ** 3 - u ** 2
            y0, y1, f0, f1 = self.ys[s], self.ys[s + 1], self.fs[s], self.fs[s + 1]
            for p, i in idx.items():
                out[p].append(h00 * y0[i] + h10 * self.h * f0[i] + h01 * y1[i] + h11 * self.h * f1[i])
        return out
