"""sleigh.Model against `sleigh eval --json` and `sleigh models --json`: names, parameters,
rhs, Jacobian, energy, mass matrix, bit for bit (the same generated or interpreted kernels);
parameters by name; batches; bad shapes, dtypes and names; threads on one model."""

import concurrent.futures
import pathlib

import numpy as np
import pytest

import sleigh
from conftest import ROOT, TURNING_GUESS, cli, cli_json, csv_state

STATES = [TURNING_GUESS, [0.5, -1.0, 2.0, 0.3], [3.0, 0.1, -0.2, -1.1]]


def test_every_compiled_model_has_the_names_and_defaults_of_the_command_line():
    listed = {m["name"]: m for m in cli_json("models")["models"]}
    assert sorted(sleigh.models()) == sorted(listed)
    for name, info in listed.items():
        m = sleigh.load(name)
        assert m.name == name
        assert m.state_names == info["state"]
        assert sorted(m.param_names) == sorted(info["parameters"])
        assert m.params == info["parameters"]
        assert m.dim == len(info["state"])


@pytest.mark.parametrize("source", ["two_link_sleigh", "models/two_link_sleigh.toml"])
@pytest.mark.parametrize("x", STATES)
def test_rhs_jacobian_energy_and_mass_matrix_are_those_of_eval_bit_for_bit(source, x):
    m = sleigh.load(str(ROOT / source) if source.endswith(".toml") else source)
    t = 0.37
    e = cli_json("eval", source, "--state", csv_state(x), "--t", repr(t))
    assert m.rhs(np.array(x), t=t).tolist() == e["rhs"]
    assert m.jacobian(x, t=t).tolist() == e["jacobian"]
    assert m.mass_matrix(x).tolist() == e["N"]
    assert m.energy(x, t=t) == e["energy"]
    assert m.power(x, t=t) == e["power"]
    g, f = m.forces(x, t=t)
    assert g.tolist() == e["g"] and f.tolist() == e["f"]


def test_the_rhs_solves_the_mass_matrix_equation():
    # N rhs = g + f: an identity between independent outputs.
    m = sleigh.load("two_link_sleigh")
    for x in STATES:
        g, f = m.forces(x, t=0.2)
        residual = m.mass_matrix(x) @ m.rhs(x, t=0.2) - (g + f)
        assert np.max(np.abs(residual)) < 1e-12 * (1 + np.max(np.abs(g + f)))


@pytest.mark.parametrize("source", ["two_link_sleigh", "models/two_link_sleigh.toml"])
def test_with_params_sets_by_name_and_leaves_the_model_unchanged(source):
    m = sleigh.load(str(ROOT / source) if source.endswith(".toml") else source)
    before = m.params
    m2 = m.with_params(A=1.2, Omega=20.0)
    assert m.params == before
    assert m2.params == {**before, "A": 1.2, "Omega": 20.0}
    x = STATES[1]
    e = cli_json("eval", source, "--set", "A=1.2,Omega=20.0", "--state", csv_state(x), "--t", "0.3")
    assert m2.rhs(x, t=0.3).tolist() == e["rhs"]
    assert m.rhs(x, t=0.3).tolist() != e["rhs"]
    # The params dict is a copy: changing it changes nothing.
    p = m.params
    p["A"] = 5.0
    assert m.params["A"] == 1.0


def test_unknown_or_non_finite_parameters_are_value_errors():
    m = sleigh.load("two_link_sleigh")
    with pytest.raises(ValueError, match="unknown parameter `Omeg`.*Omega"):
        m.with_params(Omeg=20.0)
    with pytest.raises(ValueError, match="not a finite number"):
        m.with_params(A=float("nan"))
    with pytest.raises(ValueError, match="not a number"):
        m.with_params(A="big")


def test_a_batch_is_each_row_bit_for_bit():
    m = sleigh.load("two_link_sleigh")
    rng = np.random.default_rng(7)
    X = rng.normal(size=(1000, 4)) * [3, 10, 10, 1]
    Y = m.rhs(X, t=0.1)
    assert Y.shape == (1000, 4) and Y.dtype == np.float64
    for i in (0, 1, 500, 999):
        assert Y[i].tolist() == m.rhs(X[i], t=0.1).tolist()
    # A non-contiguous view is read as the rows it shows.
    assert m.rhs(X[::2], t=0.1).tolist() == Y[::2].tolist()
    assert m.rhs(np.empty((0, 4))).shape == (0, 4)


def test_lists_and_integer_arrays_are_states_other_dtypes_are_not():
    m = sleigh.load("two_link_sleigh")
    assert m.rhs([1, 2, 3, 0]).tolist() == m.rhs(np.array([1.0, 2.0, 3.0, 0.0])).tolist()
    assert m.rhs(np.array([1, 2, 3, 0], dtype=np.int32)).tolist() == m.rhs([1.0, 2.0, 3.0, 0.0]).tolist()
    for bad in (np.array([1, 2, 3, 0], dtype=complex), np.array([True, False, True, True]), ["a", "b", "c", "d"]):
        with pytest.raises(ValueError, match="dtype"):
            m.rhs(bad)
    with pytest.raises(ValueError, match="cannot be read as an array"):
        m.rhs([[1.0, 2.0], [3.0]])


@pytest.mark.parametrize("shape", [(3,), (5,), (2, 3), (2, 2, 4), ()])
def test_wrong_shapes_are_value_errors_naming_the_states(shape):
    m = sleigh.load("two_link_sleigh")
    with pytest.raises(ValueError, match=r"u, w1, w2, delta"):
        m.rhs(np.zeros(shape))
    if len(shape) != 2:
        with pytest.raises(ValueError, match=r"\(4,\)"):
            m.jacobian(np.zeros(shape))


def test_non_finite_states_are_value_errors():
    m = sleigh.load("two_link_sleigh")
    with pytest.raises(ValueError, match="component `w2` of state 0 is NaN"):
        m.rhs([1.0, 2.0, float("nan"), 0.0])
    X = np.zeros((3, 4))
    X[2, 3] = np.inf
    with pytest.raises(ValueError, match="component `delta` of state 2 is inf"):
        m.rhs(X)


def test_a_bad_spec_is_a_spec_error_with_its_location(tmp_path: pathlib.Path):
    text = (ROOT / "models" / "two_link_sleigh.toml").read_text()
    # An unknown name in the potential: the error is located at it.
    lines = text.splitlines()
    line = next(i for i, l in enumerate(lines) if l.strip().startswith("potential"))
    lines[line] = lines[line].rstrip()[:-1] + " + zzz\""
    bad = tmp_path / "bad.toml"
    bad.write_text("\n".join(lines) + "\n")
    check = cli("check", str(bad))
    assert check.returncode == 2
    with pytest.raises(sleigh.SpecError) as e:
        sleigh.load(str(bad))
    assert isinstance(e.value, ValueError)
    assert e.value.file == str(bad) and e.value.line == line + 1
    # The message is the Rust one, as the command line prints it.
    assert check.stderr.strip() == f"error: {e.value}"
    assert str(e.value).startswith(f"{bad}:{e.value.line}:{e.value.column}:")
    with pytest.raises(sleigh.SpecError) as e2:
        sleigh.loads("\n".join(lines), file="notebook")
    assert (e2.value.file, e2.value.line, e2.value.column) == ("notebook", e.value.line, e.value.column)


def test_an_unknown_model_is_a_value_error_listing_the_models():
    with pytest.raises(ValueError, match="two_link_sleigh"):
        sleigh.load("no_such_model")


def test_a_spec_from_text_is_the_spec_from_its_file():
    path = ROOT / "models" / "duffing.toml"
    a, b = sleigh.load(str(path)), sleigh.loads(path.read_text())
    for x in ([0.1, 0.2], [1.5, -0.3]):
        assert a.rhs(x, t=0.4).tolist() == b.rhs(x, t=0.4).tolist()
    assert a.params == b.params


def test_threads_calling_into_the_same_model_get_the_serial_results():
    m = sleigh.load("two_link_sleigh")
    rng = np.random.default_rng(3)
    batches = [rng.normal(size=(2000, 4)) for _ in range(16)]
    serial = [m.rhs(X) for X in batches]
    singles = [[m.jacobian(X[i]) for i in range(20)] for X in batches]
    with concurrent.futures.ThreadPoolExecutor(max_workers=8) as pool:
        parallel = list(pool.map(m.rhs, batches))
        jac = list(pool.map(lambda X: [m.jacobian(X[i]) for i in range(20)], batches))
    for a, b in zip(serial, parallel):
        assert np.array_equal(a, b)
    for a, b in zip(singles, jac):
        assert all(np.array_equal(p, q) for p, q in zip(a, b))
