#!/usr/bin/env python3
"""The incumbent baseline: SymPy's sympy.physics.mechanics (Kane's method) deriving the same
systems as `sleigh`, written the way its users write them.

    bench/peers/.venv/bin/python bench/peers/sympy_kane.py [--sleigh PATH] [--repeats K] [--max-links N] [--no-chains]

Systems:
- "two_link_sleigh": the shipped models/two_link_sleigh.toml (parameters eps, gamma, r, alpha, c,
  A, Omega; masses, inertias and lengths as expressions in eps, gamma, r);
- "chain" with N links: the template of `sleigh new chain --links N` (parameters L_i, m_i, I_i,
  k_j, c_j, A_j, cu, cw, Omega as independent symbols).

The user's way: ReferenceFrames for the links (each oriented by a simple rotation about z from
the previous one), Points located link by link with v2pt_theory, RigidBodies with their
centroidal inertia dyadics, body-fixed generalized speeds for the knife-edge point P
(u1 forward, u2 sideways), the knife edge as a nonholonomic velocity constraint
P.vel(N) . A.y = 0 with u2 the dependent speed that KanesMethod eliminates, joint springs,
dampers and motors as equal and opposite torques on neighbouring links, then
kanes_equations() and trigsimp() on every entry of the mass matrix and the forcing vector.

Timed: from building the frames to the simplified mass matrix and forcing (what a user waits
for before having equations), in wall-clock seconds ("seconds", as our bench measures) and in
CPU seconds of the process ("cpu_seconds", which a busy machine disturbs less: SymPy runs on
one thread). Each case runs in a fresh interpreter (SymPy caches results
process-wide, so a second run in the same process would measure the cache), with a timeout of
10 minutes; the first case that times out ends the series.

Validation (not timed): with --sleigh PATH (the sleigh binary), the SymPy equations are
evaluated at one state and compared with `sleigh eval ... --json`: the dynamic rows of Kane's
mass matrix (columns of the independent speeds u1 = u, w_i) against sleigh's velocity block of N,
Kane's forcing at u2 = 0 against g + f, and the accelerations of both. The maximum absolute
difference is reported per case.

Output: one JSON object on stdout:
    {"tool": "sympy", "version", "python", "cases": [{"system", "links", "seconds", "runs",
     "kane_seconds", "trigsimp_seconds", "trigsimp": true, "validation": {...}}, ...]}
"""

import argparse
import json
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time

TIMEOUT_SECONDS = 600
# The validation point: (u, w1, ..., wN, delta1, ..., delta(N-1)) and t.
VALIDATION_T = 0.37


def validation_state(links):
    speeds = [0.7] + [0.3 - 0.11 * i for i in range(links)]
    angles = [0.4 * (-1) ** j - 0.05 * j for j in range(links - 1)]
    return speeds + angles


def derive(system, links):
    """Kane's equations of the system, trigsimp'ed. Returns (symbols, mass matrix, forcing,
    wall seconds for kanes_equations, wall seconds for trigsimp, CPU seconds of both)."""
    import sympy as sm
    import sympy.physics.mechanics as me

    start, start_cpu = time.perf_counter(), time.process_time()
    t = me.dynamicsymbols._t
    x, y, theta = me.dynamicsymbols("x y theta")
    deltas = list(me.dynamicsymbols(f"delta1:{links}")) if links > 1 else []
    u1, u2 = me.dynamicsymbols("u1 u2")  # forward and sideways speed of P in the tail frame
    ws = list(me.dynamicsymbols(f"w1:{links + 1}"))  # w1 = theta', w(j+1) = delta_j'

    if system == "two_link_sleigh":
        eps, gamma, r, alpha, c, A, Omega = sm.symbols("eps gamma r alpha c A Omega")
        params = [eps, gamma, r, alpha, c, A, Omega]
        lengths = [2 * eps, 2 * (1 - eps)]
        masses = [eps, 1 - eps]
        inertias = [gamma * masses[0] * (16 * eps**2 + r**2), gamma * masses[1] * (16 * (1 - eps) ** 2 + r**2)]
        stiffness, damping, amplitude = [alpha**2], [c], [A]
        cu, cw = c, c
    else:
        L = sm.symbols(f"L1:{links + 1}")
        m = sm.symbols(f"m1:{links + 1}")
        I = sm.symbols(f"I1:{links + 1}")
        k = sm.symbols(f"k1:{links}") if links > 1 else ()
        cj = sm.symbols(f"c1:{links}") if links > 1 else ()
        Aj = sm.symbols(f"A1:{links}") if links > 1 else ()
        cu, cw, Omega = sm.symbols("cu cw Omega")
        params = [s for i in range(links) for s in (L[i], m[i], I[i])]
        params += [s for j in range(links - 1) for s in (k[j], cj[j], Aj[j])] + [cu, cw, Omega]
        lengths, masses, inertias = list(L), list(m), list(I)
        stiffness, damping, amplitude = list(k), list(cj), list(Aj)

    N = me.ReferenceFrame("N")
    frames = [N.orientnew("F1", "Axis", [theta, N.z])]
    frames[0].set_ang_vel(N, ws[0] * N.z)
    for j, d in enumerate(deltas):
        f = frames[-1].orientnew(f"F{j + 2}", "Axis", [d, frames[-1].z])
        f.set_ang_vel(frames[-1], ws[j + 1] * frames[-1].z)
        frames.append(f)
    tail = frames[0]

    O = me.Point("O")
    O.set_vel(N, 0)
    P = O.locatenew("P", x * N.x + y * N.y)
    P.set_vel(N, u1 * tail.x + u2 * tail.y)
    bodies = []
    joint = P
    for i, f in enumerate(frames):
        com = joint.locatenew(f"C{i + 1}", lengths[i] / 2 * f.x)
        com.v2pt_theory(joint, N, f)
        bodies.append(me.RigidBody(f"link{i + 1}", com, f, masses[i], (me.inertia(f, 0, 0, inertias[i]), com)))
        if i + 1 < len(frames):
            nxt = joint.locatenew(f"J{i + 1}", lengths[i] * f.x)
            nxt.v2pt_theory(joint, N, f)
            joint = nxt

    # Rayleigh damping of the forward speed and the tail's spin; at joint j a spring, a damper
    # and the motor torque act on link j+1 and, opposite, on link j.
    torques = {f: 0 for f in frames}
    torques[tail] += -cw * ws[0] * N.z
    for j, d in enumerate(deltas):
        tj = -stiffness[j] * d - damping[j] * ws[j + 1] + amplitude[j] * sm.sin(Omega * t)
        torques[frames[j + 1]] += tj * N.z
        torques[frames[j]] += -tj * N.z
    loads = [(P, -cu * u1 * tail.x)] + [(f, torques[f]) for f in frames]

    kd = [
        x.diff(t) - (u1 * sm.cos(theta) - u2 * sm.sin(theta)),
        y.diff(t) - (u1 * sm.sin(theta) + u2 * sm.cos(theta)),
        theta.diff(t) - ws[0],
    ] + [d.diff(t) - w for d, w in zip(deltas, ws[1:])]
    kane = me.KanesMethod(
        N,
        q_ind=[x, y, theta] + deltas,
        u_ind=[u1] + ws,
        u_dependent=[u2],
        kd_eqs=kd,
        velocity_constraints=[P.vel(N).dot(tail.y)],
    )
    kane.kanes_equations(bodies, loads)
    mass, forcing = kane.mass_matrix, kane.forcing
    after_kane = time.perf_counter()
    mass = mass.applyfunc(sm.trigsimp)
    forcing = forcing.applyfunc(sm.trigsimp)
    after_simp, cpu = time.perf_counter(), time.process_time() - start_cpu
    symbols = {"params": params, "speeds": [u1] + ws, "u2": u2, "deltas": deltas, "t": t}
    return symbols, mass, forcing, after_kane - start, after_simp - after_kane, cpu


def sleigh_eval(sleigh, system, links, state, t, params):
    """`sleigh eval ... --json` on the shipped model or on a fresh chain spec."""
    with tempfile.TemporaryDirectory() as tmp:
        if system == "two_link_sleigh":
            model = "two_link_sleigh"
        else:
            model = os.path.join(tmp, f"chain{links}.toml")
            subprocess.run([sleigh, "new", "chain", "--links", str(links), "--out", model], check=True,
                           capture_output=True)
        args = [sleigh, "eval", model, "--state", ",".join(repr(v) for v in state), "--t", repr(t), "--json"]
        if params:
            args += ["--set", ",".join(f"{k}={v!r}" for k, v in params.items())]
        out = subprocess.run(args, check=True, capture_output=True, text=True)
        return json.loads(out.stdout)


def validate(sleigh, system, links, symbols, mass, forcing):
    state = validation_state(links)
    speeds, deltas = state[: links + 1], state[links + 1 :]
    # Evaluate at sleigh's parameter values (the defaults of the spec), read back from its output.
    ours = sleigh_eval(sleigh, system, links, state, VALIDATION_T, {})
    values = {p: ours["params"][p.name] for p in symbols["params"]}
    values.update({s: v for s, v in zip(symbols["speeds"], speeds)})
    values[symbols["u2"]] = 0.0  # the knife edge
    values.update({d: v for d, v in zip(symbols["deltas"], deltas)})
    n = links + 1  # independent speeds: the dynamic rows and their columns come first
    # Time last: substituting t first would turn delta1(t) into delta1(0.37), which no key matches.
    mm = mass.subs(values).subs(symbols["t"], VALIDATION_T).evalf()
    fo = forcing.subs(values).subs(symbols["t"], VALIDATION_T).evalf()
    mm_dyn = [[float(mm[i, j]) for j in range(n)] for i in range(n)]
    f_dyn = [float(fo[i]) for i in range(n)]
    vel = list(range(n))  # sleigh's state order puts u, w1..wN first
    n_ours = [[ours["N"][i][j] for j in vel] for i in vel]
    gf_ours = [ours["g"][i] + ours["f"][i] for i in vel]
    acc = mm.LUsolve(fo)
    acc_sympy = [float(acc[i]) for i in range(n)]
    d_mass = max(abs(a - b) for ra, rb in zip(mm_dyn, n_ours) for a, b in zip(ra, rb))
    d_force = max(abs(a - b) for a, b in zip(f_dyn, gf_ours))
    d_acc = max(abs(a - b) for a, b in zip(acc_sympy, ours["rhs"][:n]))
    # Relative to the size of each quantity, as tests/common judges model-to-model agreement.
    scale = lambda v: 1.0 + max(abs(e) for e in v)
    rel = max(
        d_mass / scale([e for row in n_ours for e in row]),
        d_force / scale(gf_ours),
        d_acc / scale(ours["rhs"][:n]),
    )
    return {
        "state": state,
        "t": VALIDATION_T,
        "max_abs_difference": max(d_mass, d_force, d_acc),
        "max_relative_difference": rel,
        "mass_matrix": d_mass,
        "forcing": d_force,
        "accelerations": d_acc,
    }


def one_case(system, links, sleigh):
    """Runs in a child interpreter: one derivation, timed, then its validation."""
    import sympy  # noqa: F401  (loaded before the clock starts, as in a user's session)
    import sympy.physics.mechanics  # noqa: F401

    symbols, mass, forcing, kane_s, simp_s, cpu_s = derive(system, links)
    result = {"kane_seconds": kane_s, "trigsimp_seconds": simp_s, "seconds": kane_s + simp_s, "cpu_seconds": cpu_s}
    if sleigh:
        result["validation"] = validate(sleigh, system, links, symbols, mass, forcing)
    print(json.dumps(result))


def run_child(system, links, sleigh, validate_it):
    args = [sys.executable, os.path.abspath(__file__), "--child", system, str(links)]
    if sleigh and validate_it:
        args += ["--sleigh", sleigh]
    try:
        out = subprocess.run(args, capture_output=True, text=True, timeout=TIMEOUT_SECONDS)
    except subprocess.TimeoutExpired:
        return None
    if out.returncode != 0:
        raise RuntimeError(f"{system} {links}: the SymPy child failed:\n{out.stderr}")
    return json.loads(out.stdout.strip().splitlines()[-1])


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--sleigh", help="path of the sleigh binary, to validate the SymPy equations")
    ap.add_argument("--repeats", type=int, default=3, help="runs per case (fresh interpreter each); the median is reported")
    ap.add_argument("--min-links", type=int, default=2)
    ap.add_argument("--max-links", type=int, default=5)
    ap.add_argument("--no-chains", action="store_true", help="the two-link sleigh only (the chains take minutes)")
    ap.add_argument("--child", nargs=2, metavar=("SYSTEM", "LINKS"), help=argparse.SUPPRESS)
    a = ap.parse_args()
    if a.child:
        one_case(a.child[0], int(a.child[1]), a.sleigh)
        return
    import sympy

    plan = [("two_link_sleigh", 2)]
    if not a.no_chains:
        plan += [("chain", n) for n in range(a.min_links, a.max_links + 1)]
    cases = []
    for system, links in plan:
        runs = []
        validation = None
        timed_out = False
        for k in range(max(1, a.repeats)):
            r = run_child(system, links, a.sleigh, validate_it=(k == 0))
            if r is None:
                timed_out = True
                break
            validation = validation or r.get("validation")
            runs.append(r)
            print(f"sympy {system} N={links}: run {k + 1}: {r['seconds']:.2f} s", file=sys.stderr)
            # One run is enough once a case takes minutes: the spread is then far below the ratio.
            if r["seconds"] > 120:
                break
        case = {"system": system, "links": links, "trigsimp": True, "runs": len(runs)}
        if timed_out and not runs:
            case.update({"seconds": None, "timeout_seconds": TIMEOUT_SECONDS})
        else:
            case["seconds"] = statistics.median(r["seconds"] for r in runs)
            case["kane_seconds"] = statistics.median(r["kane_seconds"] for r in runs)
            case["trigsimp_seconds"] = statistics.median(r["trigsimp_seconds"] for r in runs)
            case["cpu_seconds"] = statistics.median(r["cpu_seconds"] for r in runs)
            if validation:
                case["validation"] = validation
        cases.append(case)
        if timed_out and system == "chain":
            print(f"sympy chain N={links}: over {TIMEOUT_SECONDS} s, stopping the series", file=sys.stderr)
            break
    print(
        json.dumps(
            {
                "tool": "sympy",
                "version": sympy.__version__,
                "python": platform.python_version(),
                "method": "sympy.physics.mechanics.KanesMethod + trigsimp of mass matrix and forcing",
                "cases": cases,
            },
            indent=1,
        )
    )


if __name__ == "__main__":
    main()
