"""Property-based fuzzing of the public Python API (hypothesis).

Every call either returns a finite, documented result or raises the documented
exception class (TypeError / ValueError, ParameterError for parameters,
SimulationError and its EnvelopeError / CrashError for a run that cannot go on,
TrimError for a trim that does not converge) with a message that names the
argument (or, for a SimulationError, the time and what failed).  Never a crash,
never a non-finite result, never an exception of another class.

The example counts are small so that CI stays fast; for a long run by hand:
``HELISIM_FUZZ_EXAMPLES=5000 .venv/bin/pytest tests/test_fuzz_api.py -q``.
"""
from __future__ import annotations

import math
import os

import numpy as np
import pytest
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

import helisim as hs

N_EXAMPLES = int(os.environ.get("HELISIM_FUZZ_EXAMPLES", "25"))
FUZZ = settings(max_examples=N_EXAMPLES, deadline=None, derandomize=True,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large,
                                       HealthCheck.function_scoped_fixture])

DOCUMENTED = (TypeError, ValueError, hs.SimulationError)
S = hs.StateIndex

#: floats a user (or an RL agent) can produce: ordinary, huge, tiny, special
any_float = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.floats(-1e3, 1e3),
    st.sampled_from([0.0, -0.0, 1e308, -1e308, 5e-324, math.nan, math.inf, -math.inf, 3.4e9]),
)
#: values that are not floats at all
non_float = st.one_of(st.none(), st.booleans(), st.text(max_size=4), st.just([1.0, 2.0]),
                      st.just(1 + 2j), st.just(object()), st.just(np.zeros((2, 2))))


@pytest.fixture(scope="module")
def models():
    """The default T-REX, one with ground contact and actuators, one in autorotation."""
    return [hs.Helicopter(),
            hs.Helicopter(components={"ground_contact": True, "actuators": True}),
            hs.Helicopter(engine="off", inflow="uniform")]


@st.composite
def states(draw, nx):
    """A hover state with up to 4 entries replaced; returns (x, changed entry names)."""
    x = np.zeros(nx)
    x[S.x_Z] = -draw(st.sampled_from([30.0, 0.3, 2.0]))
    x[S.Omega] = 141.37
    x[S.lambda_0] = 0.05
    changed = set()
    for _ in range(draw(st.integers(0, 4))):
        i = draw(st.integers(0, nx - 1))
        x[i] = draw(st.one_of(any_float, st.floats(-2.0, 2.0).map(lambda d, i=i: x[i] * (1 + d))))
        changed.add(i)
    return x, changed


def vector_or_junk(n, scale):
    """A valid (n,) vector, one with special entries, or something that is not one."""
    return st.one_of(
        st.lists(st.floats(-scale, scale), min_size=n, max_size=n).map(np.array),
        st.lists(any_float, min_size=n, max_size=n),
        st.lists(st.floats(-scale, scale), min_size=0, max_size=n + 2),
        non_float,
    )


def names_argument(msg: str, args) -> bool:
    return any(f"'{a}'" in msg or f"{a} " in msg or f"{a}=" in msg or msg.startswith(a) for a in args)


def check_outcome(call, bad_args, nx=None):
    """Run call(); a result must be finite; an exception documented and clear."""
    try:
        out = call()
    except hs.SimulationError as e:
        event(f"raised {type(e).__name__}")   # counted by --hypothesis-show-statistics
        msg = str(e)
        assert "t = " in msg or "failed" in msg, msg
        if isinstance(e, hs.EnvelopeError):
            assert e.state in msg and np.all(np.isfinite(e.x)) and math.isfinite(e.t)
        return "simulation"
    except (TypeError, ValueError) as e:
        event(f"raised {type(e).__name__}")
        msg = str(e)
        assert bad_args, f"valid arguments raised {type(e).__name__}: {msg}"
        assert names_argument(msg, bad_args), f"{type(e).__name__} names none of {bad_args}: {msg}"
        return "rejected"
    event("returned")
    if isinstance(out, np.ndarray):
        assert np.all(np.isfinite(out)), out
        if nx is not None:
            assert out.shape == (nx,)
    elif isinstance(out, dict):
        for k, v in out.items():
            if isinstance(v, (float, np.ndarray)):
                assert np.all(np.isfinite(v)), (k, v)
    return "ok"


def state_is_bad(x, changed):
    return any(not math.isfinite(x[i]) for i in changed)


@FUZZ
@given(data=st.data())
def test_step_returns_a_finite_state_or_a_documented_error(models, data):
    heli = data.draw(st.sampled_from(models))
    x, changed = data.draw(states(heli.nx))
    bad = ["x"] if state_is_bad(x, changed) else []
    kw = {}
    u = data.draw(st.one_of(st.just([0.1, 0.0, 0.0, 0.0]), vector_or_junk(4, 0.5)))
    bad.append("u")
    if data.draw(st.booleans()):
        kw["dt"] = data.draw(st.one_of(st.floats(1e-5, 5e-3), any_float, non_float))
        bad.append("dt")
    if data.draw(st.booleans()):
        kw["n"] = data.draw(st.one_of(st.integers(0, 30), st.integers(), non_float))
        bad.append("n")
    for name, scale in (("wind", 20.0), ("force", 100.0), ("moment", 10.0)):
        if data.draw(st.booleans()):
            kw[name] = data.draw(vector_or_junk(3, scale))
            bad.append(name)
    if data.draw(st.booleans()):
        kw["t"] = data.draw(st.one_of(st.floats(0, 100), any_float, non_float))
        bad.append("t")
    if isinstance(kw.get("n"), int) and not isinstance(kw["n"], bool) and kw["n"] > 30:
        kw["n"] = 30  # bounded run time; huge counts are in the C fuzzer
    check_outcome(lambda: heli.step(x, u, **kw), bad, heli.nx)


@FUZZ
@given(data=st.data())
def test_derivative_and_loads_return_finite_values_or_a_documented_error(models, data):
    heli = data.draw(st.sampled_from(models[:2]))
    x, changed = data.draw(states(heli.nx))
    bad = ["x"] if state_is_bad(x, changed) else []
    u = data.draw(st.one_of(st.just([0.1, 0.0, 0.0, 0.0]), vector_or_junk(4, 0.5)))
    wind = data.draw(st.one_of(st.none(), vector_or_junk(3, 20.0)))
    bad += ["u", "wind"]
    check_outcome(lambda: heli.derivative(x, u, wind=wind), bad, heli.nx)
    check_outcome(lambda: heli.loads(x, u, wind=wind), bad)


param_names = [name for name, *_ in hs._core.param_table()]


@FUZZ
@given(changes=st.dictionaries(st.sampled_from(param_names), st.one_of(any_float, non_float,
                                                                        st.integers(-10, 10)),
                               min_size=1, max_size=3))
def test_parameters_are_accepted_or_rejected_by_name(changes):
    try:
        p = hs.Params.trex(**changes)
    except hs.ParameterError as e:
        msg = str(e)
        # the rule names the parameter it checks (possibly a related one, e.g. the blade
        # radius R_rot for y_G_bl, or the inertia products together)
        assert any(f"'{n}'" in msg for n in param_names), msg
        return
    # accepted: every value is finite and the model builds and steps (or stops clearly)
    for v in p.to_dict().values():
        assert math.isfinite(v)
    try:
        heli = hs.Helicopter(p)
    except hs.ParameterError as e:
        assert any(f"'{n}'" in str(e) for n in param_names), str(e)
        return
    check_outcome(lambda: heli.step(heli.initial_state(altitude=30.0), [0.1, 0, 0, 0], n=2), [])


env_names = list(hs.Helicopter.ENVELOPE)


@FUZZ
@given(env=st.dictionaries(st.one_of(st.sampled_from(env_names), st.text(max_size=5)),
                           st.one_of(any_float, non_float, st.integers(-3, 3)), max_size=3))
def test_envelope_settings_are_accepted_or_rejected_by_name(env):
    try:
        heli = hs.Helicopter(envelope=env)
    except (TypeError, ValueError) as e:
        assert any(f"'{k}'" in str(e) or repr(k) in str(e) for k in env), str(e)
        return
    assert set(heli.envelope) == set(env_names)
    check_outcome(lambda: heli.step(heli.initial_state(altitude=30.0), [0.1, 0, 0, 0], n=2), [])


@settings(FUZZ, max_examples=max(3, N_EXAMPLES // 5))
@given(V=st.tuples(st.floats(-15, 15), st.floats(-5, 5), st.floats(-5, 5)),
       altitude=st.one_of(st.floats(0.0, 100.0), any_float), engine=st.sampled_from(["on", "off"]))
def test_trim_converges_fails_clearly_or_rejects(models, V, altitude, engine):
    try:
        tr = hs.trim(models[0], *V, altitude=altitude, engine=engine, max_iter=3, settle_revs=2)
    except hs.TrimError as e:
        assert "did not converge" in str(e) and np.all(np.isfinite(e.result.controls))
        return
    except ValueError as e:
        assert "altitude" in str(e), str(e)
        assert not (math.isfinite(altitude) and altitude >= 0.0)
        return
    assert np.all(np.isfinite(tr.controls)) and np.all(np.isfinite(tr.state))


@FUZZ
@given(seed=st.one_of(st.integers(0, 2**64 - 1), st.integers(), non_float),
       altitude=any_float, W20=any_float, V=any_float, dt=any_float)
def test_dryden_returns_finite_gusts_or_rejects(seed, altitude, W20, V, dt):
    try:
        d = hs.Dryden(seed, altitude=altitude, W20=W20)
    except (TypeError, ValueError) as e:
        assert names_argument(str(e), ["seed", "altitude", "W20"]), str(e)
        return
    check_outcome(lambda: d.step(V, dt), ["airspeed", "dt"])


@FUZZ
@given(t_end=st.one_of(st.floats(1e-3, 0.02), any_float, non_float),
       u=st.one_of(st.just([0.1, 0, 0, 0]), vector_or_junk(4, 0.5)),
       record_every=st.one_of(st.integers(1, 3), st.integers(-2, 0), non_float))
def test_simulate_returns_a_finite_history_or_a_documented_error(models, t_end, u, record_every):
    heli = models[0]
    x0 = heli.initial_state(altitude=30.0)
    if isinstance(t_end, float) and t_end > 0.05:
        t_end = 0.05  # bounded run time
    try:
        th = hs.simulate(heli, x0, t_end, u=u, record_every=record_every)
    except DOCUMENTED as e:
        if not isinstance(e, hs.SimulationError):
            assert names_argument(str(e), ["t_end", "u", "record_every"]), str(e)
        return
    assert np.all(np.isfinite(th.x)) and np.all(np.isfinite(th.t))
