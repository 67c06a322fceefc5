"""Gymnasium environments (helisim.envs): API checks, vector = single, autoreset,
observation bounds, touchdown detection, baselines, SB3 adapter."""
from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

gymnasium = pytest.importorskip("gymnasium", reason="the rl/test extra (gymnasium) is not installed")

import helisim as hs  # noqa: E402
from helisim.envs import baselines  # noqa: E402
from helisim.envs._sim import DEG, AutorotationSim  # noqa: E402
from helisim.state import StateIndex as S  # noqa: E402

IDS = ("helisim/Hover-v0", "helisim/Autorotation-v0")


def make_vec(env_id, n, **kw):
    return gymnasium.make_vec(env_id, n, vectorization_mode="vector_entry_point", **kw)


def test_helisim_imports_without_gymnasium():
    code = ("import sys; sys.modules['gymnasium'] = None; import helisim; "
            "assert 'helisim.envs' not in sys.modules; print(helisim.Helicopter().nx)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd="/")
    assert out.returncode == 0, out.stderr


@pytest.mark.parametrize("env_id", IDS)
def test_registered_and_gymnasium_check_env(env_id):
    from gymnasium.utils.env_checker import check_env

    env = gymnasium.make(env_id)
    check_env(env.unwrapped, skip_render_check=False)
    venv = make_vec(env_id, 2)
    assert isinstance(venv, gymnasium.vector.VectorEnv)
    assert venv.metadata["autoreset_mode"] == gymnasium.vector.AutoresetMode.NEXT_STEP


@pytest.mark.parametrize("env_id", IDS)
def test_sb3_check_env(env_id):
    pytest.importorskip("stable_baselines3", reason="the rl/test extra (stable-baselines3) is not installed")
    from stable_baselines3.common.env_checker import check_env

    check_env(gymnasium.make(env_id).unwrapped, warn=True)


def test_action_mapping_onto_table1():
    env = gymnasium.make("helisim/Autorotation-v0").unwrapped
    sim = env.sim
    P = sim.P
    lo = np.array([P.theta_0_min, P.theta_1c_min, P.theta_1s_min, P.theta_TR_min])
    hi = np.array([P.theta_0_max, P.theta_1c_max, P.theta_1s_max, P.theta_TR_max])
    np.testing.assert_allclose(np.degrees(hi), [13, 6, 6, 20])   # paper Table 1
    np.testing.assert_allclose(sim.action_to_controls(-np.ones(4)), lo)
    np.testing.assert_allclose(sim.action_to_controls(np.ones(4)), hi)
    np.testing.assert_allclose(sim.action_to_controls(np.full(4, 5.0)), hi)   # clipped
    np.testing.assert_allclose(sim.action_to_controls(np.zeros(4)), (lo + hi) / 2)
    assert np.isclose(env.dt, 11 * hs.Helicopter().dt_default)   # 20.4 ms, 49 Hz


@pytest.mark.parametrize("env_id", IDS)
def test_vector_of_one_equals_single_env_with_autoreset(env_id):
    """Same seed, same actions: the vector env of one gives the single env's numbers
    exactly, and on the step after an episode's end (autoreset, action ignored) it
    returns what the single env's reset() (no seed: its stream goes on) returns."""
    rng = np.random.default_rng(0)
    nsteps = 700 if "Autorotation" in env_id else 600
    actions = rng.uniform(-0.3, 0.3, size=(nsteps, 4))
    if "Hover" in env_id:     # near-trim collective plus noise: episodes end by drift
        actions[:, 0] += 0.25
    env = gymnasium.make(env_id).unwrapped
    venv = make_vec(env_id, 1)
    o_s, _ = env.reset(seed=7)
    obs, _ = venv.reset(seed=7)
    np.testing.assert_array_equal(obs[0], o_s)
    single_done = False
    ended = 0
    for a in actions:
        obs, r, te, tr, info = venv.step(a[None])
        if single_done:          # the vector env's autoreset step
            o_s, _ = env.reset()
            np.testing.assert_array_equal(obs[0], o_s)
            assert r[0] == 0.0 and not te[0] and not tr[0]
            single_done = False
            continue
        o_s, r_s, te_s, tr_s, info_s = env.step(a)
        np.testing.assert_array_equal(obs[0], o_s)
        assert r[0] == r_s and te[0] == te_s and tr[0] == tr_s
        for key, val in info_s.items():
            assert info["_" + key][0], key
            assert info[key][0] == val, key
        single_done = te_s or tr_s
        ended += single_done
    assert ended >= 2, "the rollout must cover at least two episode ends"


def test_vector_info_masks_copies_and_seeding():
    venv = make_vec("helisim/Autorotation-v0", 3)
    o1, _ = venv.reset(seed=11)
    o2, _ = venv.reset(seed=11)
    np.testing.assert_array_equal(o1, o2)
    o3, _ = venv.reset(seed=12)
    np.testing.assert_array_equal(o3[0], o1[1])     # sub-env i is seeded with seed + i
    assert not np.array_equal(o3[0], o1[0])
    assert not np.shares_memory(o1, venv.unwrapped.sim.x)
    venv.reset(seed=11)
    a = np.zeros((3, 4))   # do nothing: every episode ends (crash) within 10 s
    for _ in range(600):
        obs, r, te, tr, info = venv.step(a)
        assert not np.shares_memory(obs, venv.unwrapped.sim.x)
        assert info["_time"].all()
        if (te | tr).any():
            done = te | tr
            np.testing.assert_array_equal(info["_reason"], done)
            np.testing.assert_array_equal(info["_touchdown_sink_rate"], done)
            assert all(info["reason"][i] for i in np.flatnonzero(done))
            nxt = venv.step(a)
            assert np.all(nxt[1][done] == 0.0) and not nxt[2][done].any()   # autoreset step
            assert not nxt[4]["_time"][done].any()
            return
    pytest.fail("no episode ended")


def test_reset_options_set_the_initial_conditions():
    """reset(options=...) sets height, forward speed, heading, wind and turbulence of
    each sub-environment instead of drawing them (Monte-Carlo studies, the H-V
    diagram); a speed on the trim grid starts from that exact trim."""
    venv = make_vec("helisim/Autorotation-v0", 3, speed_grid=(0.0, 10.0))
    h = np.array([5.0, 20.0, 40.0])
    V = np.array([0.0, 10.0, 10.0])
    venv.reset(seed=1, options={"height": h, "speed": V, "heading": 0.5, "wind": 0.0, "W20": 0.0})
    sim = venv.unwrapped.sim
    x = sim.x
    np.testing.assert_allclose(-x[:, S.x_Z], h)
    np.testing.assert_allclose(sim.earth_velocity(x)[:, 0] ** 2 + sim.earth_velocity(x)[:, 1] ** 2,
                               V ** 2, atol=1e-9)
    np.testing.assert_allclose(x[:, S.psi], 0.5)
    assert np.all(sim.wind_mean == 0.0)
    with pytest.raises(ValueError, match="unknown reset option"):
        venv.reset(options={"altitude": 3.0})
    with pytest.raises(ValueError, match="'height' must be a scalar or have shape"):
        venv.reset(options={"height": [1.0, 2.0]})
    # without options the draws come back
    venv.reset(seed=1)
    assert not np.allclose(-sim.x[:, S.x_Z], h)


def test_observations_inside_space_and_finite_over_many_random_episodes():
    """Random full-range actions: every observation finite and inside the space; the
    unclipped observation inside the bounds at every step that did not end the episode."""
    for env_id in IDS:
        venv = make_vec(env_id, 16)
        sim = venv.unwrapped.sim
        lo, hi = sim.obs_bounds()
        space = venv.single_observation_space
        obs, _ = venv.reset(seed=3)
        rng = np.random.default_rng(1)
        episodes = 0
        for _ in range(400):
            obs, r, te, tr, info = venv.step(rng.uniform(-1, 1, size=(16, 4)))
            raw = sim.observe()
            assert np.all(np.isfinite(obs)) and np.all(np.isfinite(r))
            assert all(space.contains(o) for o in obs)
            live = ~(te | tr)
            assert np.all((raw[live] >= lo) & (raw[live] <= hi))
            episodes += int((te | tr).sum())
        assert episodes >= 16, f"{env_id}: only {episodes} episodes ended"


def _drop(w_down: float):
    """A level vehicle, skids 0.05 m above the ground, sinking at w_down, collective at minimum."""
    sim = AutorotationSim(1)
    sim.seed(0, 0)
    sim.reset_envs(np.ones(1, bool))
    x = sim.x[0].copy()
    x[S.phi] = x[S.theta] = 0.0
    x[S.p:S.r + 1] = 0.0
    x[S.u], x[S.v], x[S.w] = 0.0, 0.0, w_down
    x[S.x_Z] = -(sim.P.skid_z + 0.05)
    sim.batch.reset(np.ones(1, bool), x[None])
    sim.wind_mean[:] = 0.0
    sim.dryden[0] = hs.Dryden(1, W20=0.0)
    a = sim.controls_to_action(np.array([sim.P.theta_0_min, 0.0, 0.0, 0.0]))[None]
    for _ in range(200):
        r, te, tr, (info, ended) = sim.step(a, np.ones(1, bool))
        if sim.touched[0]:
            return info, sim, r[0]
    raise AssertionError("no touchdown")


@pytest.mark.parametrize("w_down", [1.0, 3.0])
def test_touchdown_sink_rate_and_crash_gate(w_down):
    """The recorded touchdown sink rate is the skid speed just before contact: the drop
    speed plus what 0.05 m of fall adds, bounded with a downward acceleration of at most
    3 g (gravity plus the negative thrust at the minimum collective; the fall takes
    < 0.05 s, so the speed cannot fall by more than 0.2 m/s either), and the crash gate
    at 2.0 m/s splits the two drops."""
    info, sim, _ = _drop(w_down)
    v = info["touchdown_sink_rate"][0]
    assert w_down - 0.2 <= v <= np.sqrt(w_down**2 + 2 * 3 * 9.81 * 0.05)
    assert (info["reason"][0] == "crash_sink") == (v > 2.0)


def test_do_nothing_crashes():
    res = baselines.evaluate("helisim/Autorotation-v0", baselines.do_nothing, 20, num_envs=20,
                             progress=False)
    assert res["success_rate"] == 0.0
    assert set(res["reasons"]) <= {"crash_sink", "crash_speed", "crash_attitude", "crash_tipover",
                                   "rotor_low", "attitude", "envelope"}


def test_scripted_autorotation_lands():
    """The task is solvable: the scripted controller lands in at least 80 % of 40
    randomised episodes (0.949 over seeds 0..999, README; with p = 0.949 the chance of
    fewer than 32 of 40 is below 0.5 %)."""
    res = baselines.evaluate("helisim/Autorotation-v0", baselines.ScriptedAutorotation(), 40,
                             num_envs=40, seed0=5000, progress=False)
    assert res["success_rate"] >= 0.8, res["reasons"]
    ok = res["success"]
    assert np.all(res["touchdown_sink_rate"][ok] <= 2.0)
    assert np.all(res["touchdown_horizontal_speed"][ok] <= 4.0)


def test_lqr_hover_holds_position():
    res = baselines.evaluate("helisim/Hover-v0", baselines.LQRHover(), 12, num_envs=12, progress=False)
    assert res["success_rate"] >= 0.9, res["reasons"]
    assert np.all(res["position_error_max"][res["success"]] <= 3.0)


def test_dlqr_matches_scalar_riccati():
    """Scalar system x+ = a x + b u: the Riccati fixed point p = q + a^2 p - (a b p)^2 / (r + b^2 p)
    has the closed form root; the gain is a b p / (r + b^2 p)."""
    a, b, q, r = 1.2, 0.5, 2.0, 1.0
    # p^2 b^2 - p (q b^2 + a^2 r - r) - q r = 0
    A2, B2, C2 = b * b, -(q * b * b + a * a * r - r), -q * r
    p = (-B2 + np.sqrt(B2 * B2 - 4 * A2 * C2)) / (2 * A2)
    K = baselines.dlqr(np.array([[a]]), np.array([[b]]), np.array([[q]]), np.array([[r]]))
    assert np.isclose(K[0, 0], a * b * p / (r + b * b * p), rtol=1e-8)


def test_c2d_matches_closed_form():
    A = np.array([[0.0, 1.0], [0.0, 0.0]])    # double integrator
    B = np.array([[0.0], [1.0]])
    Ad, Bd = baselines._c2d(A, B, 0.1)
    np.testing.assert_allclose(Ad, [[1, 0.1], [0, 1]], atol=1e-14)
    np.testing.assert_allclose(Bd, [[0.005], [0.1]], atol=1e-14)


def test_render_rgb_array():
    env = gymnasium.make("helisim/Autorotation-v0", render_mode="rgb_array")
    env.reset(seed=0)
    for _ in range(5):
        env.step(np.zeros(4))
    img = env.render()
    assert img.dtype == np.uint8 and img.ndim == 3 and img.shape[2] == 3
    assert img.std() > 5   # something is drawn
    venv = make_vec("helisim/Hover-v0", 2, render_mode="rgb_array")
    venv.reset(seed=0)
    frames = venv.render()
    assert len(frames) == 2 and frames[0].shape == img.shape


def test_sb3_adapter_vecenv_checks_and_short_training():
    sb3 = pytest.importorskip("stable_baselines3", reason="the rl/test extra (stable-baselines3) is not installed")
    from stable_baselines3.common.vec_env import VecCheckNan, VecMonitor

    from helisim.envs.sb3 import SB3VecEnv

    v = SB3VecEnv("helisim/Autorotation-v0", 4)
    v.seed(1)
    o1 = v.reset()
    v.seed(1)
    np.testing.assert_array_equal(o1, v.reset())
    assert o1.shape == (4, 21) and v.observation_space.contains(o1[0])
    seen = False
    for _ in range(600):
        obs, rew, dones, infos = v.step(np.zeros((4, 4)))
        assert rew.dtype == np.float32 and dones.dtype == bool and len(infos) == 4
        for i in np.flatnonzero(dones):
            term = infos[i]["terminal_observation"]
            assert v.observation_space.contains(term)
            assert not np.array_equal(term, obs[i])          # obs is the next episode's first
            assert infos[i]["TimeLimit.truncated"] is (infos[i]["reason"] == "timeout")
            seen = True
        if seen:
            break
    assert seen
    checked = VecCheckNan(VecMonitor(v), raise_exception=True)   # raises on NaN/inf in the rollouts
    model = sb3.PPO("MlpPolicy", checked, n_steps=32, batch_size=64, n_epochs=2, seed=0, device="cpu")
    before = [p.detach().clone() for p in model.policy.parameters()]
    model.learn(3 * 32 * 4)   # three updates
    assert model.num_timesteps >= 3 * 32 * 4
    after = list(model.policy.parameters())
    assert any(not np.allclose(b.numpy(), a.detach().numpy()) for b, a in zip(before, after))


def test_reset_of_some_environments_leaves_the_others_clocks():
    """Each sub-environment keeps its own episode clock: resetting one starts its clock
    at 0 and leaves the running episodes' elapsed time (control steps x T) alone, so
    their time limits and the autorotation's touchdown timing stay theirs."""
    from helisim.envs._sim import HoverSim

    sim = HoverSim(3)
    for i in range(3):
        sim.seed(i, i)
    sim.reset_envs(np.ones(3, bool))
    a = np.zeros((3, 4))
    for _ in range(4):
        sim.step(a, np.ones(3, bool))
    sim.reset_envs(np.array([False, True, False]))
    # 4 control steps of T: the clock is a sum of 4 equal doubles, exact to rounding
    np.testing.assert_allclose(sim.t, [4 * sim.dt_ctrl, 0.0, 4 * sim.dt_ctrl], rtol=1e-12, atol=0)


@pytest.mark.parametrize("env_id", IDS)
def test_heading_and_height_observations_at_reset(env_id):
    """At an episode's start the vehicle points at the target heading, so the heading
    observation (relative to it, README) is sin 0 = 0, cos 0 = 1 whatever the drawn
    heading; the height observation is the skids' height above the ground / 20 m,
    here checked against the mean height of the four skid end points (rotated by
    skid_kinematics): the ends are symmetric about the CG in x and y, so their mean
    lies skid_z = 0.25 m below the CG along the body z axis, whose height differs
    from the observation by skid_z (1 - cos phi cos theta) < 0.25 (1 - cos^2 5 deg)
    = 2 mm at the trims' attitudes (< 5 deg, checked); a wrong sign of the skid
    offset is off by 0.5 m."""
    venv = make_vec(env_id, 4)
    venv.reset(seed=21)
    sim = venv.unwrapped.sim
    o = sim.observe()
    assert len(set(np.round(sim.psi_ref, 6))) == 4            # four different headings
    np.testing.assert_allclose(o[:, 4], 0.0, atol=1e-12)      # sin(psi - psi_ref)
    np.testing.assert_allclose(o[:, 5], 1.0, atol=1e-12)      # cos(psi - psi_ref)
    h_skids, _ = sim.skid_kinematics(sim.x)
    assert np.all(np.abs(sim.x[:, S.phi]) < 5 * DEG) and np.all(np.abs(sim.x[:, S.theta]) < 5 * DEG)
    np.testing.assert_allclose(20.0 * o[:, 12], h_skids.mean(axis=1), atol=0.002)


def test_hover_failure_ends_with_the_penalty():
    """A hover episode that ends by failure (full cyclic: the attitude limit within a
    few seconds) pays the README's -50 end penalty: a step's reward is otherwise in
    [-0.5, 1] (1 minus four capped terms of weights 1, 0.3, 0.1, 0.1), so the last
    reward is at most 1 - 50 = -49 and every earlier one at least -0.5."""
    from helisim.envs._sim import HoverSim

    sim = HoverSim(1)
    sim.seed(0, 3)
    sim.reset_envs(np.ones(1, bool))
    a = sim.controls_to_action(sim.trim.controls)[None].copy()
    a[0, 1] = a[0, 2] = 1.0
    for _ in range(500):
        r, te, tr, (info, ended) = sim.step(a, np.ones(1, bool))
        if te[0] or tr[0]:
            break
        assert r[0] >= -0.5
    assert te[0] and info["reason"][0] in ("attitude", "drift", "ground", "envelope")
    assert r[0] <= -49.0


@pytest.mark.parametrize("w_down", [1.0, 3.0])
def test_touchdown_step_charges_the_impact(w_down):
    """The touchdown step's reward carries the README's impact terms
    -2 sink_rate - 1 horizontal_speed [per m/s] (plus the end's +10 / -10 where the
    episode ends at this step: a crash, here the 3 m/s drop); the per-second terms
    are never positive, so the reward is at most these."""
    info, sim, r = _drop(w_down)
    v, vh = info["touchdown_sink_rate"][0], info["touchdown_horizontal_speed"][0]
    assert v > 0.5                       # a real impact (w_down - 0.2 at least, above)
    end = {"": 0.0, "landed": 10.0}.get(info["reason"][0], -10.0)
    assert r <= -2.0 * v - 1.0 * vh + end


def test_train_autorotation_example_runs_end_to_end(tmp_path):
    """examples/train_autorotation.py at toy size: trains (residual PPO), validates on
    held-out seeds, keeps the best policy, evaluates it on seeds 0..n-1 and writes
    its files; the kept policy reloads and flies the same evaluation."""
    pytest.importorskip("stable_baselines3", reason="the rl/test extra (stable-baselines3) is not installed")
    import json
    from pathlib import Path

    script = Path(__file__).resolve().parents[1] / "examples" / "train_autorotation.py"
    if not script.exists():
        pytest.fail(f"{script} is missing (the test runs from the source tree)")
    out = tmp_path / "run"
    proc = subprocess.run([sys.executable, str(script), "--residual", "--minutes", "0.05",
                           "--n-envs", "4", "--n-steps", "16", "--val-episodes", "4",
                           "--val-every", "1", "--eval-episodes", "4", "--threads", "1",
                           "--out", str(out)], capture_output=True, text=True, cwd=tmp_path,
                          timeout=600)
    assert proc.returncode == 0, proc.stderr[-3000:]
    for f in ("model.zip", "vecnormalize.pkl", "learning_curve.csv", "learning_curve.png",
              "train.json", "result.json"):
        assert (out / f).stat().st_size > 0, f
    meta = json.loads((out / "train.json").read_text())
    res = json.loads((out / "result.json").read_text())
    assert meta["residual"] is True and meta["updates"] >= 1
    # validations: the untrained policy's, one per update, the final one
    assert len(meta["validation"]) >= meta["updates"] + 1
    assert meta["kept_validation_success"] == max(v[2] for v in meta["validation"])
    assert res["eval_episodes"] == 4 and len(res["success"]) == 4
    assert res["success_rate"] == np.mean(res["success"])


def test_shipped_trained_policy_lands_at_least_as_often_as_the_scripted_one():
    """The trained residual policy in examples/results (README table: 0.988 against the
    scripted 0.949 on seeds 0..999) reloads and flies: on 60 fresh seeds (20000..)
    it lands in at least 90 % (with p = 0.988 the chance of fewer than 54 of 60 is
    below 0.1 %) and in no fewer episodes than the scripted controller minus 2 (a
    margin for the seeds where both are near the crash limits)."""
    pytest.importorskip("stable_baselines3", reason="the rl/test extra (stable-baselines3) is not installed")
    import json
    from pathlib import Path

    from stable_baselines3 import PPO
    from stable_baselines3.common.vec_env import VecNormalize

    from helisim.envs.sb3 import SB3VecEnv

    run = Path(__file__).resolve().parents[1] / "examples" / "results" / "ppo_residual_autorotation"
    if not (run / "model.zip").exists():
        pytest.fail(f"{run}/model.zip is missing (the test runs from the source tree)")
    assert json.loads((run / "train.json").read_text())["residual"] is True
    model = PPO.load(run / "model.zip", device="cpu")
    vn = VecNormalize.load(str(run / "vecnormalize.pkl"), SB3VecEnv("helisim/Autorotation-v0", 1))
    vn.training = False
    scripted = baselines.ScriptedAutorotation()

    def trained(obs, venv):
        a, _ = model.predict(vn.normalize_obs(obs), deterministic=True)
        return np.clip(scripted(obs, venv) + a, -1.0, 1.0)

    kw = dict(num_envs=60, seed0=20000, progress=False)
    res = baselines.evaluate("helisim/Autorotation-v0", trained, 60, **kw)
    ref = baselines.evaluate("helisim/Autorotation-v0", baselines.ScriptedAutorotation(), 60, **kw)
    assert res["success"].sum() >= 54, res["reasons"]
    assert res["success"].sum() >= ref["success"].sum() - 2, (res["reasons"], ref["reasons"])
