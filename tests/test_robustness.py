"""Robustness (issue 14): memory safety under threads, statuses that mean one thing, strict
arguments, no silent results, interruptible C, and the C API edges.

Every test here reproduced its problem on the code before the fix (see the issue); the C
checks are in tests/c/test_robust.c.
"""
from __future__ import annotations

import os
import re
import signal
import subprocess
import sys
import textwrap
import time

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import helisim as hs
from helisim import _core
from cbuild import ROOT, build, compiler, core_sources

U0 = np.zeros(4)
#: Working directory of child interpreters: not the repository root, whose helisim/
#: source folder (no compiled _core) would shadow the installed package.
CHILD_CWD = str(ROOT / "tests")


def run_py(code: str, timeout: float = 120.0) -> subprocess.CompletedProcess:
    """Run ``code`` in a fresh interpreter (a memory error there cannot take pytest down)."""
    return subprocess.run([sys.executable, "-c", textwrap.dedent(code)], capture_output=True, text=True,
                          timeout=timeout, cwd=CHILD_CWD)


# ------------------------------------------------------------------ 1. use after free
def test_reinit_while_another_thread_steps_is_refused():
    """Model.__init__ again while another thread is inside step (GIL released) used to free the
    C model under it (heap-use-after-free under ASan, a silently corrupted run otherwise).  Now
    re-initialisation is refused and the run is exactly the reference."""
    proc = run_py("""
        import threading, numpy as np
        from helisim import _core
        m = _core.Model()
        x0 = np.zeros(m.nx); x0[15] = 141.37; x0[12] = 0.05
        u = np.array([0.1, 0.0, 0.0, 0.0])
        ref = m.step(x0, u, None, 3000)
        out = {}
        th = threading.Thread(target=lambda: out.setdefault("x", m.step(x0, u, None, 3000)))
        th.start()
        refused = 0
        while th.is_alive():
            try:
                m.__init__({"N_b": 3})
            except TypeError as e:
                assert "already initialised" in str(e)
                refused += 1
        th.join()
        assert refused > 0 and np.array_equal(out["x"], ref) and m.nx == 30
        d = _core.Dryden(1)
        try:
            d.__init__(2)
        except TypeError as e:
            assert "already initialised" in str(e)
        else:
            raise AssertionError("Dryden re-init accepted")
        print("ok", refused)
    """)
    assert proc.returncode == 0 and proc.stdout.startswith("ok"), proc.stdout + proc.stderr


# ------------------------------------------------------------------ 2. integer overflow
def test_fuselage_size_check_does_not_wrap():
    """6 * n_alpha * n_beta = 2**64 + 32 wrapped to 32 in the old check, which then passed
    for a 32-value array and read the table far past its end."""
    proc = run_py("""
        import math, numpy as np
        from helisim import _core
        na, nb = 1684887088, 1824726041
        assert 6 * na * nb == 2**64 + 32
        fus = (na, -math.pi, 2 * math.pi / (na - 1), nb, -math.pi / 2, math.pi / (nb - 1), np.zeros(32))
        try:
            _core.Model(fuselage=fus)
        except ValueError as e:
            print("ValueError:", e)
    """)
    assert proc.returncode == 0, proc.stderr
    assert "fuselage table too large" in proc.stdout and "n_alpha = 1684887088" in proc.stdout


def test_counts_out_of_range_name_the_argument(heli):
    m = heli._model
    # was: OverflowError "signed integer is greater than maximum" naming no argument
    with pytest.raises(ValueError, match=r"argument 'settle_revs' must be an int in 1\.\.2147483647"):
        m.trim([0.0, 0.0, 0.0], settle_revs=2**31)
    with pytest.raises(ValueError, match=r"argument 'settle_revs' must be an int in 0\.\."):
        m.periodic_average(heli.initial_state(), U0, 2**40)
    with pytest.raises(ValueError, match=r"argument 'n' must be an int in 0\.\."):
        heli.step(heli.initial_state(), U0, n=2**70)
    with pytest.raises(ValueError, match=r"argument 'max_iter'"):
        heli.trim(max_iter=0)
    with pytest.raises(ValueError, match=r"argument 'k' must be an int"):
        m.blade_kinematics(heli.initial_state(), U0, 2**40)


# --------------------------------------------------- 3. errors that name the right thing
def test_rotor_spinning_down_through_zero_is_a_simulation_error():
    """Engine off from Omega = 10 rad/s with 0.1 rad collective: the rotor stops after
    2-3 s (3.03 s before the rotor-body inertia of issue 9, 2.38 s with it; the time is
    physics, not checked here beyond 1-5 s).  Was 'invalid argument' (the tail rotor's
    check of its Omega argument); now a SimulationError naming Omega."""
    # with the default envelope 10 rad/s is already below Omega_min = 0.2 Omega_nom
    with pytest.raises(hs.EnvelopeError, match="Omega = 10 rad/s is below the limit Omega_min"):
        hs.Helicopter(engine="off").step(hs.Helicopter().initial_state(altitude=100.0, Omega=10.0),
                                         [0.1, 0, 0, 0])
    # the domain check behind the envelope (whose advance-ratio limit the stopping rotor also crosses)
    heli = hs.Helicopter(engine="off", envelope={"Omega_min": -np.inf, "mu_max": np.inf})
    x = heli.initial_state(altitude=100.0, Omega=10.0)
    with pytest.raises(hs.SimulationError, match=r"step failed at t = [1-4]\.\d* s: .*'Omega' = [\d.e-]+ rad/s "
                                                 r"falls through 0"):
        heli.step(x, [0.1, 0, 0, 0], n=3000)
    x[hs.StateIndex.Omega] = -1.0
    for f in (heli.derivative, heli.loads):
        with pytest.raises(hs.SimulationError, match=r"'Omega' = -1 rad/s is below 0"):
            f(x, U0)


def test_singular_attitude_and_divergence_are_simulation_errors(heli, rigid):
    x = heli.initial_state()
    x[hs.StateIndex.theta] = np.pi / 2
    with pytest.raises(hs.SimulationError, match=r"'theta' = 1\.5708 rad is at the Euler-angle singularity"):
        heli.derivative(x, U0)
    # a trim far outside the model diverges: SimulationError naming the condition (was ValueError)
    with pytest.raises(hs.SimulationError, match=r"trim failed at V_ned = \(10000, 0, 0\) m/s: .*diverged"):
        heli._model.trim([1e4, 0.0, 0.0], max_iter=2)


def test_linsolve_names_its_arguments():
    # was "LAPACKE reported an illegal argument" for a NaN (LAPACKE's own NaN check)
    with pytest.raises(ValueError, match=r"arguments 'A' and 'b' must be finite"):
        _core.linsolve(np.array([[np.nan]]), np.array([1.0]))
    # was a silent [inf]
    with pytest.raises(ValueError, match=r"matrix 'A' is singular .*not finite"):
        _core.linsolve(np.array([[1e-300]]), np.array([1e300]))


#: Bad-input classes of the Python API and what each gets: (call, exception, message).
#: Each was an unclear error (AttributeError, NumPy's isfinite error, an OverflowError
#: naming no argument) or a silent coercion before issue 14.
def _bad_inputs():
    heli = hs.Helicopter()
    m = heli._model
    x = heli.initial_state()
    d = hs.Dryden(1)
    return [
        (lambda: hs.Helicopter(components=["rotor_aero"]), TypeError, r"components must be a dict"),
        (lambda: _core.Model({"N_b": 2**70}), ValueError, r"parameter 'N_b' is out of range"),
        (lambda: _core.Model({"mass": 10**400}), ValueError, r"parameter 'mass' must be finite"),
        (lambda: _core.Model(components=2.5), TypeError, r"argument 'components' must be an int"),
        (lambda: _core.Model(components=True), TypeError, r"argument 'components' must be an int"),
        (lambda: _core.Model(inflow="dynamic"), TypeError, r"argument 'inflow' must be an int"),
        (lambda: _core.Model(airfoil=[1, 2]), TypeError, r"argument 'airfoil' must be a tuple"),
        (lambda: _core.Model(fuselage=(2.5, 0, 0, 2, 0, 0, [0])), TypeError, r"'fuselage n_alpha' must be an int"),
        (lambda: heli.initial_state(altitude=None), TypeError, r"argument 'altitude' must be a real number"),
        (lambda: heli.initial_state(theta="0.1"), TypeError, r"argument 'theta' must be a real number"),
        (lambda: heli.initial_state(u=True), TypeError, r"argument 'u' must be a real number"),
        (lambda: heli.initial_state(Omega=1e-310), ValueError, r"argument 'Omega' .* give 'lambda_0'"),
        (lambda: heli.trim(V_N=None), TypeError, r"argument 'V_N' must be a real number"),
        (lambda: heli.trim(settle_revs=2**40), ValueError, r"argument 'settle_revs'"),
        (lambda: m.trim([0, 0, 0], tol=float("inf")), ValueError, r"argument 'tol' must be finite"),
        (lambda: m.trim([0, 0, 0], tol=0.0), ValueError, r"argument 'tol' must be a finite number > 0"),
        (lambda: m.trim([0, 0, 0], autorotation=1), TypeError, r"argument 'autorotation' must be True or False"),
        (lambda: m.trim([0, 0, 0], psi=True), TypeError, r"argument 'psi' must be a real number"),
        (lambda: heli.derivative(x, U0, engine_failed="False"), TypeError,
         r"argument 'engine_failed' must be True or False"),
        (lambda: heli.step(x, U0, engine_failed=1), TypeError, r"argument 'engine_failed' must be True or False"),
        (lambda: heli.step(x, U0, dt=True), TypeError, r"argument 'dt' must be a real number, got bool"),
        (lambda: heli.step(x, U0, t=np.True_), TypeError, r"argument 't' must be a real number"),
        (lambda: heli.step(x, U0, n=2.0), TypeError, r"argument 'n' must be an int"),
        (lambda: heli.step(x, U0, n=True), TypeError, r"argument 'n' must be an int"),
        (lambda: m.periodic_average(x, U0, 1, "yes"), TypeError, r"argument 'hold_omega' must be True or False"),
        (lambda: m.periodic_average(np.r_[x[:15], 0.0, x[16:]], U0, 1), ValueError,
         r"entry 15 \('Omega'\) must be > 0 rad/s"),
        (lambda: hs.Dryden(1, W20="7.7"), TypeError, r"argument 'W20' must be a real number"),
        (lambda: hs.Dryden(1, altitude=None), TypeError, r"argument 'altitude' must be a real number"),
        (lambda: _core.Dryden(-1), ValueError, r"argument 'seed' must be an int in 0\.\.2\*\*64-1"),
        (lambda: _core.Dryden(1.5), TypeError, r"argument 'seed' must be an int"),
        (lambda: d.step("10", 0.1), TypeError, r"argument 'airspeed' must be a real number"),
        (lambda: d.step(10.0, True), TypeError, r"argument 'dt' must be a real number"),
        (lambda: d.step_earth([1.0, 2.0, 3.0, 4.0], 0.1), ValueError, r"argument 'v_rel_E' must have shape \(3,\)"),
        (lambda: d.step_earth([[1.0, 2.0, 3.0]], 0.1), ValueError, r"argument 'v_rel_E' must have shape \(3,\)"),
        (lambda: d.step_earth("abc", 0.1), TypeError, r"argument 'v_rel_E' must be 3 real numbers"),
        (lambda: d.step_earth([1.0, np.nan, 0.0], 0.1), ValueError, r"argument 'v_rel_E' must be finite"),
        (lambda: _core.T_ob(0.0, "0", 0.0), TypeError, r"argument 'theta' must be a real number"),
        (lambda: hs.simulate(heli, x, None), TypeError, r"argument 't_end' must be a real number"),
        (lambda: hs.simulate(heli, x, 0.1, dt="0.01"), TypeError, r"argument 'dt' must be a real number"),
    ]


BAD_INPUTS = _bad_inputs()


@pytest.mark.parametrize("i", range(len(BAD_INPUTS)))
def test_bad_input_class(i):
    call, exc, msg = BAD_INPUTS[i]
    with pytest.raises(exc, match=msg):
        call()


def test_bools_of_numpy_and_python_are_accepted_where_bools_belong(heli):
    x = heli.initial_state()
    a = heli.derivative(x, U0, engine_failed=np.False_)
    b = heli.derivative(x, U0, engine_failed=False)
    np.testing.assert_array_equal(a, b)
    c = heli.derivative(x, U0, engine_failed=True)
    assert c[hs.StateIndex.P_shaft] <= 0.0  # the shaft power decays (Eq. 71), P_shaft = 0 here
    np.testing.assert_array_equal(heli.step(x, U0, n=np.int64(2)), heli.step(x, U0, n=2))


# ------------------------------------------------------------------ 5. silent results
def test_rigid_body_only_derivative_never_returns_non_finite(rigid):
    x = rigid.initial_state()
    x[hs.StateIndex.p] = x[hs.StateIndex.q] = 1e200   # omega x I omega overflows
    with pytest.raises(hs.SimulationError, match=r"diverged.*largest state entry: 'p' = 1e\+200"):
        rigid.derivative(x, U0)


finite_or_huge = st.one_of(st.floats(-1e3, 1e3), st.floats(-1e300, 1e300), st.sampled_from([1e-310, -1e-310]))


@settings(max_examples=150, deadline=None)
@given(vals=st.lists(finite_or_huge, min_size=8, max_size=8), idx=st.lists(st.integers(0, 29), min_size=8,
                                                                            max_size=8))
def test_derivative_and_loads_are_finite_or_raise(heli, vals, idx):
    """Any finite state: the derivative and every load are finite, or SimulationError."""
    x = heli.initial_state()
    for i, v in zip(idx, vals):
        x[i] = v
    for f in (heli.derivative, heli.loads):
        try:
            out = f(x, U0)
        except hs.SimulationError:
            continue
        if isinstance(out, dict):
            for k, v in out.items():
                if k == "blades":
                    for b in v:
                        assert all(np.all(np.isfinite(bv)) for bv in b.values())
                elif not isinstance(v, (bool, int)):
                    assert np.all(np.isfinite(v)), k
        else:
            assert np.all(np.isfinite(out))


@pytest.mark.parametrize("inflow", ["uniform", "dynamic"])
def test_a_rotor_at_a_denormal_speed_fails_alike_in_derivative_and_loads(inflow):
    """A rotor turning at 2e-315 rad/s under a body rate: its advance ratios
    overflow (|V_hub| / (Omega R)); the derivative raises as the loads do (found by
    the C fuzz harness: with the uniform inflow the derivative returned finite
    rates while the loads reported the infinite advance ratio), and a stopped rotor
    (Omega = 0 exactly) is fine on both."""
    h = hs.Helicopter(inflow=inflow, engine="off")
    x = h.initial_state(altitude=0.3)
    iq, iom = hs.STATE_NAMES.index("q"), hs.STATE_NAMES.index("Omega")
    x[iq] = 1.0                         # pitch rate [rad/s]: the hub moves through the air
    x[iom] = 1.9890472631682843e-315    # Omega [rad/s], a denormal
    for f in (h.derivative, h.loads):
        with pytest.raises(hs.SimulationError, match="diverged"):
            f(x, [0.1, 0.0, 0.0, 0.0], engine_failed=True)
    x[iom] = 0.0
    assert np.all(np.isfinite(h.derivative(x, [0.1, 0.0, 0.0, 0.0], engine_failed=True)))
    assert np.isfinite(h.loads(x, [0.1, 0.0, 0.0, 0.0], engine_failed=True)["mu"])


# ------------------------------------------------------------------ 7. interruptible C
LATENCY_CHILD = """
import sys, time, numpy as np
import helisim as hs
heli = hs.Helicopter()
x = heli.initial_state(altitude=30.0)
kind = sys.argv[1]
calls = {
    "step": lambda: heli.step(x, [0.06, 0, 0, 0.1], n=10**8),
    "trim": lambda: heli._model.trim([0.0, 0.0, 0.0], settle_revs=10**6),
    "periodic_average": lambda: heli._model.periodic_average(x, [0.06, 0, 0, 0.1], 10**7),
    "batch_step": lambda: batch.step(np.tile([0.06, 0, 0, 0.1], (64, 1)), n=10**8),
}
batch = hs.Batch(heli, 64, threads=2)
batch.state[:] = x   # the state the single step above flies for hours
print("ready", flush=True)
try:
    calls[kind]()
except KeyboardInterrupt:
    print("interrupted", time.monotonic(), flush=True)
    sys.exit(0)
print("finished", flush=True)
sys.exit(3)
"""


def interrupt_latency(kind: str, wait: float = 1.0) -> float:
    """Start ``kind`` in a child process, send SIGINT ``wait`` s after it is inside the
    call, and return the time from the signal to the KeyboardInterrupt [s]
    (time.monotonic is CLOCK_MONOTONIC, one clock for both processes on Linux)."""
    p = subprocess.Popen([sys.executable, "-c", LATENCY_CHILD, kind], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True, cwd=CHILD_CWD)
    try:
        assert p.stdout.readline().strip() == "ready"
        time.sleep(wait)   # the call is in C by then (it runs for hours)
        t_sent = time.monotonic()
        p.send_signal(signal.SIGINT)
        out, err = p.communicate(timeout=60)
    finally:
        if p.poll() is None:
            p.kill()
    assert p.returncode == 0 and out.startswith("interrupted"), out + err
    return float(out.split()[1]) - t_sent


@pytest.mark.skipif(sys.platform == "win32", reason="SIGINT to a child process is POSIX")
@pytest.mark.parametrize("kind", ["step", "trim", "periodic_average", "batch_step"])
def test_ctrl_c_stops_long_calls(kind):
    """Ctrl-C stops step(n=1e8), trim(settle_revs=1e6), periodic_average(settle_revs=1e7)
    and Batch.step(n=1e8) on 64 vehicles, which ran for hours ignoring it.  The design target is 0.2 s (one chunk of steps, sized
    to 10-40 ms, or one rotor revolution, ~1 ms here); the assertion is a generous 2 s because the test
    machine is shared and loaded (measured: benchmarks/bench_interrupt.py)."""
    assert interrupt_latency(kind) < 2.0


# ------------------------------------------------------------------ 8. C API edges
pytestmark_c = pytest.mark.skipif(compiler() is None, reason="no C compiler on this machine (set $CC)")


def _run_c(exe, env=None):
    proc = subprocess.run([str(exe)], capture_output=True, text=True, timeout=300, env=env)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    return proc


@pytestmark_c
def test_c_api_edges(tmp_path):
    exe = build(tmp_path / "test_robust", core_sources() + [ROOT / "tests" / "c" / "test_robust.c"])
    proc = _run_c(exe)
    m = re.search(r"^(\d+) passed, (\d+) failed$", proc.stdout, re.M)
    assert m is not None and int(m.group(1)) >= 35 and int(m.group(2)) == 0, proc.stdout


@pytestmark_c
def test_c_api_edges_under_address_and_ub_sanitizers(tmp_path):
    """The same checks built with -fsanitize=address,undefined: the old code reported
    signed overflows at trim.c 24 * settle_revs and 3 * settle_revs, and a NULL member
    access in hs_dryden_get_params."""
    probe = tmp_path / "probe.c"
    probe.write_text("int main(void) { return 0; }\n")
    ok = subprocess.run([compiler(), "-fsanitize=address,undefined", str(probe), "-o", str(tmp_path / "probe")],
                        capture_output=True).returncode == 0
    if not ok or subprocess.run([str(tmp_path / "probe")]).returncode != 0:
        pytest.skip(f"the compiler {compiler()} cannot build and run -fsanitize=address,undefined here")
    flags = ["-fsanitize=address,undefined", "-fno-sanitize-recover=all", "-fno-omit-frame-pointer", "-g"]
    exe = build(tmp_path / "robust_san", core_sources() + [ROOT / "tests" / "c" / "test_robust.c"],
                extra_cflags=flags)
    env = {**os.environ, "ASAN_OPTIONS": "detect_leaks=1", "UBSAN_OPTIONS": "print_stacktrace=1"}
    proc = _run_c(exe, env)
    assert "runtime error" not in proc.stderr and "AddressSanitizer" not in proc.stderr
    assert proc.stdout.strip().endswith(" 0 failed")


# ------------------------------------------------------------------ the status table
def test_status_table_in_readme_matches_the_c_core():
    """README "Errors": one row per status, code -> meaning -> Python exception; the
    numbers are the C enum's and every code has its own message."""
    text = (ROOT / "README.md").read_text()
    rows = {}
    for line in text.splitlines():
        parts = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(parts) >= 4 and parts[0].startswith("`HS_"):
            rows[parts[0].strip("`")] = int(parts[1])
    ours = ["HS_OK", "HS_EINVAL", "HS_EPARAM", "HS_ENONFINITE", "HS_ESINGULAR", "HS_ENOCONV", "HS_ENOMEM",
            "HS_ELAPACK", "HS_EINTERRUPTED", "HS_EDIVERGED", "HS_EDOMAIN"]
    for name in ours:
        assert rows.get(name) == getattr(_core, name), name
    msgs = [_core.strerror(getattr(_core, n)) for n in ours]
    assert len(set(msgs)) == len(msgs) and "unknown status code" not in msgs
