"""motordyn.runup and motordyn.warmup give the command line's orders, thermal steps and summary."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

import motordyn
from conftest import read_csv, run_cli


def _close(a: float, b: float) -> bool:
    """Equal to the CSV's ten significant digits (or both NaN / empty)."""
    if math.isnan(a) and math.isnan(b):
        return True
    return abs(a - b) <= 1e-9 * max(abs(a), abs(b), 1e-300)


def _cell(v: str) -> float:
    return float(v) if v != "" else math.nan


def _without_time(summary):
    s = json.loads(json.dumps(summary))
    del s["elapsed_s"]
    return s


def test_a_runup_equals_the_command_line(cli, tmp_path):
    out = tmp_path / "up"
    run_cli(cli, "runup", "--from-hz", "20", "--to-hz", "30", "--duration-s", "4", "--out", str(out))
    t = motordyn.runup(from_hz=20, to_hz=30, duration_s=4)
    expected = json.loads((out / "transient.json").read_text(encoding="utf-8"))["summary"]
    assert _without_time(t.summary) == _without_time(expected)
    rows = read_csv(out / "orders.csv")
    assert list(t.orders) == list(rows[0])
    assert len(t.orders["t_s"]) == len(rows)
    for i, row in enumerate(rows):
        for name, value in row.items():
            assert _close(float(t.orders[name][i]), float(value)), (name, i)
    record = read_csv(out / "response.csv")
    assert t.record is not None and list(t.record) == list(record[0])
    assert len(t.record["t_s"]) == len(record) == 8197
    assert _close(float(t.record["y_um"][-1]), float(record[-1]["y_um"]))
    assert not t.orders["x_1x_um"].flags.writeable
    assert t.thermal["t_s"].size == 0


def test_a_warmup_equals_the_command_line_and_warms(cli, tmp_path):
    out = tmp_path / "warm"
    run_cli(cli, "warmup", "--duration-s", "30", "--thermal-step-s", "10", "--out", str(out))
    t = motordyn.warmup(duration_s=30, thermal_step_s=10)
    rows = read_csv(out / "thermal.csv")
    assert list(t.thermal) == list(rows[0])
    for i, row in enumerate(rows):
        for name, value in row.items():
            assert _close(float(t.thermal[name][i]), _cell(value)), (name, i)
    assert np.all(np.diff(t.thermal["bearing_temperature_c"]) > 0)
    assert t.record is None
    bare = motordyn.warmup(duration_s=600, dynamics=False)
    assert bare.summary["samples"] == 0 and bare.orders["t_s"].size == 0
    assert bare.thermal["core_temperature_c"][-1] > bare.thermal["core_temperature_c"][0]


def test_bad_transients_raise_config_errors_by_name():
    with pytest.raises(motordyn.ConfigError, match="from-hz"):
        motordyn.runup(from_hz=-5, duration_s=1)
    with pytest.raises(motordyn.ConfigError, match="rotor.model"):
        motordyn.runup(duration_s=1, set={"rotor.model": "fe"})
    with pytest.raises(motordyn.ConfigError, match="thermal-step-s"):
        motordyn.warmup(duration_s=10, thermal_step_s=0)
    with pytest.raises(motordyn.ConfigError):
        motordyn.runup(duration_s=True)
