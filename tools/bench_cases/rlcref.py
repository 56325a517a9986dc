"""Exact reference for linear R-L-C networks driven by grounded PULSE or DC
voltage sources (the accuracy reference of the RLC mesh; numpy and scipy).

The network is read from the netlist: R and L between any nodes, C from a
node to ground, V from a node to ground with a DC value or
PULSE(V1 V2 TD TR TF PW PER). Anything else raises Unsupported.

Nodes split into those a source fixes (u), those with a capacitor (the
states v_s) and the rest (algebraic, v_a). With the conductance Laplacian G,
the inductor incidence B (+1 at an inductor's first node, -1 at its second)
and i the inductor currents,

    0         = -(G_as v_s + G_aa v_a + G_au u) - B_a i    ->  v_a = ...
    C v_s'    = -(G_ss v_s + G_sa v_a + G_su u) - B_s i
    L i'      =  B_s^T v_s + B_a^T v_a + B_u^T u

which is x' = A x + E u. A PULSE is linear between its corners, so on each
interval between output times and corners the augmented state (x, u, u')
moves by the exact matrix exponential of its interval length: the reference
is exact up to rounding, with no truncation error of any order. The probes
and their exact rates are kept at every time; other times are read by cubic
Hermite interpolation between them.
"""

from __future__ import annotations

import math

import lcref

__all__ = ["Unsupported", "RlcReference"]


class Unsupported(Exception):
    """The netlist is outside what this reference covers."""


def _pulse_corners(args, tstop):
    """(time, value) corners of a PULSE on [0, tstop], a piecewise-linear
    function between them."""
    v1, v2, td, tr, tf, pw, per = (args + [0.0] * 7)[:7]
    if tr <= 0 or tf <= 0:
        raise Unsupported("PULSE without explicit rise and fall times")
    if per <= 0:
        per = math.inf
    corners = [(0.0, v1)]
    start = td
    while start <= tstop:
        for t, v in ((start, v1), (start + tr, v2), (start + tr + pw, v2), (start + tr + pw + tf, v1)):
            corners.append((t, v))
        start += per
    return corners


class RlcReference:
    def __init__(self, path):
        try:
            import numpy as np
            import scipy.linalg
        except ImportError as e:
            raise Unsupported("numpy and scipy are needed (python3-numpy, python3-scipy)") from e
        self.np, self.expm = np, scipy.linalg.expm
        cards = lcref.read_cards(path)
        params = lcref.read_params(cards)
        self.tstep, self.tstop = lcref.tran_card(cards, params)
        self._read(cards, params)
        self._assemble()
        self._cache = {}

    # ------------------------------------------------------------ netlist
    def _read(self, cards, params):
        value = lambda text: lcref.evaluate(text.strip("{}'"), params)
        self.resistors, self.inductors, self.capacitors, self.sources = [], [], {}, {}
        for card in cards:
            words = card.split()
            head = words[0].lower()
            if head.startswith("."):
                if head in (".tran", ".print", ".options", ".option", ".param", ".end"):
                    continue
                raise Unsupported(f"card {words[0]}")
            kind, (a, b) = head[0], (w.lower() for w in words[1:3])
            rest = " ".join(words[3:])
            if kind == "r":
                self.resistors.append((a, b, value(words[3])))
            elif kind == "l":
                self.inductors.append((a, b, value(words[3])))
            elif kind == "c":
                if "0" not in (a, b):
                    raise Unsupported(f"{words[0]}: a capacitor between two nodes")
                node = b if a == "0" else a
                self.capacitors[node] = self.capacitors.get(node, 0.0) + value(words[3])
            elif kind == "v":
                if b != "0":
                    raise Unsupported(f"{words[0]}: a source not to ground")
                low = rest.lower().replace("(", " ").replace(")", " ").replace(",", " ").split()
                if low and low[0] == "pulse":
                    self.sources[a] = _pulse_corners([value(w) for w in low[1:]], self.tstop)
                elif low and low[0] == "dc" and len(low) == 2 or len(low) == 1:
                    self.sources[a] = [(0.0, value(low[-1]))]
                else:
                    raise Unsupported(f"{words[0]}: source {rest}")
            else:
                raise Unsupported(f"element {words[0]}")

    def _assemble(self):
        np = self.np
        nodes = sorted({n for a, b, _ in self.resistors + self.inductors for n in (a, b)} |
                       set(self.capacitors) | set(self.sources))
        nodes.remove("0")
        fixed = sorted(self.sources)
        states = [n for n in nodes if n in self.capacitors and n not in self.sources]
        algebraic = [n for n in nodes if n not in self.capacitors and n not in self.sources]
        index = {n: i for i, n in enumerate(states + algebraic + fixed)}
        ns, na, nu, nl = len(states), len(algebraic), len(fixed), len(self.inductors)
        g = np.zeros((len(index), len(index)))
        for a, b, r in self.resistors:
            for p, q in ((a, b), (b, a)):
                if p != "0":
                    g[index[p], index[p]] += 1 / r
                    if q != "0":
                        g[index[p], index[q]] -= 1 / r
        inc = np.zeros((len(index), nl))
        for j, (a, b, _) in enumerate(self.inductors):
            if a != "0":
                inc[index[a], j] += 1
            if b != "0":
                inc[index[b], j] -= 1
        s, a_, u = slice(0, ns), slice(ns, ns + na), slice(ns + na, ns + na + nu)
        # v_a = P_s v_s + P_i i + P_u u
        gaa = g[a_, a_]
        solve = (lambda m: np.linalg.solve(gaa, m)) if na else (lambda m: np.zeros((0, m.shape[1])))
        p_s, p_i, p_u = -solve(g[a_, s]), -solve(inc[a_, :]), -solve(g[a_, u])
        cinv = 1 / np.array([self.capacitors[n] for n in states])
        linv = 1 / np.array([lv for _, _, lv in self.inductors])
        gsa = g[s, a_]
        dv_s = -(g[s, s] + gsa @ p_s)
        dv_i = -(inc[s, :] + gsa @ p_i)
        dv_u = -(g[s, u] + gsa @ p_u)
        di_s = inc[s, :].T + inc[a_, :].T @ p_s
        di_i = inc[a_, :].T @ p_i
        di_u = inc[u, :].T + inc[a_, :].T @ p_u
        self.a = np.block([[cinv[:, None] * dv_s, cinv[:, None] * dv_i],
                           [linv[:, None] * di_s, linv[:, None] * di_i]])
        self.e = np.vstack([cinv[:, None] * dv_u, linv[:, None] * di_u])
        self.fixed = fixed
        # Node voltages from (x, u): v_s directly, v_a through P, v_u = u.
        self.read = {}
        for n in states:
            row = np.zeros(ns + nl + nu); row[index[n]] = 1; self.read[n] = row
        for k, n in enumerate(algebraic):
            self.read[n] = np.concatenate([p_s[k], p_i[k], p_u[k]])
        for k, n in enumerate(fixed):
            row = np.zeros(ns + nl + nu); row[ns + nl + k] = 1; self.read[n] = row
        self.nx = ns + nl

    # --------------------------------------------------------- integration
    def _inputs(self, times):
        """Values and slopes of the sources just after each time."""
        np = self.np
        vals, slopes = np.zeros((len(times), len(self.fixed))), np.zeros((len(times), len(self.fixed)))
        for j, n in enumerate(self.fixed):
            ct = np.array([tc for tc, _ in self.sources[n]])
            cv = np.array([v for _, v in self.sources[n]])
            k = np.searchsorted(ct, times, side="right") - 1
            nxt = np.minimum(k + 1, len(ct) - 1)
            span = ct[nxt] - ct[k]
            slope = np.where(span > 0, (cv[nxt] - cv[k]) / np.where(span > 0, span, 1.0), 0.0)
            vals[:, j], slopes[:, j] = cv[k] + slope * (times - ct[k]), slope
        return vals, slopes

    def _node_row(self, probe):
        low = probe.lower()
        if not (low.startswith("v(") and low.endswith(")")) or "," in low:
            raise Unsupported(f"no reference for {probe}")
        node = low[2:-1]
        if node not in self.read:
            raise Unsupported(f"no node {node}")
        return self.read[node]

    def supports(self, probes):
        for p in probes:
            self._node_row(p)

    def _propagate(self, probes):
        """Probe values and rates at every output time and corner."""
        np = self.np
        nx, nu = self.nx, len(self.fixed)
        grid = np.linspace(0.0, self.tstop, int(round(self.tstop / self.tstep)) + 1)
        corners = [tc for n in self.fixed for tc, _ in self.sources[n] if 0 < tc < self.tstop]
        times = np.unique(np.concatenate([grid, corners]))
        u, s = self._inputs(times)
        if np.any(u[0] != 0):
            raise Unsupported("sources not at 0 V at t = 0")
        # Augmented generator: x' = A x + E u, u' = s, s' = 0.
        m = np.zeros((nx + 2 * nu, nx + 2 * nu))
        m[:nx, :nx], m[:nx, nx:nx + nu] = self.a, self.e
        m[nx:nx + nu, nx + nu:] = np.eye(nu)
        read = np.array([self._node_row(p) for p in probes])  # over (x, u)
        steps, x = {}, np.zeros(nx)  # sources at 0 V: the operating point is rest
        values, rates = np.zeros((len(times), len(probes))), np.zeros((len(times), len(probes)))
        for k in range(len(times)):
            xu = np.concatenate([x, u[k]])
            values[k] = read @ xu
            # Rates from the side the interval starts on; the state is smooth,
            # only a fixed node's own rate jumps at a corner.
            rates[k] = read @ np.concatenate([self.a @ x + self.e @ u[k], s[k]])
            if k + 1 == len(times):
                break
            h = times[k + 1] - times[k]
            key = round(h / self.tstep, 6)
            if key not in steps:
                steps[key] = self.expm(m * h)[:nx]
            x = steps[key] @ np.concatenate([x, u[k], s[k]])
        return times, values, rates

    def evaluate(self, probes, times):
        np = self.np
        key = tuple(probes)
        if key not in self._cache:  # one propagation serves every tool's output
            self._cache[key] = self._propagate(probes)
        ts, ys, fs = self._cache[key]
        t = np.asarray(times, dtype=float)
        k = np.clip(np.searchsorted(ts, t, side="right") - 1, 0, len(ts) - 2)
        h = ts[k + 1] - ts[k]
        w = ((t - ts[k]) / h)[:, None]
        h00, h10 = 2 * w ** 3 - 3 * w ** 2 + 1, w ** 3 - 2 * w ** 2 + w
        h01, h11 = -2 * w ** 3 + 3 * w ** 2, w ** 3 - w ** 2
        hh = h[:, None]
        y = h00 * ys[k] + h10 * hh * fs[k] + h01 * ys[k + 1] + h11 * hh * fs[k + 1]
        return {p: y[:, j].tolist() for j, p in enumerate(probes)}
