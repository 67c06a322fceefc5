"""helisim.Batch: many vehicles stepped in C by a thread pool.

With the scalar kernel every vehicle of a batch is stepped by hs_step, the
function behind Helicopter.step, so those comparisons are exact (bit for bit):
any difference would mean the batch mixes vehicles up, uses another integrator
or lets threads interfere.  The vector kernels evaluate blocks of 32 vehicles
together with the same lane kernels that the single-vehicle derivative runs on
its own blades (blade elements, sines and cosines) and lane versions of its
solves that repeat its operations in its order (the coupled solve, the tail
rotors' inflow), so they too are compared bit for bit, whatever the instruction
set, the thread count, the position in the batch or the neighbours.
"""
from __future__ import annotations

import gc
import threading

import numpy as np
import pytest

import helisim as hs
from helisim import StateIndex as S
from helisim.batch import available_kernels

KERNELS = available_kernels()
VECTOR_KERNELS = [k for k in KERNELS if k != "scalar"]
# The block of vehicles the vector path evaluates together (HS_BATCH_BLOCK of
# the C header): the tests put vehicles on both sides of a block edge.
BLOCK = hs._core.BATCH_BLOCK


@pytest.fixture(scope="module")
def heli():
    return hs.Helicopter(engine="limited")


def _scatter(heli, n, seed=0):
    """n different flight states and inputs around hover (every channel varied)."""
    rng = np.random.default_rng(seed)
    x = np.empty((n, heli.nx))
    for i in range(n):
        x[i] = heli.initial_state(altitude=30.0, u=rng.uniform(-3, 3), v=rng.uniform(-2, 2),
                                  w=rng.uniform(-1, 1), phi=rng.uniform(-0.2, 0.2),
                                  theta=rng.uniform(-0.2, 0.2), psi=rng.uniform(-3, 3),
                                  p=rng.uniform(-0.3, 0.3), q=rng.uniform(-0.3, 0.3),
                                  Omega=heli.params.Omega_nom * rng.uniform(0.95, 1.05))
    u = np.column_stack([rng.uniform(0.04, 0.12, n), rng.uniform(-0.05, 0.05, n),
                         rng.uniform(-0.05, 0.05, n), rng.uniform(0.0, 0.1, n)])
    wind = rng.uniform(-3, 3, (n, 3))
    force = rng.uniform(-5, 5, (n, 3))
    moment = rng.uniform(-0.5, 0.5, (n, 3))
    failed = rng.uniform(size=n) < 0.3
    return x, u, wind, force, moment, failed


# The mechanics tests (resets, masks, inputs) run on the scalar kernel and on the
# widest vector kernel, both compared bit for bit.
TWO_PATHS = ["scalar", VECTOR_KERNELS[-1]]


def _agrees(kernel, a, ref):
    """a equals ref bit for bit (the scalar and the vector kernels alike)."""
    return np.array_equal(a, ref)


def _single(heli, x, u, wind, force, moment, failed, nsteps):
    return np.array([heli.step(x[i], u[i], n=nsteps, wind=wind[i], force=force[i], moment=moment[i],
                               engine_failed=bool(failed[i])) for i in range(len(x))])


def test_batch_equals_single_vehicle_steps_bit_for_bit(heli):
    n, nsteps = 7, 12
    x, u, wind, force, moment, failed = _scatter(heli, n)
    b = hs.Batch(heli, n, threads=2, kernel="scalar")
    b.state[:] = x
    st = b.step(u, nsteps, wind=wind, force=force, moment=moment, engine_failed=failed)
    assert np.all(st == 0)
    ref = _single(heli, x, u, wind, force, moment, failed, nsteps)
    assert np.array_equal(b.state, ref)
    # per-vehicle time: nsteps default steps, accumulated as hs_step does
    t_end = 0.0
    for _ in range(nsteps):
        t_end += heli.dt_default
    assert np.array_equal(b.time, np.full(n, t_end))
    # a second call goes on from there (time and state carried)
    b.step(u, 3, wind=wind, force=force, moment=moment, engine_failed=failed)
    ref2 = np.array([heli.step(ref[i], u[i], n=3, wind=wind[i], force=force[i], moment=moment[i],
                               engine_failed=bool(failed[i]), t=t_end)
                     for i in range(n)])
    assert np.array_equal(b.state, ref2)


def test_vector_kernels_equal_single_vehicle_steps_bit_for_bit(heli):
    """Every vector kernel against Helicopter.step over one revolution (24 steps), and
    over ten, in states scattered around hover (wind, external loads, engine failures):
    the same bits (the same lane kernels and the same operations in the same order, no
    FMA contraction), for every instruction set."""
    assert VECTOR_KERNELS, "the portable/baseline vector kernel is always available"
    n = BLOCK + 5   # one full block and a partial one
    x, u, wind, force, moment, failed = _scatter(heli, n, seed=11)
    for revs in (1, 10):
        ref = _single(heli, x, u, wind, force, moment, failed, 24 * revs)
        for kernel in VECTOR_KERNELS:
            b = hs.Batch(heli, n, threads=2, kernel=kernel)
            b.state[:] = x
            b.step(u, 24 * revs, wind=wind, force=force, moment=moment, engine_failed=failed)
            assert np.all(b.status == 0)
            assert np.array_equal(b.state, ref), (kernel, revs, np.max(np.abs(b.state - ref)))
        np.testing.assert_array_equal(b.time, np.full(n, b.time[0]))


def _assert_vector_kernels_match_single(heli, x, u, wind, force, moment, failed, nsteps):
    """Every vector kernel steps the batch to Helicopter.step's bits, every vehicle OK."""
    ref = _single(heli, x, u, wind, force, moment, failed, nsteps)
    for kernel in VECTOR_KERNELS:
        b = hs.Batch(heli, len(x), kernel=kernel)
        b.state[:] = x
        b.step(u, nsteps, wind=wind, force=force, moment=moment, engine_failed=failed)
        assert np.all(b.status == 0), (kernel, b.status)
        assert np.array_equal(b.state, ref), (kernel, np.max(np.abs(b.state - ref)))


@pytest.mark.parametrize("rotor", ["trex-3-blades", "bo105-4-blades"])
def test_vector_kernels_with_other_blade_counts(rotor):
    """The vector path lays the blades of a block out blade by blade (flap-lag lanes,
    the coupled systems' blade shares): with three and four blades too, every kernel
    gives Helicopter.step's bits (one revolution from states scattered around hover)."""
    heli = (hs.Helicopter(hs.Params.trex(N_b=3)) if rotor.startswith("trex")
            else hs.bo105.helicopter())
    assert heli.params.N_b == int(rotor.split("-")[1])
    n = BLOCK + 3
    x, u, wind, force, moment, failed = _scatter(heli, n, seed=5)
    u[:, 0] = np.linspace(0.9, 1.1, n) * heli.trim().controls[0]   # around its hover collective
    _assert_vector_kernels_match_single(heli, x, u, wind, force, moment, failed, 24)


@pytest.mark.parametrize("options", [
    {"inflow": "uniform"},                        # the inflow solved in phase 1
    {"components": {"rotor_dynamics": False}},    # blades frozen: identity blade rows
    {"components": {"rotor_loads": False}},       # the body rows replaced
    {"components": {"rigid_body": False}},        # held body
    {"components": {"tail_rotor": False}},
    {"components": {"rotor_aero": False}},
], ids=["uniform-inflow", "frozen-blades", "no-rotor-loads", "held-body", "no-tail-rotor",
        "no-rotor-aero"])
def test_vector_kernels_with_model_options(options):
    """The vector path's branches for the model's options (the coupled systems' rows
    that they replace, the blades' aerodynamics off, the uniform inflow): every kernel
    gives Helicopter.step's bits."""
    heli = hs.Helicopter(**options)
    n = BLOCK + 3
    x, u, wind, force, moment, failed = _scatter(heli, n, seed=7)
    _assert_vector_kernels_match_single(heli, x, u, wind, force, moment, failed, 12)


def test_kernel_choice_and_errors(heli):
    assert hs.Batch(heli, BLOCK).kernel == VECTOR_KERNELS[-1]   # auto: the widest this CPU runs,
    vmin = hs._core.BATCH_VECTOR_MIN   # ... from a quarter block (8) up, measured (README)
    assert vmin == BLOCK // 4
    assert hs.Batch(heli, vmin).kernel == VECTOR_KERNELS[-1]
    assert hs.Batch(heli, vmin - 1).kernel == "scalar"
    b = hs.Batch(heli, 3)
    assert b.kernel == "scalar"
    assert KERNELS[0] == "scalar" and KERNELS[1] in ("baseline", "portable")
    for k in KERNELS:
        b.kernel = k
        assert b.kernel == k
        assert hs.Batch(heli, 2, kernel=k).kernel == k
    b.kernel = "auto"
    assert b.kernel == "scalar"
    big = hs.Batch(heli, BLOCK + 1, kernel="scalar")
    big.kernel = "auto"
    assert big.kernel == VECTOR_KERNELS[-1]
    # the generic vector kernel answers to both of its names
    other = {"baseline": "portable", "portable": "baseline"}[KERNELS[1]]
    assert hs.Batch(heli, 2, kernel=other).kernel == KERNELS[1]
    with pytest.raises(ValueError, match="argument 'kernel' must be one of"):
        hs.Batch(heli, 2, kernel="sse9")
    with pytest.raises(TypeError, match="argument 'kernel' must be a str"):
        b.kernel = 2
    for k in ("avx2", "avx512"):
        if k not in KERNELS:   # a CPU without it: refused, naming the argument
            with pytest.raises(ValueError, match="'kernel'.*not available"):
                hs.Batch(heli, 2, kernel=k)
    assert "kernel=" in repr(b)


@pytest.mark.parametrize("kernel", KERNELS)
def test_identical_whatever_the_thread_count(heli, kernel):
    n = BLOCK + 13
    x, u, wind, force, moment, failed = _scatter(heli, n, seed=3)
    out = []
    for threads in (1, 2, 3, n):
        b = hs.Batch(heli, n, threads=threads, kernel=kernel)
        assert b.threads == threads
        b.state[:] = x
        b.step(u, 6, wind=wind, force=force, moment=moment, engine_failed=failed)
        out.append(b.state.copy())
    for o in out[1:]:
        assert np.array_equal(o, out[0])
    # more threads than vehicles: capped at n
    assert hs.Batch(heli, 2, threads=8).threads == 2


@pytest.mark.parametrize("kernel", KERNELS)
def test_identical_wherever_a_vehicle_sits(heli, kernel):
    n = BLOCK + 4
    x, u, wind, force, moment, failed = _scatter(heli, n, seed=5)
    probe = [a[0].copy() for a in (x, u, wind, force, moment, failed)]
    results = []
    for pos in (0, 1, 7, BLOCK - 1, BLOCK, n - 1):   # in the first block, at its edges, in the second
        xs, us, ws, fs, ms, es = (np.roll(a, pos, axis=0).copy() for a in (x, u, wind, force, moment, failed))
        for a, p in zip((xs, us, ws, fs, ms, es), probe):
            assert np.array_equal(a[pos], p)
        b = hs.Batch(heli, n, threads=2, kernel=kernel)
        b.state[:] = xs
        b.step(us, 5, wind=ws, force=fs, moment=ms, engine_failed=es)
        results.append(b.state[pos].copy())
    for r in results[1:]:
        assert np.array_equal(r, results[0])


def _run(heli, x, u, nsteps, threads=2, kernel="auto"):
    b = hs.Batch(heli, len(x), threads=threads, kernel=kernel)
    b.state[:] = x
    b.step(u, nsteps)
    return b


@pytest.mark.parametrize("kernel", KERNELS)
@pytest.mark.parametrize("threads", [1, 2])
def test_nan_state_is_frozen_and_flagged_neighbours_unchanged(heli, threads, kernel):
    n = 5
    x, u, *_ = _scatter(heli, n, seed=7)
    good = _run(heli, x, u, 4, threads, kernel)
    bad_x = x.copy()
    bad_x[2, S.Omega] = np.nan
    b = _run(heli, bad_x, u, 4, threads, kernel)
    assert b.status[2] == 3  # HS_ENONFINITE
    assert b.which[2] == S.Omega  # the entry named
    assert b.time[2] == 0.0  # no step taken
    assert np.array_equal(b.state[2], bad_x[2], equal_nan=True)  # frozen where it was
    others = [0, 1, 3, 4]
    assert np.all(b.status[others] == 0)
    assert np.array_equal(b.state[others], good.state[others])
    assert any("vehicle 2" in line and "Omega" in line for line in b.explain())
    # later calls skip it; the others go on
    b.step(u, 2)
    good.step(u, 2)
    assert np.array_equal(b.state[2], bad_x[2], equal_nan=True)
    assert np.array_equal(b.state[others], good.state[others])


@pytest.mark.parametrize("kernel", KERNELS)
def test_over_speeding_rotor_is_stopped_neighbours_unchanged(heli, kernel):
    """Random actions used to spin the rotor to 3.4e9 rad/s: such a vehicle must stop
    (the status says why) and leave its neighbours untouched."""
    n = 4
    x, u, *_ = _scatter(heli, n, seed=8)
    good = _run(heli, x, u, 3, kernel=kernel)
    fast = x.copy()
    fast[1, S.Omega] = 3.4e9
    b = _run(heli, fast, u, 3, kernel=kernel)
    assert b.status[1] != 0
    assert b.time[1] < 3 * heli.dt_default
    assert np.all(np.isfinite(b.state[1]))  # frozen at a (finite) last good step
    assert np.array_equal(b.state[[0, 2, 3]], good.state[[0, 2, 3]])
    assert np.all(b.status[[0, 2, 3]] == 0)


@pytest.mark.parametrize("kernel", KERNELS)
def test_absurd_controls(heli, kernel):
    """NaN controls are refused with the entry named; huge finite ones are clipped to the
    actuator limits like Helicopter.step does, leaving the other vehicles alone."""
    n = 3
    x, u, *_ = _scatter(heli, n, seed=9)
    b = hs.Batch(heli, n, kernel=kernel)
    b.state[:] = x
    bad = u.copy()
    bad[1, 2] = np.nan
    with pytest.raises(ValueError, match=r"'controls'.*\[1, 2\].*theta_1s"):
        b.step(bad)
    assert np.array_equal(b.state, x)  # nothing stepped
    huge = u.copy()
    huge[1] = [1e6, -1e6, 1e6, -1e6]
    b.step(huge, 2)
    assert np.all(b.status == 0)
    ref = np.array([heli.step(x[i], huge[i], n=2) for i in range(n)])
    assert np.array_equal(b.state, ref)
    good = _run(heli, x, u, 2, kernel=kernel)
    assert np.array_equal(b.state[[0, 2]], good.state[[0, 2]])


@pytest.mark.parametrize("kernel", TWO_PATHS)
def test_resets_through_the_view_and_reset(heli, kernel):
    n = 4
    x, u, *_ = _scatter(heli, n, seed=11)
    b = hs.Batch(heli, n, kernel=kernel)
    b.state[:] = x
    b.step(u, 2)
    # reset vehicle 3 by writing its row, and its time
    b.state[3] = x[0]
    b.time[3] = 0.0
    b.step(u, 2)
    assert _agrees(kernel, b.state[3], heli.step(x[0], u[3], n=2))
    # named channel views write through
    b["Omega"][0] = 150.0
    assert b.state[0, S.Omega] == 150.0
    assert b["Omega"].shape == (n,) and np.shares_memory(b["Omega"], b.state)
    with pytest.raises(KeyError, match="Omgea"):
        b["Omgea"]
    # a frozen vehicle runs again after reset(mask, states)
    b.state[1, S.u] = np.inf
    b.step(u)
    assert b.status[1] == 3
    mask = np.zeros(n, bool)
    mask[1] = True
    b.reset(mask, x[1])
    assert b.status[1] == 0 and b.which[1] == -1 and b.time[1] == 0.0
    b.step(u, 2)
    assert _agrees(kernel, b.state[1], heli.step(x[1], u[1], n=2))
    # by indices, with times
    b.reset([0, 2], x[[0, 2]], t=[1.0, 2.0])
    assert np.array_equal(b.state[[0, 2]], x[[0, 2]]) and list(b.time[[0, 2]]) == [1.0, 2.0]
    with pytest.raises(ValueError, match="'states'.*finite"):
        b.reset([0], np.full(heli.nx, np.nan))
    with pytest.raises(IndexError, match="'index'"):
        b.reset([n])
    with pytest.raises(ValueError, match="'mask'"):
        b.reset(np.ones(n + 1, bool))


@pytest.mark.parametrize("kernel", TWO_PATHS)
def test_from_trim(heli, kernel):
    tr = heli.trim()
    b = hs.Batch.from_trim(heli, tr, 3, kernel=kernel)
    assert b.kernel == kernel
    assert np.array_equal(b.state, np.tile(tr.state, (3, 1)))
    b.step(tr.controls, 24)
    assert _agrees(kernel, b.state[2], heli.step(tr.state, tr.controls, n=24))
    with pytest.raises(TypeError, match="trim_result"):
        hs.Batch.from_trim(heli, tr.state, 3)


@pytest.mark.parametrize("kernel", TWO_PATHS)
def test_inputs_checked_naming_the_argument(heli, kernel):
    n = 3
    b = hs.Batch(heli, n, kernel=kernel)
    x, u, *_ = _scatter(heli, n, seed=12)
    b.state[:] = x
    with pytest.raises(ValueError, match=r"'controls' must have shape \(3, 4\), got \(3, 3\)"):
        b.step(u[:, :3])
    with pytest.raises(TypeError, match="'controls'"):
        b.step(u.astype(complex))
    with pytest.raises(TypeError, match="'controls'"):
        b.step([["a"] * 4] * 3)
    with pytest.raises(ValueError, match=r"'wind' must have shape \(3, 3\)"):
        b.step(u, wind=np.zeros((2, 3)))
    with pytest.raises(ValueError, match=r"'wind'.*\[2, 1\].*'y'"):
        w = np.zeros((3, 3))
        w[2, 1] = np.inf
        b.step(u, wind=w)
    with pytest.raises(ValueError, match="'force'"):
        b.step(u, force=np.zeros(3))
    with pytest.raises(TypeError, match="'engine_failed'"):
        b.step(u, engine_failed=np.zeros(3))  # float flags are not silently truncated
    with pytest.raises(ValueError, match="'n'"):
        b.step(u, -1)
    with pytest.raises(TypeError, match="'n'"):
        b.step(u, 1.5)
    with pytest.raises(ValueError, match="'dt'"):
        b.step(u, dt=-1.0)
    assert np.array_equal(b.state, x) and np.all(b.time == 0)  # nothing stepped
    # non-contiguous and other-dtype inputs are copied: same result as contiguous float64
    big = np.zeros((n, 8))
    big[:, ::2] = u
    wind_f = np.asfortranarray(np.ones((n, 3), dtype=np.float32))
    b.step(big[:, ::2], 2, wind=wind_f, engine_failed=[True, False, True])
    ref = np.array([heli.step(x[i], u[i], n=2, wind=np.ones(3), engine_failed=i != 1) for i in range(n)])
    assert _agrees(kernel, b.state, ref)
    # a (4,) control vector is broadcast to all vehicles
    b2 = hs.Batch(heli, n, kernel=kernel)
    b2.state[:] = x
    b2.step(u[0])
    assert _agrees(kernel, b2.state[1], heli.step(x[1], u[0]))
    with pytest.raises(TypeError, match="'heli'"):
        hs.Batch(heli._model, 3)
    with pytest.raises(ValueError, match="'n'"):
        hs.Batch(heli, 0)
    for bad in (0, -2, 1025):   # one rule, stated the same way below and above the range
        with pytest.raises(ValueError, match=r"'threads' must be in 1\.\.1024 \(or None"):
            hs.Batch(heli, 3, threads=bad)


def test_views_keep_the_memory_alive_and_reinit_is_refused(heli):
    b = hs.Batch(heli, 4)
    b.state[:] = heli.initial_state(altitude=10.0)
    view = b.state
    status = b.status
    with pytest.raises(RuntimeError, match="already initialised"):
        b._b.__init__(heli._model, 8)
    assert not status.flags.writeable
    del b
    gc.collect()
    assert view.shape == (4, heli.nx) and np.all(view[:, S.x_Z] == -10.0)


def test_two_batches_in_two_python_threads(heli):
    """The GIL is released while C steps: two batches stepped from two Python threads at
    once give what they give one after the other."""
    n = 16
    x, u, *_ = _scatter(heli, n, seed=13)
    seq = _run(heli, x, u, 8, threads=1).state.copy()
    batches = [hs.Batch(heli, n, threads=1) for _ in range(2)]
    for b in batches:
        b.state[:] = x
    th = [threading.Thread(target=b.step, args=(u, 8)) for b in batches]
    for t in th:
        t.start()
    for t in th:
        t.join()
    for b in batches:
        assert np.array_equal(b.state, seq)


def test_memory_and_repr(heli):
    b = hs.Batch(heli, 10, threads=1)
    assert b.bytes_per_vehicle == 8 * heli.nx + 16
    assert len(b) == 10 and b.n == 10 and b.nx == heli.nx
    assert "n=10" in repr(b)
    assert hs.batch.status_name(3) == "non-finite"


# ----------------------------------------------------------------- from C alone
def _c_batch_program(tmp_path, name, extra_cflags=None):
    from cbuild import ROOT, build, core_sources

    return build(tmp_path / name, core_sources() + [ROOT / "tests" / "c" / "test_batch.c"],
                 extra_cflags=extra_cflags)


def _check_c_output(proc):
    import re

    assert proc.returncode == 0, proc.stdout + proc.stderr
    m = re.search(r"^(\d+) passed, (\d+) failed$", proc.stdout, re.M)
    assert m is not None, proc.stdout
    assert int(m.group(1)) >= 60 and int(m.group(2)) == 0, proc.stdout


def _need_compiler():
    from cbuild import compiler

    if compiler() is None:
        pytest.skip("no C compiler on this machine (set $CC)")


def _need_sanitizer(tmp_path, flag):
    """Skip (with the reason) where the compiler cannot build and run a program with ``flag``."""
    import subprocess

    from cbuild import compiler

    src = tmp_path / "probe.c"
    src.write_text("int main(void) { return 0; }\n")
    probe = subprocess.run([compiler(), flag, str(src), "-o", str(tmp_path / "probe")],
                           capture_output=True, text=True)
    if probe.returncode != 0 or subprocess.run([str(tmp_path / "probe")]).returncode != 0:
        pytest.skip(f"the compiler {compiler()} cannot build and run {flag} here")


@pytest.fixture(scope="module")
def c_batch_exe(tmp_path_factory):
    _need_compiler()
    return _c_batch_program(tmp_path_factory.mktemp("cbatch"), "test_batch")


# -O3 as the package is built (meson's release buildtype): GCC vectorises the lane
# loops only there, so the bit-for-bit checks run on that code as well; and clang,
# which contracts products into fused multiply-adds unless told not to (macOS wheels
# are built with it): CI installs it (tools/install_clang.sh)
@pytest.mark.parametrize("cc, opt", [(None, "-O2"), (None, "-O3"), ("clang", "-O3")])
def test_the_vector_kernels_pieces_from_c(tmp_path, monkeypatch, cc, opt):
    """tests/c/test_lanes.c: the vector kernels' own atan2 and log, the only arithmetic
    in which they differ from the scalar path, within a few ulp of libm's; their
    linear solve equal to hs_bordered_solve bit for bit on systems that pivot; their
    induced inflow (the tail rotors') equal to hs_inflow_lambda_emp bit for bit and their
    V_T,eff (the main rotors' dynamic inflow) to hs_inflow_vt_eff; the blade
    kinematics lanes the same bits at every row stride and with every kernel (at -O2
    GCC 12 fused the rotations' products into FMA instructions in the AVX-512 variant:
    blade_kinematics_lanes.inc), their frame orthonormal; the blade loads lanes likewise;
    the blade elements of the batch's layout (station by station across the blades,
    hs_be_blades_eval) the same bits as blade by blade; the state arithmetic
    (state_lanes.inc: finiteness checks, RK4 stage states and results) the
    single-vehicle expressions' bits; one block work area serving two models in
    turns, each model's block derivatives its hs_derivative's.  With clang too
    (every bit-for-bit check failed before the build passed -ffp-contract=off:
    clang contracts by default)."""
    import re
    import subprocess

    from cbuild import ROOT, build, core_sources

    _need_compiler()
    if cc is not None:
        import shutil

        if shutil.which(cc) is None:
            pytest.skip(f"{cc} is not installed (tools/install_clang.sh installs it; CI runs it)")
        monkeypatch.setenv("CC", cc)
    exe = build(tmp_path / "test_lanes", core_sources() + [ROOT / "tests" / "c" / "test_lanes.c"],
                extra_cflags=[opt])
    proc = subprocess.run([str(exe)], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    m = re.search(r"^(\d+) passed, (\d+) failed$", proc.stdout, re.M)
    assert m is not None and int(m.group(1)) == 37 and int(m.group(2)) == 0, proc.stdout


def test_c_batch_program(c_batch_exe):
    import subprocess

    exe = c_batch_exe
    proc = subprocess.run([str(exe)], capture_output=True, text=True, timeout=120)
    _check_c_output(proc)
    assert "alloc counter: absent" in proc.stdout


def test_no_allocation_inside_a_step(tmp_path, c_batch_exe):
    """hs_batch_step and hs_step under an LD_PRELOAD malloc counter (tests/c/alloc_count.c):
    zero allocations by any thread, LAPACKE included (its row-major driver used to make
    two per derivative)."""
    import os
    import platform
    import subprocess

    from cbuild import ROOT, build

    if platform.system() != "Linux":
        pytest.skip(f"the allocation counter interposes glibc's allocator; this is {platform.system()}")
    try:
        shim = build(tmp_path / "alloc_count.so", [ROOT / "tests" / "c" / "alloc_count.c"], shared=True)
    except RuntimeError as e:
        pytest.skip(f"the allocation counter does not build here (not glibc?): {e}")
    proc = subprocess.run([str(c_batch_exe)], capture_output=True, text=True, timeout=120,
                          env={**os.environ, "LD_PRELOAD": str(shim)})
    _check_c_output(proc)
    assert "allocations in steps: 0" in proc.stdout, proc.stdout


def test_c_batch_program_under_address_and_ub_sanitizers(tmp_path):
    import os
    import subprocess

    _need_compiler()
    _need_sanitizer(tmp_path, "-fsanitize=address,undefined")
    flags = ["-fsanitize=address,undefined", "-fno-sanitize-recover=all", "-fno-omit-frame-pointer", "-g"]
    exe = _c_batch_program(tmp_path, "test_batch_san", flags)
    env = {**os.environ, "ASAN_OPTIONS": "detect_leaks=1:abort_on_error=0", "UBSAN_OPTIONS": "print_stacktrace=1"}
    proc = subprocess.run([str(exe)], capture_output=True, text=True, timeout=300, env=env)
    _check_c_output(proc)
    assert "ERROR: AddressSanitizer" not in proc.stderr and "runtime error" not in proc.stderr


def test_c_batch_program_reads_no_uninitialised_memory(c_batch_exe):
    """tests/c/test_batch.c under valgrind's memcheck: no read of uninitialised memory
    (which AddressSanitizer does not see: the inflow lanes once floored a value left
    undefined in the lanes that leave the fast path, with unchanged results).  Valgrind
    runs the kernels its CPU model has (no AVX-512: the baseline and AVX2 ones)."""
    import os
    import shutil
    import subprocess

    vg = shutil.which("valgrind")
    if vg is None:
        pytest.skip("valgrind is not installed (Debian: apt-get install valgrind)")
    env = {**os.environ, "OPENBLAS_NUM_THREADS": "1"}
    proc = subprocess.run([vg, "-q", "--error-exitcode=99", "--leak-check=no", str(c_batch_exe)],
                          capture_output=True, text=True, timeout=600, env=env)
    assert proc.returncode != 99 and "uninitialised" not in proc.stderr, proc.stderr[-4000:]
    _check_c_output(proc)


def test_linsolve_matches_numpy():
    """hs_linalg_solve (now LAPACKE's column-major work routine on stack copies) against
    NumPy's solver; 1e-12 relative: both are LU with partial pivoting on matrices of
    condition number below 1e3, so they agree to a few ulp times the condition number."""
    rng = np.random.default_rng(0)
    for n in (1, 3, 6, 7, 20, 64):
        A = rng.normal(size=(n, n)) + n * np.eye(n)
        b = rng.normal(size=n)
        assert np.linalg.cond(A) < 1e3
        x = hs._core.linsolve(A, b)
        assert np.allclose(x, np.linalg.solve(A, b), rtol=1e-12, atol=1e-12)
    with pytest.raises(ValueError, match="singular"):
        hs._core.linsolve(np.zeros((6, 6)), np.ones(6))


def test_periodic_averages_equal_one_by_one(heli):
    """The batched revolution averages behind linearize() (and, in C, the trim Jacobian's
    columns) are the single hs_periodic_average calls, bit for bit."""
    from helisim.batch import periodic_averages

    n = 5
    x, u, *_ = _scatter(heli, n, seed=21)
    got = periodic_averages(heli, x, u, 2)
    for i in range(n):
        ref = heli._model.periodic_average(x[i], u[i], 2, True)["xdot"]
        assert np.array_equal(got[i], ref)
    got_off = periodic_averages(heli, x, u, 1, hold_omega=False, engine_failed=True)
    ref = heli._model.periodic_average(x[3], u[3], 1, False, engine_failed=True)["xdot"]
    assert np.array_equal(got_off[3], ref)
    bad = x.copy()
    bad[2, S.Omega] = -1.0  # the average needs a turning rotor
    with pytest.raises(hs.SimulationError, match="row 2"):
        periodic_averages(heli, bad, u, 1)


def test_periodic_averages_on_the_vector_path(heli):
    """From one block of rows up, the averages run on the vector kernels (as linearize()'s
    26 columns do): the one-by-one averages bit for bit, for every vector kernel, the
    failing row named."""
    n = BLOCK + 5
    x, u, *_ = _scatter(heli, n, seed=23)
    ref = np.array([heli._model.periodic_average(x[i], u[i], 2, True)["xdot"] for i in range(n)])
    for kernel in VECTOR_KERNELS:
        b = hs.Batch(heli, n, kernel=kernel)
        b.state[:] = x
        xdot, power, st = b._b.periodic_average(u, 2, True)
        assert np.all(st == 0)
        assert np.array_equal(xdot, ref), (kernel, np.max(np.abs(xdot - ref)))
    from helisim.batch import periodic_averages
    assert np.array_equal(periodic_averages(heli, x, u, 2), ref)
    bad = x.copy()
    bad[BLOCK + 1, S.Omega] = -1.0
    with pytest.raises(hs.SimulationError, match=f"row {BLOCK + 1}"):
        periodic_averages(heli, bad, u, 1)


@pytest.mark.skipif(not hasattr(__import__("os"), "fork"), reason="no os.fork on this platform")
def test_a_forked_process_steps_its_copy_without_the_workers(heli):
    """After fork() the child has none of the parent's worker threads: its copy of a
    2-thread batch must still step (on the calling thread), with the same results."""
    import os
    import pickle

    n = 4
    x, u, *_ = _scatter(heli, n, seed=23)
    b = hs.Batch(heli, n, threads=2)
    b.state[:] = x
    rfd, wfd = os.pipe()
    pid = os.fork()
    if pid == 0:  # child: step, send the states, leave without cleanup handlers
        try:
            b.step(u, 3)
            os.write(wfd, pickle.dumps(b.state.copy()))
        finally:
            os._exit(0)
    import select
    import signal

    os.close(wfd)
    data = b""
    while True:
        ready, _, _ = select.select([rfd], [], [], 120.0)
        if not ready:  # the child hangs (waiting for workers it does not have)
            os.kill(pid, signal.SIGKILL)
            os.waitpid(pid, 0)
            pytest.fail("the forked child did not finish its step within 120 s")
        chunk = os.read(rfd, 65536)
        if not chunk:
            break
        data += chunk
    os.close(rfd)
    os.waitpid(pid, 0)
    b.step(u, 3)
    assert np.array_equal(pickle.loads(data), b.state)


def test_the_gil_is_released_and_a_concurrent_call_is_refused(heli):
    """While one Python thread steps a batch, another runs Python code and finds the
    batch busy (RuntimeError), which it can only see if the GIL is released during the
    C call; the stepping thread's result is the undisturbed one."""
    n = 64
    x, u, *_ = _scatter(heli, n, seed=29)
    ref = _run(heli, x, u, 60, threads=1).state.copy()
    b = hs.Batch(heli, n, threads=1)
    b.state[:] = x
    th = threading.Thread(target=b.step, args=(u, 60))
    seen_busy = False
    th.start()
    while th.is_alive() and not seen_busy:
        try:
            b.step(u, 0)
        except RuntimeError as e:
            assert "busy" in str(e)
            seen_busy = True
    th.join()
    assert seen_busy
    assert np.array_equal(b.state, ref)


@pytest.mark.parametrize("kernel", TWO_PATHS)
def test_active_mask_steps_only_the_selected_vehicles(heli, kernel):
    n = 6
    x, u, *_ = _scatter(heli, n, seed=31)
    b = hs.Batch(heli, n, threads=2, kernel=kernel)
    b.state[:] = x
    active = np.array([True, False, True, True, False, True])
    b.step(u, 3, active=active)
    for i in range(n):
        if active[i]:
            assert _agrees(kernel, b.state[i], heli.step(x[i], u[i], n=3)) and b.time[i] > 0
        else:
            assert np.array_equal(b.state[i], x[i]) and b.time[i] == 0.0
    with pytest.raises(ValueError, match=r"'active' must have shape \(6,\)"):
        b.step(u, active=np.ones(5, bool))
    with pytest.raises(TypeError, match="'active'"):
        b.step(u, active=np.ones(6))


def test_c_batch_program_under_thread_sanitizer(tmp_path):
    """The C batch program (pools of 2 and 4 threads, hs_batch_map, the trim's pool not
    included) built with ThreadSanitizer: no data race between the caller and the
    workers."""
    import os
    import subprocess

    _need_compiler()
    _need_sanitizer(tmp_path, "-fsanitize=thread")
    exe = _c_batch_program(tmp_path, "test_batch_tsan", ["-fsanitize=thread", "-g"])
    proc = subprocess.run([str(exe)], capture_output=True, text=True, timeout=300,
                          env={**os.environ, "TSAN_OPTIONS": "halt_on_error=1"})
    _check_c_output(proc)
    assert "ThreadSanitizer" not in proc.stderr, proc.stderr


@pytest.mark.parametrize("kernel", TWO_PATHS)
def test_a_vehicle_stopped_by_its_inputs_stays_frozen_until_reset(heli, kernel):
    """A failed vehicle is frozen until reset even when a later call's inputs would let
    it fly on: a 100 m/s wind gives vehicle 1 an advance ratio of about 100 / (Omega R)
    = 100 / 127 = 0.79, beyond the envelope's 0.5, so its first step fails (status
    HS_EENVELOPE = 8, nothing stepped); the following still-air calls, which a healthy
    vehicle in its state would fly through, must leave its state, time and status
    alone, while its neighbours step on as single vehicles do."""
    n = 3
    x, u, *_ = _scatter(heli, n, seed=13)
    b = hs.Batch(heli, n, threads=2, kernel=kernel)
    b.state[:] = x
    wind = np.zeros((n, 3))
    wind[1, 0] = 100.0
    b.step(u, 3, wind=wind)
    assert b.status[1] == 8 and b.time[1] == 0.0
    assert np.all(b.status[[0, 2]] == 0)
    frozen = b.state[1].copy()
    np.testing.assert_array_equal(frozen, x[1])
    assert np.all(np.isfinite(heli.step(x[1], u[1], n=3)))   # in still air it would fly
    for _ in range(2):
        b.step(u, 3)
    assert b.status[1] == 8 and b.time[1] == 0.0
    np.testing.assert_array_equal(b.state[1], frozen)
    for i in (0, 2):
        ref = x[i]
        for _ in range(3):          # their wind is zero in all three calls
            ref = heli.step(ref, u[i], n=3)
        assert _agrees(kernel, b.state[i], ref)
