"""The reference data ship inside the package (helisim/data/reference) and are read through it.

The developers keep the public reference data beside the repository (../shared/reference);
tools/sync_reference_data.py copies them into the package with a SHA256SUMS manifest.  These
tests hold in any clone: none needs ../shared.
"""
from __future__ import annotations

import hashlib
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import helisim
from helisim import data

ROOT = Path(__file__).resolve().parents[1]
TOOL = ROOT / "tools" / "sync_reference_data.py"
SHARED = ROOT.parent / "shared" / "reference"

EXPECTED = {"SOURCES.md", "bo105_flighttest_trim_padfield.csv", "bo105_fuselage_heroes_largeangle.csv",
            "bo105_fuselage_padfield_smallangle_poly.csv", "bo105_params_padfield.csv",
            "naca0015_sheldahl_klimas_Re160k.csv", "naca0015_sheldahl_klimas_Re360k.csv",
            "naca0015_sheldahl_klimas_Re700k.csv", "naca0015_sheldahl_klimas_allRe.csv"}


def test_files_ship_in_the_installed_package():
    assert set(data.reference_files()) == EXPECTED
    pkg = Path(helisim.__file__).resolve().parent
    for name in EXPECTED:
        p = data.reference_path(name).resolve()
        assert pkg in p.parents, f"{p} is not inside the installed package {pkg}"


def test_shipped_files_match_their_manifest():
    folder = data.reference_path("SOURCES.md").parent
    lines = (folder / "SHA256SUMS").read_text(encoding="utf-8").splitlines()
    sums = dict(reversed(line.split("  ", 1)) for line in lines)
    assert set(sums) == EXPECTED
    for name, digest in sums.items():
        assert hashlib.sha256((folder / name).read_bytes()).hexdigest() == digest, name


def test_package_copy_is_current_with_the_workspace():
    """In the developers' workspace: the package copy equals ../shared/reference.
    In a plain clone (no ../shared): the tool says so and exits 2 (the manifest test
    above then guards the copy)."""
    proc = subprocess.run([sys.executable, str(TOOL), "--check"], capture_output=True, text=True)
    if SHARED.is_dir():
        assert proc.returncode == 0, proc.stdout + proc.stderr
    else:
        assert proc.returncode == 2 and "source folder not found" in proc.stderr


def test_sync_check_detects_a_changed_copy(tmp_path):
    src = tmp_path / "src"
    shutil.copytree(data.reference_path("SOURCES.md").parent, src)
    dst = tmp_path / "dst"
    assert subprocess.run([sys.executable, str(TOOL), "--source", str(src), "--target", str(dst)],
                          capture_output=True).returncode == 0
    ok = subprocess.run([sys.executable, str(TOOL), "--check", "--source", str(src), "--target", str(dst)],
                        capture_output=True, text=True)
    assert ok.returncode == 0, ok.stderr
    f = dst / "bo105_flighttest_trim_padfield.csv"
    f.write_text(f.read_text().replace("2.71375", "2.71376"))
    bad = subprocess.run([sys.executable, str(TOOL), "--check", "--source", str(src), "--target", str(dst)],
                         capture_output=True, text=True)
    assert bad.returncode == 1 and "bo105_flighttest_trim_padfield.csv" in bad.stderr


def test_reference_dir_fixture_is_the_package_copy(reference_dir):
    assert reference_dir == data.reference_path("SOURCES.md").parent


def test_flight_test_channels():
    ft = data.bo105_flight_test()
    assert set(ft) == {"Theta_fuselage_pitch", "theta0_collective", "theta1s_long_cyclic",
                       "theta1c_lat_cyclic", "theta0tr_tail_collective", "power_total"}
    assert ft["power_total"].unit == "kW" and ft["theta0_collective"].unit == "deg"
    # first collective point, hover: 14.2571 deg at 0.1 kn (file line 17)
    c = ft["theta0_collective"]
    assert c.airspeed_kn[0] == 0.1 and c.value[0] == 14.2571
    assert sum(len(ch.value) for ch in ft.values()) == 71
    for ch in ft.values():
        assert np.all(np.diff(ch.airspeed_kn) > 0), ch.quantity


def test_params_table_rows():
    t = data.bo105_params_table()
    assert t["main_rotor_number_of_blades"].value == 4
    assert t["main_rotor_flap_hinge_spring"].value == 113330
    assert np.isnan(t["main_rotor_tip_loss_factor"].value)   # 'NA' in the source
    assert t["aircraft_mass"].line > 4


# ------------------------------------------------------------- loader errors
def _write(tmp_path, text, name="ref.csv"):
    p = tmp_path / name
    p.write_text(text)
    return p


def test_read_csv_names_file_line_row_and_column(tmp_path):
    p = _write(tmp_path, "# a comment\nspeed,value\n1,2\n3,x\n")
    with pytest.raises(data.ReferenceDataError) as e:
        data.read_csv(p, numeric=("speed", "value"))
    msg = str(e.value)
    assert str(p) in msg and "line 4" in msg and "data row 2" in msg and "column 'value'" in msg
    assert "'x'" in msg


def test_read_csv_errors(tmp_path):
    with pytest.raises(data.ReferenceDataError, match="not found"):
        data.read_csv(tmp_path / "nope.csv")
    p = _write(tmp_path, "a,b\n1,2\n")
    with pytest.raises(data.ReferenceDataError, match="missing column 'c'"):
        data.read_csv(p, numeric=("c",))
    p = _write(tmp_path, "a,b\n1,2,3\n")
    with pytest.raises(data.ReferenceDataError, match=r"line 2 \(data row 1\): 3 fields, expected 2"):
        data.read_csv(p)
    p = _write(tmp_path, "# only comments\n")
    with pytest.raises(data.ReferenceDataError, match="no header"):
        data.read_csv(p)
    p = _write(tmp_path, "a,b\n")
    with pytest.raises(data.ReferenceDataError, match="no data rows"):
        data.read_csv(p)
    p = _write(tmp_path, "a,b\n1,inf\n")
    with pytest.raises(data.ReferenceDataError, match="not a finite number"):
        data.read_csv(p, numeric=("b",))
    with pytest.raises(data.ReferenceDataError, match="bare file name"):
        data.reference_path("../x.csv")
    with pytest.raises(data.ReferenceDataError, match="no shipped reference file"):
        data.reference_path("x.csv")


def test_read_csv_quoted_fields_and_na(tmp_path):
    p = _write(tmp_path, 'q,value,note\nm,NA,"a, b"\nn,2,c\n')
    t = data.read_csv(p, numeric=("value",), allow_na=True)
    assert t["note"] == ("a, b", "c") and np.isnan(t["value"][0]) and t["value"][1] == 2.0
    assert t.where(1, "value").endswith("line 3 (data row 2, column 'value')")


def test_a_clone_without_shared_skips_nothing_for_lack_of_data(tmp_path):
    """Copy the repository (no .git, .venv or build outputs) to a folder with no
    ../shared beside it and run the tests that read reference data there: they pass
    and skip nothing."""
    clone = tmp_path / "clone" / "helisim-repo"
    ignore = shutil.ignore_patterns(".git", ".venv", "build", "__pycache__", "*.so", ".pytest_cache")
    shutil.copytree(ROOT, clone, ignore=ignore)
    assert not (clone.parent / "shared").exists()
    pytest_exe = Path(sys.executable).with_name("pytest")
    files = ["tests/test_reference_data.py::test_shipped_files_match_their_manifest",
             "tests/test_reference_data.py::test_package_copy_is_current_with_the_workspace",
             "tests/test_airfoil.py", "tests/test_fuselage.py"]
    proc = subprocess.run([str(pytest_exe), "-q", "-rs", "-p", "no:randomly", "-p", "no:cacheprovider",
                           "-o", "addopts=", *files], capture_output=True, text=True, cwd=clone)
    out = proc.stdout + proc.stderr
    assert proc.returncode == 0, out[-3000:]
    assert "skipped" not in out.lower() and "SKIP" not in out, out[-3000:]
