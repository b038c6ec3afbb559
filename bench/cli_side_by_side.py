"""Wall time of continue-orbit and of the fold curve on the command line: an old binary, a new
one on one thread and on two, interleaved round by round, medians (BENCHMARKS.md, issue 20).

    python3 bench/cli_side_by_side.py OLD_SLEIGH NEW_SLEIGH [ROUNDS]
"""
import os
import statistics
import subprocess
import sys
import time

GUESS = ["--guess", "23.0852,20.3774,2.6547,1.8896"]
RUNS = {
    "continue-orbit": ["continue-orbit", "two_link_sleigh", *GUESS, "--param", "Omega", "--range", "17:27", "--json"],
    "fold curve": ["continue-bifurcation", "two_link_sleigh", *GUESS, "--param", "Omega", "--range", "17:27",
                   "--param2", "A", "--range2", "0.5:1.5", "--type", "LP", "--json"],
}


def main():
    old, new = sys.argv[1], sys.argv[2]
    rounds = int(sys.argv[3]) if len(sys.argv) > 3 else 7
    variants = [("old", old, []), ("new 1 thread", new, ["--threads", "1"]), ("new 2 threads", new, ["--threads", "2"])]
    for name, args in RUNS.items():
        times = {v[0]: [] for v in variants}
        for _ in range(rounds):
            for label, binary, extra in variants:
                t = time.perf_counter()
                subprocess.run([binary, *args, *extra], stdout=subprocess.DEVNULL, check=True)
                times[label].append(time.perf_counter() - t)
        medians = {k: statistics.median(v) for k, v in times.items()}
        print(name, "load average", os.getloadavg())
        for k, v in times.items():
            print(f"  {k:14s} median {medians[k] * 1e3:7.1f} ms (min {min(v) * 1e3:.1f}, max {max(v) * 1e3:.1f})"
                  f"  / old {medians[k] / medians['old']:.2f}")


if __name__ == "__main__":
    main()
