"""Thread stress: several Python threads stepping, trimming, batching, hitting the
envelope and creating and dropping models and gust generators at the same time
(the binding releases the GIL around the C calls, so they truly overlap).

Every thread's results must equal, bit for bit, the same computation done
alone first: the C core has no shared mutable state.  The same test runs under
AddressSanitizer and UBSan in tests/test_sanitized_extension.py, where any
memory error, race-induced use after free or undefined behaviour aborts.
``HELISIM_STRESS_ROUNDS`` sets the rounds per thread (default 3).
"""
from __future__ import annotations

import os
import threading

import numpy as np
import pytest

import helisim as hs

ROUNDS = int(os.environ.get("HELISIM_STRESS_ROUNDS", "3"))
S = hs.StateIndex
U_HOVER = np.array([0.1, 0.0, 0.0, 0.0])


def _step_work(heli, x0):
    return heli.step(x0, U_HOVER, n=48)


def _trim_work(heli):
    tr = heli.trim(5.0, 0.0, 0.0, settle_revs=2, max_iter=3, tol=1e9)  # tol: a fixed iteration count
    return np.concatenate([tr.controls, tr.state])


def _batch_work(heli, x0):
    b = hs.Batch(heli, 8, threads=2)
    b.state[:] = x0
    b.state[3, S.Omega] = 400.0   # one vehicle outside the envelope: frozen, the others go on
    b.step(np.tile(U_HOVER, (8, 1)), n=24)
    return b.state.copy(), b.status.copy()


def _envelope_work(heli, x0):
    x = x0.copy()
    x[hs._core.X_BLADE0] = 0.7
    try:
        heli.step(x, U_HOVER)
    except hs.EnvelopeError as e:
        return (e.state, e.value, e.limit, e.x.copy())
    raise AssertionError("the flap angle 0.7 rad was not refused")


def _create_work(seed):
    """Models and generators created and dropped; their results depend only on the seed."""
    rng = np.random.default_rng(seed)
    p = hs.Params.trex(mass=7.75 * (1.0 + 0.1 * rng.uniform()))
    heli = hs.Helicopter(p, envelope={"mu_max": 0.4})
    d = hs.Dryden(int(rng.integers(0, 2**63)), altitude=20.0, W20=7.7)
    gust = d.step(5.0, 0.01)
    x = heli.step(heli.initial_state(altitude=10.0), U_HOVER, n=4, wind=gust)
    return np.concatenate([gust, x])


def test_threads_stepping_trimming_batching_and_creating_agree_with_serial_runs(heli):
    x0 = heli.initial_state(altitude=30.0)
    jobs = {
        "step": lambda: _step_work(heli, x0),
        "trim": lambda: _trim_work(heli),
        "batch": lambda: _batch_work(heli, x0),
        "envelope": lambda: _envelope_work(heli, x0),
        "create": lambda: _create_work(7),
    }
    reference = {name: job() for name, job in jobs.items()}
    names = list(jobs) * 2            # two threads of each kind: 10 threads
    results = {i: [] for i in range(len(names))}
    errors = []
    barrier = threading.Barrier(len(names))

    def run(i, name):
        try:
            barrier.wait()
            for _ in range(ROUNDS):
                results[i].append(jobs[name]())
        except BaseException as e:   # reported below with the thread's job
            errors.append((name, repr(e)))

    threads = [threading.Thread(target=run, args=(i, n)) for i, n in enumerate(names)]
    for t in threads:
        t.start()
    for t in threads:
        t.join(timeout=600)
    assert not any(t.is_alive() for t in threads), "a thread hangs"
    assert errors == []
    for i, name in enumerate(names):
        assert len(results[i]) == ROUNDS
        ref = reference[name]
        for r in results[i]:
            if name == "batch":
                assert np.array_equal(r[0], ref[0]) and np.array_equal(r[1], ref[1])
            elif name == "envelope":
                assert r[:3] == ref[:3] and np.array_equal(r[3], ref[3])
            else:
                assert np.array_equal(r, ref), name
    # the batch did freeze the over-speeding vehicle only
    st = reference["batch"][1]
    assert st[3] == 8 and np.all(np.delete(st, 3) == 0)


def test_models_dropped_while_other_threads_step_their_own():
    """Create, step and drop models in many threads at once (allocation and freeing of C
    models racing with stepping on others)."""
    out = []
    errors = []

    def run(seed):
        try:
            for k in range(ROUNDS * 2):
                out.append((seed, k, _create_work(seed)))
        except BaseException as e:
            errors.append(repr(e))

    threads = [threading.Thread(target=run, args=(s,)) for s in range(6)]
    for t in threads:
        t.start()
    for t in threads:
        t.join(timeout=600)
    assert errors == [] and len(out) == 6 * ROUNDS * 2
    first = {}
    for seed, _, r in out:
        assert np.all(np.isfinite(r))
        first.setdefault(seed, r)
        assert np.array_equal(first[seed], r)
