#!/usr/bin/env bash
# Our generator and SymPy's KanesMethod on the same systems, in one go, with the ratios.
#
#     bench/run_peers.sh                 # everything (SymPy chains N = 2..5: tens of minutes)
#     SYMPY_MAX_LINKS=4 bench/run_peers.sh
#
# 1. `cargo bench --bench equations`: our codegen of the two-link sleigh and of chains N = 2..8,
#    the generated rhs and Jacobian against hand-written and interpreted ones;
# 2. bench/peers/sympy_kane.py: SymPy deriving the two-link sleigh and chains N = 2..5, each
#    validated against `sleigh eval` at one state;
# 3. the ratios SymPy / ours, per case.
#
# Raw outputs are kept in $OUT (default: target-peers/ under the repository) for BENCHMARKS.md.
# Needs the SymPy venv of bench/peers/README.md (or PYTHON pointing to a python with sympy).
set -euo pipefail

root="$(cd "$(dirname "$0")/.." && pwd)"
cd "$root"
out="${OUT:-$root/target-peers}"
mkdir -p "$out"
target="${CARGO_TARGET_DIR:-$root/target}"
python="${PYTHON:-$root/bench/peers/.venv/bin/python}"
if ! "$python" -c 'import sympy' 2>/dev/null; then
    echo "error: $python cannot import sympy; see bench/peers/README.md for the venv" >&2
    exit 2
fi

echo "== machine" >&2
{
    echo "nproc: $(nproc)"
    echo "cpu: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//')"
    echo "rustc: $(rustc --version)"
    echo "date: $(date -u +%Y-%m-%dT%H:%M:%SZ)"
    echo "load average at start: $(cut -d' ' -f1-3 /proc/loadavg)"
} | tee "$out/machine.txt" >&2

echo "== ours: cargo bench --bench equations" >&2
cargo build --release --bin sleigh >&2
cargo bench --bench equations 2>/dev/null | tee "$out/ours.txt" >&2

echo "== SymPy KanesMethod" >&2
"$python" bench/peers/sympy_kane.py --sleigh "$target/release/sleigh" \
    --max-links "${SYMPY_MAX_LINKS:-5}" --repeats "${SYMPY_REPEATS:-3}" | tee "$out/sympy.json" >&2

echo "load average at end: $(cut -d' ' -f1-3 /proc/loadavg)" | tee -a "$out/machine.txt" >&2

echo "== ratios (SymPy seconds / ours)" >&2
"$python" - "$out/ours.txt" "$out/sympy.json" <<'EOF'
import json, math, re, sys

ours_text = open(sys.argv[1]).read()
sympy = json.load(open(sys.argv[2]))
m = re.search(r"codegen two_link_sleigh: generate \(.*?\) ([0-9.]+) ms, derive \+ lower ([0-9.]+) ms", ours_text)
two_generate, two_derive = float(m.group(1)) / 1e3, float(m.group(2)) / 1e3
chains = {int(n): float(ms) / 1e3 for n, ms in re.findall(r"^\s+N = (\d+): ([0-9.]+) ms", ours_text, re.M)}

print("SymPy: KanesMethod + trigsimp (wall, and CPU of its process); 'kane only': kanes_equations() without")
print("the trigsimp. Ours: derive + lower + emit + format (all kernels: rhs, Jacobians, dN, dp, energy, power).")
print(f"{'case':<20} {'ours':>9} {'SymPy':>9} {'ratio':>7} {'SymPy CPU':>10} {'ratio':>7} {'kane only':>10} {'ratio':>7} {'check':>8}")
def row(name, ours, case):
    case = case or {}
    v = case.get("validation", {}).get("max_relative_difference")
    cells = [f"{name:<20}", f"{ours * 1e3:>7.1f}ms"]
    for key, width in (("seconds", 9), ("cpu_seconds", 10), ("kane_seconds", 10)):
        s = case.get(key)
        if s is not None:
            cells += [f"{s:>{width - 1}.2f}s", f"{s / ours:>6.0f}x"]
        elif key == "seconds" and case.get("timeout_seconds"):
            cells += [f"{'>%ds' % case['timeout_seconds']:>{width}}", f"{'-':>7}"]
        else:
            cells += [f"{'-':>{width}}", f"{'-':>7}"]
    cells.append(f"{v:>8.0e}" if v is not None else f"{'-':>8}")
    print(" ".join(cells))

cases = {(c["system"], c["links"]): c for c in sympy["cases"]}
row("two_link_sleigh", two_generate, cases.get(("two_link_sleigh", 2)))
row("  (derive + lower)", two_derive, cases.get(("two_link_sleigh", 2)))
for n in sorted(chains):
    row(f"chain N = {n}", chains[n], cases.get(("chain", n)))
if 4 in chains and 8 in chains:
    g = chains[8] / chains[4]
    print(f"ours: N = 8 in {chains[8]:.2f} s (target <= 2 s); growth N=4 -> N=8: {g:.1f}x "
          f"(target <= 30x), exponent {math.log(g) / math.log(2):.2f}")
sy = {c["links"]: c["seconds"] for c in sympy["cases"] if c["system"] == "chain" and c.get("seconds")}
if len(sy) >= 2:
    lo, hi = min(sy), max(sy)
    print(f"SymPy: growth N={lo} -> N={hi}: {sy[hi] / sy[lo]:.0f}x, "
          f"exponent {math.log(sy[hi] / sy[lo]) / math.log(hi / lo):.2f}")
EOF
