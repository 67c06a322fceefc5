"""The curated mutation list of tools/mutate.py stays applicable to the code.

Every mutation's ``find`` text must occur exactly once in its file and its
test selection must exist, so that a refactoring which silently disables a
mutation (the bug could no longer be planted) fails here and the list is
re-anchored.  The mutation run itself (``python tools/mutate.py``, about
half an hour) is run by hand; its last table is in the README.
"""
from __future__ import annotations

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def test_every_mutation_still_applies():
    r = subprocess.run([sys.executable, str(ROOT / "tools" / "mutate.py"), "--check"],
                       capture_output=True, text=True, cwd=ROOT)
    assert r.returncode == 0, r.stderr
    n = int(r.stdout.split()[0])
    assert n >= 30, f"the issue asks for at least 30 curated mutations, the list has {n}"
