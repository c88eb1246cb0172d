"""The package as a user gets it: the wheel imports in a clean virtualenv, everything public
has a docstring, and the native module's stubs match it."""

from __future__ import annotations

import ast
import inspect
import json
import os
import subprocess
import sys
import venv
from pathlib import Path

import pytest

import motordyn
from motordyn import _core
from conftest import REPO


def test_everything_public_has_a_docstring():
    missing = []
    for name in motordyn.__all__:
        obj = getattr(motordyn, name)
        if name.startswith("__"):
            continue
        if not (obj.__doc__ or "").strip():
            missing.append(name)
        if inspect.isclass(obj) and not issubclass(obj, BaseException):
            for member, value in vars(obj).items():
                if member.startswith("_") or not (callable(value) or isinstance(value, (property, classmethod))):
                    continue
                if not (getattr(value, "__doc__", None) or "").strip():
                    missing.append(f"{name}.{member}")
    assert not missing, f"no docstring: {missing}"
    assert (motordyn.__doc__ or "").strip()


def test_the_native_modules_stubs_declare_what_it_has():
    stub = ast.parse((Path(motordyn.__file__).parent / "_core.pyi").read_text(encoding="utf-8"))
    declared = {}
    for node in stub.body:
        if isinstance(node, ast.FunctionDef):
            declared[node.name] = {a.arg for a in node.args.args}
        elif isinstance(node, ast.ClassDef):
            declared[node.name] = {n.name for n in node.body if isinstance(n, ast.FunctionDef)}
    public = {n for n in dir(_core) if not n.startswith("_")}
    assert public == set(declared), "stubs and module differ"
    for name in public:
        obj = getattr(_core, name)
        if inspect.isclass(obj):
            methods = {m for m in vars(obj) if not m.startswith("_")}
            assert methods == declared[name] - {"__init__", "__eq__"}, name
        else:
            signature = inspect.signature(obj)
            assert set(signature.parameters) == declared[name], name
    assert (Path(motordyn.__file__).parent / "py.typed").is_file()


def _wheel(tmp_path: Path) -> Path:
    """The wheel scripts/test.sh built ($MOTORDYN_WHEEL), or one built here with pip."""
    given = os.environ.get("MOTORDYN_WHEEL")
    if given:
        return Path(given)
    out = tmp_path / "wheels"
    subprocess.run(
        [sys.executable, "-m", "pip", "wheel", "--no-deps", "-w", str(out), str(REPO / "python")],
        check=True,
        env={**os.environ, "CARGO_TARGET_DIR": os.environ.get("CARGO_TARGET_DIR", str(REPO / "target"))},
    )
    return next(out.glob("motordyn-*.whl"))


def test_the_wheel_imports_and_runs_in_a_clean_virtualenv(tmp_path):
    wheel = _wheel(tmp_path)
    env_dir = tmp_path / "clean"
    venv.create(env_dir, with_pip=True, clear=True)
    python = env_dir / ("Scripts" if sys.platform == "win32" else "bin") / "python"
    subprocess.run([str(python), "-m", "pip", "install", "--quiet", str(wheel)], check=True)
    probe = (
        "import json, motordyn; r = motordyn.run(set={'solver.samples': 4098}); "
        "print(json.dumps({'file': motordyn.__file__, 'version': motordyn.__version__, "
        "'samples': len(r.t_s), 'fr': r.components['fr'], 'bearing': motordyn.bearing(load_n=250)}))"
    )
    # From an empty folder, with no source tree on the path: only the installed wheel is there.
    out = subprocess.run(
        [str(python), "-I", "-c", probe], cwd=tmp_path, capture_output=True, text=True, check=True
    )
    got = json.loads(out.stdout)
    assert Path(got["file"]).resolve().is_relative_to(env_dir.resolve())
    assert got["version"] == motordyn.__version__
    assert got["samples"] == 4098
    assert got["fr"] == motordyn.run(set={"solver.samples": 4098}).components["fr"]
    assert got["bearing"] == motordyn.bearing(load_n=250)
