"""Progress: a Python callback during a run, and the CLI's line on a
terminal only (never in redirected output, never with --quiet)."""

import os
import pty
import subprocess

import pytest

import gravelsim
from conftest import LONG_RUN as LONG



def test_the_callback_sees_the_run_advance_and_finish():
    calls = []
    result = gravelsim.loads(LONG).run(tstop=1.0, progress=lambda t, tstop, steps: calls.append((t, tstop, steps)))
    assert len(calls) >= 2
    times = [c[0] for c in calls]
    assert times == sorted(times)
    assert all(c[1] == 1.0 for c in calls)
    assert calls[-1][0] == pytest.approx(1.0)
    assert calls[-1][2] > 1000
    assert len(result) == 1000001


def test_an_exception_in_the_callback_stops_the_run():
    def give_up(t, tstop, steps):
        raise RuntimeError("enough")

    with pytest.raises(RuntimeError, match="enough"):
        gravelsim.loads(LONG).run(progress=give_up)


def run_on_a_terminal(cli, args, tmp_path):
    """stderr on a pseudo-terminal; returns what the terminal showed."""
    netlist = tmp_path / "long.cir"
    netlist.write_text(LONG)
    main, secondary = pty.openpty()
    proc = subprocess.Popen([str(cli), "run", str(netlist), "-o", str(tmp_path / "out.csv"), *args],
                            stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=secondary)
    os.close(secondary)
    shown = b""
    while True:
        try:
            chunk = os.read(main, 4096)
        except OSError:
            break
        if not chunk:
            break
        shown += chunk
    proc.wait()
    os.close(main)
    assert proc.returncode == 0
    return shown.decode()


def test_the_cli_shows_a_progress_line_on_a_terminal(cli, tmp_path):
    shown = run_on_a_terminal(cli, [], tmp_path)
    assert "gravelsim: t = " in shown and "steps" in shown and "left" in shown
    assert shown.endswith("\r\x1b[K")  # erased at the end


def test_quiet_or_redirected_the_cli_shows_none(cli, tmp_path):
    assert "gravelsim: t = " not in run_on_a_terminal(cli, ["--quiet"], tmp_path)
    netlist = tmp_path / "long.cir"
    done = subprocess.run([str(cli), "run", str(netlist), "-o", str(tmp_path / "o.csv")], capture_output=True, text=True)
    assert done.returncode == 0 and done.stderr == ""
