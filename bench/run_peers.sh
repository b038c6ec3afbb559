#!/usr/bin/env bash
# Ours and the peers on the same problems, in one go, with the ratios.
#
#     bench/run_peers.sh                       # everything (SymPy chains N = 2..5: tens of minutes)
#     SYMPY_MAX_LINKS=3 bench/run_peers.sh     # SymPy chains N = 2..3 only
#     SYMPY_CHAINS=0 bench/run_peers.sh        # SymPy on the two-link sleigh only, no chains
#     SKIP_SYMPY=1 bench/run_peers.sh          # no SymPy at all (SymPy ratios show "-")
#     SKIP_OURS=1 bench/run_peers.sh           # reuse the criterion results already in the target dir
#     PIN_CPU=1 bench/run_peers.sh             # every measured run on CPU 1 (taskset)
#
# PIN_CPU: on the 2-vCPU VM the benchmarks were written on, one vCPU at a time sometimes runs
# 1.6x slower than the other for minutes (host contention): the same continuation measured
# 34 ms pinned to one and 55 ms pinned to the other, back to back. Pinning ours and the peers
# to the same CPU keeps a side-by-side run on equal terms.
#
# 1. `cargo bench` (criterion; benches/equations.rs, periodic.rs, equilibria.rs): our codegen of
#    the two-link sleigh and of chains N = 2..10, the generated rhs and Jacobian against
#    hand-written and interpreted ones, one orbit, the whole Omega continuation, the fold curve,
#    the equilibria; BENCH_FILTER (a criterion filter, e.g. "periodic|codegen_two_link") runs a
#    subset;
# 2. bench/peers/sympy_kane.py: SymPy deriving the two-link sleigh and chains N = 2..SYMPY_MAX_LINKS
#    (default 5), SYMPY_REPEATS runs each (default 3), each validated against `sleigh eval`;
# 3. bench/peers/scipy_shooting.py: the SciPy solve_ivp shooting sweep over Omega in [17, 27]
#    (SCIPY_REPEATS runs, default 3; SCIPY_STEP, default 0.05), validated against `sleigh orbit`;
# 4. bench/ratios.py: the tables, with the ratios peer / ours.
#
# Raw outputs are kept in $OUT (default: target-peers/ under the repository) for BENCHMARKS.md:
# machine.txt, ours.txt (the cargo bench log), sympy.json, scipy.json, ratios.txt, ratios.json.
# Needs the venv of bench/peers/README.md (or PYTHON pointing to a python with sympy and scipy).
set -euo pipefail

root="$(cd "$(dirname "$0")/.." && pwd)"
cd "$root"
out="${OUT:-$root/target-peers}"
mkdir -p "$out"
target="${CARGO_TARGET_DIR:-$root/target}"
python="${PYTHON:-$root/bench/peers/.venv/bin/python}"
modules="scipy"
[ "${SKIP_SYMPY:-0}" = 1 ] || modules="sympy, $modules"
if ! "$python" -c "import $modules" 2>/dev/null; then
    echo "error: $python cannot import $modules; see bench/peers/README.md for the venv" >&2
    exit 2
fi

echo "== machine" >&2
{
    echo "nproc: $(nproc)"
    echo "cpu: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//')"
    echo "rustc: $(rustc --version)"
    echo "python: $("$python" -c 'import platform, scipy, numpy; print(platform.python_version(), "scipy", scipy.__version__, "numpy", numpy.__version__)')"
    echo "date: $(date -u +%Y-%m-%dT%H:%M:%SZ)"
    echo "load average at start: $(cut -d' ' -f1-3 /proc/loadavg)"
} | tee "$out/machine.txt" >&2

pin=()
if [ -n "${PIN_CPU:-}" ]; then
    pin=(taskset -c "$PIN_CPU")
    echo "pinned to CPU $PIN_CPU" | tee -a "$out/machine.txt" >&2
fi

cargo build --release --bin sleigh >&2
if [ "${SKIP_OURS:-0}" != 1 ]; then
    echo "== ours: cargo bench" >&2
    # Criterion's results land in $target/criterion; its log (with what each measured run found)
    # goes to ours.txt.
    "${pin[@]}" cargo bench -- ${BENCH_FILTER:+"$BENCH_FILTER"} 2>&1 | tee "$out/ours.txt" >&2
    echo "load average after ours: $(cut -d' ' -f1-3 /proc/loadavg)" | tee -a "$out/machine.txt" >&2
fi

if [ "${SKIP_SYMPY:-0}" != 1 ]; then
    echo "== SymPy KanesMethod" >&2
    chains=()
    [ "${SYMPY_CHAINS:-1}" = 0 ] && chains=(--no-chains)
    "${pin[@]}" "$python" bench/peers/sympy_kane.py --sleigh "$target/release/sleigh" \
        --max-links "${SYMPY_MAX_LINKS:-5}" --repeats "${SYMPY_REPEATS:-3}" "${chains[@]}" | tee "$out/sympy.json" >&2
else
    rm -f "$out/sympy.json"
fi

echo "== SciPy solve_ivp shooting sweep" >&2
"${pin[@]}" "$python" bench/peers/scipy_shooting.py --sleigh "$target/release/sleigh" \
    --repeats "${SCIPY_REPEATS:-3}" --step "${SCIPY_STEP:-0.05}" | tee "$out/scipy.json" >&2

echo "load average at end: $(cut -d' ' -f1-3 /proc/loadavg)" | tee -a "$out/machine.txt" >&2

echo "== ratios (peer / ours)" >&2
"$python" bench/ratios.py --criterion "$target/criterion" --sympy "$out/sympy.json" --scipy "$out/scipy.json" \
    --ours-log "$out/ours.txt" --json "$out/ratios.json" | tee "$out/ratios.txt"
