"""The command line: every subcommand on the built-in models, CSV/JSON output, one-line errors (exit 2)."""
from __future__ import annotations

import csv
import json
import subprocess
import sys

import pytest

import helisim as hs
from helisim import cli


def run(*args, cwd):
    """The installed helisim as a program (cwd outside the source tree)."""
    return subprocess.run([sys.executable, "-m", "helisim", *args], capture_output=True, text=True, cwd=cwd)


def test_version(tmp_path):
    p = run("--version", cwd=tmp_path)
    assert p.returncode == 0 and p.stdout.strip() == f"helisim {hs.__version__}"


@pytest.mark.parametrize("model", ["trex", "bo105"])
def test_trim_csv_and_json(model, tmp_path, capsys):
    assert cli.main(["trim", "--model", model, "--V-N", "5", "--output", str(tmp_path / "t.csv")]) == 0
    rows = list(csv.DictReader(open(tmp_path / "t.csv")))
    assert len(rows) == 1 and float(rows[0]["V_N"]) == 5.0
    ref = hs.bo105.helicopter() if model == "bo105" else hs.Helicopter()
    tr = ref.trim(V_N=5.0)
    assert float(rows[0]["theta_0_deg"]) == pytest.approx(tr.theta_0 * 180 / 3.141592653589793, rel=1e-9)
    assert cli.main(["trim", "--model", model, "--output", str(tmp_path / "t.json")]) == 0
    d = json.loads((tmp_path / "t.json").read_text())
    assert d["rows"][0]["iterations"] >= 1 and "model" in d


def test_sweep_and_linearize(tmp_path, capsys):
    assert cli.main(["sweep", "--axis", "V_N", "--start", "0", "--stop", "4", "--step", "2",
                     "--output", str(tmp_path / "s.json"), "--plot", str(tmp_path / "s.png")]) == 0
    d = json.loads((tmp_path / "s.json").read_text())
    assert [r["V_N"] for r in d["rows"]] == [0.0, 2.0, 4.0]
    assert (tmp_path / "s.png").stat().st_size > 10_000
    assert cli.main(["linearize", "--model", "bo105", "--output", str(tmp_path / "l.json")]) == 0
    d = json.loads((tmp_path / "l.json").read_text())
    assert len(d["A"]) == 9 and len(d["B"][0]) == 4 and d["rows"]
    assert "modes" in capsys.readouterr().out


def test_validate_bo105(tmp_path, capsys):
    png, js = tmp_path / "v.png", tmp_path / "v.json"
    assert cli.main(["validate", "bo105", "--plot", str(png), "--output", str(js)]) == 0
    out = capsys.readouterr().out
    assert "theta0_collective" in out and "max |dev|" in out
    d = json.loads(js.read_text())
    assert {r["channel"] for r in d["rows"]} == set(hs.bo105.TRIM_CHANNELS)
    assert png.stat().st_size > 10_000


@pytest.mark.parametrize("args, text", [
    (["trim", "--V-N", "abc"], "invalid float value"),
    (["trim", "--params", "/no/such/file.json"], "parameter file not found"),
    (["simulate", "--params", "/no/such/file.json"], "parameter file not found"),
    (["bogus"], "invalid choice"),
    (["trim", "--output", "x.txt"], "must end in .csv or .json"),
    (["sweep", "--step", "0"], "--step must be > 0"),
    (["validate", "lynx"], "invalid choice"),
    (["trim", "--model", "lynx"], "invalid choice"),
    ([], "required"),
])
def test_bad_arguments_exit_2_with_one_line(args, text, tmp_path):
    p = run(*args, cwd=tmp_path)
    assert p.returncode == 2, p.stdout + p.stderr
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("helisim: error:") and text in lines[0], p.stderr
