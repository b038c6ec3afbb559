"""Equilibria of the full system: ``sleigh.equilibrium`` and ``sleigh.continue_equilibria``
without ``energy``, against ``sleigh equilibrium`` and ``sleigh continue-equilibria --start``
(the same library calls: bit for bit) and against closed forms (the unforced Duffing
oscillator's equilibria, van der Pol's Hopf point and its first Lyapunov coefficient); then the
refusals, as ValueError or NumericalError with the command line's message."""

import numpy as np
import pytest

import sleigh
from conftest import cli, cli_json


def one_coordinate(name, parameters, potential, rayleigh):
    """The spec of a particle on a line, x'' = -V'(x) - dR/dx_dot, state (v, x)."""
    return f"""
[model]
name = "{name}"
description = "a particle on a line"

[parameters]
{parameters}

[coordinates]
names = ["x"]

[energy]
kinetic = "x_dot^2/2"
potential = "{potential}"

[dissipation]
rayleigh = "{rayleigh}"

[reduction]
velocities = ["v"]
kinematics = {{ x_dot = "v" }}
group = []
shape = {{ x = "x" }}
state = ["v", "x"]
"""


# x'' - (mu + s x^2) x' + x = 0 from a negative Rayleigh function: the origin has the
# eigenvalues mu/2 +- i sqrt(1 - mu^2/4), a Hopf point at mu = 0 with omega = 1 and l1 = s/4
# (tests/steady.rs derives it).
VAN_DER_POL = one_coordinate(
    "van_der_pol",
    'mu = { value = -0.5, doc = "linear (anti)damping" }\ns = { value = -1.0, doc = "cubic damping" }',
    "x^2/2",
    "-(mu + s*x^2)*x_dot^2/2",
)

# x'' + c x' + sqrt(mu) x + x^3 = 0: at mu = 0 the origin is an equilibrium, but d rhs / d mu
# is not finite there, so no branch in mu can start from it.
WELL_PARAMETERS = 'mu = { value = 0.0, doc = "squared stiffness" }\nc = { value = 0.5, doc = "damping" }'
SQRT_WELL = one_coordinate("sqrt_well", WELL_PARAMETERS, "sqrt(mu)*x^2/2 + x^4/4", "c*x_dot^2/2")

# x'' + c x' = 1 + x^2: no equilibrium at all.
NO_REST = one_coordinate("no_rest", WELL_PARAMETERS, "-(x + x^3/3)", "c*x_dot^2/2")


def complex_list(pairs):
    return [complex(re, im) for re, im in pairs]


@pytest.fixture(scope="module")
def duffing():
    # Unforced, double well: k = -1, beta = 1, c = 0.1.
    return sleigh.load("duffing").with_params(A=0.0, k=-1.0)


@pytest.fixture
def vdp(tmp_path):
    path = tmp_path / "van_der_pol.toml"
    path.write_text(VAN_DER_POL)
    return sleigh.load(str(path)), str(path)


def test_equilibrium_is_equilibrium_bit_for_bit(duffing):
    e = cli_json("equilibrium", "duffing", "--set", "A=0,k=-1", "--guess", "0.1,-0.8")
    eq = sleigh.equilibrium(duffing, [0.1, -0.8])
    assert eq.state.tolist() == e["state"]
    assert eq.eigenvalues.tolist() == complex_list(e["eigenvalues"])
    assert (eq.residual, eq.newton_iterations) == (e["residual"], e["newton_iterations"])
    assert (eq.stable, eq.stability) == (e["stable"], e["stability"])
    assert eq.half_planes == sleigh.HalfPlanes(**e["half_planes"])
    # The closed form: x = -1 with lambda^2 + c lambda + 2 = 0.
    c = duffing.params["c"]
    assert np.allclose(eq.state, [0.0, -1.0], atol=1e-12)
    assert abs(eq.eigenvalues[0] - complex(-c / 2, np.sqrt(2 - c * c / 4))) < 1e-12
    # And the Jacobian's spectrum, computed by numpy from m.jacobian.
    assert np.allclose(np.sort_complex(np.linalg.eigvals(duffing.jacobian(eq.state))), np.sort_complex(eq.eigenvalues))
    saddle = sleigh.equilibrium(duffing, [0.2, 0.1])
    assert (saddle.stability, saddle.half_planes) == ("saddle", sleigh.HalfPlanes(left=1, axis=0, right=1))


def test_continue_equilibria_without_energy_is_continue_equilibria_start_bit_for_bit(vdp):
    m, path = vdp
    e = cli_json("continue-equilibria", path, "--start", "0.01,-0.02", "--param", "mu", "--range=-1:1")
    (b,) = sleigh.continue_equilibria(m, start=[0.01, -0.02], param="mu", range=(-1, 1))
    assert isinstance(b, sleigh.SteadyBranch)
    (c,) = e["branches"]
    assert b.params.tolist() == [p["param"] for p in c["points"]]
    assert b.states.tolist() == [p["state"] for p in c["points"]]
    assert b.stable.tolist() == [p["stable"] for p in c["points"]]
    assert b.stability == [p["stability"] for p in c["points"]]
    assert b.eigenvalues.tolist() == [complex_list(p["eigenvalues"]) for p in c["points"]]
    assert len(b.special_points) == len(c["special_points"])
    for ours, theirs in zip(b.special_points, c["special_points"]):
        assert (ours.kind, ours.param, ours.state.tolist()) == (theirs["type"], theirs["param"], theirs["state"])
        assert ours.eigenvalues.tolist() == complex_list(theirs["eigenvalues"])
        assert (ours.stability, ours.residual, ours.test_value, ours.converged, ours.note) == (
            theirs["stability"],
            theirs["residual"],
            theirs["test_value"],
            theirs["converged"],
            theirs["note"],
        )
        for field in ("frequency", "first_lyapunov_coefficient", "criticality"):
            assert getattr(ours, field) == theirs.get(field)
    # The closed forms: eigenvalues mu/2 +- i sqrt(1 - mu^2/4) along the branch, one Hopf
    # point at mu = 0 with omega = 1 and l1 = -1/4 (supercritical).
    mu = b.params
    assert np.allclose(b.eigenvalues[:, 0], mu / 2 + 1j * np.sqrt(1 - mu**2 / 4), atol=1e-12)
    (h,) = [s for s in b.special_points if s.kind == "H"]
    assert abs(h.param) < 1e-10 and abs(h.frequency - 1) < 1e-10
    assert abs(h.first_lyapunov_coefficient + 0.25) < 1e-8 and h.criticality == "supercritical"
    assert all(s.frequency is None for s in b.special_points if s.kind != "H")


def test_the_subcritical_variant_through_with_params(vdp):
    m, _ = vdp
    (b,) = sleigh.continue_equilibria(m.with_params(s=1.0), start=[0.01, -0.02], param="mu", range=(-1, 1))
    (h,) = [s for s in b.special_points if s.kind == "H"]
    assert abs(h.first_lyapunov_coefficient - 0.25) < 1e-8 and h.criticality == "subcritical"


def test_bad_input_is_a_value_error_with_the_reason(duffing, vdp):
    m, _ = vdp
    with pytest.raises(ValueError, match="depends on time"):
        sleigh.equilibrium(sleigh.load("duffing"), [0.0, 0.0])
    with pytest.raises(ValueError, match="guess: shape"):
        sleigh.equilibrium(duffing, [0.0, 0.0, 0.0])
    with pytest.raises(ValueError, match="dtype"):
        sleigh.equilibrium(duffing, np.array([1j, 0.0]))
    with pytest.raises(ValueError, match="param: `stiffness` is not a parameter of `duffing`"):
        sleigh.continue_equilibria(duffing, start=[0.0, 0.0], param="stiffness", range=(0, 2))
    with pytest.raises(ValueError, match=r"range=\(0.5, 1\) does not contain the starting value mu = -0.5"):
        sleigh.continue_equilibria(m, start=[0.0, 0.0], param="mu", range=(0.5, 1))
    with pytest.raises(ValueError, match="empty or inverted"):
        sleigh.continue_equilibria(m, start=[0.0, 0.0], param="mu", range=(1, -1))
    with pytest.raises(ValueError, match="give start="):
        sleigh.continue_equilibria(m, param="mu", range=(-1, 1))
    with pytest.raises(ValueError, match="needs energy="):
        sleigh.continue_equilibria(m, start=[0.0, 0.0], param="mu", range=(-1, 1), shape_box=(-1, 1))
    with pytest.raises(ValueError, match="start: shape"):
        sleigh.continue_equilibria(m, start=[0.0], param="mu", range=(-1, 1))
    with pytest.raises(TypeError, match="param= and range="):
        sleigh.continue_equilibria(m, start=[0.0, 0.0])


def test_failures_are_numerical_errors_with_the_command_lines_message(tmp_path):
    no_rest = tmp_path / "no_rest.toml"
    no_rest.write_text(NO_REST)
    p = cli("equilibrium", str(no_rest), "--guess", "0,0.5", "--json")
    assert p.returncode == 1
    with pytest.raises(sleigh.NumericalError, match="Newton from the guess failed") as e:
        sleigh.equilibrium(sleigh.load(str(no_rest)), [0.0, 0.5])
    assert p.stderr.strip() == f"error: {e.value}"
    assert e.value.partial is None
    path = tmp_path / "sqrt_well.toml"
    path.write_text(SQRT_WELL)
    well = sleigh.load(str(path))
    # The branch cannot start where d rhs / d mu is not finite; the equilibrium it would start
    # from is the partial result, with the command's exit code 1 and message.
    p = cli("continue-equilibria", str(path), "--start", "0,0", "--param", "mu", "--range=0:1", "--json")
    assert p.returncode == 1, p.stderr
    with pytest.raises(sleigh.NumericalError, match="at the start point") as e:
        sleigh.continue_equilibria(well, start=[0.0, 0.0], param="mu", range=(0, 1))
    assert p.stderr.strip() == f"error: {e.value}"
    assert isinstance(e.value.partial, sleigh.SteadyState)
    eq = sleigh.equilibrium(well, [0.0, 0.0])
    assert e.value.partial.state.tolist() == eq.state.tolist() == [0.0, 0.0]
    assert e.value.partial.eigenvalues.tolist() == eq.eigenvalues.tolist()
    assert e.value.partial.half_planes == sleigh.HalfPlanes(left=1, axis=1, right=0)
