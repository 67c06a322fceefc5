"""helisim.distributed: Monte-Carlo studies on a local Ray with two workers.

Ray is started once for the module (``num_cpus=2``: this machine's cores) and
shut down at the end.  The chunk function is the real one a user runs: every
chunk trims the model and steps its cases in one helisim.Batch.
"""
from __future__ import annotations

import numpy as np
import pytest

pd = pytest.importorskip("pandas", reason="helisim.distributed needs pandas (the 'distributed' extra)")
ray = pytest.importorskip("ray", reason="helisim.distributed needs Ray (the 'distributed' extra)")

from helisim import distributed as hd  # noqa: E402
from helisim.studies import collective_step_chunk, worker_cache  # noqa: E402


@pytest.fixture(scope="module")
def local_ray(tmp_path_factory):
    # Ray's workers start in the driver's working directory with it on sys.path: from the
    # repository root they would import the source tree's helisim (no compiled _core)
    # instead of the installed one, so start Ray from an empty folder
    import os

    cwd = os.getcwd()
    os.chdir(tmp_path_factory.mktemp("ray"))
    try:
        ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    finally:
        os.chdir(cwd)
    yield
    ray.shutdown()


def _study(n=12):
    rng = np.random.default_rng(7)
    return pd.DataFrame({"dtheta_0": rng.uniform(-1.0, 2.0, n),
                         "P_max": rng.choice([700.0, 1600.0], n)},
                        index=pd.RangeIndex(100, 100 + n, name="case"))


CONST = {"duration": 0.25}


def test_two_ray_workers_equal_the_serial_run_row_for_row(local_ray):
    study = _study()
    serial = hd.run_study(study, collective_step_chunk, CONST, chunk_size=4, backend="serial",
                          progress=False)
    dist = hd.run_study(study, collective_step_chunk, CONST, chunk_size=4, num_workers=2,
                        progress=False)
    assert serial.ok and dist.ok
    assert dist.chunks_run == 3 and dist.chunks_resumed == 0
    # same index, same columns (the study's first), same values bit for bit: the
    # chunks are deterministic C batch runs, wherever they execute
    pd.testing.assert_frame_equal(dist.table, serial.table, check_exact=True)
    assert list(dist.table.columns[:2]) == ["dtheta_0", "P_max"]
    # a per-worker cache (model and trims built once per worker) changes nothing
    cached = hd.run_study(study, collective_step_chunk, CONST, chunk_size=4, num_workers=2,
                          init_fn=worker_cache, progress=False)
    pd.testing.assert_frame_equal(cached.table, serial.table, check_exact=True)
    # and the outcomes are physical: more collective climbs faster, with either engine
    t = dist.table
    for P in (700.0, 1600.0):
        e = t[t.P_max == P].sort_values("dtheta_0")
        assert np.all(np.diff(e.climb_rate) > 0), e
    assert np.all((t.Omega_min > 0.9 * 141.37) & (t.status == "ok"))


def test_a_failing_chunk_is_reported_with_its_inputs_and_a_rerun_resumes(local_ray, tmp_path):
    study = _study()
    bad = study.copy()
    bad.loc[105, "P_max"] = -1.0         # row 105 sits in the second chunk (rows 104-107)
    res = hd.run_study(bad, collective_step_chunk, CONST, chunk_size=4, num_workers=2,
                       checkpoint=tmp_path, progress=False)
    assert len(res.failures) == 1
    f = res.failures[0]
    assert f.chunk == 1 and list(f.rows.index) == [104, 105, 106, 107]
    assert "ValueError" in f.error and "105" in f.error and "P_max" in f.error
    assert "chunk 1 (rows 104..107" in str(f)
    # the other chunks completed and were checkpointed
    assert sorted(res.table.index) == [100, 101, 102, 103, 108, 109, 110, 111]
    assert len(list(tmp_path.glob("chunk_*.pkl"))) == 2
    # rerun with the row fixed: only the failed chunk runs; the result equals a fresh run
    again = hd.run_study(study, collective_step_chunk, CONST, chunk_size=4, num_workers=2,
                         checkpoint=tmp_path, progress=False)
    assert again.ok and again.chunks_resumed == 2 and again.chunks_run == 1
    fresh = hd.run_study(study, collective_step_chunk, CONST, chunk_size=4, backend="serial",
                         progress=False)
    pd.testing.assert_frame_equal(again.table, fresh.table, check_exact=True)


def test_changed_inputs_are_not_taken_from_the_checkpoint(tmp_path):
    study = _study(4)
    hd.run_study(study, collective_step_chunk, CONST, chunk_size=4, backend="serial",
                 checkpoint=tmp_path, progress=False)
    changed = study.copy()
    changed["dtheta_0"] += 0.5
    res = hd.run_study(changed, collective_step_chunk, CONST, chunk_size=4, backend="serial",
                       checkpoint=tmp_path, progress=False)
    assert res.chunks_resumed == 0 and res.chunks_run == 1


@pytest.mark.parametrize("kw, msg", [
    (dict(chunk_size=0), "chunk_size"), (dict(chunk_size=2.5), "chunk_size"),
    (dict(backend="dask"), "backend"), (dict(num_workers=0), "num_workers"),
])
def test_bad_arguments_name_the_argument(kw, msg):
    with pytest.raises(ValueError, match=msg):
        hd.run_study(_study(2), collective_step_chunk, CONST, progress=False, **kw)


def test_study_must_be_a_dataframe_with_a_unique_index():
    with pytest.raises(TypeError, match="study"):
        hd.run_study({"dtheta_0": [0.0]}, collective_step_chunk, progress=False)
    s = _study(2)
    s.index = [1, 1]
    with pytest.raises(ValueError, match="unique"):
        hd.run_study(s, collective_step_chunk, progress=False)


# ------------------------------------------------ the engine-failure study (H-V diagram)
def test_engine_failure_cases_show_the_height_velocity_avoid_region():
    """The shape every published height-velocity diagram has: an engine failure
    in hover at an intermediate height crashes (too high to cushion on the rotor's
    stored energy, too low to build up autorotative descent and flare), while one
    just above the ground and one high up land.  Scripted autorotation, no wind."""
    from helisim.studies import engine_failure_chunk

    rows = pd.DataFrame({"height": [2.5, 10.0, 40.0], "speed": [0.0, 0.0, 0.0]})
    out = engine_failure_chunk({}, rows)
    assert list(out.success) == [True, False, True], out
    assert out.reason[1].startswith("crash")
    assert np.all(out.Omega_min < 141.37) and np.all(out.time > 0)
    # landing sink rates inside the 2 m/s gate where it landed
    assert np.all(out.sink_rate[out.success] < 2.0)


def test_engine_failure_chunk_rejects_bad_rows():
    from helisim.studies import engine_failure_chunk

    with pytest.raises(KeyError, match="speed"):
        engine_failure_chunk({}, pd.DataFrame({"height": [10.0]}))
    with pytest.raises(ValueError, match=r"rows \[1\].*height"):
        engine_failure_chunk({}, pd.DataFrame({"height": [10.0, -1.0], "speed": [0.0, 0.0]}))
