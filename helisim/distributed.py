"""Monte-Carlo studies over Ray: one :class:`helisim.Batch` per chunk of cases.

A *study* is a table (a pandas DataFrame), one row per case: initial
conditions, seeds and parameter overrides.  :func:`run_study` splits it
into chunks of ``chunk_size`` rows, runs each chunk on a Ray worker as one
call of a *chunk function* (which typically steps all of the chunk's
vehicles in one ``helisim.Batch``), and gathers the outcomes into one table
with the study's columns first.

- The study's constants (model parameters, controller settings, ...) are put
  in Ray's object store once and handed to each worker (a Ray actor) once,
  when it starts: a worker builds its model once and reuses it for every
  chunk it runs, so nothing large travels per task.
- A chunk that raises does not lose the others: it is reported in
  :attr:`StudyResult.failures` with its inputs and the error, and the rest
  of the study completes.
- With ``checkpoint=folder`` every finished chunk is written there (a pandas
  pickle, exact dtypes) as soon as it arrives, named with a fingerprint of its
  inputs, the chunk function and the constants; a rerun of the
  same study skips the chunks already done (resume after a crash, a
  Ctrl-C, or after fixing a failing chunk).
- ``ray_address=None`` and no running Ray: a local Ray is started with
  ``num_workers`` CPUs (``ray.init()``), so the same call runs unchanged on a
  laptop and, with ``ray_address="auto"`` (or a ``ray://`` URL), on a
  cluster.  ``backend="serial"`` runs the same chunks in this process
  without Ray (the reference the distributed run must equal row for row).

Ray and pandas come with the ``distributed`` extra:
``pip install "helisim[distributed]"``.

The chunk function is ``fn(constants, rows) -> DataFrame`` with one output
row per input row (same order); it must be a module-level function (it is
pickled to the workers).  :func:`helisim.studies.engine_failure_chunk` is the
built-in one (engine failure, scripted autorotation, touchdown outcomes).
"""
from __future__ import annotations

import hashlib
import json
import time
import traceback
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable

import numpy as np

__all__ = ["StudyResult", "ChunkFailure", "run_study", "split"]


def _pd():
    try:
        import pandas as pd
    except ImportError as e:  # pragma: no cover - exercised only without the extra
        raise ImportError("helisim.distributed needs pandas: pip install 'helisim[distributed]'") from e
    return pd


def _ray():
    try:
        import ray
    except ImportError as e:  # pragma: no cover - exercised only without the extra
        raise ImportError("helisim.distributed needs Ray: pip install 'helisim[distributed]'") from e
    return ray


@dataclass
class ChunkFailure:
    """A chunk whose function raised: its index, its input rows and the error."""

    chunk: int
    rows: Any            # the chunk's input DataFrame
    error: str           # "ExceptionType: message"
    traceback: str

    def __str__(self) -> str:
        idx = list(self.rows.index)
        span = f"rows {idx[0]}..{idx[-1]}" if idx else "no rows"
        return f"chunk {self.chunk} ({span}, {len(idx)} cases) failed: {self.error}"


@dataclass
class StudyResult:
    """Outcome of :func:`run_study`.

    Attributes
    ----------
    table : pandas.DataFrame
        The study's rows that completed (original index, in study order), its
        columns followed by the chunk function's outcome columns.
    failures : list of ChunkFailure
        Chunks that raised (the other chunks are in ``table``).
    chunks_run, chunks_resumed : int
        Chunks computed in this call, and chunks read back from the checkpoint.
    wall_time : float
        Seconds for the whole call (Ray start-up included when it started Ray).
    """

    table: Any
    failures: list = field(default_factory=list)
    chunks_run: int = 0
    chunks_resumed: int = 0
    wall_time: float = 0.0

    @property
    def ok(self) -> bool:
        return not self.failures

    def __repr__(self) -> str:
        return (f"StudyResult({len(self.table)} rows, {self.chunks_run} chunks run, "
                f"{self.chunks_resumed} resumed, {len(self.failures)} failed, "
                f"{self.wall_time:.1f} s)")


def split(study, chunk_size: int) -> list:
    """The study's rows in consecutive chunks of at most ``chunk_size`` rows."""
    if isinstance(chunk_size, bool) or not isinstance(chunk_size, (int, np.integer)) or chunk_size < 1:
        raise ValueError(f"chunk_size must be a positive int, got {chunk_size!r}")
    n = len(study)
    return [study.iloc[i:i + chunk_size] for i in range(0, n, int(chunk_size))]


def _fingerprint(rows, fn: Callable, constants) -> str:
    h = hashlib.sha256()
    h.update(f"{fn.__module__}.{fn.__qualname__}".encode())
    h.update(json.dumps(constants, sort_keys=True, default=repr).encode())
    h.update(rows.to_csv().encode())
    return h.hexdigest()[:16]


def _run_chunk(fn, constants, state, rows):
    """Call the chunk function and check its output: one row per input row."""
    out = fn(constants, rows) if state is None else fn(constants, rows, state)
    pd = _pd()
    if not isinstance(out, pd.DataFrame):
        raise TypeError(f"the chunk function must return a pandas DataFrame, got {type(out).__name__}")
    if len(out) != len(rows):
        raise ValueError(f"the chunk function returned {len(out)} rows for {len(rows)} cases")
    out = out.set_axis(rows.index)
    clash = set(out.columns) & set(rows.columns)
    if clash:
        raise ValueError(f"outcome columns clash with the study's columns: {sorted(clash)}")
    return pd.concat([rows, out], axis=1)


class _Worker:
    """Body of the Ray actor: holds the constants (and the function's state) for its life."""

    def __init__(self, fn, constants, init_fn):
        self.fn, self.constants = fn, constants
        self.state = init_fn(constants) if init_fn is not None else None

    def run(self, k: int, rows):
        try:
            return k, _run_chunk(self.fn, self.constants, self.state, rows), None
        except Exception as e:  # reported with the chunk's inputs; the study goes on
            return k, None, (f"{type(e).__name__}: {e}", traceback.format_exc())


def run_study(study, fn: Callable, constants: dict | None = None, *, chunk_size: int = 256,
              num_workers: int | None = None, backend: str = "ray", checkpoint=None,
              ray_address: str | None = None, init_fn: Callable | None = None,
              progress: bool = True) -> StudyResult:
    """Run a Monte-Carlo study chunk by chunk, on Ray workers or serially.

    Parameters
    ----------
    study : pandas.DataFrame
        One row per case (any columns the chunk function understands).
    fn : callable
        ``fn(constants, rows) -> DataFrame`` (or ``fn(constants, rows, state)``
        with ``init_fn``): one outcome row per case, same order.  Module-level.
    constants : dict, optional
        Everything the cases share (parameters, settings); shipped once per worker.
    chunk_size : int
        Cases per chunk (one Batch each): larger chunks amortise the per-task
        overhead, smaller ones balance the load (see benchmarks/bench_distributed.py).
    num_workers : int, optional
        Ray actors to run the chunks (default: the CPUs Ray reports).
    backend : {"ray", "serial"}
        "serial" runs the same chunks in this process (no Ray).
    checkpoint : str or Path, optional
        Folder for finished chunks; a rerun skips those already there (a chunk
        whose inputs or constants changed is run again).
    ray_address : str, optional
        Passed to ``ray.init(address=...)`` when Ray is not yet initialised;
        ``None`` starts a local Ray.
    init_fn : callable, optional
        ``init_fn(constants) -> state``, run once per worker (e.g. build the
        model and trims), passed as the third argument of ``fn``.
    progress : bool
        A tqdm progress bar over the chunks.

    Returns
    -------
    StudyResult
    """
    pd = _pd()
    if not isinstance(study, pd.DataFrame):
        raise TypeError(f"study must be a pandas DataFrame, got {type(study).__name__}")
    if not callable(fn):
        raise TypeError("fn must be callable: fn(constants, rows) -> DataFrame")
    if backend not in ("ray", "serial"):
        raise ValueError(f"backend must be 'ray' or 'serial', got {backend!r}")
    if num_workers is not None and (isinstance(num_workers, bool) or not isinstance(num_workers, int)
                                    or num_workers < 1):
        raise ValueError(f"num_workers must be a positive int, got {num_workers!r}")
    if not study.index.is_unique:
        raise ValueError("the study's index must be unique (rows are matched by it)")
    constants = {} if constants is None else constants
    t0 = time.perf_counter()
    chunks = split(study, chunk_size)
    ckdir = Path(checkpoint) if checkpoint is not None else None
    done: dict[int, Any] = {}
    prints = [_fingerprint(c, fn, constants) for c in chunks]
    if ckdir is not None:
        ckdir.mkdir(parents=True, exist_ok=True)
        for k, fp in enumerate(prints):
            f = ckdir / f"chunk_{k:05d}_{fp}.pkl"
            if f.is_file():
                done[k] = pd.read_pickle(f)
    resumed = len(done)
    todo = [k for k in range(len(chunks)) if k not in done]
    failures: list[ChunkFailure] = []

    def finish(k, table, err):
        if err is not None:
            failures.append(ChunkFailure(k, chunks[k], err[0], err[1]))
            return
        done[k] = table
        if ckdir is not None:
            table.to_pickle(ckdir / f"chunk_{k:05d}_{prints[k]}.pkl")

    bar = None
    if progress and todo:
        from tqdm.auto import tqdm

        bar = tqdm(total=len(todo), desc="chunks", unit="chunk")
    try:
        if backend == "serial":
            w = _Worker(fn, constants, init_fn)
            for k in todo:
                finish(*w.run(k, chunks[k]))
                if bar is not None:
                    bar.update()
        elif todo:
            ray = _ray()
            if not ray.is_initialized():
                kw = {"address": ray_address} if ray_address else {"num_cpus": num_workers}
                ray.init(include_dashboard=False, log_to_driver=False, **kw)
            n_w = num_workers or max(1, int(ray.available_resources().get("CPU", 1)))
            n_w = min(n_w, len(todo))
            const_ref = ray.put(constants)       # once, in the object store
            Actor = ray.remote(num_cpus=1)(_Worker)
            actors = [Actor.remote(fn, const_ref, init_fn) for _ in range(n_w)]
            pending = {}
            queue = list(todo)

            def submit(a):
                if queue:
                    k = queue.pop(0)
                    pending[a.run.remote(k, chunks[k])] = (a, k)

            for a in actors:                      # one chunk in flight per worker
                submit(a)
            while pending:
                ready, _ = ray.wait(list(pending), num_returns=1)
                for ref in ready:
                    a, k = pending.pop(ref)
                    try:
                        finish(*ray.get(ref))
                    except Exception as e:        # the worker process died: report, replace it
                        finish(k, None, (f"{type(e).__name__}: {e}", ""))
                        actors.remove(a)
                        a = Actor.remote(fn, const_ref, init_fn)
                        actors.append(a)
                    if bar is not None:
                        bar.update()
                    submit(a)
            for a in actors:
                ray.kill(a)
    finally:
        if bar is not None:
            bar.close()
    parts = [done[k] for k in sorted(done)]
    table = pd.concat(parts) if parts else study.iloc[:0].copy()
    failures.sort(key=lambda f: f.chunk)
    return StudyResult(table=table, failures=failures, chunks_run=len(todo) - len(failures),
                       chunks_resumed=resumed, wall_time=time.perf_counter() - t0)
