"""Studies from Python: a scene over a grid of settings, error against run time.

:func:`study` runs every combination of the values in ``vary`` (dotted scene
keys, as for ``soilpen study --vary``), each variant through the run driver
into ``<out>/variants/<name>/``, and returns a ``pandas.DataFrame`` with one
row per variant: a column per varied key, ``error``, ``wall_time_s``,
``particles``, ``particle_steps_per_s``, ``variant``, ``status``,
``on_front`` and the measures; ``df.attrs["study"]`` holds the whole report
(also written to ``study.json`` and ``study.csv``).

Parallelism: with a Dask ``distributed`` client each variant is one task
(``client.submit``); each task runs on ``cores // nthreads`` threads of its
worker, so the tasks a worker runs at once do not oversubscribe its cores.
Without a client, a local pool runs ``jobs`` variants at once on
``cores // jobs`` threads each. The engine releases the GIL while a variant
runs. Workers on other machines need the scene file and the output
directory at the same paths (a shared file system).
"""
from __future__ import annotations

import json
import os
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union

from soilpen import _core

PathLike = Union[str, "os.PathLike[str]"]

#: The pinned leading columns after the varied keys.
PINNED = ["error", "wall_time_s", "particles", "particle_steps_per_s"]


def _pandas():
    try:
        import pandas as pd
    except ImportError:
        raise ImportError(
            "soilpen.study() returns a pandas DataFrame and needs pandas: "
            "pip install 'soilpen[study]' (or pip install pandas)"
        ) from None
    return pd


def _vary_list(vary: Mapping[str, Sequence[float]]) -> List[Tuple[str, List[float]]]:
    if not vary:
        raise ValueError("vary is empty; give at least one key, e.g. {'simulation.dt_safety': [0.1, 0.2]}")
    out = []
    for key, values in vary.items():
        if isinstance(values, (str, bytes)):
            raise ValueError(f"vary[{key!r}]: expected a list of numbers, not the string {values!r}")
        try:
            nums = [float(v) for v in values]
        except (TypeError, ValueError):
            raise ValueError(f"vary[{key!r}]: expected a list of numbers, got {values!r}") from None
        out.append((str(key), nums))
    return out


def _run_variant(scene: str, vary, reference, index: int, out: str, threads: int) -> str:
    """One variant (a Dask task or a pool job): the result as JSON text."""
    from soilpen import _core as core  # imported on the worker

    return core.study_run_variant(scene, vary, reference, index, out, threads)


def _dask_threads(client) -> int:
    """Threads per task on a Dask cluster: cores // nthreads on the tightest worker."""
    nthreads = client.nthreads()  # {worker: task slots}
    cores = client.run(os.cpu_count)  # {worker: cores}
    per = [max(1, (cores.get(w) or 1) // max(1, n)) for w, n in nthreads.items()]
    return min(per) if per else 1


def study(
    scene: PathLike,
    vary: Mapping[str, Sequence[float]],
    reference: Optional[str] = None,
    client: Any = None,
    out: Optional[PathLike] = None,
    jobs: Optional[int] = None,
    budget: Optional[float] = None,
):
    """Runs ``scene`` over the grid ``vary`` and returns a DataFrame (see the module doc).

    ``reference``: ``"scene"`` (its ``[reference]``), ``"hertz"`` (analytic,
    two-body scenes), ``"bar"`` (an elastic FE bar on a rigid wall: contact
    time 2L/c0 and rebound speed), ``"finest"`` (the finest variant: errors are estimates,
    ``df.attrs["study"]["estimate"]`` is True), or a TOML file with a
    ``[reference]`` table; default: the scene's ``[reference]``, else finest.
    ``out``: the study directory (default ``out/<scene stem>-study``); a
    directory holding someone else's files is refused. ``jobs``: variants at
    once without a client (default: one per core, at most one per variant).
    ``budget``: wall time [s]; the report names the best variant within it.

    Raises ``ImportError`` without pandas, ``ValueError`` (``SceneError``)
    for bad keys, values, references, ``OSError`` for the directory.
    """
    pd = _pandas()
    scene = os.fspath(scene)
    vlist = _vary_list(vary)
    plan = _core.study_plan(scene, vlist, reference)
    n = len(plan["variants"])
    out = os.fspath(out) if out is not None else os.path.join("out", Path(scene).stem + "-study")
    _core.study_prepare(out)
    cores = plan["cores"]
    if client is not None:
        threads = _dask_threads(client)
        futures = [client.submit(_run_variant, scene, vlist, reference, i, out, threads, pure=False)
                   for i in range(n)]
        results = client.gather(futures)
        jobs_used = sum(client.nthreads().values())
    else:
        jobs_used = max(1, min(jobs or cores, cores, n))
        threads = max(1, cores // jobs_used)
        with ThreadPoolExecutor(max_workers=jobs_used) as pool:
            results = list(pool.map(
                lambda i: _run_variant(scene, vlist, reference, i, out, threads), range(n)))
    report = _core.study_finish(scene, vlist, reference, list(results), out, budget, jobs_used, threads)
    return _frame(pd, report)


def _frame(pd, report: Dict[str, Any]):
    keys = report["keys"]
    measures = sorted({m for v in report["variants"] for m in v["measures"]})
    rows = []
    for v in report["variants"]:
        row: Dict[str, Any] = dict(zip(keys, v["values"]))
        row.update({
            "error": v["error"], "wall_time_s": v["wall_time_s"], "particles": v["particles"],
            "particle_steps_per_s": v["particle_steps_per_s"], "variant": v["name"],
            "status": v["status"], "on_front": v["on_front"], "steps": v["steps"], "dt": v["dt"],
        })
        for m in measures:
            row[m] = v["measures"].get(m)
            row["error_" + m] = v["errors"].get(m)
        rows.append(row)
    columns = keys + PINNED + ["variant", "status", "on_front", "steps", "dt"] + measures + \
        ["error_" + m for m in measures]
    df = pd.DataFrame(rows, columns=columns)
    for c in PINNED + ["dt"] + measures:
        df[c] = pd.to_numeric(df[c], errors="coerce")
    df.attrs["study"] = report
    return df


def read_study(path: PathLike):
    """A written study (its directory or ``study.json``) as the same DataFrame."""
    p = Path(path)
    if p.is_dir():
        p = p / "study.json"
    return _frame(_pandas(), json.loads(p.read_text()))
