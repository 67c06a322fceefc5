"""Type information: mypy on the installed package, and the _core stub against the module."""
from __future__ import annotations

import ast
import inspect
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

import helisim
import helisim._core as core

ROOT = Path(__file__).resolve().parent.parent
STUB = Path(helisim.__file__).with_name("_core.pyi")


def _stub_names() -> tuple[set[str], dict[str, set[str]]]:
    """Top-level public names of the stub, and the public members of its classes."""
    tree = ast.parse(STUB.read_text())
    names: set[str] = set()
    members: dict[str, set[str]] = {}
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            names.add(node.name)
            if isinstance(node, ast.ClassDef):
                members[node.name] = {n.name for n in node.body
                                      if isinstance(n, ast.FunctionDef) and not n.name.startswith("_")}
        elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            names.add(node.target.id)
    return {n for n in names if not n.startswith("_")}, members


def _module_names() -> set[str]:
    return {n for n in dir(core) if not n.startswith("_")}


def test_package_ships_py_typed_and_the_stub():
    assert Path(helisim.__file__).with_name("py.typed").exists()
    assert STUB.exists()


def test_stub_lists_every_public_name_of_core_and_nothing_else():
    """Every public name of helisim._core is in _core.pyi and the reverse.
    (A name added to the C binding without the stub fails here, listed by name.)"""
    stub, _ = _stub_names()
    module = _module_names()
    missing, extra = sorted(module - stub), sorted(stub - module)
    assert not missing and not extra, (
        f"helisim/_core.pyi is out of date: add {missing} (in the module, not in the stub); "
        f"remove {extra} (in the stub, not in the module)")


def test_stub_classes_list_every_public_member():
    _, members = _stub_names()
    problems = []
    for cls_name, stub_members in members.items():
        cls = getattr(core, cls_name, None)
        if not inspect.isclass(cls) or issubclass(cls, BaseException):
            continue
        actual = {n for n in vars(cls) if not n.startswith("_")}
        if actual - stub_members:
            problems.append(f"{cls_name}: add {sorted(actual - stub_members)}")
        if stub_members - actual:
            problems.append(f"{cls_name}: remove {sorted(stub_members - actual)}")
    assert not problems, "helisim/_core.pyi classes out of date: " + "; ".join(problems)


def test_stub_keyword_names_match_the_binding():
    """The stub's keyword parameters are accepted by the C methods (a wrong name raises TypeError)."""
    tree = ast.parse(STUB.read_text())
    model = next(n for n in tree.body if isinstance(n, ast.ClassDef) and n.name == "Model")
    sigs = {f.name: [a.arg for a in f.args.kwonlyargs] for f in model.body
            if isinstance(f, ast.FunctionDef)}
    m = core.Model()
    import numpy as np

    x = np.zeros(m.nx)
    x[helisim.StateIndex.Omega] = m.params["Omega_nom"]
    u = np.zeros(4)
    for kw in sigs["derivative"]:
        m.derivative(x, u, **{kw: {"t": 0.0, "engine_failed": False}.get(kw)})
    for kw in sigs["step"]:
        m.step(x, u, **{kw: {"t": 0.0, "engine_failed": False}.get(kw)})
    assert set(sigs["trim"]) == {"pqr", "psi", "altitude", "wind", "autorotation", "guess",
                                 "x_guess", "settle_revs", "max_iter", "tol"}


@pytest.mark.slow
def test_mypy_passes_on_the_package(tmp_path):
    """mypy (configured in pyproject.toml) on the installed package (found through its
    py.typed marker, from a folder outside the source tree): no errors."""
    if shutil.which("mypy", path=str(Path(sys.executable).parent)) is None:
        pytest.importorskip("mypy", reason="mypy is in the test extra: pip install '.[test]'")
    proc = subprocess.run([sys.executable, "-m", "mypy", "--config-file", str(ROOT / "pyproject.toml"),
                           "--no-incremental", "-p", "helisim"],
                          capture_output=True, text=True, cwd=tmp_path)
    assert proc.returncode == 0, proc.stdout[-6000:] + proc.stderr[-2000:]
    assert "Success: no issues found" in proc.stdout
