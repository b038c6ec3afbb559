#!/usr/bin/env python3
"""Ours against the peers: reads criterion's medians and the peers' JSON, prints the tables of
BENCHMARKS.md with the ratios, and writes them as one JSON object.

    python3 bench/ratios.py --criterion TARGET/criterion [--sympy sympy.json] [--scipy scipy.json]
                            [--ours-log ours.txt] [--json ratios.json]

Ours: the median of each criterion benchmark, target/criterion/GROUP/BENCH/new/estimates.json
("median.point_estimate", nanoseconds per iteration; see benches/*.rs for what an iteration is).
A benchmark that was not run (filtered out, or its binary skipped) shows as "-". The peers'
files are the outputs of bench/peers/sympy_kane.py and bench/peers/scipy_shooting.py.
--ours-log is the output of `cargo bench`, for what the benchmarks print about their runs
(points and special points found); it is quoted, not parsed for figures.
"""

import argparse
import json
import math
import os
import re
import sys

# Time per call of the evaluation benchmarks = median / STATES (benches/equations.rs).
STATES = 8


class Ours:
    def __init__(self, root):
        self.root = root

    def seconds(self, *parts):
        path = os.path.join(self.root, *parts, "new", "estimates.json")
        try:
            with open(path) as f:
                return json.load(f)["median"]["point_estimate"] * 1e-9
        except FileNotFoundError:
            return None

    def throughput(self, *parts):
        path = os.path.join(self.root, *parts, "new", "benchmark.json")
        try:
            with open(path) as f:
                t = json.load(f).get("throughput") or {}
        except FileNotFoundError:
            return None
        return t.get("Elements")


def fmt_time(s):
    if s is None:
        return "-"
    if s >= 1.0:
        return f"{s:.2f} s"
    if s >= 1e-3:
        return f"{s * 1e3:.3g} ms"
    if s >= 1e-6:
        return f"{s * 1e6:.3g} us"
    return f"{s * 1e9:.3g} ns"


def ratio(a, b):
    return a / b if a is not None and b is not None and b > 0 else None


def fmt_ratio(r):
    if r is None:
        return "-"
    return f"{r:.0f}x" if r >= 10 else f"{r:.2f}x"


def table(title, header, rows):
    print(f"\n{title}")
    widths = [max(len(str(c)) for c in col) for col in zip(header, *rows)]
    for line in [header] + rows:
        print("  ".join(str(c).rjust(w) if i else str(c).ljust(w) for i, (c, w) in enumerate(zip(line, widths))))


def load(path):
    if not path or not os.path.exists(path):
        return None
    with open(path) as f:
        return json.load(f)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--criterion", required=True, help="criterion's output directory (TARGET/criterion)")
    ap.add_argument("--sympy", help="output of bench/peers/sympy_kane.py")
    ap.add_argument("--scipy", help="output of bench/peers/scipy_shooting.py")
    ap.add_argument("--ours-log", help="output of cargo bench")
    ap.add_argument("--json", help="write the figures and ratios here")
    a = ap.parse_args()
    ours = Ours(a.criterion)
    sympy = load(a.sympy)
    scipy = load(a.scipy)
    log = open(a.ours_log).read() if a.ours_log and os.path.exists(a.ours_log) else ""
    out = {"ours": {}, "ratios": {}}

    # Code generation against SymPy.
    cases = {(c["system"], c["links"]): c for c in (sympy or {}).get("cases", [])}
    rows = []

    def codegen_row(name, ours_s, case, key):
        case = case or {}
        sy, cpu, kane = case.get("seconds"), case.get("cpu_seconds"), case.get("kane_seconds")
        check = case.get("validation", {}).get("max_relative_difference")
        sy_cell = fmt_time(sy) if sy is not None else (f">{case['timeout_seconds']} s" if case.get("timeout_seconds") else "-")
        rows.append([name, fmt_time(ours_s), sy_cell, fmt_ratio(ratio(sy, ours_s)), fmt_time(cpu),
                     fmt_ratio(ratio(cpu, ours_s)), fmt_time(kane), fmt_ratio(ratio(kane, ours_s)),
                     f"{check:.0e}" if check is not None else "-"])
        out["ours"][key] = ours_s
        out["ratios"][key + "/sympy"] = ratio(sy, ours_s)

    two_gen = ours.seconds("codegen_two_link", "generate")
    two_prog = ours.seconds("codegen_two_link", "program")
    codegen_row("two_link_sleigh", two_gen, cases.get(("two_link_sleigh", 2)), "codegen_two_link/generate")
    codegen_row("  (derive + lower)", two_prog, cases.get(("two_link_sleigh", 2)), "codegen_two_link/program")
    chains = {}
    for n in range(2, 11):
        t = ours.seconds("codegen_chain", "generate", str(n))
        if t is None:
            continue
        chains[n] = t
        codegen_row(f"chain N = {n}", t, cases.get(("chain", n)), f"codegen_chain/generate/{n}")
    table("Code generation: ours (derive + lower + emit + format, all kernels) against SymPy KanesMethod + trigsimp "
          "(wall and CPU of its process; 'kane only' = kanes_equations() without trigsimp)",
          ["case", "ours", "SymPy", "ratio", "SymPy CPU", "ratio", "kane only", "ratio", "check"], rows)

    rows = []
    for n, t in chains.items():
        d = ours.seconds("codegen_chain", "derive", str(n))
        p = ours.seconds("codegen_chain", "program", str(n))
        lower = p - d if p is not None and d is not None else None
        emit = t - p if p is not None else None
        rows.append([f"N = {n}", fmt_time(t), fmt_time(d), fmt_time(lower), fmt_time(emit)])
    if rows:
        table("Where our codegen time goes (separate medians: the phases sum to the total only approximately)",
              ["chain", "generate", "derive", "lower", "emit + format"], rows)
    if 4 in chains and 8 in chains:
        g = chains[8] / chains[4]
        print(f"ours: N = 8 in {chains[8]:.2f} s (target <= 2 s); growth N=4 -> N=8: {g:.1f}x (target <= 30x), "
              f"exponent {math.log(g) / math.log(2):.2f}")
    if 8 in chains and 10 in chains:
        print(f"ours: N = 10 in {chains[10]:.2f} s; local exponent N=8 -> N=10: "
              f"{math.log(chains[10] / chains[8]) / math.log(10 / 8):.2f}")
    sy = {c["links"]: c["seconds"] for c in (sympy or {}).get("cases", []) if c["system"] == "chain" and c.get("seconds")}
    if len(sy) >= 2:
        lo, hi = min(sy), max(sy)
        print(f"SymPy: growth N={lo} -> N={hi}: {sy[hi] / sy[lo]:.0f}x, "
              f"exponent {math.log(sy[hi] / sy[lo]) / math.log(hi / lo):.2f}")

    # Evaluation of the equations.
    per_call = lambda s: s / STATES if s is not None else None
    gr = per_call(ours.seconds("rhs", "generated"))
    hr = per_call(ours.seconds("rhs", "hand_written"))
    ir = per_call(ours.seconds("rhs", "interpreted"))
    gj = per_call(ours.seconds("rhs_jacobian", "generated"))
    ij = per_call(ours.seconds("rhs_jacobian", "interpreted"))
    out["ours"].update({"rhs/generated": gr, "rhs/hand_written": hr, "rhs/interpreted": ir,
                        "rhs_jacobian/generated": gj, "rhs_jacobian/interpreted": ij})
    out["ratios"].update({"rhs/generated/hand_written": ratio(gr, hr), "rhs/interpreted/generated": ratio(ir, gr),
                          "rhs_jacobian/interpreted/generated": ratio(ij, gj)})
    table("Two-link sleigh, per call (medians over 8 states)",
          ["", "generated", "hand-written", "generated / hand", "interpreted", "interpreted / generated"],
          [["rhs", fmt_time(gr), fmt_time(hr), fmt_ratio(ratio(gr, hr)), fmt_time(ir), fmt_ratio(ratio(ir, gr))],
           ["rhs + Jacobian", fmt_time(gj), "-", "-", fmt_time(ij), fmt_ratio(ratio(ij, gj))]])

    # Periodic orbits, and the SciPy sweep.
    per = {k: ours.seconds("periodic", k) for k in
           ("map_plain", "map_omega_sensitivity", "orbit", "omega_continuation", "fold_curve", "ns_curve")}
    out["ours"].update({f"periodic/{k}": v for k, v in per.items()})
    targets = {"orbit": 2e-3, "omega_continuation": 0.05, "fold_curve": 0.4}
    rows = [[k, fmt_time(v), fmt_time(targets.get(k)), "met" if v is not None and k in targets and v <= targets[k]
             else ("missed" if v is not None and k in targets else "-")] for k, v in per.items()]
    table("Periodic orbits (two-link sleigh, A = 1)", ["periodic/", "ours", "target", ""], rows)
    for line in re.findall(r"^periodic/\w+: .*$", log, re.M):
        print(f"  {line}")
    if scipy:
        cont = per["omega_continuation"]
        sweep = scipy["seconds"]
        r = ratio(sweep, cont)
        per_map = sweep / scipy["map_evaluations"]
        r_map = ratio(per_map, per["map_plain"])
        out["scipy"] = {k: scipy[k] for k in ("seconds", "cpu_seconds", "orbits", "newton_iterations",
                                               "map_evaluations", "omega_range_covered", "special_points")}
        out["ratios"]["scipy_sweep/omega_continuation"] = r
        out["ratios"]["scipy_sweep_cpu/omega_continuation"] = ratio(scipy["cpu_seconds"], cont)
        out["ratios"]["scipy_map/map_plain"] = r_map
        lo, hi = scipy["omega_range_covered"]
        v = scipy.get("validation", {})
        table("SciPy solve_ivp (DOP853, rtol %g) shooting sweep against our Omega continuation" % scipy["rtol"],
              ["", "SciPy", "ours", "SciPy / ours", "target"],
              [["Omega sweep / continuation (wall)", fmt_time(sweep), fmt_time(cont), fmt_ratio(r), ">= 200x"],
               ["  (SciPy CPU)", fmt_time(scipy["cpu_seconds"]), fmt_time(cont),
                fmt_ratio(ratio(scipy["cpu_seconds"], cont)), ""],
               ["one map with variations", fmt_time(per_map), fmt_time(per["map_plain"]), fmt_ratio(r_map), ""]])
        print(f"  SciPy: {scipy['orbits']} orbits on Omega in [{lo:g}, {hi:g}] (step {scipy['omega_step']:g}; "
              f"ends: up {scipy['ends']['up']['reason']} at {scipy['ends']['up']['next_omega']}, "
              f"down {scipy['ends']['down']['reason']} at {scipy['ends']['down']['next_omega']}), "
              f"{scipy['newton_iterations']} Newton iterations, {scipy['map_evaluations']} map runs, "
              f"{len(scipy['special_points'])} special points by sign changes of det(M - I), det(M + I)")
        if v:
            print(f"  SciPy check at Omega = 21 against sleigh orbit: state {v['state0_max_relative_difference']:.1e} "
                  f"(relative), multipliers {v['multipliers_max_abs_difference']:.1e}, "
                  f"rhs {v['rhs_max_abs_difference']:.1e}, Jacobian {v['jacobian_max_abs_difference']:.1e}: "
                  f"{'agrees' if v['agrees'] else 'DISAGREES'} (tolerance {v['tolerance']:g})")
        if r is not None:
            print(f"  SciPy sweep / our Omega continuation: {r:.0f}x (target >= 200x: {'met' if r >= 200 else 'missed'})")

    # Equilibria.
    eq = {k: ours.seconds("equilibria", k) for k in ("folds", "search", "dop853_plain", "dop853_variations")}
    steps = {k: ours.throughput("equilibria", k) for k in ("dop853_plain", "dop853_variations")}
    per_step = {k: eq[k] / steps[k] if eq[k] is not None and steps[k] else None for k in steps}
    out["ours"].update({f"equilibria/{k}": v for k, v in eq.items()})
    out["ours"].update({f"equilibria/{k}/per_step": v for k, v in per_step.items()})
    table("Equilibria and folds (conservative sleigh)", ["equilibria/", "ours", "target"],
          [["folds (four levels)", fmt_time(eq["folds"]), "50 ms"], ["search (four levels)", fmt_time(eq["search"]), "-"],
           ["DOP853 per step", fmt_time(per_step["dop853_plain"]), "-"],
           ["  with variational equations", fmt_time(per_step["dop853_variations"]), "-"]])

    if a.json:
        with open(a.json, "w") as f:
            json.dump(out, f, indent=1)


if __name__ == "__main__":
    sys.exit(main())
