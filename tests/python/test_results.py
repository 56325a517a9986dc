"""Results in Python equal the CLI's CSV bit for bit (the same library, the
same rows), and the result objects behave as documented."""

import math

import numpy as np
import pytest

import gravelsim
from conftest import read_csv, run_cli

STUDY = ["netlists/halfcar_passive.net", "netlists/halfcar_active.net", "netlists/halfcar_spice.cir",
         "netlists/quarter_car.net", "netlists/quarter_car_liftoff.net"]


@pytest.mark.parametrize("netlist", STUDY)
def test_tran_and_meas_equal_the_cli_bit_for_bit(netlist, root, cli, tmp_path):
    base = tmp_path / "out.csv"
    run_cli(cli, "run", root / netlist, "-o", base)
    result = gravelsim.run(root / netlist)
    tran = base if base.exists() else tmp_path / "out.tran.csv"
    header, data = read_csv(tran)
    assert header == result.columns
    assert data.shape == result.values.shape
    assert np.array_equal(data, result.values), "the tables differ"
    meas_file = tmp_path / "out.meas.csv"
    if meas_file.exists():
        with open(meas_file) as fh:
            lines = fh.read().splitlines()[1:]
        expected = {line.split(",")[0]: float(line.split(",")[1]) for line in lines}
        assert expected.keys() == result.meas.keys()
        for name, value in expected.items():
            assert value == result.meas[name] or (math.isnan(value) and math.isnan(result.meas[name])), name


def test_parameters_change_the_run_as_param_does(root, cli, tmp_path):
    netlist = root / "netlists/halfcar_passive.net"
    out = tmp_path / "p.csv"
    run_cli(cli, "run", netlist, "--param", "speed=7.5", "-o", out)
    car = gravelsim.load(netlist)
    assert "speed" in car.parameters
    header, data = read_csv(out)
    assert np.array_equal(data, car.run({"speed": 7.5}).values)
    # Loaded once, run again with the netlist's own value: the default run.
    run_cli(cli, "run", netlist, "-o", out)
    assert np.array_equal(read_csv(out)[1], car.run().values)


def test_columns_are_views_and_frames_are_indexed_by_time(root):
    result = gravelsim.run(root / "netlists/halfcar_passive.net")
    zc = result["zc"]
    assert zc.base is not None  # a view into the run's table, not a copy
    assert np.shares_memory(zc, result.values)
    frame = result.to_pandas()
    assert list(frame.columns) == result.columns[1:]
    assert frame.index.name == "time"
    assert np.array_equal(frame.index.to_numpy(), result.time)
    with pytest.raises(KeyError, match="no column 'nope'"):
        result["nope"]


def test_op_ac_and_modes_tables(root, cli, tmp_path):
    netlist = root / "netlists/halfcar_ac.net"
    result = gravelsim.run(netlist)
    run_cli(cli, "run", netlist, "-o", tmp_path / "r.csv")
    if result.ac is not None:
        header, data = read_csv(tmp_path / "r.ac.csv" if (tmp_path / "r.ac.csv").exists() else tmp_path / "r.csv")
        assert header == result.ac.columns
        assert np.array_equal(data, result.ac.values)
        assert np.array_equal(result.ac.frequency, data[:, 0])
    op = gravelsim.loads("divider\nV1 1 0 DC 3\nR1 1 2 1k\nR2 2 0 2k\n.op\n.end\n").run().op
    assert op["v(2)"] == pytest.approx(2.0, rel=1e-12)
    assert op["i(v1)"] == pytest.approx(-1e-3, rel=1e-12)


def test_tstop_runs_as_a_netlist_with_that_stop_time(root, cli, tmp_path):
    source = root / "netlists/halfcar_passive.net"
    text = source.read_text().replace(".tran 0.5m 10", ".tran 0.5m 2")
    assert ".tran 0.5m 2" in text
    edited = tmp_path / "short.net"
    edited.write_text(text)
    run_cli(cli, "run", edited, "-o", tmp_path / "short.csv")
    short = gravelsim.load(source).run(tstop=2.0)
    assert short.time[-1] == 2.0
    assert np.array_equal(read_csv(tmp_path / "short.csv")[1], short.values)


def test_the_study_example_script_runs_and_draws_its_figures(root, tmp_path):
    """examples/study_figures.py, executed as a user would (CI runs it here)."""
    import subprocess
    import sys

    done = subprocess.run([sys.executable, str(root / "examples" / "study_figures.py"), str(tmp_path)],
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    for name in ("zc_speeds.png", "zc_peaks.png"):
        assert (tmp_path / name).stat().st_size > 10000
    assert "zc_max" in done.stdout


def test_options_change_the_run_as_an_options_card_does(root, cli, tmp_path):
    source = root / "netlists/halfcar_passive.net"
    text = source.read_text().replace(".tran 0.5m 10", ".tran 0.5m 10\n.options reltol=1e-5 abstol=1e-9")
    edited = tmp_path / "tight.net"
    edited.write_text(text)
    run_cli(cli, "run", edited, "-o", tmp_path / "tight.csv")
    tight = gravelsim.load(source).run(options={"reltol": 1e-5, "abstol": 1e-9})
    assert np.array_equal(read_csv(tmp_path / "tight.csv")[1], tight.values)
    assert not np.array_equal(tight.values, gravelsim.load(source).run().values)
    with pytest.raises(ValueError, match="unknown option 'reltoll'"):
        gravelsim.load(source).run(options={"reltoll": 1e-5})


def test_dc_sweep_is_a_table_of_the_swept_source_and_the_printed_columns():
    # A divider: v(mid) = 3/4 V1 at every point, the closed form.
    netlist = gravelsim.loads("divider\nV1 in 0 0\nR1 in mid 1k\nR2 mid 0 3k\n.dc V1 -1 1 0.5\n.print dc v(mid)\n"
                              ".meas dc cross WHEN v(mid)=0.3\n.end\n")
    result = netlist.run()
    assert result.dc is not None
    assert result.dc.columns == ["v1", "v(mid)"]
    assert np.allclose(result.dc.sweep, [-1, -0.5, 0, 0.5, 1], rtol=0, atol=1e-15)
    assert np.allclose(result.dc["v(mid)"], 0.75 * result.dc.sweep, rtol=0, atol=1e-12)
    assert result.meas["cross"] == pytest.approx(0.4, abs=1e-12)
