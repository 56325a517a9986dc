"""Runs release the GIL (two threads, the same results as one after the
other), Ctrl-C stops a run within a step and leaves the interpreter usable,
and a thousand runs do not grow the process."""

import os
import signal
import threading
import time

import numpy as np
import pytest

import gravelsim
from conftest import LONG_RUN as LONG



def test_two_threads_give_the_serial_results(root):
    car = gravelsim.load(root / "netlists/halfcar_passive.net")
    serial = [car.run({"speed": 5}).values, car.run({"speed": 20}).values]
    out = [None, None]

    def work(i, speed):
        out[i] = car.run({"speed": speed}).values

    threads = [threading.Thread(target=work, args=(0, 5)), threading.Thread(target=work, args=(1, 20))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert np.array_equal(out[0], serial[0])
    assert np.array_equal(out[1], serial[1])


def test_a_run_releases_the_gil():
    """While a long run integrates, another Python thread keeps running."""
    netlist = gravelsim.loads(LONG)
    ticks = []
    stop = threading.Event()

    def ticker():
        while not stop.is_set():
            ticks.append(time.monotonic())
            time.sleep(0.01)

    t = threading.Thread(target=ticker)
    t.start()
    try:
        netlist.run(tstop=0.3)
    finally:
        stop.set()
        t.join()
    assert len(ticks) >= 5


def test_ctrl_c_stops_a_run_and_leaves_the_interpreter_usable():
    netlist = gravelsim.loads(LONG)
    timer = threading.Timer(0.3, lambda: os.kill(os.getpid(), signal.SIGINT))
    started = time.monotonic()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        netlist.run()
    took = time.monotonic() - started
    timer.join()
    assert took < 5.0, f"the run went on for {took:.1f} s after the interrupt"
    # The interpreter and the module still work.
    assert gravelsim.loads("ok\nV1 a 0 DC 2\nR1 a 0 1\n.op\n.end\n").run().op["v(a)"] == 2.0


def rss_bytes():
    with open("/proc/self/statm") as fh:
        return int(fh.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")


def test_a_thousand_runs_do_not_grow_the_process():
    netlist = gravelsim.loads("rc\nV1 in 0 PULSE(0 1 0 1u 1u 1m 2m)\nR1 in out 1k\nC1 out 0 1u\n"
                              ".tran 10u 5m\n.print tran v(out)\n.meas tran top MAX v(out)\n.end\n")
    for _ in range(50):  # allocator and caches settle
        netlist.run()
    before = rss_bytes()
    for _ in range(1000):
        result = netlist.run()
        assert len(result) == 501
    grown = rss_bytes() - before
    assert grown < 5 * 1024 * 1024, f"RSS grew by {grown / 1024 / 1024:.2f} MiB over 1000 runs"
