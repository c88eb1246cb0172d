"""Shared fixtures: the command line built by cargo, to compare the package with, and short
records for tests that need many runs."""

from __future__ import annotations

import csv
import json
import os
import shutil
import subprocess
from pathlib import Path
from typing import Any, Dict, List

import pytest

REPO = Path(__file__).resolve().parents[2]

# A short record (2 s transient + 4,098 samples) for the tests that run many points; the
# comparisons with the command line use the default record too.
SHORT = {"solver.samples": 4098}


def _cli_path() -> Path:
    given = os.environ.get("MOTORDYN_CLI")
    if given:
        return Path(given)
    target = Path(os.environ.get("CARGO_TARGET_DIR", REPO / "target"))
    return target / "release" / "motordyn"


@pytest.fixture(scope="session")
def cli() -> Path:
    """The `motordyn` binary: $MOTORDYN_CLI, else target/release/motordyn, built with cargo
    when it is not there yet."""
    path = _cli_path()
    if not path.exists() and "MOTORDYN_CLI" not in os.environ:
        cargo = shutil.which("cargo")
        if cargo is None:
            pytest.fail(f"the motordyn command line is needed at {path} (or $MOTORDYN_CLI), and no cargo builds it")
        subprocess.run([cargo, "build", "--release", "-p", "motordyn-cli"], cwd=REPO, check=True)
    if not path.exists():
        pytest.fail(f"no motordyn command line at {path}")
    return path


def run_cli(cli: Path, *args: str, expect: int = 0) -> subprocess.CompletedProcess:
    """Run the command line; its exit status must be `expect`."""
    p = subprocess.run([str(cli), *args], capture_output=True, text=True)
    assert p.returncode == expect, f"motordyn {' '.join(args)} exited {p.returncode}: {p.stderr}"
    return p


def sets(overrides: Dict[str, Any]) -> List[str]:
    """`--set` flags for `overrides`."""
    flags: List[str] = []
    for key, value in overrides.items():
        flags += ["--set", f"{key}={json.dumps(value) if isinstance(value, str) else value}"]
    return flags


def read_csv(path: Path) -> List[Dict[str, str]]:
    with open(path, newline="", encoding="utf-8") as f:
        return list(csv.DictReader(f))


def without_wall_time(summary: Dict[str, Any]) -> Dict[str, Any]:
    """The summary without `solver.wall_s`, the one value that differs between two runs."""
    s = json.loads(json.dumps(summary))
    del s["solver"]["wall_s"]
    return s
