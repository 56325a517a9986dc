"""The structured form of a random test circuit, shared by the generators,
the runner and the minimiser.

A circuit is a list of elements plus its .tran card, .ic values and
options. Generators build it, `render` writes the netlist both simulators
read (SPICE syntax that ngspice 39 and gravelsim accept unchanged), and the
minimiser edits the structure (drops elements, simplifies waveforms) rather
than the text.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field

# Element kinds and their terminal counts. F and H name a controlling
# voltage source in `control`; E and G have four nodes.
TERMINALS = {"R": 2, "C": 2, "L": 2, "V": 2, "I": 2, "E": 4, "G": 4, "F": 2, "H": 2}


def num(x: float) -> str:
    """Shortest text that reads back as the same double."""
    return repr(float(x))


@dataclass
class Waveform:
    kind: str            # "sin", "pulse" or "pwl"
    args: list[float]

    def render(self) -> str:
        return f"{self.kind.upper()}({' '.join(num(a) for a in self.args)})"


@dataclass
class Element:
    name: str                     # as written, e.g. "R3"; the first letter is the kind
    nodes: list[str]              # 2 nodes, or 4 for E and G
    value: float = 0.0            # R, C, L value; gain of E/F/G/H; DC value of V/I
    control: str | None = None    # controlling V source of F and H
    waveform: Waveform | None = None  # transient function of V and I
    ic: float | None = None       # IC= of C and L (used under uic)

    @property
    def kind(self) -> str:
        return self.name[0].upper()

    def render(self) -> str:
        parts = [self.name, *self.nodes]
        k = self.kind
        if k in "FH":
            parts.append(self.control or "")
        if k in "VI":
            parts += ["DC", num(self.value)]
            if self.waveform is not None:
                parts.append(self.waveform.render())
        else:
            parts.append(num(self.value))
        if self.ic is not None and k in "CL":
            parts.append(f"IC={num(self.ic)}")
        return " ".join(parts)


@dataclass
class Circuit:
    title: str
    elements: list[Element]
    tstep: float
    tstop: float
    uic: bool = False
    node_ics: dict[str, float] = field(default_factory=dict)
    options: dict[str, str] = field(default_factory=dict)

    def copy(self) -> "Circuit":
        return dataclasses.replace(
            self,
            elements=[dataclasses.replace(e, nodes=list(e.nodes),
                                          waveform=None if e.waveform is None else
                                          Waveform(e.waveform.kind, list(e.waveform.args)))
                      for e in self.elements],
            node_ics=dict(self.node_ics), options=dict(self.options))

    def nodes(self) -> list[str]:
        """Every non-ground node an element connects, in first-use order."""
        seen: dict[str, None] = {}
        for e in self.elements:
            for n in e.nodes[:2] if e.kind in "EG" else e.nodes:
                if n != "0":
                    seen.setdefault(n, None)
            if e.kind in "EG":
                for n in e.nodes[2:]:
                    if n != "0":
                        seen.setdefault(n, None)
        return list(seen)

    def probes(self) -> list[str]:
        """The signals compared: every node voltage, every V source and inductor current."""
        out = [f"v({n})" for n in self.nodes()]
        out += [f"i({e.name.lower()})" for e in self.elements if e.kind in "VL"]
        return out

    def render(self, extra_options: dict[str, str] | None = None, tran_extra: str = "") -> str:
        lines = [self.title]
        lines += [e.render() for e in self.elements]
        opts = dict(self.options)
        opts.update(extra_options or {})
        if opts:
            lines.append(".options " + " ".join(f"{k}={v}" for k, v in opts.items()))
        ics = {n: v for n, v in self.node_ics.items() if n in self.nodes()}
        if ics:
            lines.append(".ic " + " ".join(f"v({n})={num(v)}" for n, v in ics.items()))
        tran = f".tran {num(self.tstep)} {num(self.tstop)}"
        if tran_extra:
            tran += " " + tran_extra
        if self.uic:
            tran += " uic"
        lines.append(tran)
        lines.append(".end")
        return "\n".join(lines) + "\n"
