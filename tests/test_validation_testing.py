"""helisim.validation metrics and the helisim.testing assertions and pytest plugin."""
from __future__ import annotations

import subprocess
import sys
import textwrap

import numpy as np
import pytest

import helisim as hs
from helisim import testing, validation


# ----------------------------------------------------------------------- VAF
def test_vaf_known_cases():
    rng = np.random.default_rng(0)
    x = rng.normal(size=20000)
    assert validation.vaf(x, x) == 100.0                      # identical: 100 %
    # independent noise of the same variance: 1 - var(x - n)/var(x) = 1 - 2 -> floored at 0
    assert validation.vaf(x, rng.normal(size=x.size)) == 0.0
    # independent noise of variance s^2: VAF = 100 (1 - s^2); 20000 samples: the variance
    # estimates scatter by ~sqrt(2/n) = 1 %, so 1.5 points of VAF
    n = 0.5 * rng.normal(size=x.size)
    assert validation.vaf(x, x + n) == pytest.approx(75.0, abs=1.5)
    # a scaled signal k x: 100 (1 - (1 - k)^2), exactly (to rounding)
    for k in (0.5, 0.9, 1.2, 1.8):
        assert validation.vaf(x, k * x) == pytest.approx(100 * (1 - (1 - k) ** 2), rel=1e-12)
    assert validation.vaf(x, 3.0 * x) == 0.0                   # 1 - 4 < 0: the paper's floor


def test_resample_and_align():
    t = np.linspace(0, 1, 11)
    np.testing.assert_allclose(validation.resample(t, 2 * t, [0.05, 0.5]), [0.1, 1.0])
    with pytest.raises(ValueError, match="no extrapolation"):
        validation.resample(t, t, [1.5])
    with pytest.raises(ValueError, match="strictly increasing"):
        validation.resample(t[::-1], t, [0.5])
    a = {"p": (t, np.sin(t))}
    b = {"p": (np.linspace(0.2, 1.4, 25), np.sin(np.linspace(0.2, 1.4, 25)))}
    tg, ya, yb = validation.align(a, b, ["p"])
    assert tg[0] == pytest.approx(0.2) and tg[-1] <= 1.0 + 1e-12
    assert validation.vaf_table(a, b, ["p"])["p"] > 99.9       # the same sine: linear-interp error only
    with pytest.raises(ValueError, match="do not overlap"):
        validation.align(a, {"p": (t + 5, t)}, ["p"])


# ------------------------------------------------------------- trim tables
def _synthetic():
    """Model curves and a reference with known deviations: collective +0.5 deg at every
    point, cyclic -1 at one point and 0 elsewhere, power +5 % everywhere."""
    x = np.linspace(0, 100, 11)
    model = {"theta_0": (x, 10 + 0.01 * x), "theta_1s": (x, -0.02 * x), "power": (x, 200 + x)}
    xr = np.array([5.0, 35.0, 65.0, 95.0])
    ref = {"theta_0": (xr, 10 + 0.01 * xr - 0.5),
           "theta_1s": (xr, -0.02 * xr + np.array([0, 1.0, 0, 0])),
           "power": (xr, (200 + xr) / 1.05)}
    return model, ref


def test_trim_deviations_on_a_synthetic_reference():
    model, ref = _synthetic()
    c = validation.trim_deviations(model, ref, ranges={"theta_0": 20.0, "theta_1s": 10.0},
                                   relative=("power",))
    assert c["theta_0"].max_abs == pytest.approx(0.5) and c["theta_0"].rms == pytest.approx(0.5)
    assert c["theta_0"].max_pct == pytest.approx(2.5)
    assert c["theta_1s"].max_abs == pytest.approx(1.0) and c["theta_1s"].rms == pytest.approx(0.5)
    assert c["theta_1s"].max_pct == pytest.approx(10.0)
    assert c["power"].max_pct == pytest.approx(5.0) and c["power"].rms_pct == pytest.approx(5.0)
    np.testing.assert_allclose(c["theta_1s"].deviation, [0, -1, 0, 0], atol=1e-12)
    d = c.to_dict()
    assert d["theta_0"]["points"][0] == pytest.approx([5.0, 9.55, 10.05])
    with pytest.raises(ValueError, match="no extrapolation"):
        validation.trim_deviations(model, {"theta_0": ([150.0], [1.0])})
    with pytest.raises(ValueError, match="model has no channel 'x'"):
        validation.trim_deviations(model, {"x": ([1.0], [1.0])})


def test_assert_trim_close_passes_and_fails_with_the_table():
    model, ref = _synthetic()
    tol = {"theta_0": 0.6, "theta_1s": 1.1, "power": 6.0}
    c = testing.assert_trim_close(model, ref, tol, relative=("power",))
    assert c["theta_0"].max_abs == pytest.approx(0.5)
    with pytest.raises(AssertionError) as e:
        testing.assert_trim_close(model, ref, {**tol, "theta_1s": 0.9}, relative=("power",))
    msg = str(e.value)
    assert "theta_1s" in msg.splitlines()[0]
    rows = {line.split()[0]: line for line in msg.splitlines()[2:]}
    assert rows["theta_1s"].rstrip().endswith("FAIL") and rows["theta_0"].rstrip().endswith("ok")
    assert "max |dev|" in msg and "RMS" in msg
    with pytest.raises(ValueError, match="tol has no entry"):
        testing.assert_trim_close(model, ref, {"theta_0": 1.0})


def test_assert_vaf_passes_and_fails_with_the_table():
    t = np.linspace(0, 2, 201)
    ref = {"p": (t, np.sin(3 * t)), "q": (t, np.cos(2 * t))}
    sim = {"p": (t, 0.9 * np.sin(3 * t)), "q": (t, np.zeros_like(t) + 0.1 * np.cos(2 * t))}
    v = testing.assert_vaf(sim, ref, min_vaf={"p": 98.0, "q": 0.0})
    assert v["p"] == pytest.approx(99.0, rel=1e-9)
    with pytest.raises(AssertionError) as e:
        testing.assert_vaf(sim, ref, min_vaf=50.0)
    msg = str(e.value)
    assert "VAF below the minimum in q" in msg and "VAF [%]" in msg
    assert [ln for ln in msg.splitlines() if ln.startswith("q")][0].endswith("FAIL")


def test_assert_vaf_on_time_histories(rigid):
    x0 = rigid.initial_state(altitude=10.0, p=0.2)
    a = hs.simulate(rigid, x0, 0.3, moment=[0.01, 0, 0])
    b = hs.simulate(rigid, x0, 0.3, moment=[0.01, 0, 0], dt=rigid.dt_default / 2)
    v = testing.assert_vaf(b, a, 99.9, names=("p", "phi"))
    assert set(v) == {"p", "phi"}


def test_load_reference_csv_errors_name_file_column_and_row(tmp_path):
    p = tmp_path / "trim.csv"
    p.write_text("speed_kn,theta_0\n0,14\n10,oops\n")
    with pytest.raises(testing.ReferenceDataError) as e:
        testing.load_reference_csv(p, numeric=("speed_kn", "theta_0"))
    assert str(p) in str(e.value) and "column 'theta_0'" in str(e.value) and "data row 2" in str(e.value)
    t = testing.load_reference_csv("bo105_flighttest_trim_padfield.csv", numeric=("value",))
    assert len(t) == 71


def test_pytest_plugin_fixtures(tmp_path):
    test = tmp_path / "test_user.py"
    test.write_text(textwrap.dedent("""
        def test_vehicles(helisim_trex, helisim_bo105, helisim_trex_hover):
            assert helisim_trex.params.N_b == 2 and helisim_bo105.params.N_b == 4
            assert helisim_trex_hover.converged
    """))
    proc = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "helisim.testing", "-p", "no:cacheprovider",
                           "-o", "addopts=", str(test)], capture_output=True, text=True, cwd=tmp_path)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert "1 passed" in proc.stdout
