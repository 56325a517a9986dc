"""Greedy delta debugging on the circuit structure.

A candidate is accepted when ngspice still runs it (it stays a valid test)
and gravelsim still shows the same outcome: the same exit class, and for
fail/refused the same message with its numbers stripped (so a refusal does
not drift into a different refusal), for crash the same kind of crash, for
wrong the same verdict as evaluate.judge gives (off default, tight and
tighter ngspice, with tight and tighter agreeing). Candidates must also keep
a non-singular MNA (see Oracle). Candidates come
from the current circuit in order of how much they remove; after an
acceptance the list is regenerated, until a whole pass accepts nothing or
the budget of tests is spent. Identical candidates are tested once.
"""

from __future__ import annotations

from dataclasses import dataclass

import gravelsim
import mna
import ngspice
import waves
from circuit import Circuit, Element, Waveform
from evaluate import Scratch, Verdict, judge, rejudge_from_exact_hold


@dataclass
class Minimised:
    circuit: Circuit
    verdict: Verdict           # of the minimised circuit
    tests: int                 # candidates tested (the budget's unit)
    accepted: int


def _crash_kind(msg: str) -> str:
    return gravelsim.message_kind(msg.split(":")[0])


class Oracle:
    """Does a circuit still show the target outcome? Cheapest checks first."""

    def __init__(self, target: Verdict, binary: str, timeout: float):
        self.target = target
        self.kind = gravelsim.message_kind(target.message)
        self.binary = binary
        self.timeout = timeout

    def __call__(self, c: Circuit) -> Verdict | None:
        o = self.target.outcome
        # ngspice runs some degenerate circuits (a network floating as a
        # whole); a singular MNA keeps the minimiser from drifting into them
        if mna.singular(c):
            return None
        with Scratch() as d:
            gs = gravelsim.run(c.render(), self.binary, d, self.timeout)
            if o in ("fail", "refused"):
                if gs.kind != o or gravelsim.message_kind(gs.message) != self.kind:
                    return None
            elif o == "crash":
                if gs.kind != "crash" or _crash_kind(gs.message) != _crash_kind(self.target.message):
                    return None
            elif gs.kind != "ok":
                return None
            ng = ngspice.run(c, d, timeout=self.timeout)
            if not ng.ok:
                return None
            if o != "wrong":
                return Verdict(o, gs.message)
            v = judge(c, gs, ng, d, self.timeout)
            if v.outcome == "wrong":
                v = rejudge_from_exact_hold(c, gs, ng, d, self.timeout, v)
            return v if v.outcome == "wrong" else None


# ---------------------------------------------------------------- edits

def _prune(c: Circuit) -> Circuit | None:
    """Drop what an edit left meaningless: shorted two-terminal elements,
    controlled sources whose output is shorted or whose controlling source is
    gone; None if nothing is left."""
    changed = True
    while changed:
        changed = False
        names = {e.name.lower() for e in c.elements}
        keep = []
        for e in c.elements:
            dead = e.nodes[0] == e.nodes[1]
            if e.kind in "FH" and (e.control or "").lower() not in names:
                dead = True
            if dead:
                changed = True
            else:
                keep.append(e)
        c.elements = keep
    if not c.elements:
        return None
    live = set(c.nodes())
    c.node_ics = {n: v for n, v in c.node_ics.items() if n in live}
    return c


def drop(c: Circuit, idx: set[int]) -> Circuit | None:
    d = c.copy()
    d.elements = [e for i, e in enumerate(d.elements) if i not in idx]
    return _prune(d)


def merge(c: Circuit, keep: str, gone: str) -> Circuit | None:
    d = c.copy()
    for e in d.elements:
        e.nodes = [keep if n == gone else n for n in e.nodes]
    d.node_ics.pop(gone, None)
    return _prune(d)


def _round(x: float, digits: int) -> float:
    return float(f"{x:.{digits}g}") if x != 0 else 0.0


def _round_wave(wf: Waveform, digits: int) -> Waveform | None:
    args = [_round(a, digits) for a in wf.args]
    if wf.kind == "pwl":
        ts = args[0::2]
        if any(b <= a for a, b in zip(ts, ts[1:])):
            return None
    return Waveform(wf.kind, args)


def round_element(e: Element, digits: int) -> bool:
    """Round e in place; False if rounding would make its waveform invalid."""
    if e.waveform is not None:
        wf = _round_wave(e.waveform, digits)
        if wf is None:
            return False
        waves.set_waveform(e, wf)
    else:
        e.value = _round(e.value, digits)
    if e.value == 0 and e.kind in "RCL":
        return False
    if e.ic is not None:
        e.ic = _round(e.ic, digits)
    return True


def round_all(c: Circuit, digits: int) -> Circuit | None:
    d = c.copy()
    for e in d.elements:
        if not round_element(e, digits):
            return None
    d.node_ics = {n: _round(v, digits) for n, v in d.node_ics.items()}
    d.tstep, d.tstop = _round(d.tstep, digits), _round(d.tstop, digits)
    if d.tstep <= 0 or d.tstep > d.tstop:
        return None
    return d


def tidy_names(c: Circuit) -> Circuit:
    """Nodes 1..n in first-use order and elements numbered per kind."""
    d = c.copy()
    nodes = {n: str(k + 1) for k, n in enumerate(d.nodes())}
    nodes["0"] = "0"
    count: dict[str, int] = {}
    names = {}
    for e in d.elements:
        count[e.kind] = count.get(e.kind, 0) + 1
        names[e.name.lower()] = f"{e.name[0].upper()}{count[e.kind]}"
    for e in d.elements:
        e.name = names[e.name.lower()]
        e.nodes = [nodes[n] for n in e.nodes]
        if e.control:
            e.control = names.get(e.control.lower(), e.control)
    d.node_ics = {nodes[n]: v for n, v in d.node_ics.items() if n in nodes}
    return d


def candidates(c: Circuit):
    """(description, circuit) edits of c, biggest reductions first."""
    n = len(c.elements)
    k = n // 2
    while k >= 1:
        for start in range(0, n, k):
            idx = set(range(start, min(n, start + k)))
            d = drop(c, idx)
            if d is not None:
                yield "drop " + " ".join(c.elements[i].name for i in sorted(idx)), d
        k //= 2
    if c.uic:
        d = c.copy(); d.uic = False
        yield "no uic", d
    if c.node_ics:
        d = c.copy(); d.node_ics = {}
        yield "no .ic", d
        if len(c.node_ics) > 1:
            for node in c.node_ics:
                d = c.copy(); del d.node_ics[node]
                yield f"no .ic v({node})", d
    with_ic = [i for i, e in enumerate(c.elements) if e.ic is not None]
    if with_ic:
        d = c.copy()
        for i in with_ic:
            d.elements[i].ic = None
        yield "no IC=", d
        if len(with_ic) > 1:
            for i in with_ic:
                d = c.copy(); d.elements[i].ic = None
                yield f"no IC= on {c.elements[i].name}", d
    for i, e in enumerate(c.elements):
        if e.waveform is None:
            continue
        d = c.copy(); d.elements[i].waveform = None
        yield f"{e.name} DC", d
        for wf in waves.simpler(e.waveform):
            d = c.copy(); waves.set_waveform(d.elements[i], wf)
            yield f"{e.name} simpler {wf.kind}", d
    seen = set()
    for e in c.elements:
        a, b = e.nodes[0], e.nodes[1]
        for keep, gone in ((a, b), (b, a)):
            if gone == "0" or (keep, gone) in seen:
                continue
            seen.add((keep, gone))
            d = merge(c, keep, gone)
            if d is not None:
                yield f"merge {gone} into {keep}", d
    if c.tstop / c.tstep >= 20:
        d = c.copy(); d.tstop = c.tstop / 2
        yield "half tstop", d
    for digits in (1, 2):
        d = round_all(c, digits)
        if d is not None:
            yield f"round to {digits} digits", d
    for i in range(n):
        d = c.copy()
        if round_element(d.elements[i], 1):
            yield f"round {c.elements[i].name}", d
    yield "tidy names", tidy_names(c)


def minimise(c: Circuit, target: Verdict, binary: str, budget: int = 200,
             timeout: float = 60.0) -> Minimised:
    """Sweeps over the candidate list. After an acceptance the list is rebuilt
    for the new circuit but the sweep resumes at the same position (the next
    element, the next edit) instead of starting over, which keeps a sweep
    linear in the circuit's size; another sweep follows while one changed
    anything."""
    oracle = Oracle(target, binary, timeout)
    if target.outcome == "crash" and target.message.startswith("timeout"):
        budget = min(budget, 10)     # every test of a hang costs a whole timeout
    tested: set[str] = {c.render()}
    tests = accepted = 0
    verdict = target
    changed = True
    while changed and tests < budget:
        changed = False
        pos = 0
        while tests < budget:
            cands = list(candidates(c))
            hit = None
            for k in range(pos, len(cands)):
                cand = cands[k][1]
                text = cand.render()
                if text in tested:
                    continue
                if tests >= budget:
                    break
                tested.add(text)
                tests += 1
                v = oracle(cand)
                if v is not None:
                    hit = k
                    c, verdict = cand, v
                    accepted += 1
                    changed = True
                    break
            if hit is None:
                break
            pos = hit
    return Minimised(c, verdict, tests, accepted)
