"""A model written in the script and analysed at once, without a rebuild: the spec is TOML
text given to ``sleigh.loads`` (interpreted; no compiler needed), here a forced, damped
pendulum ``x'' + c x' + sin x = A cos(Omega t)``. Its periodic orbit, the orbit's branch in
the forcing amplitude, and a check of the equations against the pendulum's own.

    python examples/python/spec_in_a_script.py
"""

import numpy as np

import sleigh

SPEC = """
[model]
name = "forced_pendulum"
description = "A damped pendulum driven by a periodic torque"
forcing_frequency = "Omega"

[parameters]
c     = { value = 0.2, doc = "damping" }
A     = { value = 0.5, doc = "forcing amplitude" }
Omega = { value = 0.8, doc = "forcing frequency" }

[coordinates]
names = ["x"]

[energy]
kinetic = "x_dot^2/2"
potential = "1 - cos(x)"

[dissipation]
rayleigh = "c/2*x_dot^2"

[forces]
x = "A*cos(Omega*t)"

[reduction]
velocities = ["v"]
kinematics = { x_dot = "v" }
group = []
shape = { x = "x" }
state = ["v", "x"]
"""


def main() -> None:
    m = sleigh.loads(SPEC, file="forced_pendulum.toml")
    print(m)
    # The interpreted equations are the pendulum's: v' = -c v - sin x + A cos(Omega t), x' = v.
    x, t = np.array([0.3, 1.1]), 0.7
    p = m.params
    expected = np.array([-p["c"] * x[0] - np.sin(x[1]) + p["A"] * np.cos(p["Omega"] * t), x[0]])
    print("rhs", m.rhs(x, t=t), "by hand", expected)
    assert np.allclose(m.rhs(x, t=t), expected, rtol=1e-14, atol=1e-14)
    # A guess for the shooting: where a run from rest settles, sampled once per forcing period.
    period = 2 * np.pi / p["Omega"]
    settled = sleigh.simulate(m, [0.0, 0.0], 60 * period, samples=60).states[-1]
    o = sleigh.find_orbit(m, settled)
    print(f"orbit: state0 {o.state0}, period {o.period:.6f}, |mu| {np.abs(o.multipliers)}, stable {o.stable}")
    b = sleigh.continue_orbit(m, o.state0, param="A", range=(0.05, 1.2))
    print(f"branch in A: {len(b.params)} orbits;", ", ".join(f"{s.kind} at A = {s.param:.6f}" for s in b.special_points))


if __name__ == "__main__":
    main()
