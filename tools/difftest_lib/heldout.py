"""Held-out generator of random linear circuits for the differential tester.

Written independently of generator.py (whose design this file must not
share): it builds circuits from named structural families rather than from
random graphs, so the two generators reach different corners of the
simulator.

    generate(seed) -> Circuit

Families (one per circuit, chosen by the seed):

  rc_line     RC / tapered RC / LC transmission-line ladders, V, V+Rs or Norton drive
  lc_filter   doubly terminated Butterworth LC ladders, low-, high- and band-pass
  active      Sallen-Key, multiple-feedback, lossy-integrator and Tow-Thomas filters,
              op-amps as finite-gain E sources (ideal, with output R, or single pole)
  bridge      Wheatstone bridges with reactive arms sensed by R, E, G or H (ammeter),
              and twin-T notches, plain or bootstrapped through an E buffer
  mirror      current mirrors from F sources on 0 V ammeters, cascaded mirrors,
              H transresistance outputs, weak F feedback into the reference
  gyrator     simulated inductors from two G sources and a C (grounded and floating),
              tanks, pi low-passes and high-pass ladders built on them
  coupled     two or three LC tanks coupled by C, L, R, a G-pair or an ideal
              transformer made of E + F on an ammeter
  grid        R/L/C meshes (2x2..3x4), stars and wheels with several sources
  multiscale  random series-parallel networks whose impedance level jumps by up to
              10^3 per level (mohm next to Gohm, pF next to mF) with parasitics
  initcond    RLC networks with IC= on L/C and uic, capacitor-only islands, .ic on
              nodes with and without uic (IC= present but ignored without uic)
  drive       small RC/RL/RLC loads under one to three sources of every kind, long
              runs of many periods, zero and tiny rise times, many-point PWL
  ctrlmix     chains of E/F/G/H stages with 4-node differential sensing, ammeters,
              floating outputs and one weak feedback path

Every circuit is checked before it is returned: element and node budget,
a DC path (or, under uic, a path through R/C/V/E/H) from every node to
ground, no loop of V/E/H (+L without uic, +C with uic) sources, controls
that exist. A failed draw is redrawn from the same random stream, so the
result stays a function of the seed.
"""

from __future__ import annotations

import math
import random

from circuit import Circuit, Element, Waveform

MAX_ELEMENTS = 20
MAX_NODES = 12
TWO_PI = 2.0 * math.pi


def _lu(rng: random.Random, lo: float, hi: float) -> float:
    """Log-uniform draw in [lo, hi]."""
    return math.exp(rng.uniform(math.log(lo), math.log(hi)))


class _Reject(Exception):
    pass


# ---------------------------------------------------------------------------
# builder


class _B:
    def __init__(self, rng: random.Random, family: str):
        self.rng = rng
        self.family = family
        self.els: list[Element] = []
        self.counts: dict[str, int] = {}
        self.used: set[str] = set()
        self.nnode = 0
        self.node_style = rng.choices(["n", "num", "word"], weights=[4, 2, 3])[0]
        self.name_style = rng.choices(["num", "word", "lower"], weights=[5, 3, 1])[0]
        self.rounding = rng.random() < 0.75
        self.uic = False
        self.node_ics: dict[str, float] = {}
        self.options: dict[str, str] = {}
        self.T = 1.0
        self.tstop = 1.0
        self.max_nper = 1.0
        self.long_runs = False

    # values -----------------------------------------------------------
    def val(self, x: float) -> float:
        if x == 0 or not self.rounding:
            return float(x)
        return float(f"{x:.3g}")

    def jit(self, lo=0.8, hi=1.25) -> float:
        return _lu(self.rng, lo, hi)

    # names --------------------------------------------------------------
    def node(self, hint: str = "n") -> str:
        self.nnode += 1
        if self.node_style == "num":
            return str(self.nnode)
        if self.node_style == "n":
            return f"n{self.nnode}"
        return f"{hint}{self.nnode}"

    def name(self, kind: str, hint: str = "") -> str:
        c = self.counts.get(kind, 0) + 1
        self.counts[kind] = c
        while True:
            if self.name_style == "word" and hint:
                nm = f"{kind}{hint}{c}"
            elif self.name_style == "lower":
                nm = f"{kind.lower()}{hint}{c}"
            elif hint == "am":
                nm = f"{kind}am{c}"
            else:
                nm = f"{kind}{c}"
            if nm.lower() not in self.used:
                self.used.add(nm.lower())
                return nm
            c += 1

    def nodes_list(self) -> list[str]:
        seen: dict[str, None] = {}
        for e in self.els:
            for n in e.nodes:
                if n != "0":
                    seen.setdefault(n, None)
        return list(seen)

    # elements -----------------------------------------------------------
    def add(self, kind, nodes, value, control=None, waveform=None, ic=None, hint=""):
        nm = self.name(kind, hint)
        self.els.append(Element(nm, list(nodes), float(value), control, waveform, ic))
        if len(self.els) > MAX_ELEMENTS + 4:
            raise _Reject("too many elements")
        return nm

    def R(self, a, b, v, hint=""):
        return self.add("R", [a, b], self.val(v), hint=hint)

    def C(self, a, b, v, ic=None, hint=""):
        return self.add("C", [a, b], self.val(v), ic=ic, hint=hint)

    def L(self, a, b, v, ic=None, hint=""):
        return self.add("L", [a, b], self.val(v), ic=ic, hint=hint)

    def E(self, o1, o2, c1, c2, g, hint=""):
        return self.add("E", [o1, o2, c1, c2], self.val(g), hint=hint)

    def G(self, o1, o2, c1, c2, g, hint=""):
        return self.add("G", [o1, o2, c1, c2], self.val(g), hint=hint)

    def _ctrl(self, vname):
        # now and then spell the controlling source in another case
        if self.rng.random() < 0.08:
            return vname.swapcase()
        return vname

    def F(self, o1, o2, vname, g, hint=""):
        return self.add("F", [o1, o2], self.val(g), control=self._ctrl(vname), hint=hint)

    def H(self, o1, o2, vname, g, hint=""):
        return self.add("H", [o1, o2], self.val(g), control=self._ctrl(vname), hint=hint)

    def ammeter(self, a, b):
        return self.add("V", [a, b], 0.0, hint="am")

    def Vdc(self, a, b, v, hint=""):
        return self.add("V", [a, b], self.val(v), hint=hint)

    def Vsrc(self, a, b, amp, hint="", kinds=None):
        dc, w = self.wave(amp, kinds)
        return self.add("V", [a, b], dc, waveform=w, hint=hint)

    def Isrc(self, a, b, amp, hint="", kinds=None):
        dc, w = self.wave(amp, kinds)
        return self.add("I", [a, b], dc, waveform=w, hint=hint)

    # timing -------------------------------------------------------------
    def set_T(self, T, lo=4.0, hi=40.0):
        self.T = T
        self.tstop = self.val(T * _lu(self.rng, lo, hi))

    # waveforms ----------------------------------------------------------
    def _nper(self, lo=1.0):
        hi = 200.0 if self.long_runs else 40.0
        n = _lu(self.rng, lo, hi)
        if self.rng.random() < 0.4:
            n = float(max(1, round(n)))  # whole number of periods in the run
        self.max_nper = max(self.max_nper, n)
        return n

    def wave(self, amp, kinds=None):
        """(DC value, waveform or None) for an independent source."""
        rng = self.rng
        tstop = self.tstop
        kinds = kinds or ["dc", "sin", "pulse", "pwl"]
        weights = {"dc": 1, "sin": 3, "pulse": 3, "pwl": 2}
        kind = rng.choices(kinds, weights=[weights[k] for k in kinds])[0]
        A = self.val(amp * rng.choice([1, 1, -1]))
        off = self.val(amp * rng.uniform(-1, 1)) if rng.random() < 0.35 else 0.0
        v = self.val
        if kind == "dc":
            return A, None
        if kind == "sin":
            freq = v(self._nper() / tstop)
            td = v(rng.uniform(0, 0.3) * tstop) if rng.random() < 0.3 else 0.0
            theta = v(_lu(rng, 0.2, 5.0) / tstop) if rng.random() < 0.3 else 0.0
            phase = v(rng.uniform(-180, 180)) if rng.random() < 0.35 else 0.0
            args = [off, A, freq, td, theta, phase]
            n = 6
            while n > 3 and args[n - 1] == 0.0 and rng.random() < 0.7:
                n -= 1
            args = args[:n]
            t0 = off + A * math.sin(math.radians(phase))
        elif kind == "pulse":
            lv = rng.choice([(0.0, A), (A, 0.0), (-A, A), (off, v(off + A))])
            periodic = rng.random() < 0.65
            base = tstop / self._nper(1.5) if periodic else tstop * rng.uniform(0.2, 0.8)
            td = v(rng.uniform(0, 0.3) * base) if rng.random() < 0.5 else 0.0

            def edge():
                r = rng.random()
                if r < 0.2:
                    return 0.0
                if r < 0.45:
                    return v(base * _lu(rng, 1e-7, 1e-4))
                return v(base * _lu(rng, 1e-3, 0.2))

            tr, tf = edge(), edge()
            if rng.random() < 0.3:
                tf = tr
            pw = v(max(base - tr - tf, 0.0) * rng.uniform(0.05, 0.9))
            if periodic:
                args = [lv[0], lv[1], td, tr, tf, pw, v(base)]
            else:
                r = rng.random()
                if r < 0.4:
                    args = [lv[0], lv[1], td, tr, tf, pw]
                elif r < 0.7:
                    args = [lv[0], lv[1], td, tr, tf, pw, v(tstop * _lu(rng, 2, 10))]
                else:
                    # a step that never comes back
                    args = [lv[0], lv[1], td, tr, tf, v(tstop * 3), v(tstop * 10)]
            t0 = lv[0]
        else:  # pwl
            k = rng.randint(2, 9)
            times = sorted(rng.uniform(0, 1.05) * tstop for _ in range(k))
            if rng.random() < 0.6:
                times[0] = 0.0
            out = []
            last = -1.0
            for t in times:
                t = v(t)
                if rng.random() < 0.25 and last >= 0:
                    t = last + tstop * _lu(rng, 1e-7, 1e-3)  # near-vertical step
                if t <= last:
                    t = last + tstop * 1e-3
                out.append(t)
                last = t
            vals = [v(amp * rng.uniform(-1, 1)) for _ in out]
            args = []
            for t, y in zip(out, vals):
                args += [t, y]
            t0 = vals[0]
        dc = self.val(t0) if rng.random() < 0.75 else self.val(amp * rng.uniform(-1, 1))
        return dc, Waveform(kind, [float(a) for a in args])


# ---------------------------------------------------------------------------
# checks


class _UF:
    def __init__(self):
        self.p: dict[str, str] = {}

    def find(self, x):
        self.p.setdefault(x, x)
        while self.p[x] != x:
            self.p[x] = self.p[self.p[x]]
            x = self.p[x]
        return x

    def union(self, a, b) -> bool:
        ra, rb = self.find(a), self.find(b)
        if ra == rb:
            return False
        self.p[ra] = rb
        return True


def _check(c: Circuit) -> None:
    els = c.elements
    nodes = c.nodes()
    if not (2 <= len(nodes) <= MAX_NODES):
        raise _Reject(f"{len(nodes)} nodes")
    if len(els) > MAX_ELEMENTS:
        raise _Reject(f"{len(els)} elements")
    names = set()
    vnames = set()
    for e in els:
        if e.name.lower() in names:
            raise _Reject("duplicate name")
        names.add(e.name.lower())
        if e.kind == "V":
            vnames.add(e.name.lower())
    out_nodes = {"0"}
    for e in els:
        a, b = e.nodes[0], e.nodes[1]
        if a == b:
            raise _Reject("self loop")
        out_nodes.update((a, b))
        if e.kind in "RCL" and not (e.value > 0 and math.isfinite(e.value)):
            raise _Reject("bad value")
    for e in els:
        if e.kind in "FH" and (e.control or "").lower() not in vnames:
            raise _Reject("missing control")
        if e.kind in "EG":
            if any(n not in out_nodes for n in e.nodes[2:]):
                raise _Reject("control node only")
            if e.nodes[2] == e.nodes[3]:
                raise _Reject("shorted control")
    conduct = "RCVEH" if c.uic else "RLVEH"
    uf = _UF()
    for e in els:
        if e.kind in conduct:
            uf.union(e.nodes[0], e.nodes[1])
    g = uf.find("0")
    for n in nodes:
        if uf.find(n) != g:
            raise _Reject(f"node {n} has no path to ground")
    loop = "VEHC" if c.uic else "VEHL"
    uf = _UF()
    for e in els:
        if e.kind in loop and not uf.union(e.nodes[0], e.nodes[1]):
            raise _Reject("source loop")
    if not c.uic:
        # at the operating point an .ic node is held like a V source to ground
        for n in c.node_ics:
            if n in nodes and not uf.union(n, "0"):
                raise _Reject(".ic node shorted to ground or to another .ic")
    # .ic on a node held by a voltage source would fight it
    driven = set()
    for e in els:
        if e.kind in "VEH":
            driven.update(e.nodes[:2])
    for n in c.node_ics:
        if n in driven:
            raise _Reject(".ic on driven node")
    if not (0 < c.tstep < c.tstop) or not math.isfinite(c.tstop):
        raise _Reject("bad timing")


def _dc_islands(b: _B) -> list[list[str]]:
    """Groups of nodes with no DC path to ground (as _check sees it)."""
    conduct = "RCVEH" if b.uic else "RLVEH"
    uf = _UF()
    for e in b.els:
        if e.kind in conduct:
            uf.union(e.nodes[0], e.nodes[1])
    g = uf.find("0")
    groups: dict[str, list[str]] = {}
    seen = set()
    for e in b.els:
        for n in e.nodes[:2]:
            if n != "0" and n not in seen and uf.find(n) != g:
                seen.add(n)
                groups.setdefault(uf.find(n), []).append(n)
    return list(groups.values())


def _bleed(b: _B, R: float) -> None:
    """Give every DC-isolated group a large resistor to ground."""
    for grp in _dc_islands(b):
        b.R(b.rng.choice(grp), "0", R * b.jit(0.5, 2.0), hint="bl")


# ---------------------------------------------------------------------------
# families


def _fam_rc_line(b: _B) -> None:
    rng = b.rng
    variant = rng.choice(["rc", "rc", "taper", "lc"])
    n = rng.randint(3, 8)
    R0 = _lu(rng, 1.0, 1e5)
    T0 = _lu(rng, 1e-9, 1e-1)
    C0 = T0 / R0
    L0 = R0 * R0 * C0
    if variant == "lc":
        b.set_T(n * T0, 3, 25)
    else:
        b.set_T(n * n * T0 / 2, 1.5, 12)
    amp = _lu(rng, 0.1, 10)
    inp = b.node("in")
    drive = rng.choice(["rs", "direct", "norton"])
    if drive == "rs":
        s = b.node("s")
        b.Vsrc(s, "0", amp)
        b.R(s, inp, R0 * (_lu(rng, 0.5, 2) if variant == "lc" else _lu(rng, 0.02, 2)))
    elif drive == "direct":
        b.Vsrc(inp, "0", amp)
    else:
        b.Isrc("0", inp, amp / R0)
        b.R(inp, "0", R0 * _lu(rng, 0.3, 3))
    taper = _lu(rng, 0.3, 3) ** (1.0 / n) if variant == "taper" else 1.0
    prev = inp
    for k in range(n):
        x = b.node("x")
        f = taper ** k
        if variant == "lc":
            b.L(prev, x, L0 * f * b.jit(0.9, 1.1))
            if rng.random() < 0.15:
                b.R(x, "0", R0 * _lu(rng, 20, 1000))
        else:
            b.R(prev, x, R0 * f * b.jit())
        b.C(x, "0", C0 / f * b.jit())
        prev = x
    if variant == "lc":
        if rng.random() < 0.85:
            b.R(prev, "0", R0 * _lu(rng, 0.5, 2))
    elif rng.random() < 0.6:
        b.R(prev, "0", R0 * _lu(rng, 0.3, 30))


def _fam_lc_filter(b: _B) -> None:
    rng = b.rng
    typ = rng.choice(["lp", "lp", "hp", "bp"])
    n = rng.randint(1, 3) if typ == "bp" else rng.randint(2, 7)
    R0 = _lu(rng, 1.0, 1e4)
    fc = _lu(rng, 10.0, 1e8)
    wc = TWO_PI * fc
    B = wc * _lu(rng, 0.1, 0.8)
    g = [2 * math.sin((2 * k - 1) * math.pi / (2 * n)) * b.jit(0.9, 1.1) for k in range(1, n + 1)]
    if typ == "bp":
        b.set_T(TWO_PI / B, 3, 25)
    else:
        b.set_T(1.0 / fc, 5, 40)
    amp = _lu(rng, 0.1, 10)
    cur = b.node("in")
    if rng.random() < 0.8:
        s = b.node("s")
        b.Vsrc(s, "0", amp)
        b.R(s, cur, R0 * rng.choice([1.0, _lu(rng, 0.5, 2)]))
    else:
        b.Isrc("0", cur, amp / R0)
        b.R(cur, "0", R0)
    shunt = rng.random() < 0.5
    for gk in g:
        if shunt:
            if typ == "lp":
                b.C(cur, "0", gk / (R0 * wc))
            elif typ == "hp":
                b.L(cur, "0", R0 / (gk * wc))
            else:
                b.C(cur, "0", gk / (R0 * B))
                b.L(cur, "0", R0 * B / (gk * wc * wc))
        else:
            nxt = b.node("f")
            if typ == "lp":
                b.L(cur, nxt, gk * R0 / wc)
            elif typ == "hp":
                b.C(cur, nxt, 1.0 / (gk * R0 * wc))
            else:
                m = b.node("m")
                b.L(cur, m, gk * R0 / B)
                b.C(m, nxt, B / (gk * R0 * wc * wc))
            cur = nxt
        shunt = not shunt
    b.R(cur, "0", R0 * rng.choice([1.0, _lu(rng, 0.5, 2)]))


def _opamp(b: _B, out, inp, inn, A, model):
    rng = b.rng
    if model == "ideal":
        b.E(out, "0", inp, inn, A, hint="op")
    elif model == "rout":
        x = b.node("o")
        b.E(x, "0", inp, inn, A, hint="op")
        b.R(x, out, _lu(rng, 1, 200), hint="o")
    else:  # single pole: gain A, pole at gbw/A
        p = b.node("p")
        q = b.node("q")
        b.E(p, "0", inp, inn, 1.0, hint="in")
        Rp = 1e3
        fp = b.gbw / A
        b.R(p, q, Rp, hint="p")
        b.C(q, "0", 1.0 / (TWO_PI * fp * Rp), hint="p")
        b.E(out, "0", q, "0", A, hint="op")


def _fam_active(b: _B) -> None:
    rng = b.rng
    f0 = _lu(rng, 10.0, 1e6)
    w0 = TWO_PI * f0
    model = rng.choices(["ideal", "rout", "pole"], weights=[5, 2, 2])[0]
    A = rng.choice([30.0, 1e2, 1e3, 1e4, 1e5, 1e6])
    b.gbw = f0 * _lu(rng, 50, 2000)
    kinds = ["sk_lp", "sk_hp", "mfb_lp", "mfb_bp", "integ", "towthomas"]
    first = rng.choice(kinds)
    if first == "towthomas" or model == "pole":
        stages = [first]
    else:
        stages = [first] + [rng.choice(kinds[:5]) for _ in range(rng.randint(0, 1))]
    Q = _lu(rng, 0.5, 4.0)
    b.set_T(max(1.0, Q) / f0, 4, 30)
    inp = b.node("in")
    b.Vsrc(inp, "0", _lu(rng, 0.05, 2))
    cur = inp
    for st in stages:
        R = _lu(rng, 1e3, 1e5)
        C = 1.0 / (w0 * R)
        j = b.jit
        if st in ("sk_lp", "sk_hp"):
            a = b.node("a")
            m = b.node("b")
            out = b.node("out")
            gain_k = rng.random() < 0.5
            q = min(Q, 3.0) if gain_k else Q
            if st == "sk_lp":
                b.R(cur, a, R * j(0.95, 1.05))
                b.R(a, m, R * j(0.95, 1.05))
                if gain_k:
                    b.C(a, out, C * j(0.95, 1.05))
                    b.C(m, "0", C * j(0.95, 1.05))
                else:
                    b.C(a, out, 2 * q * C)
                    b.C(m, "0", C / (2 * q))
            else:
                b.C(cur, a, C * j(0.95, 1.05))
                b.C(a, m, C * j(0.95, 1.05))
                if gain_k:
                    b.R(a, out, R * j(0.95, 1.05))
                    b.R(m, "0", R * j(0.95, 1.05))
                else:
                    b.R(a, out, R / (2 * q))
                    b.R(m, "0", R * 2 * q)
            if gain_k:
                K = min(3.0 - 1.0 / q, 2.5)
                fb = b.node("fb")
                Rg = _lu(rng, 1e3, 1e5)
                b.R(out, fb, Rg * max(K - 1.0, 1e-3))
                b.R(fb, "0", Rg)
                _opamp(b, out, m, fb, A, model)
            else:
                _opamp(b, out, m, out, A, model)
        elif st == "mfb_lp":
            a = b.node("a")
            m = b.node("m")
            out = b.node("out")
            b.R(cur, a, R * j())
            b.R(a, out, R * j())
            b.R(a, m, R * j())
            b.C(a, "0", C * 2 * Q * 1.5)
            b.C(m, out, C / (3 * Q))
            _opamp(b, out, "0", m, A, model)
        elif st == "mfb_bp":
            a = b.node("a")
            m = b.node("m")
            out = b.node("out")
            b.R(cur, a, R / (2 * Q) * j())
            b.C(a, m, C * j())
            b.C(a, out, C * j())
            b.R(m, out, R * 2 * Q * j())
            if rng.random() < 0.5:
                b.R(a, "0", R / (2 * Q) * _lu(rng, 0.2, 5))
            _opamp(b, out, "0", m, A, model)
        elif st == "integ":
            m = b.node("m")
            out = b.node("out")
            b.R(cur, m, R * j())
            b.R(m, out, R * _lu(rng, 1, 30))
            b.C(m, out, C * j())
            _opamp(b, out, "0", m, A, model)
        else:  # Tow-Thomas biquad: lossy integrator, integrator, inverter
            m1, o1, m2, o2, m3, o3 = (b.node(h) for h in ("m", "bp", "m", "lp", "m", "inv"))
            b.R(cur, m1, R * j())
            b.R(m1, o1, Q * R * j(0.95, 1.05))
            b.C(m1, o1, C * j(0.95, 1.05))
            b.R(o3, m1, R * j(0.95, 1.05))
            _opamp(b, o1, "0", m1, A, model)
            b.R(o1, m2, R * j(0.95, 1.05))
            b.C(m2, o2, C * j(0.95, 1.05))
            _opamp(b, o2, "0", m2, A, model)
            r3 = _lu(rng, 1e3, 1e5)
            b.R(o2, m3, r3)
            b.R(m3, o3, r3 * j(0.95, 1.05))
            _opamp(b, o3, "0", m3, A, model)
            out = o2
        cur = out
    if rng.random() < 0.5:
        b.R(cur, "0", _lu(rng, 100, 1e5), hint="ld")


def _arm(b: _B, a, c, typ, Z, w0):
    if typ == "R":
        b.R(a, c, Z)
    elif typ == "RC":
        b.R(a, c, Z)
        b.C(a, c, 1.0 / (Z * w0) * b.jit(0.3, 3))
    elif typ == "C":
        b.C(a, c, 1.0 / (Z * w0))
    else:
        b.L(a, c, Z / w0)


def _det_load(b: _B, d, R0, C0) -> None:
    """Load on a voltage-source (E/H) output: R, or an RC low-pass behind it.
    (A C straight across the source would only add a C*dv/dt current.)"""
    if b.rng.random() < 0.5:
        f = b.node("f")
        b.R(d, f, R0 * _lu(b.rng, 0.1, 10))
        b.C(f, "0", C0 * _lu(b.rng, 0.1, 10))
    else:
        b.R(d, "0", R0 * _lu(b.rng, 0.1, 10))


def _fam_bridge(b: _B) -> None:
    rng = b.rng
    R0 = _lu(rng, 1.0, 1e6)
    T = _lu(rng, 1e-8, 1e-1)
    w0 = 1.0 / T
    C0 = T / R0
    amp = _lu(rng, 0.1, 20)
    b.set_T(T, 4, 40)
    variant = rng.choice(["wheat", "wheat", "twin_t"])
    if variant == "wheat":
        t = b.node("top")
        if rng.random() < 0.5:
            s = b.node("s")
            b.Vsrc(s, "0", amp)
            b.R(s, t, R0 * _lu(rng, 0.01, 1))
        else:
            b.Vsrc(t, "0", amp)
        a = b.node("a")
        c = b.node("b")
        ta = rng.choice(["R", "R", "RC", "C", "L"])
        tb = rng.choice(["R", "R", "RC", "C", "L"])
        z1 = R0 * _lu(rng, 0.1, 10)
        z2 = R0 * _lu(rng, 0.1, 10)
        k = _lu(rng, 0.1, 10)
        eps = rng.choice([0.0, 1e-6, 1e-3, 0.02, 0.3]) * rng.choice([1, -1])
        _arm(b, t, a, ta, z1, w0)
        _arm(b, a, "0", tb, z2, w0)
        _arm(b, t, c, ta, z1 * k, w0)
        _arm(b, c, "0", tb, z2 * k * (1 + eps), w0)
        det = rng.choice(["R", "E", "G", "H"])
        if det == "R":
            b.R(a, c, R0 * _lu(rng, 0.1, 10), hint="d")
            if rng.random() < 0.3:
                b.C(a, c, C0 * _lu(rng, 0.1, 10), hint="d")
        elif det in "EG":
            d = b.node("d")
            if det == "E":
                b.E(d, "0", a, c, _lu(rng, 1, 1e4), hint="d")
                _det_load(b, d, R0, C0)
            else:
                Rl = R0 * _lu(rng, 0.1, 10)
                b.G(d, "0", a, c, _lu(rng, 1, 1e3) / Rl, hint="d")
                b.R(d, "0", Rl)
                if rng.random() < 0.5:
                    b.C(d, "0", C0 * _lu(rng, 0.1, 10))
        else:
            m = b.node("m")
            b.R(a, m, R0 * _lu(rng, 0.1, 10), hint="d")
            am = b.ammeter(m, c)
            d = b.node("d")
            b.H(d, "0", am, R0 * _lu(rng, 1, 100), hint="d")
            _det_load(b, d, R0, C0)
    else:
        inp = b.node("in")
        if rng.random() < 0.5:
            s = b.node("s")
            b.Vsrc(s, "0", amp)
            b.R(s, inp, R0 * _lu(rng, 0.001, 0.1))
        else:
            b.Vsrc(inp, "0", amp)
        x, y, out = b.node("x"), b.node("y"), b.node("out")
        j = b.jit
        boot = rng.random() < 0.5
        gnd = "0"
        b.R(inp, x, R0 * j(0.98, 1.02))
        b.R(x, out, R0 * j(0.98, 1.02))
        b.C(inp, y, C0 * j(0.98, 1.02))
        b.C(y, out, C0 * j(0.98, 1.02))
        if boot:
            gnd = b.node("g")
        b.C(x, gnd, 2 * C0 * j(0.98, 1.02))
        b.R(y, gnd, R0 / 2 * j(0.98, 1.02))
        if boot or rng.random() < 0.5:
            o = b.node("buf")
            gbuf = 1.0 if rng.random() < 0.5 else 1.0 - 10 ** -rng.uniform(2, 6)
            b.E(o, "0", out, "0", gbuf, hint="b")
            b.R(o, "0", R0 * _lu(rng, 0.1, 10))
            b.R(out, "0", R0 * _lu(rng, 10, 1e4))
            if boot:
                b.E(gnd, "0", o, "0", rng.uniform(0.3, 0.9), hint="k")
        else:
            b.R(out, "0", R0 * _lu(rng, 0.3, 100))


def _fam_mirror(b: _B) -> None:
    rng = b.rng
    R0 = _lu(rng, 10, 1e5)
    T = _lu(rng, 1e-8, 1e-1)
    C0 = T / R0
    b.set_T(T, 4, 40)
    vcc = b.node("vcc")
    vv = _lu(rng, 1, 30)
    if rng.random() < 0.6:
        b.Vdc(vcc, "0", vv, hint="cc")
    else:
        b.Vsrc(vcc, "0", vv, hint="cc", kinds=["pulse", "pwl", "sin"])
    vcc_name = b.els[-1].name
    r = b.node("r")
    b.R(vcc, r, R0 * b.jit(0.5, 2), hint="ref")
    if rng.random() < 0.4:
        e = b.node("e")
        am1 = b.ammeter(r, e)
        b.R(e, "0", R0 * _lu(rng, 0.01, 0.3), hint="deg")
    else:
        am1 = b.ammeter(r, "0")
    if rng.random() < 0.6:
        sig = b.node("sig")
        b.Vsrc(sig, "0", vv * _lu(rng, 0.05, 0.5))
        b.R(sig, r, R0 * _lu(rng, 0.5, 5))
    if rng.random() < 0.3:
        b.C(vcc, r, C0 * _lu(rng, 0.1, 10))
    nout = rng.randint(1, 3)
    ams = []
    for k in range(nout):
        o = b.node("o")
        gain = _lu(rng, 0.2, 5) * (1 if rng.random() < 0.85 else -1)
        Rl = R0 * _lu(rng, 0.1, 2)
        if rng.random() < 0.4:
            m = b.node("m")
            if rng.random() < 0.3:
                b.L(vcc, m, Rl * T * _lu(rng, 0.1, 10))
                b.R(m, "0", Rl * _lu(rng, 5, 50))
            else:
                b.R(vcc, m, Rl)
            ams.append(b.ammeter(m, o))
            b.R(o, "0", Rl * _lu(rng, 3, 30))
        else:
            b.R(vcc, o, Rl)
        b.F(o, "0", am1 if rng.random() < 0.85 else vcc_name, gain, hint="m")
        if rng.random() < 0.6:
            b.C(o, rng.choice(["0", vcc]), C0 * _lu(rng, 0.1, 10))
    for am in ams:
        kind = rng.choice(["H", "F", "fb"])
        if kind == "H":
            h = b.node("h")
            b.H(h, "0", am, R0 * _lu(rng, 0.1, 10), hint="t")
            _det_load(b, h, R0, C0)
        elif kind == "F":
            p = b.node("p")
            b.F(p, "0", am, _lu(rng, 0.2, 5), hint="m")
            b.R(vcc, p, R0 * _lu(rng, 0.1, 2))
            b.C(p, "0", C0 * _lu(rng, 0.1, 10))
        else:  # weak feedback into the reference node
            b.F(r, "0", am, rng.uniform(-0.4, 0.4), hint="fb")


def _gyro_l(b: _B, a, a2, g, Cb, Rb):
    """Simulated inductor Cb/g^2 (series loss 1/(Rb g^2)) from node a to a2."""
    m = b.node("gy")
    if b.rng.random() < 0.5:
        b.G(a, a2, m, "0", g, hint="y")
        b.G(m, "0", a2, a, g, hint="y")
    else:
        b.G(a, a2, "0", m, g, hint="y")
        b.G(m, "0", a, a2, g, hint="y")
    b.C(m, "0", Cb)
    b.R(m, "0", Rb)


def _fam_gyrator(b: _B) -> None:
    rng = b.rng
    g = _lu(rng, 1e-5, 1e-1)
    f0 = _lu(rng, 10, 1e7)
    w0 = TWO_PI * f0
    Q = _lu(rng, 1, 50)
    Z = _lu(rng, 1, 1e5)      # sqrt(L/C) of the tank
    Leq = Z / w0
    Ca = 1.0 / (Z * w0)
    Cb = Leq * g * g          # gyrator capacitor giving Leq
    Rb = Q / (w0 * Cb)        # shunt loss on it -> inductor Q
    variant = rng.choice(["tank", "tank", "float", "hp"])
    b.set_T(TWO_PI / w0 * (Q if variant == "tank" else 1.0) ** 0.5, 4, 30)
    amp = _lu(rng, 0.1, 5)
    a = b.node("a")
    if rng.random() < 0.5:
        b.Isrc("0", a, amp / Z)
        b.R(a, "0", Z * _lu(rng, 1, 100))
    else:
        s = b.node("s")
        b.Vsrc(s, "0", amp)
        b.R(s, a, Z * _lu(rng, 0.3, 30))
    if variant == "tank":
        b.C(a, "0", Ca)
        _gyro_l(b, a, "0", g, Cb, Rb)
        if rng.random() < 0.4:
            # a real inductor next to the simulated one
            c = b.node("c")
            b.C(a, c, Ca * _lu(rng, 0.05, 0.5))
            b.L(c, "0", Leq * _lu(rng, 0.5, 2))
            b.R(c, "0", Z * _lu(rng, 1, 100))
    elif variant == "float":
        a2 = b.node("a")
        b.C(a, "0", Ca)
        _gyro_l(b, a, a2, g, Cb, Rb)
        b.C(a2, "0", Ca * b.jit(0.5, 2))
        b.R(a2, "0", Z * _lu(rng, 0.5, 5))
    else:
        cur = a
        for k in range(rng.randint(1, 2)):
            nxt = b.node("h")
            b.C(cur, nxt, Ca * b.jit())
            _gyro_l(b, nxt, "0", g * b.jit(0.9, 1.1), Cb, Rb)
            cur = nxt
        b.R(cur, "0", Z * _lu(rng, 0.5, 2))
    _bleed(b, Z * 1e3)  # a simulated inductor is no DC path


def _fam_coupled(b: _B) -> None:
    rng = b.rng
    f0 = _lu(rng, 10, 1e8)
    w0 = TWO_PI * f0
    Z = _lu(rng, 0.1, 1e4)
    Q = _lu(rng, 3, 100)
    L0 = Z / w0
    C0 = 1.0 / (Z * w0)
    b.set_T(TWO_PI / w0 * math.sqrt(Q), 5, 40)
    amp = _lu(rng, 0.1, 5)
    ntank = rng.choice([2, 2, 3])
    s = b.node("s")
    tanks = []
    p = b.node("t")
    b.Vsrc(s, "0", amp)
    b.R(s, p, Z * Q * _lu(rng, 0.1, 1))
    tanks.append(p)
    b.L(p, "0", L0 * b.jit())
    b.C(p, "0", C0 * b.jit())
    for k in range(1, ntank):
        prev = tanks[-1]
        q = b.node("t")
        how = rng.choice(["C", "L", "R", "G", "xfmr"])
        det = b.jit(0.8, 1.25)
        if how == "xfmr":
            n = _lu(rng, 0.2, 5)
            e = b.node("sec")
            b.E(e, "0", prev, "0", n, hint="x")
            am = b.ammeter(e, q)
            b.F(prev, "0", am, n, hint="x")
            Lz = L0 * n * n * det
            mm = b.node("l")
            b.L(q, mm, Lz)
            b.R(mm, "0", Z * n * n / Q)
            b.C(q, "0", C0 / (n * n) * det)
            b.R(q, "0", Z * n * n * Q)
        else:
            b.L(q, "0", L0 * det)
            b.C(q, "0", C0 / det)
            b.R(q, "0", Z * Q * b.jit(0.5, 2))
            kc = _lu(rng, 0.01, 0.3)
            if how == "C":
                b.C(prev, q, C0 * kc, hint="k")
            elif how == "L":
                b.L(prev, q, L0 / kc, hint="k")
            elif how == "R":
                b.R(prev, q, Z / kc, hint="k")
            else:
                gm = kc / Z
                b.G(q, "0", "0", prev, gm, hint="k")
                b.G(prev, "0", q, "0", gm, hint="k")
        tanks.append(q)


def _fam_grid(b: _B) -> None:
    rng = b.rng
    R0 = _lu(rng, 1, 1e5)
    T = _lu(rng, 1e-9, 1e-1)
    C0 = T / R0
    L0 = T * R0
    variant = rng.choice(["mesh", "mesh", "star", "wheel"])
    edges = []
    if variant == "mesh":
        rows, cols = rng.choice([(2, 2), (2, 3), (2, 4), (3, 3), (2, 5), (3, 4), (2, 6)])
        grid = [[b.node(f"g{i}") for j in range(cols)] for i in range(rows)]
        allnodes = [x for row in grid for x in row]
        for i in range(rows):
            for j in range(cols):
                if j + 1 < cols:
                    edges.append((grid[i][j], grid[i][j + 1]))
                if i + 1 < rows:
                    edges.append((grid[i][j], grid[i + 1][j]))
        corners = [grid[0][0], grid[-1][-1], grid[0][-1], grid[-1][0]]
    else:
        hub = b.node("hub")
        k = rng.randint(3, 7)
        leaves = [b.node("sp") for _ in range(k)]
        allnodes = [hub] + leaves
        edges = [(hub, x) for x in leaves]
        if variant == "wheel":
            edges += [(leaves[i], leaves[(i + 1) % k]) for i in range(k)]
        corners = leaves[:]
    # a spanning tree by DC elements, the rest free
    uf = _UF()
    rng.shuffle(edges)
    tree = []
    extra = []
    for e in edges:
        (tree if uf.union(*e) else extra).append(e)
    budget = MAX_ELEMENTS - 5
    keep = tree + extra[: max(0, budget - len(tree))]
    for (x, y) in keep:
        r = rng.random()
        if (x, y) in tree:
            if r < 0.8:
                b.R(x, y, R0 * _lu(rng, 0.2, 5))
            else:
                b.L(x, y, L0 * _lu(rng, 0.2, 5))
        else:
            if r < 0.5:
                b.R(x, y, R0 * _lu(rng, 0.2, 5))
            elif r < 0.8:
                b.C(x, y, C0 * _lu(rng, 0.2, 5))
            else:
                b.L(x, y, L0 * _lu(rng, 0.2, 5))
    n = len(allnodes)
    b.set_T(T * max(1.0, n / 2), 3, 30)
    amp = _lu(rng, 0.1, 10)
    c0 = corners[0]
    if rng.random() < 0.5:
        b.Vsrc(c0, "0", amp)
    else:
        s = b.node("s")
        b.Vsrc(s, "0", amp)
        b.R(s, c0, R0 * _lu(rng, 0.1, 2))
    if rng.random() < 0.5:
        b.Isrc("0", corners[1], amp / R0 * _lu(rng, 0.1, 3))
    if rng.random() < 0.3:
        b.R(corners[2 % len(corners)], "0", R0 * _lu(rng, 0.1, 10))
    left = MAX_ELEMENTS - len(b.els)
    shunts = rng.sample(allnodes, min(len(allnodes), max(0, left), rng.randint(1, 4)))
    for x in shunts:
        b.C(x, "0", C0 * _lu(rng, 0.2, 5))


def _sp(b: _B, a, c, depth, Z, w0):
    rng = b.rng
    if rng.random() < 0.5:
        Z = Z * 10 ** rng.uniform(-3, 3)
        Z = min(max(Z, 1e-3), 1e9)
    if depth == 0 or rng.random() < 0.25:
        k = rng.choices("RLC", weights=[4, 2, 3])[0]
        f = _lu(rng, 0.3, 3)
        if k == "R":
            b.R(a, c, Z * f)
        elif k == "L":
            b.L(a, c, Z / w0 * f)
        else:
            b.C(a, c, 1.0 / (Z * w0) * f)
        return
    if rng.random() < 0.5:
        m = b.node("m")
        _sp(b, a, m, depth - 1, Z, w0)
        _sp(b, m, c, depth - 1, Z, w0)
    else:
        _sp(b, a, c, depth - 1, Z, w0)
        _sp(b, a, c, depth - 1, Z, w0)


def _fam_multiscale(b: _B) -> None:
    rng = b.rng
    w0 = 1.0 / _lu(rng, 1e-8, 1e-1)
    Z = 10 ** rng.uniform(-1, 7)
    b.set_T(1.0 / w0, 4, 40)
    amp = _lu(rng, 0.01, 100)
    p = b.node("p")
    if rng.random() < 0.7:
        s = b.node("s")
        b.Vsrc(s, "0", amp)
        b.R(s, p, Z * _lu(rng, 0.01, 1))
    else:
        b.Isrc("0", p, amp / Z)
        b.R(p, "0", Z * _lu(rng, 1, 100))
    _sp(b, p, "0", rng.randint(2, 3), Z, w0)
    if rng.random() < 0.5:
        # a second network hung off an inner point, or a parasitic
        inner = [x for x in b.nodes_list() if x not in ("0",)]
        x = rng.choice(inner)
        r = rng.random()
        if r < 0.4:
            b.C(x, "0", _lu(rng, 1e-15, 1e-12), hint="par")
        elif r < 0.7:
            y = b.node("q")
            b.R(x, y, _lu(rng, 1e-3, 1e-1), hint="par")
            b.C(y, "0", 1.0 / (Z * w0) * _lu(rng, 1e-3, 1e3))
        else:
            b.R(x, "0", _lu(rng, 1e8, 1e9), hint="leak")
    _bleed(b, 1e9)


def _fam_initcond(b: _B) -> None:
    rng = b.rng
    variant = rng.choice(["uic", "uic", "island", "uic_nodeic", "icop", "icop"])
    b.uic = variant != "icop"
    R0 = _lu(rng, 1, 1e6)
    T = _lu(rng, 1e-9, 1e-1)
    C0 = T / R0
    L0 = T * R0
    b.set_T(T, 4, 40)
    vic = _lu(rng, 0.1, 20)
    k = rng.randint(2, 6)
    nodes = [b.node("c") for _ in range(k)]
    caps = []
    # a tree: each node hangs off ground or an earlier node
    for i, x in enumerate(nodes):
        parent = rng.choice(["0"] + nodes[:i])
        kind = rng.choices("RLC", weights=[4, 3, 2])[0]
        if kind == "R":
            b.R(parent, x, R0 * _lu(rng, 0.2, 5))
        elif kind == "L":
            b.L(parent, x, L0 * _lu(rng, 0.2, 5), ic=b.val(vic / R0 * rng.uniform(-1, 1)))
        else:
            caps.append(b.C(parent, x, C0 * _lu(rng, 0.2, 5), ic=b.val(vic * rng.uniform(-1, 1))))
    for x in nodes:
        if rng.random() < 0.7:
            ic = b.val(vic * rng.uniform(-1, 1)) if rng.random() < 0.8 else None
            caps.append(b.C(x, "0", C0 * _lu(rng, 0.2, 5), ic=ic))
        if rng.random() < 0.3:
            b.R(x, "0", R0 * _lu(rng, 0.5, 50))
    for _ in range(rng.randint(0, 3)):
        x, y = rng.sample(nodes + ["0"], 2)
        kind = rng.choices("RLC", weights=[3, 2, 2])[0]
        if kind == "R":
            b.R(x, y, R0 * _lu(rng, 0.2, 5))
        elif kind == "L":
            b.L(x, y, L0 * _lu(rng, 0.2, 5), ic=b.val(vic / R0 * rng.uniform(-1, 1)) if rng.random() < 0.7 else None)
        else:
            b.C(x, y, C0 * _lu(rng, 0.2, 5), ic=b.val(vic * rng.uniform(-1, 1)) if rng.random() < 0.7 else None)
    if variant == "island":
        x = rng.choice(nodes)
        isl = b.node("isl")
        b.C(x, isl, C0 * _lu(rng, 0.2, 5), ic=b.val(vic * rng.uniform(-1, 1)))
        b.C(isl, "0", C0 * _lu(rng, 0.2, 5), ic=b.val(vic * rng.uniform(-1, 1)))
        if rng.random() < 0.4:
            isl2 = b.node("isl")
            b.C(isl, isl2, C0 * _lu(rng, 0.2, 5), ic=b.val(vic * rng.uniform(-1, 1)))
    r = rng.random()
    if r < 0.4:
        s = b.node("s")
        b.Vsrc(s, "0", vic, kinds=["dc", "dc", "pulse", "sin", "pwl"])
        b.R(s, rng.choice(nodes), R0 * _lu(rng, 0.2, 5))
    elif r < 0.6:
        x = rng.choice(nodes)
        b.Isrc("0", x, vic / R0, kinds=["dc", "pulse", "sin", "pwl"])
        b.R(x, "0", R0 * _lu(rng, 0.5, 5))
    if variant in ("uic_nodeic", "icop"):
        if variant == "uic_nodeic":
            for e in b.els:  # let .ic, not IC=, set some capacitors
                if e.kind == "C" and rng.random() < 0.5:
                    e.ic = None
        for x in rng.sample(nodes, rng.randint(1, len(nodes))):
            b.node_ics[x] = b.val(vic * rng.uniform(-1, 1))
    if not b.uic:
        _bleed(b, R0 * 1e3)


def _fam_drive(b: _B) -> None:
    rng = b.rng
    b.long_runs = rng.random() < 0.6
    R0 = _lu(rng, 1, 1e5)
    T = _lu(rng, 1e-9, 1e-1)
    C0 = T / R0
    L0 = T * R0
    load = rng.choice(["rc", "rl", "srlc", "prlc", "rlc2"])
    b.set_T(T, 5, 200 if b.long_runs else 40)
    amp = _lu(rng, 0.1, 20)
    x = b.node("x")
    if load == "rc":
        b.R(x, "0", R0 * _lu(rng, 0.5, 20))
        b.C(x, "0", C0)
    elif load == "rl":
        y = b.node("y")
        b.R(x, y, R0 * _lu(rng, 0.1, 2))
        b.L(y, "0", L0)
    elif load == "srlc":
        y, z = b.node("y"), b.node("z")
        b.R(x, y, R0 * _lu(rng, 0.05, 2))
        b.L(y, z, L0)
        b.C(z, "0", C0)
        if rng.random() < 0.5:
            b.R(z, "0", R0 * _lu(rng, 10, 1000))
    elif load == "prlc":
        b.R(x, "0", R0 * _lu(rng, 0.5, 50))
        b.L(x, "0", L0)
        b.C(x, "0", C0)
    else:
        y = b.node("y")
        b.L(x, y, L0 * b.jit(0.5, 2))
        b.C(y, "0", C0 * b.jit(0.5, 2))
        b.R(y, "0", R0 * b.jit(0.5, 2))
        b.C(x, "0", C0 * b.jit(0.5, 2))
    nsrc = rng.randint(1, 3)
    direct_used = False
    for k in range(nsrc):
        r = rng.random()
        if r < 0.5:
            s = b.node("s")
            b.Vsrc(s, "0", amp * b.jit(0.3, 3))
            b.R(s, x, R0 * _lu(rng, 0.05, 3))
        elif r < 0.8:
            b.Isrc("0", x, amp / R0 * b.jit(0.3, 3))
        elif not direct_used and load in ("rc", "rl", "srlc"):
            # a source coupled in through a capacitor only
            s = b.node("s")
            b.Vsrc(s, "0", amp * b.jit(0.3, 3))
            b.C(s, x, C0 * _lu(rng, 0.1, 10))
            direct_used = True
        else:
            b.Isrc(x, "0", amp / R0 * b.jit(0.3, 3))
    # a source current observed by an F/H, now and then
    vs = [e.name for e in b.els if e.kind == "V"]
    if vs and rng.random() < 0.35:
        o = b.node("o")
        if rng.random() < 0.5:
            b.F(o, "0", rng.choice(vs), _lu(rng, 0.1, 10))
        else:
            b.H(o, "0", rng.choice(vs), R0 * _lu(rng, 0.1, 10))
        b.R(o, "0", R0 * _lu(rng, 0.1, 10))


def _fam_ctrlmix(b: _B) -> None:
    rng = b.rng
    R0 = _lu(rng, 10, 1e5)
    T = _lu(rng, 1e-9, 1e-1)
    C0 = T / R0
    b.set_T(T, 4, 40)
    amp = _lu(rng, 0.1, 10)
    x0 = b.node("x")
    s = b.node("s")
    b.Vsrc(s, "0", amp)
    src = b.els[-1].name
    b.R(s, x0, R0 * _lu(rng, 0.1, 2))
    b.C(x0, "0", C0 * _lu(rng, 0.2, 5))
    if rng.random() < 0.5:
        b.R(x0, "0", R0 * _lu(rng, 0.5, 5))
    outs = [(x0, 1.0)]   # (node, rough |gain| from the source)
    ams = [(src, 1.0 / R0)]  # (ammeter, rough |current| per volt of the source)
    nst = rng.randint(2, 4)
    for k in range(nst):
        kind = rng.choice("EFGH")
        y = b.node("y")
        Rl = R0 * _lu(rng, 0.2, 5)
        if kind in "EG":
            (a, ga), (c, gc) = rng.choice(outs), rng.choice(outs + [("0", 0.0)])
            if a == c:
                c, gc = "0", 0.0
            lvl = ga + gc
            gain = _lu(rng, 0.2, 5) * rng.choice([1, -1])
            if kind == "E":
                b.E(y, "0", a, c, gain)
                Rs = R0 * _lu(rng, 0.1, 2)
                z = b.node("y")
                b.R(y, z, Rs)
                y = z
            else:
                b.G(y, "0", a, c, gain / Rl)
        else:
            am, lvl = rng.choice(ams)
            lvl *= R0
            gain = _lu(rng, 0.2, 5) * rng.choice([1, -1])
            if kind == "F":
                b.F(y, "0", am, gain * R0 / Rl)
            else:
                b.H(y, "0", am, gain * R0)
                z = b.node("y")
                b.R(y, z, R0 * _lu(rng, 0.1, 2))
                y = z
        lvl = max(lvl * abs(gain), 1e-12)
        if rng.random() < 0.5 and len(b.els) < MAX_ELEMENTS - 6:
            m = b.node("m")
            b.R(y, m, Rl)
            ams.append((b.ammeter(m, "0"), lvl / Rl))
        else:
            b.R(y, "0", Rl)
        b.C(y, "0", C0 * _lu(rng, 0.2, 5))
        outs.append((y, lvl))
    if rng.random() < 0.5:
        # one weak feedback path from the last stage into the first node
        y, lvl = outs[-1]
        loop = rng.uniform(0.05, 0.4) * rng.choice([1, -1])
        Rin = R0  # rough impedance at x0
        b.G(x0, "0", y, "0", loop / (lvl * Rin), hint="fb")


FAMILIES = {
    "rc_line": _fam_rc_line,
    "lc_filter": _fam_lc_filter,
    "active": _fam_active,
    "bridge": _fam_bridge,
    "mirror": _fam_mirror,
    "gyrator": _fam_gyrator,
    "coupled": _fam_coupled,
    "grid": _fam_grid,
    "multiscale": _fam_multiscale,
    "initcond": _fam_initcond,
    "drive": _fam_drive,
    "ctrlmix": _fam_ctrlmix,
}


def _build(rng: random.Random, seed: int, family: str) -> Circuit:
    b = _B(rng, family)
    FAMILIES[family](b)
    n = rng.randint(50, 1000)
    n = max(n, min(1000, int(10 * b.max_nper)))
    tstep = b.val(b.tstop / n)
    c = Circuit(
        title=f"* heldout seed {seed} family {family}",
        elements=b.els,
        tstep=tstep,
        tstop=b.tstop,
        uic=b.uic,
        node_ics=dict(b.node_ics),
        options=dict(b.options),
    )
    _check(c)
    return c


def _fallback(seed: int) -> Circuit:
    els = [
        Element("V1", ["in", "0"], 0.0, waveform=Waveform("pulse", [0.0, 1.0, 0.0, 1e-6, 1e-6, 5e-4, 1e-3])),
        Element("R1", ["in", "out"], 1e3),
        Element("C1", ["out", "0"], 1e-7),
    ]
    return Circuit(f"* heldout seed {seed} family fallback", els, 1e-5, 5e-3)


def generate(seed: int) -> Circuit:
    rng = random.Random(seed)
    names = list(FAMILIES)
    family = names[rng.randrange(len(names))]
    for _ in range(200):
        try:
            return _build(rng, seed, family)
        except _Reject:
            continue
    return _fallback(seed)


if __name__ == "__main__":
    import sys

    for a in sys.argv[1:] or ["1"]:
        print(generate(int(a)).render())
