"""Packaging: the bundled LAPACKE/OpenBLAS, the wheel, the editable install, the import message.

The installed package must carry its own copy of the OpenBLAS library it was
linked against (scipy-openblas32 is a build requirement only), find it through
an ``$ORIGIN`` RUNPATH, name no build folder, and keep it single-threaded.
The slow tests run the repository's wheel script (build twice, repair,
compare hashes, install in a fresh venv elsewhere, run the main job) and an
editable install from a copy of the source tree.
"""
from __future__ import annotations

import importlib.util
import os
import shutil
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

import helisim
import helisim._core
import helisim._openblas

ROOT = Path(__file__).resolve().parent.parent


def _build_wheel_module():
    spec = importlib.util.spec_from_file_location("build_wheel", ROOT / "tools" / "build_wheel.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_installed_extension_resolves_only_to_system_and_bundled_libraries():
    ext = Path(helisim._core.__file__)
    pkg = ext.parent
    lib = helisim._openblas.library_path()
    assert lib is not None, "the default build must install its OpenBLAS inside the package"
    assert Path(lib).parent in (pkg, pkg.parent / "helisim.libs")
    bw = _build_wheel_module()
    # build folders that must not appear: this clone, pip's temporary build environments
    problems = bw.check_extension(ext, pkg, [str(ROOT), "pip-build-env", "/tmp/pip-"])
    assert problems == []
    ldd = subprocess.run(["ldd", str(ext)], capture_output=True, text=True, check=True).stdout
    assert str(Path(lib).resolve().parent) in ldd or str(Path(lib).parent) in ldd


def test_check_extension_reports_foreign_libraries(tmp_path):
    """The checker itself: a program linked to a library in a build folder, with an
    absolute RUNPATH there, gives all three complaints."""
    from cbuild import compiler

    cc = compiler()
    if cc is None:
        pytest.skip("no C compiler (set $CC)")
    build = tmp_path / "build"
    build.mkdir()
    (build / "foo.c").write_text("int foo(void) { return 1; }\n")
    (build / "main.c").write_text("int foo(void);\nint main(void) { return foo() - 1; }\n")
    subprocess.run([cc, "-shared", "-fPIC", build / "foo.c", "-o", build / "libfoo.so"], check=True)
    subprocess.run([cc, build / "main.c", f"-L{build}", "-lfoo", f"-Wl,-rpath,{build}",
                    "-o", build / "prog"], check=True)
    probs = _build_wheel_module().check_extension(build / "prog", tmp_path / "pkg", [str(build)])
    assert any("resolves outside the system and the package" in p for p in probs), probs
    assert any("RUNPATH entry not relative to $ORIGIN" in p for p in probs), probs
    assert any("contains the build path" in p for p in probs), probs
    # the same program judged with the build folder as the package: only the RUNPATH is wrong
    probs = _build_wheel_module().check_extension(build / "prog", build, [])
    assert probs == [f"RUNPATH entry not relative to $ORIGIN: {build}"]


def test_scipy_openblas32_is_a_build_requirement_only():
    meta = tomllib.loads((ROOT / "pyproject.toml").read_text())
    assert not any(d.startswith("scipy-openblas32") for d in meta["project"]["dependencies"])
    assert any(d.startswith("scipy-openblas32==") for d in meta["build-system"]["requires"])


def test_bundled_openblas_is_single_threaded_and_leaves_the_environment_alone():
    """With OPENBLAS_NUM_THREADS=4 set by the user, NumPy's OpenBLAS starts its threads,
    the import of helisim starts none, restores the variable and reports 1 thread."""
    code = (
        "import os, numpy\n"
        "n0 = len(os.listdir('/proc/self/task'))\n"
        "import helisim, helisim._openblas as o\n"
        "n1 = len(os.listdir('/proc/self/task'))\n"
        "print(n0, n1, o.num_threads(), os.environ['OPENBLAS_NUM_THREADS'])\n")
    env = {**os.environ, "OPENBLAS_NUM_THREADS": "4"}
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True,
                         env=env, cwd=ROOT.parent).stdout.split()
    n0, n1, nthreads, var = int(out[0]), int(out[1]), int(out[2]), out[3]
    assert n1 == n0, f"importing helisim started {n1 - n0} threads"
    assert nthreads == 1
    assert var == "4"


def test_import_from_the_source_tree_says_what_to_do():
    """Importing from a clone without the built extension: one line naming the fix,
    not Python's misleading 'circular import'."""
    if list((ROOT / "helisim").glob("_core*.so")) or Path(helisim.__file__).parent == ROOT / "helisim":
        pytest.skip("helisim is built in (or installed editable from) this source tree")
    proc = subprocess.run([sys.executable, "-c", "import helisim"], cwd=ROOT,
                          capture_output=True, text=True)
    assert proc.returncode != 0
    last = proc.stderr.strip().splitlines()[-1]
    assert last.startswith("ImportError: helisim's C extension (helisim._core) is not built")
    assert "source tree" in last and "pip install" in last
    assert "circular" not in proc.stderr


@pytest.mark.slow
def test_wheel_script_builds_a_reproducible_self_contained_manylinux_wheel(tmp_path):
    """tools/build_wheel.py: two builds with the same hash, a manylinux tag, and the
    main job from a fresh venv in another folder without scipy-openblas32."""
    proc = subprocess.run([sys.executable, str(ROOT / "tools" / "build_wheel.py"),
                           "--out", str(tmp_path)], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stdout[-4000:] + proc.stderr[-4000:]
    assert "reproducible (SOURCE_DATE_EPOCH=" in proc.stdout
    assert "smoke test passed" in proc.stdout
    (wheel,) = tmp_path.glob("helisim-*.whl")
    assert "manylinux_" in wheel.name


@pytest.mark.slow
def test_editable_install_with_no_build_isolation(tmp_path):
    """The README's developer setup: build requirements first, then
    pip install --no-build-isolation -e . (on a copy of the tracked files)."""
    if shutil.which("git") is None or not (ROOT / ".git").exists():
        pytest.skip("needs a git clone to copy the tracked files")
    files = subprocess.run(["git", "ls-files", "-co", "--exclude-standard"], cwd=ROOT,
                           capture_output=True, text=True, check=True).stdout.splitlines()
    src = tmp_path / "src"
    for f in files:
        if (ROOT / f).is_file():
            (src / f).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(ROOT / f, src / f)
    subprocess.run([sys.executable, "-m", "venv", tmp_path / "venv"], check=True)
    py = tmp_path / "venv" / "bin" / "python"
    reqs = tomllib.loads((src / "pyproject.toml").read_text())["build-system"]["requires"]
    env = {**os.environ, "PATH": f"{tmp_path / 'venv' / 'bin'}:{os.environ['PATH']}"}
    subprocess.run([py, "-m", "pip", "install", "-q", *reqs], check=True, env=env)
    proc = subprocess.run([py, "-m", "pip", "install", "-q", "--no-build-isolation", "-e", str(src)],
                          capture_output=True, text=True, env=env)
    assert proc.returncode == 0, proc.stderr[-4000:]
    code = "import helisim; t = helisim.Helicopter().trim(); print(helisim.__file__, t.converged)"
    out = subprocess.run([py, "-c", code], cwd=tmp_path, capture_output=True, text=True, env=env)
    assert out.returncode == 0, out.stderr[-4000:]
    path, ok = out.stdout.split()
    assert Path(path).is_relative_to(src)  # imported from the editable source tree
    assert ok == "True"


@pytest.mark.slow
def test_system_lapacke_build_option(tmp_path):
    """-Dlapacke=system: a wheel linked to the system LAPACKE (no bundled copy) that trims."""
    if shutil.which("pkg-config") is None or subprocess.run(
            ["pkg-config", "--exists", "lapacke"]).returncode != 0:
        pytest.skip("no system LAPACKE found by pkg-config (Debian: apt-get install liblapacke-dev)")
    proc = subprocess.run([sys.executable, "-m", "pip", "wheel", "-q", "--no-deps", "-w", tmp_path,
                           "-Csetup-args=-Dlapacke=system", ROOT], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr[-4000:]
    (wheel,) = tmp_path.glob("helisim-*.whl")
    shutil.unpack_archive(wheel, tmp_path / "site", format="zip")
    pkg = tmp_path / "site" / "helisim"
    assert not list(pkg.glob("libscipy_openblas*"))
    (ext,) = pkg.glob("_core*.so")
    dyn = subprocess.run(["readelf", "-d", ext], capture_output=True, text=True, check=True).stdout
    assert "liblapacke" in dyn and "scipy_openblas" not in dyn
    code = ("import helisim, helisim._openblas as o; assert o.library_path() is None; "
            "print(helisim.Helicopter().trim().converged)")
    out = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True, text=True,
                         env={**os.environ, "PYTHONPATH": str(tmp_path / "site")})
    assert out.returncode == 0, out.stderr[-4000:]
    assert out.stdout.strip() == "True"


def test_installed_metadata():
    """The installed distribution: Python >= 3.11 (tomllib), MIT license file,
    classifiers, and no run-time scipy-openblas32."""
    from importlib.metadata import distribution

    meta = distribution("helisim").metadata
    assert meta["Requires-Python"] == ">=3.11"
    assert meta["License-Expression"] == "MIT"
    assert "Typing :: Typed" in meta.get_all("Classifier")
    assert not any("scipy-openblas32" in r and "extra ==" not in r
                   for r in meta.get_all("Requires-Dist"))
    files = [str(f) for f in distribution("helisim").files]
    assert any(f.endswith("licenses/LICENSE") or f.endswith("/LICENSE") for f in files), files[:20]
    assert "MIT License" in (ROOT / "LICENSE").read_text()


def test_citation_file_names_the_paper():
    yaml = pytest.importorskip("yaml", reason="PyYAML (a dependency of the docs stack) reads CITATION.cff")
    cff = yaml.safe_load((ROOT / "CITATION.cff").read_text())
    assert cff["cff-version"] == "1.2.0" and cff["license"] == "MIT"
    paper = cff["preferred-citation"]
    assert paper["title"] == "A Flight Dynamics Model for a Small-Scale Flybarless Helicopter"
    assert paper["authors"][0]["family-names"] == "Taamallah"
    assert "NLR" in paper["institution"]["name"]
