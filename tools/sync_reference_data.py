#!/usr/bin/env python3
"""Copy the shared reference data into the package: ../shared/reference -> helisim/data/reference.

The developers' workspace keeps the public reference data (Sheldahl & Klimas NACA 0015,
Padfield's Bo-105 data as transcribed by HEROES; provenance in SOURCES.md) beside the
repository.  Users get the package only, so the data that tests and users compare against
ship inside it, byte for byte, with SOURCES.md and a SHA256SUMS manifest (checked by
tests/test_reference_data.py in every clone).

Usage:
    python tools/sync_reference_data.py                 # copy and rewrite SHA256SUMS
    python tools/sync_reference_data.py --check         # exit 1 if the package copy differs
    python tools/sync_reference_data.py --source DIR    # another source folder

Exit status 2 when the source folder is missing.
"""
from __future__ import annotations

import argparse
import hashlib
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
SOURCE = REPO.parent / "shared" / "reference"
TARGET = REPO / "helisim" / "data" / "reference"
MANIFEST = "SHA256SUMS"
#: What ships: the data tables and their provenance (MODEL_NOTES.md is about equations, not data).
PATTERNS = ("*.csv", "SOURCES.md")


def data_files(folder: Path) -> list[Path]:
    out = set()
    for pat in PATTERNS:
        out.update(folder.glob(pat))
    return sorted(out)


def manifest_text(folder: Path) -> str:
    lines = [f"{hashlib.sha256(p.read_bytes()).hexdigest()}  {p.name}" for p in data_files(folder)]
    return "\n".join(lines) + "\n"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--source", type=Path, default=SOURCE, help=f"source folder (default {SOURCE})")
    ap.add_argument("--target", type=Path, default=TARGET, help=f"package folder (default {TARGET})")
    ap.add_argument("--check", action="store_true", help="compare only; exit 1 if anything differs")
    args = ap.parse_args(argv)
    if not args.source.is_dir():
        print(f"sync_reference_data: source folder not found: {args.source}", file=sys.stderr)
        return 2
    src = {p.name: p.read_bytes() for p in data_files(args.source)}
    if args.check:
        dst = {p.name: p.read_bytes() for p in data_files(args.target)} if args.target.is_dir() else {}
        bad = sorted(n for n in set(src) | set(dst) if src.get(n) != dst.get(n))
        man = args.target / MANIFEST
        if not man.is_file() or man.read_text(encoding="utf-8") != manifest_text(args.source):
            bad.append(MANIFEST)
        if bad:
            print(f"sync_reference_data: {args.target} differs from {args.source} in: {', '.join(bad)}; "
                  "run tools/sync_reference_data.py", file=sys.stderr)
            return 1
        print(f"sync_reference_data: {args.target} is current")
        return 0
    args.target.mkdir(parents=True, exist_ok=True)
    for old in data_files(args.target):
        if old.name not in src:
            old.unlink()
    for name, data in src.items():
        (args.target / name).write_bytes(data)
    (args.target / MANIFEST).write_text(manifest_text(args.source), encoding="utf-8", newline="\n")
    print(f"sync_reference_data: wrote {len(src)} files and {MANIFEST} to {args.target}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
