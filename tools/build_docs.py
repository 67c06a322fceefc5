"""Build the documentation site (Sphinx, numpydoc, myst-nb) with warnings as errors.

    python tools/build_docs.py [--out docs/_build/html]

Documents the *installed* helisim (Sphinx runs from a folder outside the source
tree), generates the C API page from csrc/include/helisim.h and executes the
notebooks (docs/conf.py).  Needs the docs extra: pip install ".[docs]".
Exit status: Sphinx's (non-zero on any warning).
"""
from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=ROOT / "docs" / "_build" / "html")
    args = ap.parse_args(argv)
    out = args.out.resolve()
    with tempfile.TemporaryDirectory(prefix="helisim-docs-") as cwd:
        cmd = [sys.executable, "-m", "sphinx", "-W", "--keep-going", "-b", "html",
               "-d", str(Path(cwd) / "doctrees"), str(ROOT / "docs"), str(out)]
        print("+", " ".join(cmd), flush=True)
        rc = subprocess.call(cmd, cwd=cwd)
    if rc == 0:
        print(f"documentation: {out / 'index.html'}")
    return rc


if __name__ == "__main__":
    raise SystemExit(main())
