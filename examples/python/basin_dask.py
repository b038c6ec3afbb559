"""A basin map of the two-link sleigh computed on a Dask cluster: which gait (straight or
turning) each start (w1, delta) reaches at Omega = 21.

Each Dask task computes one shard of the grid with ``sleigh.basin_shard`` (the cells of
``sleigh basin --task-id I --tasks N``), and ``sleigh.merge_shards`` joins them into the whole
map, byte for byte the output of ``sleigh basin`` for the same grid. The example starts a
``LocalCluster``; on a real cluster pass the client of any Dask deployment (dask-jobqueue's
``SLURMCluster``, ``dask-kubernetes``, ...) to ``basin_on_dask``: a task needs only the model's
name and parameters, loaded in the worker, so nothing but numbers and text is shipped.

    python examples/python/basin_dask.py [--tasks 8] [--workers 2] [--check path/to/sleigh]
"""

from __future__ import annotations

import argparse
import csv
import io
import subprocess
from typing import Dict, Sequence, Tuple

import sleigh

Axis = Tuple[str, float, float, int]


def shard(model: str, params: Dict[str, float], base: Sequence[float], x: Axis, y: Axis,
          task_id: int, tasks: int, settings: dict) -> str:
    """One task: load the model in the worker and compute its share of the grid."""
    m = sleigh.load(model).with_params(**params)
    return sleigh.basin_shard(m, base, x, y, task_id=task_id, tasks=tasks, threads=1, **settings)


def basin_on_dask(client, model: str, params: Dict[str, float], base: Sequence[float], x: Axis,
                  y: Axis, tasks: int, **settings) -> str:
    """The whole basin map as the text of ``sleigh basin``, computed in ``tasks`` Dask tasks."""
    futures = [
        client.submit(shard, model, params, list(base), x, y, i, tasks, settings, pure=False)
        for i in range(tasks)
    ]
    return sleigh.merge_shards(client.gather(futures))


def cli_basin(binary: str, model: str, base: Sequence[float], x: Axis, y: Axis, periods: int) -> str:
    """The same map from the command line."""
    axis = lambda a: f"{a[0]}={a[1]!r}:{a[2]!r}:{a[3]}"  # noqa: E731
    args = [binary, "basin", model, "--base", ",".join(repr(float(v)) for v in base),
            "--x", axis(x), "--y", axis(y), "--periods", str(periods)]
    return subprocess.run(args, check=True, capture_output=True, text=True).stdout


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--tasks", type=int, default=8)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--periods", type=int, default=100)
    ap.add_argument("--check", metavar="SLEIGH", help="compare with `SLEIGH basin` for the same grid")
    a = ap.parse_args()

    from dask.distributed import Client, LocalCluster

    base, x, y = [20.0, 0.0, 0.0, 0.0], ("w1", -25.0, 25.0, 11), ("delta", -2.0, 2.0, 9)
    with LocalCluster(n_workers=a.workers, threads_per_worker=1) as cluster, Client(cluster) as client:
        text = basin_on_dask(client, "two_link_sleigh", {"Omega": 21.0}, base, x, y, a.tasks,
                             periods=a.periods)
    rows = list(csv.DictReader(io.StringIO("\n".join(l for l in text.splitlines() if not l.startswith("#")))))
    counts: Dict[str, int] = {}
    for r in rows:
        counts[r["gait"]] = counts.get(r["gait"], 0) + 1
    print(f"{len(rows)} starts in {a.tasks} Dask tasks: {counts}")
    if a.check:
        same = cli_basin(a.check, "two_link_sleigh", base, x, y, a.periods) == text
        print("identical to `sleigh basin`:", same)
        if not same:
            raise SystemExit(1)


if __name__ == "__main__":
    main()
