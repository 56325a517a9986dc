"""Facts about source waveforms that the generator and the minimiser share.

ngspice 39 solves the operating point of a .tran with a source's `DC` value
when one is written (it says "dc value used for op instead of transient
time=0 value"), while gravelsim ignores `DC` when a transient function is
present. Writing DC equal to the function's value at t = 0 makes the two
readings agree, so every V/I source we write keeps `value == at_zero(wf)`.
"""

from __future__ import annotations

import math

from circuit import Element, Waveform


def at_zero(wf: Waveform) -> float:
    """The waveform's value at t = 0, as ngspice evaluates it."""
    a = wf.args
    if wf.kind == "sin":
        phase = a[5] if len(a) > 5 else 0.0
        return a[0] + a[1] * math.sin(math.radians(phase))
    if wf.kind == "pulse":
        return a[0]          # TD >= 0 in everything we write
    if wf.kind == "pwl":
        return a[1]          # first time >= 0 in everything we write
    raise ValueError(f"unknown waveform {wf.kind}")


def set_waveform(e: Element, wf: Waveform | None) -> None:
    """Replace a source's function, keeping its DC value consistent."""
    e.waveform = wf
    if wf is not None:
        e.value = at_zero(wf)


def fastest_period(wf: Waveform | None) -> float | None:
    """The shortest time over which the waveform itself wiggles smoothly.

    Only SIN needs it: PULSE and PWL corners are breakpoints both simulators
    land on, so between them the waveform is a straight line."""
    if wf is None or wf.kind != "sin" or len(wf.args) < 3 or wf.args[2] <= 0:
        return None
    return 1.0 / wf.args[2]


def simpler(wf: Waveform) -> list[Waveform]:
    """Simpler variants of a waveform, for the minimiser (DC is tried elsewhere)."""
    out: list[Waveform] = []
    a = list(wf.args)
    if wf.kind == "sin":
        # Trailing optional arguments: drop PHASE, THETA, TD (in that order of
        # preference) by truncating or zeroing them.
        for n in (3, 4, 5):
            if len(a) > n:
                out.append(Waveform("sin", a[:n]))
        for i in (3, 4):
            if len(a) > i and a[i] != 0:
                b = list(a)
                b[i] = 0.0
                out.append(Waveform("sin", b))
        if a[0] != 0:
            out.append(Waveform("sin", [0.0] + a[1:]))
    elif wf.kind == "pulse":
        if len(a) > 7:
            out.append(Waveform("pulse", a[:7]))
        if a[2] != 0:
            b = list(a)
            b[2] = 0.0
            out.append(Waveform("pulse", b))
        if a[0] != 0:
            out.append(Waveform("pulse", [0.0] + a[1:]))
    elif wf.kind == "pwl":
        pts = [(a[i], a[i + 1]) for i in range(0, len(a), 2)]
        if len(pts) > 2:
            for i in range(len(pts)):
                rest = pts[:i] + pts[i + 1:]
                out.append(Waveform("pwl", [x for p in rest for x in p]))
        if pts[0][0] != 0:
            out.append(Waveform("pwl", [0.0, pts[0][1]] + a[2:]))
    return out
