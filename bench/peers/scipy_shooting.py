#!/usr/bin/env python3
"""The incumbent baseline for periodic orbits: a SciPy shooting sweep of the buckled (turning)
gait of the two-link sleigh over the forcing frequency, written the way SciPy users write it.

    bench/peers/.venv/bin/python bench/peers/scipy_shooting.py [--sleigh PATH] [--repeats K] [--step H]

The user's way:
- the reduced equations N(delta) xi' = g(xi) + f(t) of docs/model.md typed in by hand in
  NumPy (as tests/common/reference.rs has them), state xi = (u, w1, w2, delta), with the
  parameters of models/two_link_sleigh.toml (eps = 0.15, gamma = 1/12, r = 1, alpha^2 = 10,
  c = 0.001) and A = 1; the Jacobian of xi' = N^-1 (g + f) derived by hand as well;
- a T-periodic orbit (T = 2 pi / Omega) is a fixed point of the stroboscopic map
  P: xi(0) -> xi(T); P and its Jacobian, the monodromy matrix M, come from one
  solve_ivp(method="DOP853", rtol=1e-10, atol=1e-12) of the state and the variational equations
  Phi' = J Phi, Phi(0) = I, integrated alongside (20 equations);
- Newton on P(x) - x = 0 with the matrix M - I, stopping when |P(x) - x| <= 1e-10 (1 + |x|);
- a natural-parameter sweep: Omega on a fixed grid of step H (default 0.05) from 21 up to 27
  and from 21 down to 17, each Newton started from the secant predictor through the two previous
  orbits (the previous orbit for the first step). A direction ends when Newton fails, which is
  what happens at a fold of the branch: a natural-parameter sweep cannot turn around it. A
  direction also ends when Newton lands far from its predictor (more than 20 secant steps
  away): that is a jump to another branch, not the continuation of this one (the check a
  careful user adds after seeing a sweep jump; without it, the sweep would carry on there);
- special points by sign changes between consecutive orbits of det(M - I) (a multiplier
  crossing +1: fold or branch point) and det(M + I) (crossing -1: flip), each reported as the
  interval of Omega in which it lies.

Timed (wall, median of --repeats runs in this process, and CPU seconds of the process over the
same runs): the whole sweep, both directions, from the guess at Omega = 21. Not timed: the
validation.

Validation (with --sleigh PATH, the sleigh binary): the orbit at Omega = 21 and its Floquet
multipliers against `sleigh orbit two_link_sleigh --json` from the same guess; the hand-written
rhs and Jacobian against `sleigh eval --json` at one point (which separates equation errors from
integration error). Parameters are compared too.

Output: one JSON object on stdout: "seconds" (wall, median), "runs_seconds", "cpu_seconds" (per
sweep), "orbits" (converged orbits, Omega = 21 counted once), "newton_iterations" (Newton updates
of the converged orbits), "map_evaluations" (every integration of the map, the failed Newton runs
at the ends included), "rhs_evaluations", "omega_range_covered", "ends" (per direction: why it
stopped, the last converged Omega, the grid point that failed), "special_points" (the sign
changes, each with its Omega interval), "stable_orbits", and "validation".
"""

import argparse
import json
import math
import platform
import statistics
import subprocess
import sys
import time

import numpy as np
import scipy
from scipy.integrate import solve_ivp

# models/two_link_sleigh.toml defaults; A = 1. Omega is the swept parameter.
EPS = 0.15
GAMMA = 1.0 / 12.0
R = 1.0
ALPHA = math.sqrt(10.0)
C = 0.001
A = 1.0

# The scaled geometry of model.md: masses, lengths, inertias, stiffness.
M1, M2 = EPS, 1.0 - EPS
M = M1 + M2
LA, LB, LD = 2.0 * EPS, EPS, 1.0 - EPS  # a (P to joint), b (P to tail centre), d (joint to head centre)
I1 = GAMMA * M1 * (16.0 * EPS**2 + R**2)
I2 = GAMMA * M2 * (16.0 * (1.0 - EPS) ** 2 + R**2)
K = ALPHA**2
MB = M1 * LB + M2 * LA

RTOL, ATOL = 1e-10, 1e-12
NEWTON_TOL = 1e-10
NEWTON_MAX_ITER = 10
JUMP_FACTOR = 20.0

OMEGA0 = 21.0
GUESS = [23.0851, 20.3774, 2.6547, 1.8896]
OMEGA_RANGE = (17.0, 27.0)


def mass_matrix(delta):
    sd, cd = math.sin(delta), math.cos(delta)
    n12 = -M2 * LD * sd
    n22 = I1 + I2 + M1 * LB**2 + M2 * (LA**2 + LD**2) + 2.0 * M2 * LA * LD * cd
    n23 = I2 + M2 * LD**2 + M2 * LA * LD * cd
    n33 = I2 + M2 * LD**2
    return np.array([[M, n12, n12, 0.0], [n12, n22, n23, 0.0], [n12, n23, n33, 0.0], [0.0, 0.0, 0.0, 1.0]])


def dmass_ddelta(delta):
    sd, cd = math.sin(delta), math.cos(delta)
    d12 = -M2 * LD * cd
    return np.array(
        [
            [0.0, d12, d12, 0.0],
            [d12, -2.0 * M2 * LA * LD * sd, -M2 * LA * LD * sd, 0.0],
            [d12, -M2 * LA * LD * sd, 0.0, 0.0],
            [0.0, 0.0, 0.0, 0.0],
        ]
    )


def g_vec(x):
    u, w1, w2, delta = x
    sd, cd = math.sin(delta), math.cos(delta)
    return np.array(
        [
            MB * w1**2 + M2 * LD * cd * (w1 + w2) ** 2 - C * u,
            M2 * LA * LD * sd * w2 * (2.0 * w1 + w2) - (MB + M2 * LD * cd) * w1 * u - C * w1,
            -M2 * LD * cd * w1 * u - M2 * LA * LD * sd * w1**2 - K * delta - C * w2,
            w2,
        ]
    )


def dg_dx(x):
    u, w1, w2, delta = x
    sd, cd = math.sin(delta), math.cos(delta)
    s = w1 + w2
    return np.array(
        [
            [-C, 2.0 * MB * w1 + 2.0 * M2 * LD * cd * s, 2.0 * M2 * LD * cd * s, -M2 * LD * sd * s**2],
            [
                -(MB + M2 * LD * cd) * w1,
                2.0 * M2 * LA * LD * sd * w2 - (MB + M2 * LD * cd) * u - C,
                2.0 * M2 * LA * LD * sd * s,
                M2 * LA * LD * cd * w2 * (2.0 * w1 + w2) + M2 * LD * sd * w1 * u,
            ],
            [
                -M2 * LD * cd * w1,
                -M2 * LD * cd * u - 2.0 * M2 * LA * LD * sd * w1,
                -C,
                M2 * LD * sd * w1 * u - M2 * LA * LD * cd * w1**2 - K,
            ],
            [0.0, 0.0, 1.0, 0.0],
        ]
    )


def rhs(t, x, omega):
    f = np.array([0.0, 0.0, A * math.sin(omega * t), 0.0])
    return np.linalg.solve(mass_matrix(x[3]), g_vec(x) + f)


def jacobian(t, x, omega):
    """d/dx of N^-1 (g + f): N^-1 (dg/dx - (dN/ddelta x') e_delta^T), N depending on delta only."""
    n = mass_matrix(x[3])
    xdot = rhs(t, x, omega)
    dg = dg_dx(x)
    dg[:, 3] -= dmass_ddelta(x[3]) @ xdot
    return np.linalg.solve(n, dg)


def rhs_with_variations(t, y, omega):
    x, phi = y[:4], y[4:].reshape(4, 4)
    return np.concatenate([rhs(t, x, omega), (jacobian(t, x, omega) @ phi).ravel()])


class Counter:
    maps = 0
    rhs_evaluations = 0


def strobe(x, omega, counter):
    """The stroboscopic map P(x) over one forcing period and its monodromy matrix."""
    y0 = np.concatenate([x, np.eye(4).ravel()])
    sol = solve_ivp(rhs_with_variations, (0.0, 2.0 * math.pi / omega), y0, method="DOP853",
                    rtol=RTOL, atol=ATOL, args=(omega,))
    counter.maps += 1
    counter.rhs_evaluations += sol.nfev
    if not sol.success:
        raise RuntimeError(sol.message)
    return sol.y[:4, -1], sol.y[4:, -1].reshape(4, 4)


def find_orbit(x, omega, counter):
    """Newton on P(x) - x. Returns (x, M, iterations) or None when it does not converge."""
    x = np.array(x, dtype=float)
    for it in range(NEWTON_MAX_ITER + 1):
        try:
            px, mono = strobe(x, omega, counter)
        except RuntimeError:
            return None
        r = px - x
        if not np.all(np.isfinite(r)):
            return None
        if np.linalg.norm(r) <= NEWTON_TOL * (1.0 + np.linalg.norm(x)):
            return x, mono, it
        if it == NEWTON_MAX_ITER:
            return None
        x = x - np.linalg.solve(mono - np.eye(4), r)
    return None


def sweep(step):
    """The whole sweep from the guess at OMEGA0, up then down. Returns the orbits in order of
    Omega and the statistics."""
    counter = Counter()
    first = find_orbit(GUESS, OMEGA0, counter)
    if first is None:
        raise RuntimeError("no orbit at Omega = 21 from the guess")
    x0, m0, it0 = first
    iterations = it0
    ends = {}
    branches = {}
    for direction, limit in ((+1, OMEGA_RANGE[1]), (-1, OMEGA_RANGE[0])):
        pts = [(OMEGA0, x0, m0)]
        k = 1
        end = "range"
        while True:
            omega = OMEGA0 + direction * k * step
            if direction * (omega - limit) > 1e-12:
                break
            x_prev = pts[-1][1]
            secant = x_prev - pts[-2][1] if len(pts) >= 2 else None
            pred = x_prev + secant if secant is not None else x_prev
            found = find_orbit(pred, omega, counter)
            if found is None:
                end = "newton failed"
                break
            x, mono, it = found
            iterations += it
            if secant is not None and np.linalg.norm(x - pred) > JUMP_FACTOR * np.linalg.norm(secant):
                end = "jumped to another branch"
                break
            pts.append((omega, x, mono))
            k += 1
        # next_omega: the grid point where the sweep gave up (none when the range ended).
        ends[direction] = {"reason": end, "last_omega": pts[-1][0], "next_omega": None if end == "range" else omega}
        branches[direction] = pts
    orbits = list(reversed(branches[-1][1:])) + branches[+1]
    return orbits, ends, iterations, counter


def special_points(orbits):
    """Sign changes of det(M - I) and det(M + I) between neighbouring orbits of the sweep."""
    found = []
    for (o0, _, m0), (o1, _, m1) in zip(orbits, orbits[1:]):
        for label, sign in (("LP", -1.0), ("PD", +1.0)):
            d0 = np.linalg.det(m0 + sign * np.eye(4))
            d1 = np.linalg.det(m1 + sign * np.eye(4))
            if d0 * d1 < 0:
                found.append({"type": label, "omega_interval": [o0, o1]})
    return found


def match_multipliers(ours, theirs):
    """Largest distance from each of our multipliers to the nearest of theirs (same count)."""
    theirs = list(theirs)
    worst = 0.0
    for mu in ours:
        j = min(range(len(theirs)), key=lambda i: abs(mu - theirs[i]))
        worst = max(worst, abs(mu - theirs[j]))
        theirs.pop(j)
    return worst


def validate(sleigh, orbits):
    o21 = next((x, m) for om, x, m in orbits if om == OMEGA0)
    x, mono = o21
    out = subprocess.run([sleigh, "orbit", "two_link_sleigh", "--guess", ",".join(repr(v) for v in GUESS), "--json"],
                         check=True, capture_output=True, text=True)
    ref = json.loads(out.stdout)
    ref_x = np.array(ref["state0"])
    ref_mu = [complex(re, im) for re, im in ref["multipliers"]]
    mu = np.linalg.eigvals(mono)
    state_diff = float(np.max(np.abs(x - ref_x)))
    mu_diff = match_multipliers(mu, ref_mu)
    params = {"eps": EPS, "gamma": GAMMA, "r": R, "alpha": ALPHA, "c": C, "A": A, "Omega": OMEGA0}
    param_diff = max(abs(params[k] - ref["params"][k]) for k in params)

    # The hand-written equations alone, at a point off the orbit: no integration involved.
    state, t = [23.0, 20.0, 2.6, 1.9], 0.1
    out = subprocess.run([sleigh, "eval", "two_link_sleigh", "--state", ",".join(map(repr, state)), "--t", repr(t),
                          "--json"], check=True, capture_output=True, text=True)
    ev = json.loads(out.stdout)
    rhs_diff = float(np.max(np.abs(rhs(t, np.array(state), OMEGA0) - np.array(ev["rhs"]))))
    jac_diff = float(np.max(np.abs(jacobian(t, np.array(state), OMEGA0) - np.array(ev["jacobian"]))))
    rel_state = state_diff / (1.0 + float(np.max(np.abs(ref_x))))
    tolerance = 1e-7
    return {
        "omega": OMEGA0,
        "state0": x.tolist(),
        "sleigh_state0": ref_x.tolist(),
        "state0_max_abs_difference": state_diff,
        "state0_max_relative_difference": rel_state,
        "multipliers": [[m.real, m.imag] for m in mu],
        "multipliers_max_abs_difference": mu_diff,
        "params_max_abs_difference": param_diff,
        "rhs_max_abs_difference": rhs_diff,
        "jacobian_max_abs_difference": jac_diff,
        "tolerance": tolerance,
        "agrees": bool(rel_state <= tolerance and mu_diff <= tolerance and param_diff == 0.0),
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--sleigh", help="path of the sleigh binary, to validate the orbit at Omega = 21")
    ap.add_argument("--repeats", type=int, default=3, help="timed sweeps; the median wall time is reported")
    ap.add_argument("--step", type=float, default=0.05, help="Omega step of the sweep grid")
    a = ap.parse_args()

    walls = []
    cpu_start = time.process_time()
    for k in range(max(1, a.repeats)):
        start = time.perf_counter()
        orbits, ends, iterations, counter = sweep(a.step)
        walls.append(time.perf_counter() - start)
        print(f"scipy sweep: run {k + 1}: {walls[-1]:.2f} s, {len(orbits)} orbits", file=sys.stderr)
    cpu = (time.process_time() - cpu_start) / len(walls)

    specials = special_points(orbits)
    omegas = [o for o, _, _ in orbits]
    result = {
        "tool": "scipy",
        "version": scipy.__version__,
        "numpy": np.__version__,
        "python": platform.python_version(),
        "method": "solve_ivp DOP853 shooting with variational equations, Newton on P(x) - x, "
        "natural-parameter sweep with secant predictor",
        "rtol": RTOL,
        "atol": ATOL,
        "newton_tol": NEWTON_TOL,
        "omega_step": a.step,
        "omega_range_requested": list(OMEGA_RANGE),
        "omega_range_covered": [min(omegas), max(omegas)],
        "ends": {"up": ends[+1], "down": ends[-1]},
        "seconds": statistics.median(walls),
        "runs_seconds": walls,
        "cpu_seconds": cpu,
        "orbits": len(orbits),
        "newton_iterations": iterations,
        "map_evaluations": counter.maps,
        "rhs_evaluations": counter.rhs_evaluations,
        "special_points": specials,
        "stable_orbits": sum(bool(np.all(np.abs(np.linalg.eigvals(m)) < 1.0)) for _, _, m in orbits),
    }
    if a.sleigh:
        result["validation"] = validate(a.sleigh, orbits)
    print(json.dumps(result, indent=1))


if __name__ == "__main__":
    main()
