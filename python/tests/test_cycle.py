"""Limit cycles and curves of equilibria: ``sleigh.cycle``, ``sleigh.continue_cycle`` and
``sleigh.continue_equilibrium_curve`` against ``sleigh cycle``, ``sleigh continue-cycle`` and
``sleigh continue-equilibrium-curve`` (the same library calls: bit for bit), and against closed
forms on van der Pol's oscillator (tests/specs/): its cycle's period at mu = 1, the Hopf point
of the scaled oscillator ``x'' - (mu + s x^2) x' + x = 0`` at mu = 0 with omega = 1 and
l1 = s/4, hence its H curve mu = 0 in (mu, s) with a generalized Hopf point at s = 0; then the
refusals."""

import numpy as np
import pytest

import sleigh
from conftest import ROOT, cli, cli_json

VDP = str(ROOT / "tests" / "specs" / "van_der_pol.toml")
SCALED = str(ROOT / "tests" / "specs" / "van_der_pol_scaled.toml")
# The period of van der Pol's limit cycle at mu = 1 (tests/cycle.rs).
VDP_PERIOD = 6.66328685932313


def complex_list(pairs):
    return [complex(re, im) for re, im in pairs]


def assert_cycle_is(c, e):
    assert c.state0.tolist() == e["state0"]
    assert c.period == e["period"]
    assert c.params == e["params"]
    assert c.multipliers.tolist() == complex_list(e["multipliers"])
    for field in ("trivial_multiplier", "trivial_defect", "eigenvector_defect", "stable", "liouville_defect",
                  "liouville_defect_absolute", "segments", "newton_iterations", "residual", "warnings"):
        assert getattr(c, field) == e[field], field
    assert c.residual_history.tolist() == e["residual_history"]


def test_cycle_is_cycle_bit_for_bit():
    m = sleigh.load(VDP)
    e = cli_json("cycle", VDP, "--guess", "0,1.5")
    c = sleigh.cycle(m, [0.0, 1.5])
    assert_cycle_is(c, e)
    assert abs(c.period - VDP_PERIOD) < 1e-9 and c.stable
    # The trivial multiplier is 1; the other is exp(int tr J) over the period (Liouville).
    assert abs(c.multipliers[c.trivial_multiplier] - 1) < 1e-8
    e4 = cli_json("cycle", VDP, "--set", "mu=-1", "--guess", "0,2", "--period", "6.5", "--segments", "4")
    c4 = sleigh.cycle(m.with_params(mu=-1.0), [0.0, 2.0], period=6.5, segments=4)
    assert_cycle_is(c4, e4)
    # Reverse time: the same cycle, unstable, its non-trivial multiplier the inverse.
    other = lambda c: c.multipliers[1 - c.trivial_multiplier].real
    assert not c4.stable and abs(other(c4) * other(c) - 1) < 1e-8


def test_continue_cycle_from_hopf_is_continue_cycle_bit_for_bit():
    m = sleigh.load(SCALED)
    e = cli_json("continue-cycle", SCALED, "--from-hopf", "1", "--start", "0.01,-0.02", "--param", "mu",
                 "--range=-0.5:1")
    b = sleigh.continue_cycle(m, param="mu", range=(-0.5, 1), from_hopf=1, start=[0.01, -0.02])
    assert_cycle_is(b.start, e["start"])
    for k, v in e["hopf"].items():
        ours = b.hopf["kind" if k == "type" else k]
        if k == "eigenvalues":
            assert ours.tolist() == complex_list(v)
        elif k == "state":
            assert ours.tolist() == v
        else:
            assert ours == v, k
    points = e["branch"]["points"]
    assert b.params.tolist() == [p["param"] for p in points]
    assert b.periods.tolist() == [p["period"] for p in points]
    assert b.states.tolist() == [p["state0"] for p in points]
    assert b.multipliers.tolist() == [complex_list(p["multipliers"]) for p in points]
    assert b.trivial_multiplier.tolist() == [p["trivial_multiplier"] for p in points]
    assert b.stable.tolist() == [p["stable"] for p in points]
    assert b.evaluations == e["branch"]["evaluations"]
    theirs = e["branch"]["special_points"]
    assert [(s.kind, s.param, s.period, s.located, s.note) for s in b.special_points] == [
        (s["type"], s["param"], s["period"], s["located"], s["note"]) for s in theirs
    ]
    # The closed forms: the H point at mu = 0 with omega = 1 and l1 = s/4 = -1/4; the cycles
    # (stable, mu > 0) reach van der Pol's at mu = 1.
    assert abs(b.hopf["param"]) < 1e-10 and abs(b.hopf["frequency"] - 1) < 1e-10
    assert abs(b.hopf["first_lyapunov_coefficient"] + 0.25) < 1e-6
    assert (b.params > 0).all() and b.stable.all()
    end = next(s for s in b.special_points if s.kind == "EP" and abs(s.param - 1) < 1e-12)
    assert abs(end.period - VDP_PERIOD) < 1e-8


def test_continue_cycle_from_a_guess_is_continue_cycle_guess():
    m = sleigh.load(VDP)
    e = cli_json("continue-cycle", VDP, "--guess", "0,2", "--period", "6.6", "--param", "mu", "--range", "0.9:1.1")
    b = sleigh.continue_cycle(m, param="mu", range=(0.9, 1.1), guess=[0.0, 2.0], period=6.6)
    assert b.hopf is None and e["hopf"] is None
    assert_cycle_is(b.start, e["start"])
    assert b.params.tolist() == [p["param"] for p in e["branch"]["points"]]
    assert b.periods.tolist() == [p["period"] for p in e["branch"]["points"]]
    assert b.start.params["mu"] == 1.0 and abs(b.start.period - VDP_PERIOD) < 1e-9


def test_cycle_refusals_are_the_command_lines():
    vdp = sleigh.load(VDP)
    with pytest.raises(ValueError, match="equilibrium"):
        sleigh.cycle(vdp, [0.0, 0.0])
    with pytest.raises(ValueError, match="guess: shape"):
        sleigh.cycle(vdp, [0.0, 0.0, 1.0])
    with pytest.raises(ValueError, match="time"):
        sleigh.cycle(sleigh.load("duffing"), [0.0, 1.0])
    # No cycle near the guess (a stable focus): the numbers fail, as exit code 1.
    p = cli("cycle", SCALED, "--guess", "0,1", "--period", "6", "--json")
    assert p.returncode == 1
    with pytest.raises(sleigh.NumericalError) as e:
        sleigh.cycle(sleigh.load(SCALED), [0.0, 1.0], period=6.0)
    assert p.stderr.strip() == f"error: {e.value}"
    with pytest.raises(ValueError, match="either guess="):
        sleigh.continue_cycle(vdp, param="mu", range=(0, 2))
    with pytest.raises(ValueError, match="give start="):
        sleigh.continue_cycle(vdp, param="mu", range=(0, 2), from_hopf=1)
    with pytest.raises(ValueError, match="param: `zz` is not a parameter"):
        sleigh.continue_cycle(vdp, param="zz", range=(0, 2), guess=[0.0, 2.0])
    with pytest.raises(ValueError, match=r"range=\(2, 3\) does not contain the starting value mu = 1"):
        sleigh.continue_cycle(vdp, param="mu", range=(2, 3), guess=[0.0, 2.0])
    with pytest.raises(ValueError, match="has 1 H point"):
        sleigh.continue_cycle(sleigh.load(SCALED), param="mu", range=(-1, 1), from_hopf=2, start=[0.0, 0.0])
    # van der Pol's own Hopf point is degenerate (a centre at mu = 0): no amplitude law.
    with pytest.raises(sleigh.NumericalError, match="degenerate"):
        sleigh.continue_cycle(vdp.with_params(mu=-0.5), param="mu", range=(-1, 1), from_hopf=1, start=[0.0, 0.0])


def test_continue_equilibrium_curve_is_the_command_bit_for_bit():
    m = sleigh.load(SCALED)
    e = cli_json("continue-equilibrium-curve", SCALED, "--start", "0.01,-0.02", "--param", "mu", "--param2", "s",
                 "--type", "H", "--range=-1:1", "--range2=-1.5:1")
    c = sleigh.continue_equilibrium_curve(m, [0.01, -0.02], param="mu", param2="s", kind="H", range=(-1, 1),
                                          range2=(-1.5, 1))
    assert (c.kind, c.param, c.param2) == (e["type"], "mu", "s")
    assert (c.start.param, c.start.state.tolist()) == (e["start"]["param"], e["start"]["state"])
    assert c.params.tolist() == [p["param"] for p in e["curve"]]
    assert c.params2.tolist() == [p["param2"] for p in e["curve"]]
    assert c.states.tolist() == [p["state"] for p in e["curve"]]
    assert c.eigenvalues.tolist() == [complex_list(p["eigenvalues"]) for p in e["curve"]]
    for name, values in c.tests.items():
        assert values.tolist() == [p["tests"][name] for p in e["curve"]]
    assert [(s.kind, s.param, s.param2, s.test_value, s.located, s.note) for s in c.special_points] == [
        (s["type"], s["param"], s["param2"], s["test_value"], s["located"], s["note"]) for s in e["special_points"]
    ]
    # The closed form: the Hopf points are mu = 0 with eigenvalues +- i, and l1 = s/4 vanishes
    # at s = 0, the generalized Hopf point.
    assert np.max(np.abs(c.params)) < 1e-9
    assert np.allclose(np.sort(np.abs(c.eigenvalues.imag), axis=1), 1.0, atol=1e-9)
    (gh,) = [s for s in c.special_points if s.kind == "GH"]
    assert abs(gh.param2) < 1e-8 and gh.located


def test_equilibrium_curve_refusals():
    m = sleigh.load(SCALED)
    args = dict(param="mu", param2="s", range=(-1, 1), range2=(-1.5, 1))
    with pytest.raises(ValueError, match="kind: `XX` is not one of LP, H"):
        sleigh.continue_equilibrium_curve(m, [0.0, 0.0], kind="XX", **args)
    with pytest.raises(ValueError, match="param and param2 are both `mu`"):
        sleigh.continue_equilibrium_curve(m, [0.0, 0.0], kind="H", **dict(args, param2="mu"))
    with pytest.raises(ValueError, match=r"range2=\(0, 1\) does not contain the starting value s = -1"):
        sleigh.continue_equilibrium_curve(m, [0.0, 0.0], kind="H", **dict(args, range2=(0, 1)))
    # No fold on the branch: nothing to follow, as the command's exit code 1.
    p = cli("continue-equilibrium-curve", SCALED, "--start", "0,0", "--param", "mu", "--param2", "s", "--type", "LP",
            "--range=-1:1", "--range2=-1.5:1", "--json")
    assert p.returncode == 1
    with pytest.raises(sleigh.NumericalError) as e:
        sleigh.continue_equilibrium_curve(m, [0.0, 0.0], kind="LP", **args)
    assert p.stderr.strip() == f"error: {e.value}"
