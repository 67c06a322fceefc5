"""Shared fixtures.  tests/ is put on sys.path so that tests can import cbuild."""
from __future__ import annotations

import sys
from pathlib import Path

import pytest

TESTS = Path(__file__).resolve().parent
sys.path.insert(0, str(TESTS))

#: The public reference data shipped inside the package (helisim/data/reference, copied
#: from ../shared/reference by tools/sync_reference_data.py), so every clone has it.
REFERENCE = TESTS.parent / "helisim" / "data" / "reference"


@pytest.fixture(scope="session")
def reference_dir() -> Path:
    """The reference-data folder shipped in the package (never skips: it is in every clone)."""
    from helisim import data

    folder = data.reference_path("SOURCES.md").parent
    assert folder.is_dir(), folder
    return folder


@pytest.fixture(scope="session")
def heli():
    import helisim

    return helisim.Helicopter()


#: Components off that make the model a rigid body alone (no rotor, fuselage, tails).
RIGID_BODY_ONLY = __import__("helisim").Helicopter.RIGID_BODY_ONLY


@pytest.fixture(scope="session")
def rigid():
    """The T-REX as a rigid body alone (rotor components off)."""
    import helisim

    return helisim.Helicopter(components=RIGID_BODY_ONLY)
