"""Closed-form reference for undamped linear LC networks driven by SIN current
sources (the benchmark's accuracy reference; Python standard library only).

The network is read from the netlist itself, so the reference follows edits
of the case: .param lines, C and L elements between any nodes, and current
sources I with DC and/or SIN(VO VA FREQ 0 0 PHASE) values. Anything else
(resistors, voltage sources, delayed or damped SIN, ...) raises Unsupported.

With the node fluxes q (q' = v, the node voltages) the network is

    M q'' + G q = F(t),   i(L) = (q_a - q_b) / L,

M the capacitance matrix, G the inverse-inductance matrix (both stamped like
conductances) and F the currents injected into the nodes. The transient
starts from the DC operating point: v(0) = 0 and G q(0) = F(0) (the inductors
carry the sources' initial currents). With M = L L^T (Cholesky) and
L^-1 G L^-T = U diag(lam) U^T (Jacobi), Phi = L^-T U diagonalises both
(Phi^T M Phi = I, Phi^T G Phi = diag(lam)), and each mode eta = Phi^T M q obeys

    eta'' + lam eta = sum_s beta_s (VO_s + VA_s sin(w_s t + phi_s)),

solved exactly: particular part beta (VO/lam + VA sin(w t + phi)/(lam - w^2))
plus A cos(sqrt(lam) t) + B sin(sqrt(lam) t) fitted to eta(0) = g(0)/lam,
eta'(0) = 0.
"""

from __future__ import annotations

import ast
import math
import re

__all__ = ["Unsupported", "LCReference", "read_cards", "print_probes", "tran_card"]


class Unsupported(Exception):
    """The netlist is outside what the closed form covers."""


# ---------------------------------------------------------------- netlist text

def read_cards(path):
    """Logical cards of a netlist: title dropped, comments stripped, '+'
    continuations joined. Returns a list of strings (original case)."""
    cards = []
    with open(path, encoding="utf-8") as fh:
        lines = fh.read().splitlines()
    for raw in lines[1:]:  # the first line is the title
        line = raw
        for marker in (";", " $ ", "\t$ "):
            pos = line.find(marker)
            if pos >= 0:
                line = line[:pos]
        stripped = line.strip()
        if not stripped or stripped.startswith("*"):
            continue
        if stripped.startswith("+") and cards:
            cards[-1] += " " + stripped[1:].strip()
        else:
            cards.append(stripped)
    return cards


def print_probes(cards, analysis="tran"):
    """The probes of the .print ANALYSIS cards, lower-cased, in order."""
    probes = []
    for card in cards:
        words = card.split()
        if len(words) >= 2 and words[0].lower() == ".print" and words[1].lower() == analysis:
            probes += _split_args(" ".join(words[2:]))
    return [p.lower() for p in probes]


def tran_card(cards, params=None):
    """(tstep, tstop) of the .tran card."""
    for card in cards:
        words = _split_args(card)
        if words and words[0].lower() == ".tran":
            values = [evaluate(w, params or {}) for w in words[1:3]]
            return values[0], values[1]
    raise Unsupported("no .tran card")


def psd_card(cards, params=None):
    """(fstart, fstop) of the .psd card (.psd dec|oct|lin N FSTART FSTOP)."""
    for card in cards:
        words = _split_args(card)
        if words and words[0].lower() == ".psd" and len(words) >= 5:
            return evaluate(words[3], params or {}), evaluate(words[4], params or {})
    raise Unsupported("no .psd card")


def _split_args(text):
    """Split on blanks and commas outside braces and parentheses."""
    out, depth, cur = [], 0, ""
    for ch in text:
        if ch in "{(":
            depth += 1
        elif ch in "})":
            depth -= 1
        if depth == 0 and (ch.isspace() or ch == ","):
            if cur:
                out.append(cur)
            cur = ""
        else:
            cur += ch
    if cur:
        out.append(cur)
    return out


# ----------------------------------------------------------------- expressions

_SUFFIX = [("meg", 1e6), ("mil", 25.4e-6), ("f", 1e-15), ("p", 1e-12), ("n", 1e-9), ("u", 1e-6),
           ("m", 1e-3), ("k", 1e3), ("g", 1e9), ("t", 1e12)]
_TOKEN = re.compile(r"\s*(?:(?P<num>(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?[A-Za-z]*)"
                    r"|(?P<id>[A-Za-z_]\w*)|(?P<op>\*\*|[-+*/^(),]))")
_FUNCS = {"sqrt": math.sqrt, "sin": math.sin, "cos": math.cos, "tan": math.tan, "exp": math.exp,
          "log": math.log, "abs": abs, "atan": math.atan, "pow": math.pow}
_ALLOWED = (ast.Expression, ast.BinOp, ast.UnaryOp, ast.Constant, ast.Name, ast.Load, ast.Call,
            ast.Add, ast.Sub, ast.Mult, ast.Div, ast.Pow, ast.USub, ast.UAdd)


def spice_number(text):
    m = re.fullmatch(r"((?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?)([A-Za-z]*)", text)
    if not m:
        raise Unsupported(f"not a number: {text!r}")
    value, suffix = float(m.group(1)), m.group(2).lower()
    for name, scale in _SUFFIX:
        if suffix.startswith(name):
            return value * scale
    return value  # bare units ("V", "Hz") or nothing


def evaluate(text, params):
    """A SPICE value: number with suffix, {expression} or 'expression'."""
    text = text.strip()
    if text.startswith("{") and text.endswith("}") or text.startswith("'") and text.endswith("'"):
        text = text[1:-1]
    py, pos = [], 0
    while pos < len(text):
        m = _TOKEN.match(text, pos)
        if not m or m.end() == pos:
            if text[pos:].strip() == "":
                break
            raise Unsupported(f"cannot read expression {text!r}")
        pos = m.end()
        if m.group("num"):
            py.append(repr(spice_number(m.group("num"))))
        elif m.group("id"):
            name = m.group("id").lower()
            if name == "pi":
                py.append(repr(math.pi))
            elif name in _FUNCS:
                py.append(name)
            elif name in params:
                py.append(repr(params[name]))
            else:
                raise Unsupported(f"unknown parameter {name!r} in {text!r}")
        else:
            py.append("**" if m.group("op") == "^" else m.group("op"))
    tree = ast.parse(" ".join(py), mode="eval")
    for node in ast.walk(tree):
        if not isinstance(node, _ALLOWED):
            raise Unsupported(f"unsupported expression {text!r}")
    return float(eval(compile(tree, "<netlist>", "eval"), {"__builtins__": {}}, dict(_FUNCS)))


def read_params(cards):
    params = {}
    for card in cards:
        if card.split()[0].lower() != ".param":
            continue
        body = card.split(None, 1)[1] if len(card.split()) > 1 else ""
        for m in re.finditer(r"([A-Za-z_]\w*)\s*=\s*(\{[^}]*\}|'[^']*'|[^\s,]+)", body):
            params[m.group(1).lower()] = evaluate(m.group(2), params)
    return params


# --------------------------------------------------------------- linear algebra

def _cholesky(a):
    n = len(a)
    low = [[0.0] * n for _ in range(n)]
    for i in range(n):
        for j in range(i + 1):
            s = a[i][j] - sum(low[i][k] * low[j][k] for k in range(j))
            if i == j:
                if s <= 0.0:
                    raise Unsupported("capacitance matrix is not positive definite")
                low[i][i] = math.sqrt(s)
            else:
                low[i][j] = s / low[j][j]
    return low


def _lower_solve(low, b):
    x = []
    for i in range(len(b)):
        x.append((b[i] - sum(low[i][k] * x[k] for k in range(i))) / low[i][i])
    return x


def _upper_t_solve(low, b):
    """Solve L^T x = b."""
    n = len(b)
    x = [0.0] * n
    for i in reversed(range(n)):
        x[i] = (b[i] - sum(low[k][i] * x[k] for k in range(i + 1, n))) / low[i][i]
    return x


def _jacobi(a, sweeps=100):
    """Eigen-decomposition of a symmetric matrix: (eigenvalues, columns of U)."""
    n = len(a)
    a = [row[:] for row in a]
    u = [[1.0 if i == j else 0.0 for j in range(n)] for i in range(n)]
    for _ in range(sweeps):
        off = sum(a[i][j] ** 2 for i in range(n) for j in range(n) if i != j)
        scale = sum(a[i][i] ** 2 for i in range(n))
        if off <= 1e-32 * scale:
            break
        for p in range(n - 1):
            for q in range(p + 1, n):
                if a[p][q] == 0.0:
                    continue
                theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q])
                t = math.copysign(1.0, theta) / (abs(theta) + math.sqrt(theta * theta + 1.0))
                c = 1.0 / math.sqrt(t * t + 1.0)
                s = t * c
                for k in range(n):
                    akp, akq = a[k][p], a[k][q]
                    a[k][p], a[k][q] = c * akp - s * akq, s * akp + c * akq
                for k in range(n):
                    apk, aqk = a[p][k], a[q][k]
                    a[p][k], a[q][k] = c * apk - s * aqk, s * apk + c * aqk
                for k in range(n):
                    ukp, ukq = u[k][p], u[k][q]
                    u[k][p], u[k][q] = c * ukp - s * ukq, s * ukp + c * ukq
    return [a[i][i] for i in range(n)], [[u[k][i] for k in range(n)] for i in range(n)]


# -------------------------------------------------------------------- reference

class LCReference:
    """Exact waveforms of an undamped LC network with SIN current sources."""

    MAX_NODES = 60  # pure-Python Jacobi; beyond this use a tight-tolerance run

    def __init__(self, path):
        cards = read_cards(path)
        params = read_params(cards)
        _, self.tstop = tran_card(cards, params)
        self.nodes = {}
        caps, inds, sources = [], [], []
        self.inductors = {}
        for card in cards:
            words = _split_args(card)
            head = words[0].lower()
            if head.startswith("."):
                if head in (".param", ".tran", ".print", ".end", ".title"):
                    continue
                if head == ".options" or head == ".option":
                    continue  # tolerances do not change the exact solution
                raise Unsupported(f"card {words[0]} not covered by the closed form")
            kind = head[0]
            if kind not in "cli" or len(words) < 4:
                raise Unsupported(f"element {words[0]} not covered by the closed form")
            a, b = self._node(words[1]), self._node(words[2])
            if kind == "c":
                caps.append((a, b, evaluate(words[3], params)))
            elif kind == "l":
                value = evaluate(words[3], params)
                inds.append((a, b, value))
                self.inductors[head] = (a, b, value)
            else:
                sources.append((a, b) + self._source(words[3:], params))
        n = len(self.nodes)
        if n == 0 or n > self.MAX_NODES:
            raise Unsupported(f"{n} nodes: outside the closed form's range")
        mass = [[0.0] * n for _ in range(n)]
        stiff = [[0.0] * n for _ in range(n)]
        for a, b, value in caps:
            self._stamp(mass, a, b, value)
        for a, b, value in inds:
            self._stamp(stiff, a, b, 1.0 / value)
        low = _cholesky(mass)
        # A = L^-1 G L^-T, column by column.
        cols = [_lower_solve(low, [stiff[i][j] for i in range(n)]) for j in range(n)]  # L^-1 G
        rows = [_lower_solve(low, [cols[j][i] for j in range(n)]) for i in range(n)]   # L^-1 (L^-1 G)^T
        a_mat = [[0.5 * (rows[i][j] + rows[j][i]) for j in range(n)] for i in range(n)]
        lam, vecs = _jacobi(a_mat)
        self.modes = []
        for lam_i, u_i in zip(lam, vecs):
            if lam_i <= 0.0:
                raise Unsupported("a node has no inductive path to ground (zero mode)")
            phi = _upper_t_solve(low, u_i)            # mass-normalised mode shape
            w = math.sqrt(lam_i)
            terms = []                                # (const, amplitude, omega, phase)
            g0 = 0.0
            for src_a, src_b, vo, va, omega, phase in sources:
                # current flows n+ -> through the source -> n-: injected into n-
                beta = (phi[src_b] if src_b >= 0 else 0.0) - (phi[src_a] if src_a >= 0 else 0.0)
                if abs(lam_i - omega * omega) < 1e-12 * lam_i:
                    raise Unsupported("forcing at a resonance")
                terms.append((beta * vo / lam_i, beta * va / (lam_i - omega * omega), omega, phase))
                g0 += beta * (vo + va * math.sin(phase))
            eta0 = g0 / lam_i
            ep0 = sum(c + amp * math.sin(ph) for c, amp, _, ph in terms)
            dp0 = sum(amp * om * math.cos(ph) for _, amp, om, ph in terms)
            self.modes.append((phi, w, eta0 - ep0, -dp0 / w, terms))

    def _node(self, name):
        key = name.lower()
        if key in ("0", "gnd"):
            return -1
        return self.nodes.setdefault(key, len(self.nodes))

    @staticmethod
    def _stamp(mat, a, b, value):
        if a >= 0:
            mat[a][a] += value
        if b >= 0:
            mat[b][b] += value
        if a >= 0 and b >= 0:
            mat[a][b] -= value
            mat[b][a] -= value

    def _source(self, words, params):
        vo, va, freq, phase = 0.0, 0.0, 0.0, 0.0
        i = 0
        text = " ".join(words)
        m = re.search(r"\bsin\s*\(", text, re.IGNORECASE)
        head = text[:m.start()] if m else text
        hw = _split_args(head)
        while i < len(hw):
            if hw[i].lower() == "dc" and i + 1 < len(hw):
                vo, i = evaluate(hw[i + 1], params), i + 2
            elif i == 0 and hw[i].lower() not in ("ac",):
                vo, i = evaluate(hw[i], params), i + 1
            else:
                raise Unsupported(f"source value {head!r} not covered")
        if m:
            depth, j = 0, m.end() - 1
            for j in range(m.end() - 1, len(text)):
                depth += text[j] == "("
                depth -= text[j] == ")"
                if depth == 0:
                    break
            args = [evaluate(x, params) for x in _split_args(text[m.end():j])]
            if text[j + 1:].strip():
                raise Unsupported(f"source text after SIN(): {text[j + 1:]!r}")
            args += [0.0] * (6 - len(args))
            s_vo, va, freq, td, theta, phase_deg = args[:6]
            if td != 0.0 or theta != 0.0:
                raise Unsupported("SIN with delay or damping")
            vo += s_vo
            if freq == 0.0:
                freq = 1.0 / self.tstop  # ngspice's default frequency
            phase = phase_deg * math.pi / 180.0
        return vo, va, 2.0 * math.pi * freq, phase

    # The signal as coefficients on the modes: (kind, coefficient per mode),
    # kind "q" (flux-like: inductor currents) or "v" (node voltages).
    def _signal(self, probe):
        p = probe.strip().lower()
        m = re.fullmatch(r"v\(\s*([^,\s)]+)\s*(?:,\s*([^,\s)]+)\s*)?\)", p)
        if m:
            a = self._lookup(m.group(1))
            b = self._lookup(m.group(2)) if m.group(2) else -1
            return "v", [(phi[a] if a >= 0 else 0.0) - (phi[b] if b >= 0 else 0.0)
                         for phi, *_ in self.modes]
        m = re.fullmatch(r"i\(\s*([^\s)]+)\s*\)", p)
        if m and m.group(1) in self.inductors:
            a, b, ind = self.inductors[m.group(1)]
            return "q", [((phi[a] if a >= 0 else 0.0) - (phi[b] if b >= 0 else 0.0)) / ind
                         for phi, *_ in self.modes]
        raise Unsupported(f"probe {probe!r} not covered by the closed form")

    def _lookup(self, node):
        if node in ("0", "gnd"):
            return -1
        if node not in self.nodes:
            raise Unsupported(f"unknown node {node!r}")
        return self.nodes[node]

    def supports(self, probes):
        for p in probes:
            self._signal(p)
        return True

    def evaluate(self, probes, times):
        """Exact values of each probe at the given times: {probe: [values]}."""
        sigs = [(p,) + self._signal(p) for p in probes]
        out = {p: [0.0] * len(times) for p in probes}
        for k, mode in enumerate(self.modes):
            _, w, a_h, b_h, terms = mode
            coefs = [(out[p], kind, coef[k]) for p, kind, coef in sigs]
            for idx, t in enumerate(times):
                cw, sw = math.cos(w * t), math.sin(w * t)
                eta = a_h * cw + b_h * sw
                deta = w * (b_h * cw - a_h * sw)
                for const, amp, om, ph in terms:
                    arg = om * t + ph
                    eta += const + amp * math.sin(arg)
                    deta += amp * om * math.cos(arg)
                for values, kind, c in coefs:
                    values[idx] += c * (deta if kind == "v" else eta)
        return out
