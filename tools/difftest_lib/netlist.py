"""Reading a netlist back into a Circuit, for --replay.

Only the subset Circuit.render writes (plus SPICE scale suffixes and a bare
source value without DC, for hand-written regression netlists): anything
else is an error naming the line, since a comparison of a netlist we cannot
model would pick the wrong probes or tight options.
"""

from __future__ import annotations

import re

from circuit import TERMINALS, Circuit, Element, Waveform

_SUFFIX = {"t": 1e12, "g": 1e9, "meg": 1e6, "k": 1e3, "m": 1e-3, "u": 1e-6,
           "n": 1e-9, "p": 1e-12, "f": 1e-15}
_NUM = re.compile(r"^([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)(meg|[tgkmunpf])?[a-z]*$", re.I)


class NetlistError(ValueError):
    pass


def number(tok: str) -> float:
    m = _NUM.match(tok)
    if not m:
        raise NetlistError(f"not a number: {tok!r}")
    return float(m.group(1)) * _SUFFIX.get((m.group(2) or "").lower(), 1.0)


def _tokens(line: str) -> list[str]:
    # "SIN(0 1 1k)" and "SIN (0, 1, 1k)" both become SIN ( 0 1 1k )
    line = line.replace("(", " ( ").replace(")", " ) ").replace(",", " ")
    return line.split()


def _source(e: Element, toks: list[str], where: str):
    i = 0
    while i < len(toks):
        t = toks[i].lower()
        if t == "dc":
            e.value = number(toks[i + 1])
            i += 2
        elif t in ("sin", "pulse", "pwl"):
            if i + 1 >= len(toks) or toks[i + 1] != "(" or ")" not in toks[i:]:
                raise NetlistError(f"{where}: {t.upper()} needs parentheses")
            j = toks.index(")", i)
            e.waveform = Waveform(t, [number(x) for x in toks[i + 2:j]])
            i = j + 1
        else:
            e.value = number(toks[i])
            i += 1


def parse(text: str) -> Circuit:
    lines = text.splitlines()
    if not lines:
        raise NetlistError("empty netlist")
    title = lines[0]
    els: list[Element] = []
    c = Circuit(title, els, tstep=0.0, tstop=0.0)
    for k, raw in enumerate(lines[1:], start=2):
        line = raw.split(";")[0].strip()
        where = f"line {k}"
        if not line or line.startswith("*"):
            continue
        toks = _tokens(line)
        head = toks[0].lower()
        if head == ".end":
            break
        if head in (".options", ".option", ".opt"):
            for t in toks[1:]:
                if "=" in t:
                    key, val = t.split("=", 1)
                    c.options[key.lower()] = val
            continue
        if head == ".ic":
            for m in re.finditer(r"v\(\s*([^)\s]+)\s*\)\s*=\s*(\S+)", line, re.I):
                c.node_ics[m.group(1).lower()] = number(m.group(2))
            continue
        if head == ".tran":
            rest = [t for t in toks[1:] if t.lower() != "uic"]
            c.uic = any(t.lower() == "uic" for t in toks[1:])
            if len(rest) != 2:
                raise NetlistError(f"{where}: replay needs '.tran TSTEP TSTOP [uic]'")
            c.tstep, c.tstop = number(rest[0]), number(rest[1])
            continue
        if head.startswith("."):
            raise NetlistError(f"{where}: card {toks[0]} is not supported by replay")
        kind = head[0].upper()
        if kind not in TERMINALS:
            raise NetlistError(f"{where}: element kind {kind} is not supported")
        nt = TERMINALS[kind]
        if len(toks) < 1 + nt:
            raise NetlistError(f"{where}: {toks[0]} needs {nt} nodes")
        e = Element(toks[0], [n.lower() for n in toks[1:1 + nt]])
        rest = toks[1 + nt:]
        if kind in "FH":
            if len(rest) != 2:
                raise NetlistError(f"{where}: {toks[0]} needs a controlling source and a gain")
            e.control, e.value = rest[0], number(rest[1])
        elif kind in "VI":
            _source(e, rest, where)
        else:
            if not rest:
                raise NetlistError(f"{where}: {toks[0]} needs a value")
            e.value = number(rest[0])
            for t in rest[1:]:
                if t.lower().startswith("ic="):
                    e.ic = number(t[3:])
                else:
                    raise NetlistError(f"{where}: unexpected {t!r}")
        els.append(e)
    if c.tstep <= 0:
        raise NetlistError("no .tran card")
    return c
