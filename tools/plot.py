#!/usr/bin/python3
"""Plot gravelsim CSV output, and redraw the study's figures.

  tools/plot.py CSV [--columns zc,theta] [--title T] [--xlabel X] [-o fig.png]
                    [--from T0] [--to T1] [--single] [--electrical] [--unit COL=UNIT]
                    [--x COLUMN] [--markers]
      Plots the chosen columns (default: all) against the first column
      (time, for `gravelsim run`). Columns that share a unit share a panel;
      the axes carry units for the probes gravelsim prints (x() m, v() m/s,
      a() m/s^2, i() N, p() W, e() J) and for the usual named columns
      (zc m, theta rad, azc m/s^2), scaled to mm, um, ... where that reads
      better.

  tools/plot.py study --gravelsim BUILD/gravelsim [--out docs/figures]
      Runs netlists/halfcar_passive.net at speed=5, 10, 20 and
      netlists/halfcar_active.net at speed=20 and writes the study's Figs 6-8
      and 10 (z_c against time), an active-vs-passive comparison and a 0.1 s
      zoom on the 80 Hz ripple, then prints the max |z_c| of every case.

Only the standard library and matplotlib (Debian's python3-matplotlib).
"""
import argparse
import csv
import difflib
import math
import os
import re
import subprocess
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (the backend must be chosen first)

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# ----------------------------------------------------------------------------
# Units of the columns gravelsim writes
# ----------------------------------------------------------------------------

# (pattern on the lower-cased header, unit). First match wins; probes first.
MECHANICAL_UNITS = [
    (r"^(time|t)$", "s"),
    (r"^x\(.*\)$", "m"),
    (r"^v\(.*\)$", "m/s"),
    (r"^a\(.*\)$", "m/s²"),
    (r"^i\(.*\)$", "N"),
    (r"^p\(.*\)$", "W"),
    (r"^e\(.*\)$", "J"),
    # Named expressions, by the conventions of the netlists in netlists/.
    (r"^a(theta|pitch|phi)", "rad/s²"),
    (r"^(omega|w)(_|$)|^(theta|pitch|phi)dot", "rad/s"),
    (r"^(theta|pitch|phi|roll)", "rad"),
    (r"^a(z|c|s|u|f|r)", "m/s²"),
    (r"^acc", "m/s²"),
    (r"^v(z|c|s|u)", "m/s"),
    (r"^(z|y|defl|travel|stroke|road)", "m"),
    (r"^(f|force|ft)(_|$)", "N"),
    (r"^(pw|power)", "W"),
    (r"^(energy|en)(_|$)", "J"),
]
ELECTRICAL_PROBES = {"x": "V·s", "v": "V", "a": "V/s", "i": "A", "p": "W", "e": "J"}

QUANTITY = {
    "s": "time",
    "m": "displacement",
    "m/s": "velocity",
    "m/s²": "acceleration",
    "rad": "angle",
    "rad/s": "angular velocity",
    "rad/s²": "angular acceleration",
    "N": "force",
    "W": "power",
    "J": "energy",
    "V": "voltage",
    "A": "current",
}

# Readable names for the usual columns of the study's netlists.
PRETTY = {
    "zc": "$z_c$",
    "zf": "$z_f$",
    "zr": "$z_r$",
    "theta": "$\\theta$",
    "azc": "$\\ddot z_c$",
    "time": "time",
}


def unit_of(header, electrical=False, overrides=None):
    """The SI unit of a CSV column, or '' when the header says nothing."""
    if overrides and header in overrides:
        return overrides[header]
    h = header.lower()
    if electrical:
        m = re.match(r"^([xvaipe])\(.*\)$", h)
        if m:
            return ELECTRICAL_PROBES[m.group(1)]
        if h in ("time", "t"):
            return "s"
        return ""
    for pattern, unit in MECHANICAL_UNITS:
        if re.search(pattern, h):
            return unit
    return ""


PREFIXES = [(-9, "n"), (-6, "µ"), (-3, "m"), (0, ""), (3, "k"), (6, "M")]


def prefix_for(peak, unit):
    """(factor, prefixed unit) so that peak * factor reads as 1 ... 999."""
    # Time and accelerations stay in s and m/s² (ISO 2631 quotes m/s²).
    if not unit or unit in ("s", "m/s²", "rad/s²") or not math.isfinite(peak) or peak == 0:
        return 1.0, unit
    exp3 = 3 * math.floor(math.log10(peak) / 3)
    exp3 = max(PREFIXES[0][0], min(PREFIXES[-1][0], exp3))
    # Plain metres and radians read better than km or krad.
    if exp3 > 0 and unit in ("m", "rad"):
        exp3 = 0
    prefix = dict(PREFIXES)[exp3]
    return 10.0 ** (-exp3), prefix + unit


def label(header):
    return PRETTY.get(header.lower(), header)


# ----------------------------------------------------------------------------
# CSV
# ----------------------------------------------------------------------------


def read_csv(path):
    """(headers, columns): columns[j] is the list of floats under headers[j]."""
    with open(path, newline="") as f:
        rows = csv.reader(f)
        try:
            headers = [h.strip() for h in next(rows)]
        except StopIteration:
            sys.exit(f"{path}: empty file")
        columns = [[] for _ in headers]
        for lineno, row in enumerate(rows, start=2):
            if not row:
                continue
            if len(row) != len(headers):
                sys.exit(f"{path}:{lineno}: {len(row)} fields, the header has {len(headers)}")
            try:
                for j, field in enumerate(row):
                    columns[j].append(float(field))
            except ValueError:
                sys.exit(f"{path}:{lineno}: not a number: {field!r}")
    if not columns or not columns[0]:
        sys.exit(f"{path}: no data rows")
    return headers, columns


def pick(headers, wanted, path):
    """Indices of the wanted column names (case-insensitive)."""
    lower = [h.lower() for h in headers]
    out = []
    for name in wanted:
        if name.lower() not in lower:
            hint = difflib.get_close_matches(name.lower(), lower, n=1)
            sys.exit(f"{path}: no column '{name}'" + (f" (did you mean '{headers[lower.index(hint[0])]}'?)" if hint else "")
                     + f"; columns: {', '.join(headers)}")
        out.append(lower.index(name.lower()))
    return out


def window(x, series, t0, t1):
    """Rows with t0 <= x <= t1 (either bound may be None)."""
    keep = [k for k, v in enumerate(x) if (t0 is None or v >= t0) and (t1 is None or v <= t1)]
    if not keep:
        sys.exit(f"no rows between {t0} and {t1}")
    return [x[k] for k in keep], [[s[k] for k in keep] for s in series]


def max_abs(values):
    return max((abs(v) for v in values if math.isfinite(v)), default=0.0)


def style_axis(ax):
    ax.grid(True, which="major", alpha=0.35)
    ax.grid(True, which="minor", alpha=0.12)
    ax.minorticks_on()


# ----------------------------------------------------------------------------
# tools/plot.py CSV ...
# ----------------------------------------------------------------------------


def plot_csv(argv):
    p = argparse.ArgumentParser(prog="tools/plot.py", description="Plot columns of a gravelsim CSV against its first column.",
                                epilog="For the study's figures: tools/plot.py study --gravelsim BUILD/gravelsim")
    p.add_argument("csv", help="CSV written by `gravelsim run ... -o FILE`")
    p.add_argument("--columns", help="comma-separated column names (default: every column but the first)")
    p.add_argument("--title", help="figure title (default: the file name)")
    p.add_argument("--xlabel", help="x-axis label (default: the first column with its unit)")
    p.add_argument("-o", "--output", help="PNG to write (default: CSV name with .png)")
    p.add_argument("--from", dest="t0", type=float, help="first x value to show")
    p.add_argument("--to", dest="t1", type=float, help="last x value to show")
    p.add_argument("--single", action="store_true", help="all columns on one axis, whatever their units")
    p.add_argument("--electrical", action="store_true", help="probes in electrical units (V, A) instead of m/s, N")
    p.add_argument("--unit", action="append", default=[], metavar="COL=UNIT", help="unit of a column the header does not tell")
    p.add_argument("--dpi", type=int, default=130)
    p.add_argument("--x", help="the column on the x axis (default: the first); a Pareto front: --x tyre_f_rms")
    p.add_argument("--markers", action="store_true", help="mark each row (a table of points, not a waveform)")
    args = p.parse_args(argv)

    overrides = {}
    for item in args.unit:
        if "=" not in item:
            p.error(f"--unit takes COL=UNIT, not '{item}'")
        col, unit = item.split("=", 1)
        overrides[col] = unit

    headers, columns = read_csv(args.csv)
    xi = pick(headers, [args.x], args.csv)[0] if args.x else 0
    if args.columns:
        idx = pick(headers, [c.strip() for c in args.columns.split(",") if c.strip()], args.csv)
    else:
        idx = [j for j in range(len(headers)) if j != xi and j != 0]
    if not idx:
        sys.exit(f"{args.csv}: nothing to plot besides '{headers[xi]}'")
    if xi != 0:  # points along a front: ordered by their x
        order = sorted(range(len(columns[xi])), key=lambda r: columns[xi][r])
        columns = [[c[r] for r in order] for c in columns]
    x, series = window(columns[xi], [columns[j] for j in idx], args.t0, args.t1)
    style = {"lw": 0.8, "marker": "o", "ms": 4} if args.markers else {"lw": 0.8}
    names = [headers[j] for j in idx]
    units = [unit_of(n, args.electrical, overrides) for n in names]

    # One panel per unit, in the order the columns were asked for.
    groups = []
    if args.single:
        groups.append((None, list(range(len(names)))))
    else:
        for k, u in enumerate(units):
            for g in groups:
                if g[0] == u:
                    g[1].append(k)
                    break
            else:
                groups.append((u, [k]))

    fig, axes = plt.subplots(len(groups), 1, sharex=True, squeeze=False, figsize=(9, 2.2 + 2.3 * len(groups)))
    for ax, (unit, members) in zip(axes[:, 0], groups):
        if unit is None:
            for k in members:
                u = units[k]
                ax.plot(x, series[k], **style, label=f"{label(names[k])} ({u})" if u else label(names[k]))
            ax.set_ylabel("value (SI)")
        else:
            factor, shown = prefix_for(max(max_abs(series[k]) for k in members), unit)
            for k in members:
                ax.plot(x, [v * factor for v in series[k]], **style, label=label(names[k]))
            what = QUANTITY.get(unit, "")
            if len(members) == 1:
                text = label(names[members[0]]) + (f", {what}" if what else "")
            else:
                text = what or "value"
            ax.set_ylabel(f"{text} ({shown})" if shown else text)
        if len(members) > 1:
            ax.legend(loc="upper right", fontsize="small")
        style_axis(ax)
    xunit = unit_of(headers[xi], args.electrical, overrides)
    axes[-1, 0].set_xlabel(args.xlabel or (f"{headers[xi]} ({xunit})" if xunit else headers[xi]))
    axes[-1, 0].set_xlim(x[0], x[-1])
    fig.suptitle(args.title or os.path.basename(args.csv))
    fig.tight_layout()
    out = args.output or os.path.splitext(args.csv)[0] + ".png"
    fig.savefig(out, dpi=args.dpi)
    print(f"wrote {out}")


# ----------------------------------------------------------------------------
# tools/plot.py study ...
# ----------------------------------------------------------------------------

# The study's cases: (key, netlist, speed m/s, figure file, figure label, the study's reported amplitude m).
STUDY_CASES = [
    ("passive_5", "halfcar_passive.net", 5, "fig6_zc_5ms.png", "Fig. 6", 0.013),
    ("passive_10", "halfcar_passive.net", 10, "fig7_zc_10ms.png", "Fig. 7", None),
    ("passive_20", "halfcar_passive.net", 20, "fig8_zc_20ms.png", "Fig. 8", 0.008),
    ("active_20", "halfcar_active.net", 20, "fig10_zc_active_20ms.png", "Fig. 10", 0.0008),
]
GRAVEL_WAVELENGTH = 0.25  # m, the study's gravel pattern (netlists' lambda)


def run_gravelsim(binary, netlist, speed, csv_path):
    cmd = [binary, "run", netlist, "-o", csv_path, "--param", f"speed={speed}"]
    done = subprocess.run(cmd, capture_output=True, text=True)
    if done.returncode != 0:
        sys.exit(f"{' '.join(cmd)} failed ({done.returncode}):\n{done.stderr}")
    headers, columns = read_csv(csv_path)
    lower = [h.lower() for h in headers]
    if "zc" not in lower:
        sys.exit(f"{netlist}: its .print has no zc column")
    return columns[0], columns[lower.index("zc")]


def moving_average(values, width):
    """Centred moving average over `width` samples (shrinking at the ends)."""
    n = len(values)
    half = width // 2
    prefix = [0.0]
    for v in values:
        prefix.append(prefix[-1] + v)
    out = []
    for k in range(n):
        lo, hi = max(0, k - half), min(n, k + half + 1)
        out.append((prefix[hi] - prefix[lo]) / (hi - lo))
    return out


def fmt_length(value):
    factor, unit = prefix_for(value, "m")
    return f"{value * factor:.3g} {unit}"


def case_title(case, max_zc):
    key, _, speed, _, fig, reported = case
    mode = "active suspension" if key.startswith("active") else "passive"
    f = speed / GRAVEL_WAVELENGTH
    line1 = f"{fig} (study): $z_c$ at {speed} m/s, gravel at {f:.0f} Hz, {mode}"
    line2 = f"max $|z_c|$ = {fmt_length(max_zc)} ({max_zc:.3g} m)"
    if reported is not None:
        line2 += f"; the study reports ≈ {reported:g} m"
    return line1 + "\n" + line2


def figure_zc(t, zc, title, out, dpi):
    fig, ax = plt.subplots(figsize=(9, 4.2))
    factor, unit = prefix_for(max_abs(zc), "m")
    ax.plot(t, [v * factor for v in zc], lw=0.6, color="tab:blue")
    ax.set_xlabel("time (s)")
    ax.set_ylabel(f"$z_c$, centre displacement ({unit})")
    ax.set_xlim(t[0], t[-1])
    style_axis(ax)
    ax.set_title(title, fontsize=11)
    fig.tight_layout()
    fig.savefig(out, dpi=dpi)
    plt.close(fig)


def block_envelope(t, values, seconds):
    """(block start times, max |value| per block) over consecutive blocks."""
    starts, peaks = [], []
    k = 0
    while k < len(t):
        j = k
        while j < len(t) and t[j] < t[k] + seconds:
            j += 1
        starts.append(t[k])
        peaks.append(max_abs(values[k:j]))
        k = j
    return starts, peaks


def figure_active_vs_passive(tp, zp, ta, za, out, dpi):
    fig, (top, bottom) = plt.subplots(2, 1, sharex=True, figsize=(9, 6.6))
    mp, ma = max_abs(zp), max_abs(za)
    factor, unit = prefix_for(mp, "m")
    top.plot(tp, [v * factor for v in zp], lw=0.6, label=f"passive, max {fmt_length(mp)}", color="tab:blue")
    top.plot(ta, [v * factor for v in za], lw=0.6, label=f"active, max {fmt_length(ma)}", color="tab:red")
    top.set_ylabel(f"$z_c$ ({unit})")
    top.legend(loc="upper right", fontsize="small")
    style_axis(top)
    block = 0.05
    sp, ep = block_envelope(tp, zp, block)
    sa, ea = block_envelope(ta, za, block)
    bottom.step(sp, ep, where="post", lw=1.0, label="passive", color="tab:blue")
    bottom.step(sa, ea, where="post", lw=1.0, label="active", color="tab:red")
    bottom.set_yscale("log")
    bottom.set_ylabel(f"max $|z_c|$ per {block * 1000:.0f} ms (m)")
    bottom.set_xlabel("time (s)")
    bottom.legend(loc="upper right", fontsize="small")
    bottom.grid(True, which="both", alpha=0.3)
    bottom.set_xlim(tp[0], tp[-1])
    fig.suptitle(f"Active vs passive suspension at 20 m/s (80 Hz gravel)\n"
                 f"max $|z_c|$: passive {fmt_length(mp)}, active {fmt_length(ma)}, ratio {mp / ma:.0f} : 1"
                 f" (the study reports 10 : 1)", fontsize=11)
    fig.tight_layout()
    fig.savefig(out, dpi=dpi)
    plt.close(fig)


def figure_zoom(t, zc, speed, out, dpi, span=0.1):
    """A `span` s window around the largest |z_c|: the road's ripple riding on the free oscillation."""
    f_road = speed / GRAVEL_WAVELENGTH
    dt = (t[-1] - t[0]) / (len(t) - 1)
    per_period = max(1, round(1.0 / (f_road * dt)))
    slow = moving_average(zc, per_period)
    ripple = [a - b for a, b in zip(zc, slow)]
    peak = max(range(len(zc)), key=lambda k: abs(zc[k]))
    t0 = min(max(t[peak] - span / 2, t[0]), t[-1] - span)
    keep = [k for k in range(len(t)) if t0 <= t[k] <= t0 + span]
    tw = [t[k] for k in keep]
    # Drop the ends where the moving average shrinks.
    inner = [k for k in keep if per_period // 2 <= k < len(t) - per_period // 2]
    inner_ripple = [ripple[k] for k in inner]
    ripple_amp = (max(inner_ripple) - min(inner_ripple)) / 2
    # The free oscillation's frequency, from the slow part's zero crossings over the whole run.
    crossings = [t[k] for k in range(1, len(slow)) if (slow[k - 1] < 0) != (slow[k] < 0)]
    f_free = (len(crossings) - 1) / (2 * (crossings[-1] - crossings[0])) if len(crossings) > 2 else None

    fig, (top, bottom) = plt.subplots(2, 1, sharex=True, figsize=(9, 6.4))
    factor, unit = prefix_for(max_abs([zc[k] for k in keep]), "m")
    top.plot(tw, [zc[k] * factor for k in keep], lw=1.0, color="tab:blue", label="$z_c$")
    top.plot(tw, [slow[k] * factor for k in keep], lw=1.0, ls="--", color="tab:gray",
             label=f"slow part (mean over one {1000 / f_road:.1f} ms road period)")
    top.set_ylabel(f"$z_c$ ({unit})")
    top.legend(loc="best", fontsize="small")
    style_axis(top)
    rf, ru = prefix_for(ripple_amp, "m")
    bottom.plot(tw, [ripple[k] * rf for k in keep], lw=1.0, color="tab:orange")
    bottom.set_ylabel(f"$z_c$ − slow part ({ru})")
    bottom.set_xlabel("time (s)")
    bottom.set_xlim(tw[0], tw[-1])
    style_axis(bottom)
    free = f"slow free oscillation (≈ {f_free:.1f} Hz from its zero crossings)" if f_free else "slow free oscillation"
    fig.suptitle(f"Passive half car at {speed} m/s, {span:g} s around the largest $|z_c|$ ({fmt_length(max_abs(zc))})\n"
                 f"{f_road:.0f} Hz road ripple of ±{fmt_length(ripple_amp)} on the {free}", fontsize=11)
    fig.tight_layout()
    fig.savefig(out, dpi=dpi)
    plt.close(fig)
    return ripple_amp, f_free


def study(argv):
    p = argparse.ArgumentParser(prog="tools/plot.py study",
                                description="Run the study's half-car netlists and draw its Figs 6-8 and 10.")
    p.add_argument("--gravelsim", required=True, help="the gravelsim executable")
    p.add_argument("--out", default=os.path.join(REPO, "docs", "figures"), help="directory for the PNGs")
    p.add_argument("--netlists", default=os.path.join(REPO, "netlists"), help="directory with halfcar_*.net")
    p.add_argument("--keep-csv", metavar="DIR", help="keep the simulation CSVs in DIR")
    p.add_argument("--dpi", type=int, default=130)
    args = p.parse_args(argv)
    os.makedirs(args.out, exist_ok=True)

    with tempfile.TemporaryDirectory() as scratch:
        csv_dir = args.keep_csv or scratch
        os.makedirs(csv_dir, exist_ok=True)
        results = {}
        for case in STUDY_CASES:
            key, netlist, speed, png, _, _ = case
            t, zc = run_gravelsim(args.gravelsim, os.path.join(args.netlists, netlist), speed,
                                  os.path.join(csv_dir, f"{key}.csv"))
            results[key] = (t, zc)
            figure_zc(t, zc, case_title(case, max_abs(zc)), os.path.join(args.out, png), args.dpi)
            print(f"wrote {os.path.join(args.out, png)}")

    tp, zp = results["passive_20"]
    ta, za = results["active_20"]
    out = os.path.join(args.out, "active_vs_passive_20ms.png")
    figure_active_vs_passive(tp, zp, ta, za, out, args.dpi)
    print(f"wrote {out}")
    out = os.path.join(args.out, "zoom_20ms.png")
    ripple, f_free = figure_zoom(tp, zp, 20, out, args.dpi)
    print(f"wrote {out}")

    print()
    print(f"{'case':<12} {'netlist':<20} {'speed m/s':>9} {'road Hz':>8} {'max |zc| m':>12} {'at t s':>7} {'study m':>8}")
    for key, netlist, speed, _, _, reported in STUDY_CASES:
        t, zc = results[key]
        k = max(range(len(zc)), key=lambda j: abs(zc[j]))
        print(f"{key:<12} {netlist:<20} {speed:>9g} {speed / GRAVEL_WAVELENGTH:>8.0f} {abs(zc[k]):>12.4e} {t[k]:>7.3f} "
              f"{(f'{reported:g}' if reported is not None else '-'):>8}")
    print(f"active/passive at 20 m/s: {max_abs(zp) / max_abs(za):.1f} : 1")
    print(f"20 m/s ripple on z_c: ±{ripple:.3e} m" + (f", free oscillation ≈ {f_free:.2f} Hz" if f_free else ""))


def main(argv):
    if argv and argv[0] == "study":
        study(argv[1:])
    else:
        plot_csv(argv)


if __name__ == "__main__":
    main(sys.argv[1:])
