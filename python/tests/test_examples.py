"""The quickstart example runs, and prints the numbers the package gives."""

from __future__ import annotations

import subprocess
import sys

import pytest

import motordyn
from conftest import REPO

QUICKSTART = REPO / "python" / "examples" / "quickstart.py"


def test_the_quickstart_runs_each_step(tmp_path):
    out = subprocess.run([sys.executable, str(QUICKSTART)], capture_output=True, text=True, cwd=tmp_path)
    assert out.returncode == 0, out.stderr
    lines = out.stdout.splitlines()
    for step in ("1. run", "2. spectrum", "3. sweep: 8 points", "4. analysed array", "4. analysed CSV"):
        assert any(line.startswith(step) for line in lines), (step, out.stdout)
    fr = motordyn.run(speed_rpm=1196).components["fr"]
    assert f"y {fr['y_um']:.4f} µm" in lines[0]


def test_the_quickstart_saves_the_plot(tmp_path):
    pytest.importorskip("matplotlib")
    png = tmp_path / "run.png"
    out = subprocess.run([sys.executable, str(QUICKSTART), str(png)], capture_output=True, text=True,
                         cwd=tmp_path, env={"MPLBACKEND": "Agg", **__import__("os").environ})
    assert out.returncode == 0, out.stderr
    assert png.stat().st_size > 10_000
