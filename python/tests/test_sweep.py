"""sweep: its table, its progress, its folder, and Ctrl-C."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import textwrap

import numpy as np
import pytest

import motordyn
from conftest import SHORT


@pytest.fixture(scope="module")
def table():
    return motordyn.sweep("speed", speeds_rpm=[897, 1497], cases=["linear", "coupled"], set=SHORT, progress=False)


def test_the_table_has_typed_numpy_columns_one_row_per_point(table):
    assert isinstance(table, dict)
    assert table.rows == 4
    assert table["index"].dtype == np.int64 and list(table["index"]) == [0, 1, 2, 3]
    assert list(table["case"]) == ["linear", "linear", "coupled", "coupled"]
    assert list(table["speed_rpm"]) == [897.0, 1497.0, 897.0, 1497.0]
    assert table["fr_y_um"].dtype == np.float64
    assert table["static_stable"].dtype == bool
    assert table["steps"].dtype == np.int64
    assert list(table)[-1] == "error" and list(table["error"]) == [""] * 4
    assert table.failed == 0 and table.resumed == 0 and table.wall_s > 0


def test_a_sweep_point_equals_a_run_with_the_same_settings(table):
    # A speed of the study's table runs at the table's supply frequency, as in the sweep.
    r = motordyn.run(speed_rpm=1497, supply_hz=float(table["supply_hz"][3]), case="coupled", set=SHORT)
    assert table["fr_y_um"][3] == r.components["fr"]["y_um"]
    assert table["y_pp_um"][3] == r.response["y_pp_um"]
    assert table["force_evaluations"][3] == r.solver["force_evaluations"]


def test_to_pandas_gives_a_data_frame_with_the_same_columns(table):
    pd = pytest.importorskip("pandas")
    df = table.to_pandas()
    assert isinstance(df, pd.DataFrame)
    assert list(df.columns) == list(table)
    np.testing.assert_array_equal(df["fr_y_um"].to_numpy(), table["fr_y_um"])


def test_progress_reports_every_point_up_to_the_total():
    seen = []
    motordyn.sweep("speed", speeds_rpm=[897, 1196, 1497], cases="linear", set=SHORT, threads=1,
                   progress=lambda done, total: seen.append((done, total)))
    assert seen, "the callback was never called"
    assert seen[-1] == (3, 3)
    assert all(total == 3 for _, total in seen)
    assert [d for d, _ in seen] == sorted(d for d, _ in seen)


def test_a_kept_folder_holds_the_command_lines_files_and_resumes(tmp_path):
    out = tmp_path / "s"
    first = motordyn.sweep("speed", speeds_rpm=[897, 1196], cases="linear", set=SHORT, out=out, progress=False)
    assert (out / "sweep.csv").is_file() and len(list((out / "points").iterdir())) == 2
    again = motordyn.sweep("speed", speeds_rpm=[897, 1196], cases="linear", set=SHORT, out=out, resume=True,
                           progress=False)
    assert again.resumed == 2
    for name in first:
        if name != "wall_s":
            np.testing.assert_array_equal(first[name], again[name])


def test_an_exception_from_the_progress_callback_stops_the_sweep(tmp_path):
    out = tmp_path / "s"

    def stop(done, total):
        if done >= 1:
            raise RuntimeError("enough")

    with pytest.raises(RuntimeError, match="enough"):
        motordyn.sweep("speed", speeds_rpm=list(range(600, 2700, 100)), cases="linear", set=SHORT, threads=1,
                       out=out, progress=stop)
    finished = len(list((out / "points").iterdir()))
    assert 1 <= finished < 21, finished
    assert not (out / "sweep.csv").exists()
    # The folder is free again: the same sweep resumes the rest.
    rest = motordyn.sweep("speed", speeds_rpm=list(range(600, 2700, 100)), cases="linear", set=SHORT, threads=1,
                          out=out, resume=True, progress=False)
    assert rest.rows == 21 and rest.resumed == finished


CTRL_C = textwrap.dedent(
    """
    import json, os, signal, sys
    import motordyn
    # Python leaves SIGINT ignored when it starts with SIGINT ignored (a background job of a
    # script): take the default handler, which raises KeyboardInterrupt, as a terminal or a
    # notebook kernel has it.
    signal.signal(signal.SIGINT, signal.default_int_handler)
    out = sys.argv[1]
    points = dict(speeds_rpm=list(range(600, 2700, 50)), cases=["linear", "coupled"],
                  set={"solver.samples": 4098}, threads=2, out=out)
    def progress(done, total):
        if done:
            print("running", flush=True)
    try:
        motordyn.sweep("speed", progress=progress, **points)
    except KeyboardInterrupt:
        finished = len(os.listdir(os.path.join(out, "points")))
        tables = os.path.exists(os.path.join(out, "sweep.csv"))
        # The sweep's threads are done and its folder is free: the same sweep resumes there.
        rest = motordyn.sweep("speed", progress=False, resume=True, **points)
        print(json.dumps({"interrupted": True, "finished": finished, "tables": tables,
                          "resumed": rest.resumed, "rows": rest.rows}), flush=True)
    else:
        print(json.dumps({"interrupted": False}), flush=True)
    """
)


@pytest.mark.skipif(sys.platform == "win32", reason="SIGINT to a child process is POSIX")
def test_ctrl_c_stops_a_sweep_cleanly(tmp_path):
    out = tmp_path / "s"
    child = subprocess.Popen(
        [sys.executable, "-c", CTRL_C, str(out)], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
        cwd=tmp_path,
    )
    try:
        assert child.stdout.readline().strip() == "running"
        child.send_signal(signal.SIGINT)
        # A bound on the wait only, so that a hang fails instead of blocking the suite.
        stdout, stderr = child.communicate(timeout=600)
    finally:
        child.kill()
    assert child.returncode == 0, stderr
    report = json.loads([line for line in stdout.splitlines() if line.startswith("{")][-1])
    assert report["interrupted"], "the sweep ended before Ctrl-C reached it"
    assert 1 <= report["finished"] < 84, report
    assert not report["tables"], "an interrupted sweep wrote its tables"
    assert report["resumed"] == report["finished"] and report["rows"] == 84, report
