"""Basin maps: a shard from Python is the shard of `sleigh basin --task-id I --tasks N` byte
for byte, shards merge into the unsharded map, and the Dask example (a LocalCluster) gives the
command's output."""

import sys

import pytest

import sleigh
from conftest import BIN, ROOT, cli

BASE = [20.0, 0.0, 0.0, 0.0]
X, Y = ("w1", -25.0, 25.0, 5), ("delta", -2.0, 2.0, 4)
ARGS = ["basin", "two_link_sleigh", "--base", "20,0,0,0", "--x", "w1=-25:25:5", "--y", "delta=-2:2:4",
        "--periods", "40"]


@pytest.fixture(scope="module")
def whole():
    p = cli(*ARGS)
    assert p.returncode == 0, p.stderr
    return p.stdout


def test_a_task_is_the_command_line_task_byte_for_byte(whole):
    m = sleigh.load("two_link_sleigh")
    assert sleigh.basin_shard(m, BASE, X, Y, periods=40) == whole
    p = cli(*ARGS, "--task-id", "1", "--tasks", "3")
    assert sleigh.basin_shard(m, BASE, X, Y, periods=40, task_id=1, tasks=3, threads=2) == p.stdout


def test_shards_merge_into_the_whole_map(whole):
    m = sleigh.load("two_link_sleigh")
    shards = [sleigh.basin_shard(m, BASE, X, Y, periods=40, task_id=i, tasks=3) for i in (2, 0, 1)]
    assert sleigh.merge_shards(shards) == whole
    with pytest.raises(ValueError, match="task"):
        sleigh.merge_shards(shards[:2])


def test_both_gaits_are_found_and_each_mean_decides_its_gait(whole):
    rows = [l.split(",") for l in whole.splitlines() if not l.startswith("#")][1:]
    gaits = {r[4] for r in rows}
    assert gaits == {"straight", "turning"}
    for r in rows:
        assert (abs(float(r[3])) > 1.0) == (r[4] == "turning")


@pytest.mark.parametrize("kw, match", [
    (dict(threshold=float("nan")), "threshold="),
    (dict(observe="zz"), "observe=: `zz`"),
    (dict(x=("zz", 0.0, 1.0, 3)), "x=: `zz`"),
    (dict(y=("delta", 2.0, 1.0, 3)), "y=: need LO < HI"),
    (dict(task_id=5, tasks=2), "task id 5"),
    (dict(forcing_param="alpha"), "forcing_param= alpha"),
])
def test_bad_settings_are_value_errors_naming_the_keyword(kw, match):
    m = sleigh.load("two_link_sleigh")
    args = dict(x=X, y=Y, periods=2)
    args.update(kw)
    with pytest.raises(ValueError, match=match):
        sleigh.basin_shard(m, BASE, **args)


def test_failed_cells_are_warned_about():
    m = sleigh.load("two_link_sleigh")
    with pytest.warns(RuntimeWarning, match="step_limit.*max_steps="):
        text = sleigh.basin_shard(m, BASE, X, Y, periods=40, max_steps=50)
    assert ",failed,step_limit" in text


def test_the_dask_example_on_a_local_cluster_is_sleigh_basin(whole):
    distributed = pytest.importorskip("dask.distributed")
    sys.path.insert(0, str(ROOT / "examples" / "python"))
    try:
        import basin_dask
    finally:
        sys.path.pop(0)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=False) as cluster:
        with distributed.Client(cluster) as client:
            text = basin_dask.basin_on_dask(client, "two_link_sleigh", {}, BASE, X, Y, tasks=4, periods=40)
    assert text == whole
    assert basin_dask.cli_basin(str(BIN), "two_link_sleigh", BASE, X, Y, 40) == whole
