"""Build the helisim wheel, repair it to a manylinux tag, check it is reproducible,
and install it in a fresh virtual environment elsewhere to run the main job.

    python tools/build_wheel.py [--out dist] [--once] [--no-smoke]

Steps (each one fails loudly):

1. A tools venv (in a temporary folder) gets ``auditwheel`` and ``patchelf``
   from PyPI; ``pip wheel`` builds the wheel with build isolation (the build
   requirements of pyproject.toml, scipy-openblas32 included), with
   ``SOURCE_DATE_EPOCH`` set (the last commit's time, or $SOURCE_DATE_EPOCH).
2. ``auditwheel repair`` vendors the bundled OpenBLAS into ``helisim.libs/``
   and retags the wheel ``manylinux_*``.
3. Unless ``--once``: steps 1-2 again in new folders; the two repaired wheels
   must have the same SHA-256.
4. Unless ``--no-smoke``: a fresh venv in another temporary folder installs
   the wheel (dependencies from PyPI), checks that ``scipy-openblas32`` is NOT
   installed, checks the extension (:func:`check_extension`: ``ldd`` resolves
   only to system libraries and the package's own copy, no RUNPATH or string
   naming a build folder), and runs the main job ``helisim simulate --plot``
   from that folder.

The repaired wheel is copied to ``--out`` (default ``dist/``).
"""
from __future__ import annotations

import argparse
import hashlib
import os
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
TOOLS = ["auditwheel==6.8.2", "patchelf==0.19.3.0"]
SYSTEM_DIRS = ("/lib/", "/lib64/", "/usr/lib/", "/usr/lib64/")


def run(cmd: list[str], **kw) -> subprocess.CompletedProcess:
    print("+", " ".join(str(c) for c in cmd), flush=True)
    return subprocess.run([str(c) for c in cmd], check=True, **kw)


def sha256(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def source_date_epoch() -> str:
    if os.environ.get("SOURCE_DATE_EPOCH"):
        return os.environ["SOURCE_DATE_EPOCH"]
    try:
        out = subprocess.run(["git", "log", "-1", "--format=%ct"], cwd=ROOT, check=True,
                             capture_output=True, text=True).stdout.strip()
        if out:
            return out
    except (OSError, subprocess.CalledProcessError):
        pass
    return "1767225600"  # 2026-01-01T00:00:00Z, for a tree without git history


def venv(path: Path) -> Path:
    run([sys.executable, "-m", "venv", path])
    return path / "bin"


def build_once(work: Path, tools_bin: Path, epoch: str) -> Path:
    raw, fixed = work / "raw", work / "repaired"
    env = {**os.environ, "SOURCE_DATE_EPOCH": epoch, "PATH": f"{tools_bin}:{os.environ['PATH']}"}
    run([tools_bin / "python", "-m", "pip", "wheel", "--no-deps", "-w", raw, ROOT], env=env)
    (wheel,) = raw.glob("helisim-*.whl")
    run([tools_bin / "auditwheel", "repair", "-w", fixed, wheel], env=env)
    (out,) = fixed.glob("helisim-*.whl")
    if "manylinux" not in out.name:
        raise SystemExit(f"auditwheel did not give a manylinux tag: {out.name}")
    return out


def check_extension(ext: Path, package_root: Path, forbidden: list[str]) -> list[str]:
    """Problems with the installed extension ``ext`` (empty when none).

    ``ldd`` must resolve every library either in a system folder or inside
    ``package_root`` (the installed ``helisim`` or its ``helisim.libs``), none to
    a ``scipy_openblas32`` package; RUNPATH may only hold ``$ORIGIN``-relative
    entries; no string of the binary may name one of ``forbidden`` (build folders).
    """
    problems = []
    ldd = subprocess.run(["ldd", str(ext)], capture_output=True, text=True, check=True).stdout
    for line in ldd.splitlines():
        line = line.strip()
        if "=>" not in line:
            continue
        name, target = (s.strip() for s in line.split("=>", 1))
        path = target.split(" (")[0].strip()
        if path == "not found" or not path.startswith("/"):
            if name.startswith("linux-vdso"):
                continue
            problems.append(f"ldd: {name} not found")
        elif "scipy_openblas32" in path:
            problems.append(f"ldd: {name} resolves to the scipy-openblas32 wheel: {path}")
        elif not (path.startswith(SYSTEM_DIRS) or path.startswith(str(package_root))):
            problems.append(f"ldd: {name} resolves outside the system and the package: {path}")
    dyn = subprocess.run(["readelf", "-d", str(ext)], capture_output=True, text=True, check=True).stdout
    for m in re.finditer(r"\((?:RUNPATH|RPATH)\)\s+Library r(?:un)?path: \[(.*)\]", dyn):
        for entry in m.group(1).split(":"):
            if not entry.startswith("$ORIGIN"):
                problems.append(f"RUNPATH entry not relative to $ORIGIN: {entry}")
    data = ext.read_bytes()
    for f in forbidden:
        if f and f.encode() in data:
            problems.append(f"the binary contains the build path {f!r}")
    return problems


def smoke(wheel: Path, work: Path) -> None:
    bin_ = venv(work / "venv")
    run([bin_ / "python", "-m", "pip", "install", "-q", wheel])
    shown = subprocess.run([bin_ / "python", "-m", "pip", "show", "scipy-openblas32"],
                           capture_output=True, text=True)
    if shown.returncode == 0:
        raise SystemExit("scipy-openblas32 was installed with the wheel; it must be build-only")
    code = ("import helisim, helisim._core as c, helisim._openblas as o, pathlib; "
            "print(c.__file__); print(o.library_path()); print(o.num_threads())")
    out = subprocess.run([bin_ / "python", "-c", code], cwd=work, capture_output=True, text=True,
                         check=True).stdout.split()
    ext, lib, nthreads = Path(out[0]), out[1], out[2]
    print(f"extension {ext}\nbundled OpenBLAS {lib} ({nthreads} thread)")
    if nthreads != "1":
        raise SystemExit(f"bundled OpenBLAS uses {nthreads} threads, expected 1")
    site = ext.parent.parent
    problems = check_extension(ext, site / "helisim", [str(ROOT), "/tmp/pip-", "pip-build-env"])
    if lib == "None" or not Path(lib).is_relative_to(site):
        problems.append(f"no bundled OpenBLAS inside the installed package (got {lib})")
    if problems:
        raise SystemExit("extension check failed:\n  " + "\n  ".join(problems))
    run([bin_ / "helisim", "simulate", "--plot", "trex_simulation.png"], cwd=work)
    png = work / "trex_simulation.png"
    if not png.exists() or png.stat().st_size < 10_000:
        raise SystemExit("the main job did not write its plot")
    print(f"smoke test passed: {png} ({png.stat().st_size} bytes)")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=ROOT / "dist", help="folder for the repaired wheel")
    ap.add_argument("--once", action="store_true", help="build once (skip the reproducibility check)")
    ap.add_argument("--no-smoke", action="store_true", help="skip the install and smoke test")
    args = ap.parse_args(argv)
    epoch = source_date_epoch()
    with tempfile.TemporaryDirectory(prefix="helisim-wheel-") as tmp:
        tmp = Path(tmp)
        tools_bin = venv(tmp / "tools")
        run([tools_bin / "python", "-m", "pip", "install", "-q", *TOOLS])
        first = build_once(tmp / "b1", tools_bin, epoch)
        print(f"built {first.name}  sha256 {sha256(first)}")
        if not args.once:
            second = build_once(tmp / "b2", tools_bin, epoch)
            print(f"rebuilt {second.name}  sha256 {sha256(second)}")
            if second.name != first.name or sha256(first) != sha256(second):
                raise SystemExit("the wheel is not reproducible: two builds differ")
            print(f"reproducible (SOURCE_DATE_EPOCH={epoch})")
        args.out.mkdir(parents=True, exist_ok=True)
        dest = args.out / first.name
        shutil.copyfile(first, dest)
        print(f"wheel: {dest}")
        if not args.no_smoke:
            with tempfile.TemporaryDirectory(prefix="helisim-smoke-") as s:
                smoke(dest, Path(s))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
