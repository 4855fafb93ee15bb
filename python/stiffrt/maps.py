"""stiffrt.capability_map: the stiffness capability of an arm over many task
points (docs/capability-maps.md), as a pandas DataFrame with the columns of
core/maps/capability_table.hpp (the same as `stiffrt-analyze map`'s CSV).

The work per point is C++ (core/maps: inverse kinematics from seed postures,
then sigma, the SFR extent and the resistible force along the push before and
after the nullspace optimisation). Without a client it runs on local C++
threads; with a dask.distributed Client the points are cut into contiguous
chunks that run on the workers (the model travels pickled, as numbers: the
workers need stiffrt installed, not the config files). Every row is a pure
function of (model, settings, point): threads, chunks and workers change no bit.
"""
import math
import os
import sys
import time
import uuid

import numpy as np

from . import _stiffrt

# Columns whose values are whole numbers in every row (int64), that are whole
# or missing (pandas' nullable Int64: missing where the point is not ok), and
# the flag; status becomes its name (ok, unreachable, singular).
_INT_COLUMNS = ("orientation", "seed", "optimizer_iterations")
_NULLABLE_INT_COLUMNS = ("saturating_joint_initial", "saturating_joint_final")
_BOOL_COLUMNS = ("reachable",)

# Without chunk_size: about this many chunks per worker thread (load balance),
# but at least _MIN_CHUNK_POINTS points (Dask costs about 5-10 ms a chunk, a
# point 0.2-0.3 ms of work on the shipped arms: 1000 points keep the overhead
# under 5 %; docs/capability-maps.md) and at most _MAX_CHUNK_POINTS (a chunk
# lost with its worker is a few seconds of work, and the progress bar moves).
_CHUNKS_PER_THREAD = 4
_MIN_CHUNK_POINTS = 1000
_MAX_CHUNK_POINTS = 20000


def _real_array(obj, name):
    try:
        a = np.asarray(obj)
    except Exception as e:  # ragged lists and the like
        raise ValueError(f"{name}: expected an array of numbers ({e})") from None
    if a.dtype.kind not in "fiu":
        raise ValueError(f"{name}: expected real numbers, got an array of dtype {a.dtype}")
    return a.astype(np.float64, copy=False)


def _check_finite(a, name):
    bad = np.argwhere(~np.isfinite(a))
    if bad.size:
        where = tuple(int(i) for i in bad[0])
        raise ValueError(f"{name}: entry {where} is {a[where]} (expected a finite number)")


def _positions(model, points):
    d = 2 if model.task == "planar_xy" else 3
    axes = "x, y" if d == 2 else "x, y, z"
    a = _real_array(points, "points")
    if a.ndim != 2 or a.shape[1] != d:
        raise ValueError(f"points: expected an (N, {d}) array of {axes} (m) for the {model.task} task of "
                         f"{model.name}, got shape {a.shape}")
    if a.shape[0] == 0:
        raise ValueError("points: no points (expected N >= 1 rows)")
    _check_finite(a, "points")
    return a


def _orientations(model, orientations):
    """The (K, 4) quaternions, or None: planar/3-D tasks, or a 6-D task's default orientation."""
    if model.task != "pose_6d":
        if orientations is not None:
            raise ValueError(f"orientations: the {model.task} task of {model.name} has none (expected None)")
        return None
    if orientations is None:
        return None
    q = _real_array(orientations, "orientations")
    if q.ndim == 1 and q.shape == (4,):
        q = q[np.newaxis, :]
    if q.ndim != 2 or q.shape[1] != 4 or q.shape[0] == 0:
        raise ValueError(f"orientations: expected a (K, 4) array of quaternions w, x, y, z, K >= 1, got shape {q.shape}")
    _check_finite(q, "orientations")
    norms = np.linalg.norm(q, axis=1)
    if np.any(norms < 1e-9):
        raise ValueError(f"orientations: row {int(np.argmax(norms < 1e-9))} has zero length (expected a unit quaternion)")
    return q


def _tasks(model, points, orientations):
    """Every (orientation, point) pair, orientation-major as stiffrt-analyze map's
    rows: positions, quaternions (None: the default orientation), orientation index."""
    p = _positions(model, points)
    q = _orientations(model, orientations)
    if q is None:
        return p, None, np.zeros(len(p), dtype=np.int64)
    k = len(q)
    return np.tile(p, (k, 1)), np.repeat(q, len(p), axis=0), np.repeat(np.arange(k, dtype=np.int64), len(p))


def _count(value, name, low):
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < low:
        raise ValueError(f"{name}: {value!r} is not an integer >= {low}")
    return int(value)


def _rows(model, positions, quaternions, index, settings, threads, progress):
    return _stiffrt._capability_rows(model, positions, quaternions, [int(i) for i in index], settings["stiffness"],
                                     settings["push"], settings["seeds"], settings["optimize"],
                                     settings["iterations"], settings["resolution"], threads, progress)


def _map_chunk(model, positions, quaternions, index, settings, chunk, kill_first_attempt=None):
    """One chunk on a Dask worker (module level, so that workers import it by name)."""
    if kill_first_attempt is not None and kill_first_attempt[0] == chunk:
        marker = kill_first_attempt[1]
        if not os.path.exists(marker):  # tests only: the first attempt kills its worker
            with open(marker, "w") as f:
                f.write(f"chunk {chunk} killed worker {os.getpid()}\n")
            os._exit(1)
    return _rows(model, positions, quaternions, index, settings, 1, None)


def _chunk_size(rows, client, chunk_size):
    if chunk_size is not None:
        return _count(chunk_size, "chunk_size", 1)
    threads = max(1, sum(client.nthreads().values()))
    return min(_MAX_CHUNK_POINTS, max(_MIN_CHUNK_POINTS, math.ceil(rows / (_CHUNKS_PER_THREAD * threads))))


def _on_dask(client, model, tasks, settings, chunk_size, retries, progress, kill_first_attempt):
    positions, quaternions, index = tasks
    size = _chunk_size(len(positions), client, chunk_size)
    starts = range(0, len(positions), size)
    run = uuid.uuid4().hex
    model_future = client.scatter(model, broadcast=True, hash=False)
    futures = [client.submit(_map_chunk, model_future, positions[a:a + size],
                             None if quaternions is None else quaternions[a:a + size], index[a:a + size],
                             settings, n, kill_first_attempt, key=f"stiffrt-capability-map-{run}-{n}",
                             retries=retries, pure=False)
               for n, a in enumerate(starts)]
    try:
        if progress:
            from dask.distributed import progress as dask_progress
            dask_progress(futures)
        return np.concatenate(client.gather(futures), axis=0)
    except BaseException:
        client.cancel(futures)
        raise


class _ProgressLine:
    """Local runs: points done, rate and time left on stderr."""

    def __init__(self):
        self.start = time.monotonic()

    def __call__(self, done, total):
        elapsed = time.monotonic() - self.start
        rate = done / elapsed if elapsed > 0 else 0.0
        left = f"{(total - done) / rate:.0f} s left" if rate > 0 else "..."
        sys.stderr.write(f"\rcapability map: {done}/{total} points, {rate:.0f} points/s, {left}   ")
        sys.stderr.flush()


def _frame(model, rows):
    import pandas as pd

    frame = pd.DataFrame(rows, columns=_stiffrt._capability_columns(model))
    names = np.array(_stiffrt._capability_status_names(), dtype=object)
    frame["status"] = names[frame["status"].to_numpy().astype(np.int64)]
    for name in _BOOL_COLUMNS:
        frame[name] = frame[name].to_numpy() != 0.0
    for name in _INT_COLUMNS:
        if name in frame:
            frame[name] = frame[name].to_numpy().astype(np.int64)
    for name in _NULLABLE_INT_COLUMNS:
        frame[name] = frame[name].astype("Int64")
    return frame


def capability_map(model, points, stiffness=None, push=None, *, orientations=None, seeds=None, optimize=True,
                   iterations=200, resolution=None, threads=None, client=None, chunk_size=None, retries=2,
                   progress=False, _kill_first_attempt=None):
    """The stiffness capability of `model` at every task point, as a pandas DataFrame.

    points: (N, 2) x, y (planar task) or (N, 3) x, y, z (m). For a pose_6d
    task, orientations: (K, 4) quaternions w, x, y, z (normalised); the map
    holds every orientation with every point, orientation-major as
    stiffrt-analyze map (row k*N + i is orientation k, point i; column
    `orientation` is k); None: the tool orientation at the start pose (the
    config's configuration "initial", else its first one; else the middle of
    the joint ranges). stiffness: m x m SPD Kc or m
    values (its diagonal); push: m entries (normalised); None takes the
    analysis config's stiffness_N_per_m / direction, as region() does.
    seeds: None or a count c (default 8): the start pose (as above, when the
    config has one), then the middle of the joint ranges and c spread postures,
    as stiffrt-analyze map --seeds; or an (S, n) array of postures tried in order.
    optimize: run the nullspace optimisation (redundant arms). iterations: its
    limit. resolution: the SFR march's ('pinv' / 'dyn'; None: the config's, else pinv).
    threads: local C++ threads (None: every core). client: a dask.distributed
    Client; the points run in chunks of chunk_size on its workers, each chunk
    retried `retries` times if it raises (a chunk whose worker dies is rerun by
    the scheduler); progress=True shows Dask's progress bar (local runs: a line
    on stderr; or a callable(done, total), local runs only, called about every
    0.1 s). Bad inputs raise ValueError; Ctrl-C stops a local run
    (KeyboardInterrupt) and cancels a Dask one.
    """
    if not isinstance(model, _stiffrt.Model):
        raise ValueError(f"model: expected a stiffrt.Model (stiffrt.load_model), got {type(model).__name__}")
    tasks = _tasks(model, points, orientations)
    settings = {"stiffness": stiffness, "push": push, "seeds": seeds, "optimize": bool(optimize),
                "iterations": _count(iterations, "iterations", 1), "resolution": resolution}
    if client is None:
        local_threads = 0 if threads is None else _count(threads, "threads", 1)
        if chunk_size is not None:
            _count(chunk_size, "chunk_size", 1)
        line = progress if callable(progress) else _ProgressLine() if progress else None
        rows = _rows(model, *tasks, settings, local_threads, line)
        if isinstance(line, _ProgressLine):
            line(len(rows), len(rows))
            sys.stderr.write("\n")
        return _frame(model, rows)
    if threads is not None:
        raise ValueError("threads: not used with a client (each chunk runs on one worker thread; "
                         "give the workers threads instead)")
    if callable(progress):
        raise ValueError("progress: a callable is for local runs; with a client give True (Dask's progress bar)")
    _count(retries, "retries", 0)
    d = tasks[0].shape[1]
    # The settings are checked here, once, not on every worker.
    _rows(model, np.zeros((0, d)), None if tasks[1] is None else np.zeros((0, 4)), [], settings, 1, None)
    return _frame(model, _on_dask(client, model, tasks, settings, chunk_size, retries, progress, _kill_first_attempt))
