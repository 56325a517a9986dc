"""docs/fmi.md's commands and Python examples run as written, and do what
the page says they do: checked against `gravelsim run` of netlists whose
road is the table the examples feed in, and against a closed form."""

import os
import re
import shlex
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from conftest import ROOT, read_csv, run_cli

pytest.importorskip("fmpy", reason="FMPy is not installed (tools/python-env installs it)")
from fmpy import simulate_fmu  # noqa: E402
from fmu_support import export  # noqa: E402

PAGE = ROOT / "docs" / "fmi.md"
FENCE = re.compile(r"^```(\w*)\n(.*?)^```", re.S | re.M)


def page_blocks(language):
    return [code for lang, code in FENCE.findall(PAGE.read_text()) if lang == language]


def run_commands(cli, cwd):
    """Every `gravelsim` and `fmpy` command of the page's sh blocks, in order."""
    fmpy_cli = Path(sys.executable).parent / "fmpy"
    ran = []
    for block in page_blocks("sh"):
        for line in block.splitlines():
            words = shlex.split(line.split("#")[0])
            if not words:
                continue
            program = {"gravelsim": str(cli), "fmpy": str(fmpy_cli)}.get(words[0])
            assert program is not None, f"docs/fmi.md runs {words[0]!r}, which this test does not know"
            done = subprocess.run([program, *words[1:]], cwd=cwd, capture_output=True, text=True)
            assert done.returncode == 0, (line, done.stdout, done.stderr)
            ran.append(words[:2])
    return ran


@pytest.fixture(scope="module")
def page_run(cli, tmp_path_factory):
    """The page's commands, then its Python blocks, in one namespace, in a
    directory where `netlists/` is the repository's."""
    if not (cli.parent / "libgravelsim_fmi2.so").exists():
        pytest.skip("the FMU runtime is not built")
    where = tmp_path_factory.mktemp("docs")
    (where / "netlists").symlink_to(ROOT / "netlists")
    ran = run_commands(cli, where)
    namespace = {}
    previous = Path.cwd()
    try:
        os.chdir(where)
        for number, code in enumerate(page_blocks("python")):
            exec(compile(code, f"docs/fmi.md python block {number + 1}", "exec"), namespace)
    finally:
        os.chdir(previous)
    return where, ran, namespace


def cli_on_road(cli, tmp_path, road_card):
    """quarter_car.net at speed 10 with its displacement source's road replaced."""
    text = (ROOT / "netlists" / "quarter_car.net").read_text()
    original = "displacement yroad road 0 road=gravel speed={speed}"
    assert original in text
    netlist = tmp_path / "quarter_pwl.net"
    netlist.write_text(text.replace(original, road_card).replace("\n.tran", "\n.options reltol=1e-6\n.tran", 1))
    out = tmp_path / "quarter_pwl.csv"
    run_cli(cli, "run", netlist, "-o", out, "--param", "speed=10")
    return read_csv(out)


def test_the_commands_run(page_run):
    _, ran, _ = page_run
    assert ["gravelsim", "fmu"] in ran and ["fmpy", "validate"] in ran


def test_the_held_road_lags_by_one_step(cli, page_run, tmp_path):
    """FMPy gives the table's value at each 1 ms point; the FMU ramps to it over
    the step: the road is the table's polyline 1 ms late, whose corners
    (on the grid) a PWL source has too."""
    _, _, ns = page_run
    quarter = ns["quarter"]
    header, data = cli_on_road(cli, tmp_path, "displacement yroad road 0 PWL(0.001 0 0.101 0 0.121 0.02 1.501 0.02)")
    data = data[data[:, 0] <= 1.5 + 1e-9][::2]  # its 0.5 ms grid at the 1 ms points
    index = np.searchsorted(quarter["time"], data[:, 0] - 1e-12)
    assert np.all(np.abs(quarter["time"][index] - data[:, 0]) < 1e-9)
    expected = data[:, header.index("zs")]
    got = quarter["zs"][index]
    assert np.max(np.abs(got - expected)) <= 1e-4 * np.max(np.abs(expected))


def test_the_road_with_derivatives_has_no_lag(cli, page_run, tmp_path):
    _, _, ns = page_run
    zs = np.array(ns["zs"])
    header, data = cli_on_road(cli, tmp_path, "displacement yroad road 0 PWL(0 0 0.1 0 0.12 0.02 1.5 0.02)")
    rows = np.searchsorted(data[:, 0], np.arange(1, 1501) * 1e-3 - 1e-12)  # the master's rows at 1, 2, ... 1500 ms
    assert np.allclose(data[rows, 0], np.arange(1, 1501) * 1e-3, atol=1e-9)
    expected = data[rows, header.index("zs")]
    assert np.max(np.abs(zs - expected)) <= 1e-4 * np.max(np.abs(expected))


def test_the_car_example_runs_at_the_start_value(cli, page_run, tmp_path):
    _, _, ns = page_run
    out = tmp_path / "car.csv"
    run_cli(cli, "run", ROOT / "netlists" / "halfcar_active.net", "-o", out, "--param", "speed=10")
    header, data = read_csv(out)
    result = ns["result"]
    rows = np.searchsorted(result["time"], data[::2, 0] - 1e-12)  # the CLI's 0.5 ms grid, every other row
    expected = data[::2, header.index("zc")]
    assert np.max(np.abs(ns["zc"][rows] - expected)) <= 1e-6 * np.max(np.abs(expected))


def test_fmpy_set_input_derivatives_runs_with_nine_inputs(cli, tmp_path):
    """What the page says of FMPy's set_input_derivatives: with nine inputs it
    runs. Ramps F_k = c_k t: v_k = c_k/b (t - m/b (1 - exp(-b t/m)))."""
    if not (cli.parent / "libgravelsim_fmi2.so").exists():
        pytest.skip("the FMU runtime is not built")
    inputs = [f"f{k}" for k in range(1, 10)]
    fmu = export(cli, ROOT / "tests" / "netlists" / "fmu" / "nine_masses.net", tmp_path / "nine.fmu",
                 *[a for name in inputs for a in ("--input", name)])
    slopes = np.arange(1.0, 10.0)
    # From t = -1: at its table's first time FMPy holds the value and passes a zero derivative.
    table = np.array([(-1.0, *(-slopes)), (3.0, *(3.0 * slopes))], dtype=[("time", float)] + [(n, float) for n in inputs])
    result = simulate_fmu(str(fmu), input=table, set_input_derivatives=True, output_interval=0.05,
                          output=[f"v(n{k})" for k in range(1, 10)])
    m, b, t = 2.0, 4.0, result["time"]
    for k, c in enumerate(slopes, start=1):
        exact = c / b * (t - m / b * (1 - np.exp(-b * t / m)))
        assert np.max(np.abs(result[f"v(n{k})"] - exact)) <= 1e-6 * np.max(np.abs(exact)), k
