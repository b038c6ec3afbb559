"""The analysis functions against the commands of the same name (--json, --csv), bit for bit:
the same library calls with the same defaults. Then their errors, partial results, Ctrl-C and
the GIL."""

import _thread
import csv
import io
import threading
import time

import numpy as np
import pytest

import sleigh
from conftest import TURNING_GUESS, cli, cli_json, csv_state

GUESS = csv_state(TURNING_GUESS)


def complex_list(pairs):
    return [complex(re, im) for re, im in pairs]


@pytest.fixture(scope="module")
def sleigh2():
    return sleigh.load("two_link_sleigh")


def test_simulate_is_simulate_csv_bit_for_bit(sleigh2, tmp_path):
    x0 = [1.0, 0.5, -0.3, 0.2]
    out = tmp_path / "run.csv"
    e = cli_json("simulate", "two_link_sleigh", "--state", csv_state(x0), "--t-end", "3.5",
                 "--samples", "70", "--group", "0.1,0.2,0.3", "--csv", str(out))
    rows = list(csv.DictReader(io.StringIO(out.read_text())))
    tr = sleigh.simulate(sleigh2, x0, 3.5, samples=70, group0=[0.1, 0.2, 0.3])
    assert tr.states.shape == (71, 4) and tr.group.shape == (71, 3)
    assert tr.t.tolist() == [float(r["t"]) for r in rows]
    for j, name in enumerate(tr.state_names):
        assert tr.states[:, j].tolist() == [float(r[name]) for r in rows]
    for j, name in enumerate(tr.group_names):
        assert tr.group[:, j].tolist() == [float(r[name]) for r in rows]
    assert tr.energy.tolist() == [float(r["energy"]) for r in rows]
    assert tr.states[-1].tolist() == e["state_end"] and tr.group[-1].tolist() == e["group_end"]
    assert tr.steps == e["steps"]


def test_a_conservative_run_keeps_its_energy(sleigh2):
    tr = sleigh.simulate(sleigh2, [1.0, 0.5, -0.3, 0.2], 5.0, samples=50, conservative=True)
    assert np.max(np.abs(tr.energy - tr.energy[0])) < 1e-8 * abs(tr.energy[0])


def test_a_failed_simulation_carries_the_trajectory_so_far(sleigh2):
    with pytest.raises(sleigh.NumericalError, match="step") as e:
        sleigh.simulate(sleigh2, TURNING_GUESS, 100.0, samples=100, max_steps=500)
    p = e.value.partial
    assert isinstance(p, sleigh.Trajectory)
    assert 1 <= len(p.t) < 101 and p.states.shape == (len(p.t), 4)
    # The partial samples are those of a run that succeeds, up to where it stopped.
    full = sleigh.simulate(sleigh2, TURNING_GUESS, 100.0, samples=100)
    assert p.states.tolist() == full.states[: len(p.t)].tolist()


@pytest.mark.parametrize("bad, match", [
    (dict(t_end=-1.0), "t_end: -1 must be a positive number"),
    (dict(t_end=1e16), "t_end: 1e16 is too large"),
    (dict(samples=0), "samples: must be at least 1"),
    (dict(group0=[0.0]), "group0: 1 values given"),
    (dict(x0=[1.0, 2.0]), "x0"),
    (dict(rtol=1.5), "rtol must lie in"),
    (dict(atol=0.0), "atol be positive"),
])
def test_simulate_refuses_bad_input(sleigh2, bad, match):
    args = dict(x0=TURNING_GUESS, t_end=1.0)
    args.update(bad)
    with pytest.raises(ValueError, match=match):
        sleigh.simulate(sleigh2, **args)


def test_find_orbit_is_orbit_bit_for_bit(sleigh2):
    e = cli_json("orbit", "two_link_sleigh", "--guess", GUESS)
    o = sleigh.find_orbit(sleigh2, TURNING_GUESS)
    assert o.state0.tolist() == e["state0"]
    assert o.period == e["period"]
    assert o.multipliers.dtype == np.complex128
    assert o.multipliers.tolist() == complex_list(e["multipliers"])
    assert o.stable == e["stable"] is True
    assert list(o.energy_range) == e["energy_range"]
    assert o.mean.tolist() == e["mean"]
    assert o.liouville_defect == e["liouville_defect"]
    assert o.newton_iterations == e["newton_iterations"]
    assert o.residual_history.tolist() == e["residual_history"]
    assert o.turning_rate == e["turning_rate"]
    assert o.observables == e["observables"]
    # The turning gait turns: its heading changes by the turning rate times the period.
    assert abs(o.observables["heading_change"] - o.turning_rate * o.period) < 1e-9 * abs(o.turning_rate * o.period)
    # Liouville: the product of the multipliers is exp(int tr J), checked by the defect.
    assert o.liouville_defect < 1e-8


def test_the_weight_of_the_cost_of_transport_is_orbit_weight(sleigh2):
    e = cli_json("orbit", "two_link_sleigh", "--guess", GUESS, "--weight", "A")
    o = sleigh.find_orbit(sleigh2, TURNING_GUESS, weight=2.5)
    heavy = o.observables
    assert heavy["weight"] == 2.5
    o1 = sleigh.find_orbit(sleigh2, TURNING_GUESS, weight="A")
    assert o1.observables == e["observables"] and o1.observables["weight"] == sleigh2.params["A"]
    # The cost of transport is the mean input power over weight times forward speed.
    for obs in (heavy, o1.observables):
        cot = obs["mean_input_power"] / (obs["weight"] * obs["forward_speed"])
        assert abs(obs["cost_of_transport"] - cot) <= 1e-15 * abs(cot)
    with pytest.raises(ValueError, match="weight=: `zz` is neither a number nor a parameter"):
        sleigh.find_orbit(sleigh2, TURNING_GUESS, weight="zz")
    with pytest.raises(ValueError, match="weight=: -1"):
        sleigh.find_orbit(sleigh2, TURNING_GUESS, weight=-1.0)


def test_an_orbit_at_other_parameters_is_orbit_with_set(sleigh2):
    e = cli_json("orbit", "two_link_sleigh", "--set", "Omega=22", "--guess", GUESS)
    o = sleigh.find_orbit(sleigh2.with_params(Omega=22.0), TURNING_GUESS)
    assert o.state0.tolist() == e["state0"]
    assert o.period == e["period"] == 2 * np.pi / 22.0


def test_continue_orbit_is_continue_orbit_bit_for_bit(sleigh2):
    e = cli_json("continue-orbit", "two_link_sleigh", "--guess", GUESS, "--param", "Omega", "--range", "17:27")
    b = sleigh.continue_orbit(sleigh2, TURNING_GUESS, param="Omega", range=(17, 27))
    assert b.params.tolist() == [p["param"] for p in e["points"]]
    assert b.states.tolist() == [p["state0"] for p in e["points"]]
    assert b.multipliers.tolist() == [complex_list(p["multipliers"]) for p in e["points"]]
    assert b.stable.tolist() == [p["stable"] for p in e["points"]]
    assert [s.kind for s in b.special_points] == [s["type"] for s in e["special_points"]]
    for s, t in zip(b.special_points, e["special_points"]):
        assert s.param == t["param"] and s.state0.tolist() == t["state0"]
        assert s.multipliers.tolist() == complex_list(t["multipliers"])
        assert s.note == t["note"]
    assert b.max_liouville_defect == e["max_liouville_defect"]
    kinds = {s.kind for s in b.special_points}
    assert {"LP", "PD", "EP"} <= kinds


def test_continue_bifurcation_is_continue_bifurcation_bit_for_bit(sleigh2):
    e = cli_json("continue-bifurcation", "two_link_sleigh", "--guess", GUESS, "--param", "Omega",
                 "--param2", "A", "--type", "LP", "--range", "17:27", "--range2", "0.8:1.2")
    b = sleigh.continue_orbit(sleigh2, TURNING_GUESS, param="Omega", range=(17, 27))
    lp = next(s for s in b.special_points if s.kind == "LP")
    c = sleigh.continue_bifurcation(sleigh2, lp, param2="A", range=(17, 27), range2=(0.8, 1.2))
    assert c.kind == e["type"] == "LP"
    assert e["start"]["param"] == lp.param
    assert c.params.tolist() == [p["param"] for p in e["curve"]]
    assert c.params2.tolist() == [p["param2"] for p in e["curve"]]
    assert c.states.tolist() == [p["state0"] for p in e["curve"]]
    assert [s.kind for s in c.special_points] == [s["type"] for s in e["special_points"]]
    assert c.cos_theta is None
    ep = next(s for s in b.special_points if s.kind == "EP")
    with pytest.raises(ValueError, match="not at a `EP` point"):
        sleigh.continue_bifurcation(sleigh2, ep, param2="A", range=(17, 27), range2=(0.8, 1.2))
    with pytest.raises(ValueError, match="two different parameters"):
        sleigh.continue_bifurcation(sleigh2, lp, param2="Omega", range=(17, 27), range2=(17, 27))


def test_equilibria_is_equilibria_bit_for_bit(sleigh2):
    e = cli_json("equilibria", "two_link_sleigh", "--energy", "300")
    eq = sleigh.equilibria(sleigh2, energy=300)
    # The conservative part: the sleigh's damping c and forcing amplitude A are its only
    # non-conservative terms.
    conservative = sleigh2.with_params(c=0.0, A=0.0)
    assert len(eq) == len(e["equilibria"]) == 10
    for a, b in zip(eq, e["equilibria"]):
        assert a.state.tolist() == b["state"]
        assert a.eigenvalues.tolist() == complex_list(b["eigenvalues"])
        assert (a.stable, a.stability, a.energy) == (b["stable"], b["stability"], b["energy"])
        # Each is an equilibrium on the level: an identity, not the report's own word.
        assert np.max(np.abs(conservative.rhs(a.state))) < 1e-9
        assert abs(conservative.energy(a.state) - 300) < 1e-9


def test_continue_equilibria_is_continue_equilibria_bit_for_bit(sleigh2):
    e = cli_json("continue-equilibria", "two_link_sleigh", "--energy", "300", "--param", "eps", "--range", "0.01:0.28")
    bs = sleigh.continue_equilibria(sleigh2, energy=300, param="eps", range=(0.01, 0.28))
    assert len(bs) == len(e["branches"])
    for a, b in zip(bs, e["branches"]):
        assert a.params.tolist() == [p["param"] for p in b["points"]]
        assert a.states.tolist() == [p["state"] for p in b["points"]]
        assert a.stable.tolist() == [p["stable"] for p in b["points"]]
        # The command line lists the branch's special points, then an EP per end.
        listed = [(s["type"], s["param"]) for s in b["special_points"]]
        ours = [(s.kind, s.param) for s in a.special_points]
        assert ours == listed[: len(ours)]
        assert all(kind == "EP" for kind, _ in listed[len(ours):]) and len(a.ends) == len(listed) - len(ours)


def test_orbit_errors_are_value_errors_or_numerical_errors(sleigh2):
    with pytest.raises(ValueError, match="no time-dependent forcing"):
        sleigh.find_orbit(sleigh.load("chaplygin_sleigh"), [0.5, 0.0], forcing_param="a")
    with pytest.raises(ValueError, match="forcing_param= k"):
        sleigh.find_orbit(sleigh.load("duffing"), [0.5, 0.0], forcing_param="k")
    with pytest.raises(ValueError, match="Omeg"):
        sleigh.continue_orbit(sleigh2, TURNING_GUESS, param="Omeg", range=(17, 27))
    with pytest.raises(ValueError, match="does not contain the starting value Omega = 21"):
        sleigh.continue_orbit(sleigh2, TURNING_GUESS, param="Omega", range=(22, 27))
    with pytest.raises(ValueError, match="range"):
        sleigh.continue_orbit(sleigh2, TURNING_GUESS, param="Omega", range=(27, 17))
    with pytest.raises(ValueError, match="guess"):
        sleigh.find_orbit(sleigh2, [1.0, 2.0, 3.0])
    # An escaping guess: the numbers fail, as the command line's exit code 1.
    p = cli("orbit", "two_link_sleigh", "--guess", "1e7,1e7,1e7,1e7", "--json")
    assert p.returncode == 1
    with pytest.raises(sleigh.NumericalError) as e:
        sleigh.find_orbit(sleigh2, [1e7, 1e7, 1e7, 1e7])
    assert p.stderr.strip() == f"error: {e.value}"
    assert e.value.partial is None


def test_ctrl_c_stops_a_long_computation(sleigh2):
    # interrupt_main is what a SIGINT does: it sets the flag the waiting thread checks.
    timer = threading.Timer(0.3, _thread.interrupt_main)
    start = time.monotonic()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        sleigh.simulate(sleigh2, TURNING_GUESS, 1e6, samples=10)
    assert time.monotonic() - start < 5.0
    # The model still works afterwards.
    assert sleigh.find_orbit(sleigh2, TURNING_GUESS).stable


def test_long_computations_release_the_gil(sleigh2):
    ticks = []
    done = threading.Event()

    def count():
        while not done.is_set():
            ticks.append(None)
            time.sleep(0.001)

    t = threading.Thread(target=count)
    t.start()
    try:
        sleigh.simulate(sleigh2, TURNING_GUESS, 200.0, samples=10)
    finally:
        done.set()
        t.join()
    assert len(ticks) > 10
