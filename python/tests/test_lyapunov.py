"""Lyapunov exponents and regime maps: ``sleigh.lyapunov`` against ``sleigh lyapunov --json``
(with the whole running estimate) and ``sleigh.regime_shard`` against ``sleigh regime``, bit
for bit and byte for byte (the same library calls); the Liouville identity (the sum of the
exponents is the mean trace of the Jacobian, ``-c`` for Duffing's oscillator); the shards
merging into the whole map; then the refusals."""

import pytest

import sleigh
from conftest import cli, cli_json

# Cheap settings: a coarse grid, a short transient (tests/lyapunov.rs checks the regimes).
X, Y = ("A", 0.5, 7.5, 2), ("c", 0.05, 0.25, 2)
REGIME = ["regime", "duffing", "--set", "k=0,Omega=1", "--state", "0,0", "--x", "A=0.5:7.5:2",
          "--y", "c=0.05:0.25:2", "--transient", "10", "--periods", "24"]


@pytest.fixture(scope="module")
def duffing():
    return sleigh.load("duffing")


def test_lyapunov_is_lyapunov_bit_for_bit(duffing):
    e = cli_json("lyapunov", "duffing", "--state", "0.1,0", "--t-end", "20", "--transient", "2",
                 "--interval", "0.5", "--running", "1000")
    s = sleigh.lyapunov(duffing, [0.1, 0.0], 20.0, transient=2.0, interval=0.5)
    assert s.exponents.tolist() == e["exponents"]
    assert (s.sum, s.mean_trace, s.liouville_difference, s.steps) == (
        e["sum"], e["mean_trace"], e["liouville_difference"], e["steps"])
    assert s.final_state.tolist() == e["final_state"]
    assert s.zero_exponent is None and e["zero_exponent"] is None
    # The whole running estimate: every interval after the transient.
    assert s.running_t.tolist() == [r["t"] for r in e["running"]]
    assert s.running_exponents.tolist() == [r["exponents"] for r in e["running"]]
    assert s.running_exponents.shape == (36, 2) and s.running_t[-1] == 20.0
    # Liouville: tr J = -c everywhere, so the exponents sum to -c.
    assert abs(s.sum + duffing.params["c"]) < 1e-8


def test_an_autonomous_run_names_its_zero_exponent(duffing):
    m = duffing.with_params(A=0.0, c=0.0)
    e = cli_json("lyapunov", "duffing", "--set", "A=0,c=0", "--state", "0.5,0", "--t-end", "20")
    s = sleigh.lyapunov(m, [0.5, 0.0], 20.0)
    assert s.zero_exponent == e["zero_exponent"] is not None
    assert s.exponents.tolist() == e["exponents"]


def test_regime_shards_are_the_command_lines_byte_for_byte(duffing):
    m = duffing.with_params(k=0.0, Omega=1.0)
    p = cli(*REGIME)
    assert p.returncode == 0, p.stderr
    whole = sleigh.regime_shard(m, [0.0, 0.0], X, Y, transient=10, periods=24)
    assert whole == p.stdout
    shards = [sleigh.regime_shard(m, [0.0, 0.0], X, Y, transient=10, periods=24, task_id=i, tasks=2, threads=2)
              for i in (1, 0)]
    q = cli(*REGIME, "--task-id", "1", "--tasks", "2")
    assert shards[0] == q.stdout
    assert sleigh.merge_shards(shards) == whole
    rows = [l.split(",") for l in whole.splitlines() if not l.startswith("#")][1:]
    assert len(rows) == 4 and all(r[5] in ("periodic", "chaotic", "quasi_periodic", "unresolved") for r in rows)


@pytest.mark.parametrize("kw, match", [
    (dict(x=("zz", 0.0, 1.0, 3)), "x=: `zz` is not a parameter"),
    (dict(y=("A", 0.0, 2.0, 3)), "x= and y= name the same parameter"),
    (dict(periods=4), "periods="),
    (dict(threshold=-1.0), "threshold="),
    (dict(state=[1.0]), "state: shape"),
    (dict(task_id=3, tasks=2), "task id 3"),
])
def test_regime_refusals_name_the_keyword(duffing, kw, match):
    args = dict(state=[0.0, 0.0], x=X, y=Y, periods=24)
    args.update(kw)
    with pytest.raises(ValueError, match=match):
        sleigh.regime_shard(duffing, **args)


def test_lyapunov_refusals_are_the_command_lines(duffing):
    p = cli("lyapunov", "duffing", "--state", "1,0", "--t-end", "10", "--transient", "10", "--json")
    assert p.returncode == 2
    with pytest.raises(ValueError, match="later than the transient") as e:
        sleigh.lyapunov(duffing, [1.0, 0.0], 10.0, transient=10.0)
    assert p.stderr.strip() == f"error: {e.value}"
    with pytest.raises(ValueError, match="interval"):
        sleigh.lyapunov(duffing, [1.0, 0.0], 10.0, interval=0.0)
    with pytest.raises(ValueError, match="state: shape"):
        sleigh.lyapunov(duffing, [1.0], 10.0)
