"""The main random generator: generate(seed) -> Circuit.

Random but valid linear circuits, built around a per-circuit time scale T so
that most time constants and source periods land where a transient run of a
few T resolves them, with a tail of wild values. Each circuit is built by one
"shape" (picked by weight), because uniform random graphs almost never hit
the structures that break DAE integrators: capacitors across or between
voltage sources, inductor/current-source cutsets, purely algebraic networks,
inconsistent UIC starts, stiffness and controlled-source chains.

Validity is enforced while building (no loop of V/E/H, or of V/E/H/L at DC
without UIC, via a union-find) and after it (every node gets a DC path to
ground, or a transient one under UIC, by a large resistor where missing), and
checked at the end with a numpy MNA; a circuit whose equations are singular
is rebuilt from the same random stream, so generation stays deterministic.
"""

from __future__ import annotations

import math
import random

import mna
import waves
from circuit import Circuit, Element, Waveform

# shape -> weight. The groups of the brief: 1 cv_across, 2 resistive,
# 3 cv_loop, 4 uic_rc, 5 rlc_dense, 6 ic_nocap/ghz_huge_r/stiff/long_sine,
# 7 l_cutset, 8 controlled.
SHAPES = {
    "cv_across": 10, "resistive": 10, "cv_loop": 10, "uic_rc": 10,
    "rlc_dense": 12, "ic_nocap": 4, "ghz_huge_r": 4, "stiff": 4,
    "long_sine": 4, "l_cutset": 12, "controlled": 10,
}

# Probability of a UIC run, per shape (uic_rc always; l_cutset's
# inductor-only groups force it).
P_UIC = {"cv_across": 0.3, "resistive": 0.15, "cv_loop": 0.25, "uic_rc": 1.0,
         "rlc_dense": 0.15, "ic_nocap": 0.15, "ghz_huge_r": 0.15, "stiff": 0.15,
         "long_sine": 0.1, "l_cutset": 0.3, "controlled": 0.15}

MAX_ROWS = 20000


def sig(x: float, digits: int = 4) -> float:
    """Round to a few significant digits: readable netlists, same physics."""
    return float(f"{x:.{digits}g}")


class _UnionFind:
    def __init__(self):
        self.p: dict[str, str] = {}

    def find(self, x: str) -> str:
        self.p.setdefault(x, x)
        while self.p[x] != x:
            self.p[x] = self.p[self.p[x]]
            x = self.p[x]
        return x

    def union(self, a: str, b: str) -> bool:
        ra, rb = self.find(a), self.find(b)
        if ra == rb:
            return False
        self.p[ra] = rb
        return True


class Builder:
    """Element factory with the circuit's scales and the validity bookkeeping."""

    def __init__(self, rng: random.Random, shape: str):
        self.rng = rng
        self.shape = shape
        self.T = 10 ** rng.uniform(-7, 0)
        self.R0 = 10 ** rng.uniform(0.5, 4.5)
        self.wild = rng.choice([0.0, 0.0, 0.05, 0.12])
        self.uic = rng.random() < P_UIC[shape]
        self.tstop = self.T * 10 ** rng.uniform(0.3, 1.5)
        self.els: list[Element] = []
        self.node_ics: dict[str, float] = {}
        self.counts: dict[str, int] = {}
        self.nn = 0
        self.vloop = _UnionFind()
        self.consistent_uic = False  # uic_rc: ICs from the operating point

    # ----- names and nodes
    def node(self) -> str:
        self.nn += 1
        return str(self.nn)

    def nodes(self) -> list[str]:
        return [str(i) for i in range(1, self.nn + 1)]

    def _name(self, kind: str) -> str:
        self.counts[kind] = self.counts.get(kind, 0) + 1
        return f"{kind}{self.counts[kind]}"

    # ----- values
    def u(self, a, b):
        return self.rng.uniform(a, b)

    def logu(self, a, b):
        return 10 ** self.rng.uniform(math.log10(a), math.log10(b))

    def amp(self) -> float:
        return sig(self.rng.choice([-1, 1]) * 10 ** self.u(-1, 1))

    def rval(self) -> float:
        if self.rng.random() < self.wild:
            return sig(10 ** self.u(-3, 12))
        return sig(self.R0 * 10 ** self.rng.gauss(0, 0.5))

    def cval(self) -> float:
        c0 = self.T / self.R0
        if self.rng.random() < self.wild:
            return sig(c0 * 10 ** self.u(-6, 6))
        return sig(c0 * 10 ** self.rng.gauss(0, 0.5))

    def lval(self) -> float:
        l0 = self.T * self.R0
        if self.rng.random() < self.wild:
            return sig(l0 * 10 ** self.u(-6, 6))
        return sig(l0 * 10 ** self.rng.gauss(0, 0.5))

    def freq(self) -> float:
        return sig(10 ** self.u(-0.5, 0.7) / self.T)

    # ----- waveforms
    def sin(self, f: float | None = None) -> Waveform:
        f = f or self.freq()
        a = [sig(self.amp() * 0.5) if self.rng.random() < 0.3 else 0.0, self.amp(), f]
        td = sig(self.u(0, 0.25) * self.tstop) if self.rng.random() < 0.2 else 0.0
        theta = sig(self.u(0.3, 3) / self.tstop) if self.rng.random() < 0.2 else 0.0
        phase = sig(self.u(-180, 180), 3) if self.rng.random() < 0.2 else 0.0
        tail = [td, theta, phase]
        while tail and tail[-1] == 0.0:
            tail.pop()
        return Waveform("sin", a + tail)

    def pulse(self) -> Waveform:
        per = 1.0 / self.freq()
        if self.rng.random() < 0.25:           # a single pulse in the run
            per = self.tstop * self.u(1.1, 3)
        v1 = self.amp() if self.rng.random() < 0.4 else 0.0
        v2 = self.amp()
        td = sig(self.u(0, 0.5) * min(per, self.tstop)) if self.rng.random() < 0.6 else 0.0
        tr = sig(per * 10 ** self.u(-4, -1))
        tf = sig(per * 10 ** self.u(-4, -1))
        pw = sig(per * self.u(0.1, 0.6))
        per = sig(max(per, (tr + tf + pw) * 1.05))
        a = [v1, v2, td, tr, tf, pw, per]
        if self.rng.random() < 0.15:
            a.append(float(self.rng.randint(1, 3)))
        return Waveform("pulse", a)

    def pwl(self) -> Waveform:
        n = self.rng.randint(2, 7)
        t = 0.0 if self.rng.random() < 0.5 else sig(self.u(0, 0.3) * self.tstop)
        v = self.amp() if self.rng.random() < 0.7 else 0.0
        pts = [(t, v)]
        for _ in range(n - 1):
            if self.rng.random() < 0.2:        # a near-vertical edge
                dt = self.T * 10 ** self.u(-4, -2)
            else:
                dt = self.tstop * self.u(0.03, 0.4)
            t = sig(t + dt, 6)
            if t <= pts[-1][0]:
                t = pts[-1][0] * (1 + 1e-5) + 1e-30
                t = sig(t, 8)
            v = pts[-1][1] if self.rng.random() < 0.2 else self.amp()
            pts.append((t, v))
        return Waveform("pwl", [x for p in pts for x in p])

    def wf(self, weights=(0.25, 0.3, 0.25, 0.2)) -> Waveform | None:
        """(DC, SIN, PULSE, PWL) by weight; None is DC."""
        k = self.rng.choices(["dc", "sin", "pulse", "pwl"], weights=weights)[0]
        return None if k == "dc" else getattr(self, k)()

    # ----- elements
    def _voltage_like(self, kind: str) -> bool:
        return kind in "VEH" or (kind == "L" and not self.uic)

    def add(self, kind: str, nodes: list[str], value: float = 0.0, *,
            control: str | None = None, waveform: Waveform | None = None,
            ic: float | None = None) -> Element | None:
        """Add an element unless it would short itself or close a loop of
        voltage-defined branches; returns it, or None if refused."""
        if nodes[0] == nodes[1]:
            return None
        if self._voltage_like(kind):
            if self.vloop.find(nodes[0]) == self.vloop.find(nodes[1]):
                return None
            self.vloop.union(nodes[0], nodes[1])
        e = Element(self._name(kind), list(nodes), value, control=control, ic=ic)
        if kind in "VI":
            if waveform is None:
                e.value = value
            waves.set_waveform(e, waveform)
        self.els.append(e)
        return e

    def R(self, a, b, v=None):
        return self.add("R", [a, b], v if v is not None else self.rval())

    def C(self, a, b, v=None):
        return self.add("C", [a, b], v if v is not None else self.cval())

    def L(self, a, b, v=None):
        return self.add("L", [a, b], v if v is not None else self.lval())

    def V(self, a, b, wf=None, dc=None):
        return self.add("V", [a, b], self.amp() if dc is None else dc, waveform=wf)

    def I(self, a, b, wf=None, dc=None):
        scale = 1.0 / self.R0
        if wf is not None:
            wf = Waveform(wf.kind, [sig(x * scale) if self._is_level(wf, i) else x
                                    for i, x in enumerate(wf.args)])
        return self.add("I", [a, b], sig(self.amp() * scale) if dc is None else dc, waveform=wf)

    @staticmethod
    def _is_level(wf: Waveform, i: int) -> bool:
        """Whether argument i of a waveform is a level (scaled for currents)."""
        if wf.kind == "sin":
            return i in (0, 1)
        if wf.kind == "pulse":
            return i in (0, 1)
        return i % 2 == 1

    def passive(self, a, b, weights=(0.5, 0.3, 0.2)):
        k = self.rng.choices("RCL", weights=weights)[0]
        return getattr(self, k)(a, b)

    def ammeter(self, a, b) -> tuple[str, Element]:
        """A 0 V source from a new node to b, for F/H to sense: returns the new
        node (connect the measured element from a to it) and the source."""
        m = self.node()
        v = self.add("V", [m, b], 0.0)
        return m, v

    def pick(self, with_ground=True, other_than: str | None = None) -> str:
        pool = [n for n in self.nodes() + (["0"] if with_ground else []) if n != other_than]
        return self.rng.choice(pool) if pool else "0"

    def extras(self, k: int, weights=(0.5, 0.3, 0.2), new_node_p=0.3):
        for _ in range(k):
            a = self.pick(with_ground=False) if self.nn else self.node()
            b = self.node() if self.rng.random() < new_node_p and self.nn < 10 else \
                self.pick(other_than=a)
            self.passive(a, b, weights)


# ---------------------------------------------------------------- shapes

def shape_cv_across(b: Builder):
    # e.g. V1 1 0 DC 1; C1 1 0 1u; V2 2 0 SIN(0 1 1k); R2 2 0 1k
    for k in range(b.rng.randint(1, 3)):
        n = b.node()
        ref = "0" if k == 0 or b.rng.random() < 0.7 else b.pick()
        if b.V(n, ref, b.wf()) is None:
            continue
        if k == 0 or b.rng.random() < 0.5:
            b.C(n, ref)
        if b.rng.random() < 0.7:
            b.R(n, "0")
        if b.rng.random() < 0.5:
            m = b.node()
            b.R(n, m)
            b.passive(m, "0", (0.6, 0.3, 0.1))
    b.extras(b.rng.randint(0, 4), weights=(0.6, 0.3, 0.1))


def shape_resistive(b: Builder):
    small = b.rng.random() < 0.5
    rv = (lambda: sig(b.u(0.1, 3), 3)) if small else b.rval
    nodes = [b.node() for _ in range(b.rng.randint(2, 8))]
    for i, n in enumerate(nodes):
        other = "0" if i == 0 else b.rng.choice(nodes[:i] + ["0"])
        b.R(n, other, rv() if b.rng.random() < 0.7 else b.rval())
    for _ in range(b.rng.randint(0, len(nodes))):
        x = b.pick(False)
        b.R(x, b.pick(other_than=x), rv())
    for _ in range(b.rng.randint(1, 3)):
        wf = b.wf((0.05, 0.2, 0.4, 0.35))
        if b.rng.random() < 0.6:
            b.V(b.pick(False), b.pick(), wf)
        else:
            b.I(b.pick(), b.pick(False), wf)


def shape_cv_loop(b: Builder):
    a = b.node()
    b.V(a, "0", b.wf((0.1, 0.2, 0.4, 0.3)))
    c = b.node()
    if b.rng.random() < 0.5:
        b.V(c, "0", b.wf((0.1, 0.2, 0.4, 0.3)))
    else:
        b.V(c, a, b.wf((0.1, 0.2, 0.4, 0.3)))            # stacked sources
    held = [a, c]
    if b.rng.random() < 0.4:
        d = b.node()
        b.V(d, b.rng.choice(held + ["0"]), b.wf((0.1, 0.2, 0.4, 0.3)))
        held.append(d)
    b.C(a, c)
    for _ in range(b.rng.randint(0, 2)):
        x, y = b.rng.sample(held + ["0"], 2)
        b.C(x, y)
    for _ in range(b.rng.randint(0, 3)):
        b.R(b.rng.choice(held), b.pick())
    if b.rng.random() < 0.5:
        m = b.node()
        b.R(b.rng.choice(held), m)
        b.C(m, b.rng.choice(held))
    b.extras(b.rng.randint(0, 3), weights=(0.5, 0.4, 0.1))


def shape_uic_rc(b: Builder):
    b.uic = True
    a = b.node()
    b.V(a, "0", b.wf())
    m = b.node()
    b.R(a, m)                # an RC in parallel with the source
    b.C(m, "0")
    if b.rng.random() < 0.5:
        b.C(a, "0")          # and a capacitor right across it
    if b.rng.random() < 0.5:
        b.R(a, "0")
    b.extras(b.rng.randint(1, 6))
    # Mostly a consistent start (set from the operating point in _build,
    # after the DC-path fix); otherwise an arbitrary one.
    b.consistent_uic = b.rng.random() < 0.7


def shape_rlc_dense(b: Builder):
    nodes = [b.node() for _ in range(b.rng.randint(3, 8))]
    for i, n in enumerate(nodes):
        other = "0" if i == 0 else b.rng.choice(nodes[:i] + ["0"])
        b.passive(n, other)
    for _ in range(b.rng.randint(len(nodes), 2 * len(nodes))):
        x = b.pick(False)
        b.passive(x, b.pick(other_than=x))
    if b.rng.random() < 0.8:
        b.I(b.pick(), b.pick(False), b.pulse())
    for _ in range(b.rng.randint(0, 2)):
        if b.rng.random() < 0.5:
            b.V(b.pick(False), b.pick(), b.wf())
        else:
            b.I(b.pick(), b.pick(False), b.wf())


def shape_ic_nocap(b: Builder):
    shape_small_rc(b)
    capped = {n for e in b.els if e.kind == "C" for n in e.nodes}
    bare = [n for n in b.nodes() if n not in capped]
    if not bare:
        n = b.node()
        b.R(n, b.pick())
        b.R(n, "0")
        bare = [n]
    for n in b.rng.sample(bare, min(len(bare), b.rng.randint(1, 3))):
        b.node_ics[n] = b.amp()


def shape_small_rc(b: Builder):
    """A driven RC(L) network of a few nodes, the base of several shapes."""
    a = b.node()
    b.V(a, "0", b.wf()) if b.rng.random() < 0.7 else b.I("0", a, b.wf())
    prev = a
    for _ in range(b.rng.randint(1, 4)):
        n = b.node()
        b.passive(prev, n, (0.7, 0.1, 0.2))
        b.passive(n, b.pick(other_than=n), (0.4, 0.5, 0.1))
        prev = n
    b.extras(b.rng.randint(0, 3))


def shape_ghz_huge_r(b: Builder):
    b.T = 10 ** b.u(-10.5, -8.5)
    b.tstop = b.T * 10 ** b.u(0.5, 1.5)
    b.R0 = 10 ** b.u(2, 4)
    a = b.node()
    b.V(a, "0", b.sin() if b.rng.random() < 0.7 else b.pulse())
    for _ in range(b.rng.randint(2, 6)):
        x = b.pick(False)
        y = b.node() if b.rng.random() < 0.5 and b.nn < 8 else b.pick(other_than=x)
        if b.rng.random() < 0.5:
            b.R(x, y, sig(10 ** b.u(9, 12)))
        else:
            b.passive(x, y, (0.3, 0.6, 0.1))
    b.extras(b.rng.randint(0, 3))


def shape_stiff(b: Builder):
    # Sections whose time constants span 6+ decades: fast ones far below T,
    # slow ones at or above it, coupled together.
    a = b.node()
    b.V(a, "0", b.wf((0.2, 0.3, 0.3, 0.2))) if b.rng.random() < 0.7 else b.I("0", a, b.wf())
    if b.rng.random() < 0.5 or b.els[-1].kind == "I":
        b.R(a, "0")
    for k in range(b.rng.randint(2, 4)):
        tau = b.T * (10 ** b.u(-7, -4) if k % 2 == 0 else 10 ** b.u(-0.5, 1.5))
        r = sig(b.R0 * 10 ** b.u(-1.5, 1.5))
        n = b.node()
        b.R(b.pick(False, other_than=n), n, r)
        if b.rng.random() < 0.75:
            b.C(n, b.pick(other_than=n), sig(tau / r))
        else:
            b.L(n, b.pick(other_than=n), sig(tau * r))
    b.extras(b.rng.randint(0, 3))


def shape_long_sine(b: Builder):
    f = b.freq()
    cycles = b.logu(20, 200)
    b.tstop = sig(cycles / f)
    a = b.node()
    b.V(a, "0", Waveform("sin", [0.0, b.amp(), f])) if b.rng.random() < 0.7 else \
        b.I("0", a, Waveform("sin", [0.0, b.amp(), f]))
    if b.els[-1].kind == "I":
        b.R(a, "0")
    if b.rng.random() < 0.4:
        n = b.node()
        b.V(n, "0", Waveform("sin", [0.0, b.amp(), sig(f * b.u(0.3, 3))]))
        b.R(n, a)
    prev = a
    for _ in range(b.rng.randint(1, 3)):     # a ladder the sines drive
        n = b.node()
        b.passive(prev, n, (0.7, 0.1, 0.2))
        b.passive(n, b.pick(other_than=n), (0.4, 0.5, 0.1))
        prev = n
    b.extras(b.rng.randint(0, 3))


def shape_l_cutset(b: Builder):
    feats = b.rng.sample(["i_series_l", "l_series_l", "i_feeds_l", "l_group"], b.rng.randint(1, 2))
    if "l_group" in feats:
        b.uic = True
    shape_small_rc(b)
    for f in feats:
        x, y = b.pick(), b.pick()
        if f == "i_series_l":       # I from x into m, L from m to y
            m = b.node()
            b.I(x, m, b.wf((0.3, 0.3, 0.3, 0.1)))
            b.L(m, y)
        elif f == "l_series_l":     # two inductors, nothing else at their joint
            m = b.node()
            if b.L(x, m) is not None:
                b.L(m, y if y != x or x != "0" else b.pick(False))
        elif f == "i_feeds_l":      # a current source feeding an inductor alone
            m = b.node()
            b.I("0", m, b.wf((0.3, 0.3, 0.3, 0.1)))
            b.L(m, "0")
        else:                        # nodes joined to the rest only by inductors
            m = b.node()
            outs = b.rng.sample(b.nodes()[:-1] + ["0"], min(b.nn, b.rng.randint(2, 3)))
            for o in outs:
                b.L(m, o)
            if b.rng.random() < 0.5:
                m2 = b.node()
                b.L(m, m2)
                b.L(m2, b.pick())
    if b.uic:
        for e in b.els:
            if e.kind == "L" and b.rng.random() < 0.5:
                e.ic = sig(b.amp() / b.R0)


def shape_controlled(b: Builder):
    """A feed-forward chain of blocks: block k's controlled sources sense
    block j < k and drive fresh nodes, and no passive element joins blocks,
    so the chain cannot oscillate or blow up."""
    blocks: list[dict] = []
    # block 0: an independent source, passives, and an ammeter for F/H.
    a = b.node()
    src = b.V(a, "0", b.wf())
    n = b.node()
    m, am = b.ammeter(n, "0")
    b.R(a, n)
    b.passive(n, m, (0.6, 0.2, 0.2))
    if b.rng.random() < 0.5:
        b.C(n, "0")
    blocks.append({"nodes": [a, n, m], "currents": [x for x in (src, am) if x]})
    for _ in range(b.rng.randint(1, 3)):
        prev = b.rng.choice(blocks)
        out = b.node()
        kind = b.rng.choice("EFGH")
        cp, cn = b.rng.choice(prev["nodes"]), b.rng.choice(prev["nodes"] + ["0"])
        ctrl = b.rng.choice(prev["currents"]).name if prev["currents"] else None
        gain = sig(b.rng.choice([-1, 1]) * 10 ** b.u(-1, 1))
        ref = "0"
        if kind == "E" and cp != cn:
            b.add("E", [out, ref, cp, cn], gain)
        elif kind == "G" and cp != cn:
            b.add("G", [ref, out, cp, cn], sig(gain / b.R0))
        elif kind == "F" and ctrl:
            b.add("F", [ref, out], gain, control=ctrl)
        elif ctrl:
            b.add("H", [out, ref], sig(gain * b.R0), control=ctrl)
        else:
            b.add("E", [out, ref, prev["nodes"][0], "0"], gain)
        # the block's own load, with an ammeter for later F/H stages
        n2 = b.node()
        b.R(out, n2)
        m2, am2 = b.ammeter(n2, "0") if b.rng.random() < 0.6 else (None, None)
        if m2:
            b.passive(n2, m2, (0.5, 0.3, 0.2))
        else:
            b.passive(n2, "0", (0.5, 0.3, 0.2))
        if b.rng.random() < 0.4:
            b.C(out, "0")
        if b.rng.random() < 0.5:
            b.R(out, "0")
        blocks.append({"nodes": [x for x in (out, n2, m2) if x],
                       "currents": [am2] if am2 else []})


BUILDERS = {
    "cv_across": shape_cv_across, "resistive": shape_resistive, "cv_loop": shape_cv_loop,
    "uic_rc": shape_uic_rc, "rlc_dense": shape_rlc_dense, "ic_nocap": shape_ic_nocap,
    "ghz_huge_r": shape_ghz_huge_r, "stiff": shape_stiff, "long_sine": shape_long_sine,
    "l_cutset": shape_l_cutset, "controlled": shape_controlled,
}


# ---------------------------------------------------------------- finishing

def _path_kinds(uic: bool) -> str:
    # Elements through which a node's voltage is tied to ground: at DC (the
    # operating point) capacitors are open; under UIC there is no operating
    # point and a capacitor ties its nodes in the first transient step.
    return "RLVEHC" if uic else "RLVEH"


def ensure_paths(b: Builder, uic: bool):
    """Give every node a path to ground through path elements, by a large
    resistor from one node of each floating group."""
    uf = _UnionFind()
    kinds = _path_kinds(uic)
    for e in b.els:
        if e.kind in kinds:
            uf.union(e.nodes[0], e.nodes[1])
    seen = set()
    for n in b.nodes():
        r = uf.find(n)
        if r == uf.find("0") or r in seen:
            continue
        if not any(n in e.nodes for e in b.els):
            continue
        seen.add(r)
        b.R(n, "0", sig(b.R0 * 10 ** b.u(3, 6)))
        uf.union(n, "0")


def _random_ics(b: Builder):
    """IC= on some C and L and .ic on some nodes: an arbitrary, usually
    inconsistent, UIC start."""
    for e in b.els:
        if e.kind == "C" and b.rng.random() < 0.5:
            e.ic = b.amp()
        elif e.kind == "L" and e.ic is None and b.rng.random() < 0.4:
            e.ic = sig(b.amp() / b.R0)
    capped = {n for e in b.els if e.kind == "C" and e.ic is not None for n in e.nodes}
    for n in b.nodes():
        # a node of a capacitor with IC= gets no .ic, so that the two never
        # state different voltages for one capacitor
        if n not in capped and b.rng.random() < 0.2:
            b.node_ics[n] = b.amp()


def _consistent_ics(b: Builder, c: Circuit) -> bool:
    op = mna.dc_op(c)
    if op is None:
        return False
    v, i = op
    volt = lambda n: 0.0 if n == "0" else v[n]
    for e in b.els:
        if e.kind == "C":
            e.ic = sig(volt(e.nodes[0]) - volt(e.nodes[1]), 12)
        elif e.kind == "L":
            e.ic = sig(i[e.name.lower()], 12)
    for n in b.nodes():
        if n in v and b.rng.random() < 0.5:
            b.node_ics[n] = sig(v[n], 12)
    return True


def _tstep(b: Builder) -> float:
    rows = int(b.logu(50, 1000))
    for e in b.els:
        p = waves.fastest_period(e.waveform)
        if p:
            # at least 20 output rows per period: the comparison samples there
            rows = max(rows, math.ceil(b.tstop / p * 20))
    rows = min(rows, MAX_ROWS)
    return sig(b.tstop / rows, 6)


def _build(rng: random.Random, seed: int, shape: str) -> Circuit | None:
    b = Builder(rng, shape)
    BUILDERS[shape](b)
    b.tstop = sig(b.tstop)
    # Consistent UIC starts come from the operating point, which needs DC paths.
    ensure_paths(b, uic=b.uic and not b.consistent_uic)
    if b.uic and not b.consistent_uic and shape != "uic_rc" and b.rng.random() < 0.7:
        _random_ics(b)
    elif b.uic and shape == "uic_rc" and not b.consistent_uic:
        _random_ics(b)
    elif not b.uic and not b.node_ics and b.rng.random() < 0.15:
        for n in b.rng.sample(b.nodes(), min(b.nn, b.rng.randint(1, 2))):
            b.node_ics[n] = b.amp()
    c = Circuit(f"* difftest seed {seed} shape {shape}", b.els, tstep=0.0,
                tstop=b.tstop, uic=b.uic, node_ics=b.node_ics)
    c.tstep = _tstep(b)
    if b.consistent_uic and not _consistent_ics(b, c):
        return None
    c.node_ics = {n: x for n, x in b.node_ics.items() if n in c.nodes()}
    if not c.elements or len(c.elements) > 24 or mna.singular(c):
        return None
    return c


def generate(seed: int) -> Circuit:
    rng = random.Random(seed)
    shape = rng.choices(list(SHAPES), weights=list(SHAPES.values()))[0]
    for _ in range(100):
        c = _build(rng, seed, shape)
        if c is not None:
            return c
    raise RuntimeError(f"seed {seed}: no valid {shape} circuit in 100 tries")
