"""The calling overhead of the Python front: ``m.rhs`` on one state, and batched on 10,000
states (``m.rhs(X)``, X of shape (10000, 4)), for the compiled two-link sleigh. Prints the
median of ``--repeats`` timings of ``--number`` calls each, per call and per state, to set
beside the Rust figure in BENCHMARKS.md ("rhs N^-1 (g + f)", criterion bench ``rhs/generated``).

    python bench/python_overhead.py [--repeats 15] [--json out.json]
"""

import argparse
import json
import statistics
import timeit

import numpy as np

import sleigh


def median_seconds(stmt, number: int, repeats: int) -> float:
    times = timeit.repeat(stmt, number=number, repeat=repeats)
    return statistics.median(times) / number


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--repeats", type=int, default=15)
    ap.add_argument("--json", help="also write the figures to this file")
    a = ap.parse_args()
    m = sleigh.load("two_link_sleigh")
    x = np.array([23.0852, 20.3774, 2.6547, 1.8896])
    X = np.random.default_rng(0).normal(size=(10_000, 4)) * [3, 10, 10, 1] + x
    assert np.array_equal(m.rhs(X)[17], m.rhs(X[17]))
    xl = x.tolist()
    figures = {
        "rhs_one_state_ns": median_seconds(lambda: m.rhs(x), 20_000, a.repeats) * 1e9,
        "rhs_one_state_list_ns": median_seconds(lambda: m.rhs(xl), 20_000, a.repeats) * 1e9,
        "rhs_batch_10000_us": median_seconds(lambda: m.rhs(X), 50, a.repeats) * 1e6,
        # Calibration, measured in the same minutes: a Python call that does nothing, and a numpy
        # ufunc on the same state (allocating its result as m.rhs does).
        "empty_python_call_ns": median_seconds(lambda: None, 20_000, a.repeats) * 1e9,
        "numpy_add_one_state_ns": median_seconds(lambda: np.add(x, x), 20_000, a.repeats) * 1e9,
        "numpy_add_batch_10000_us": median_seconds(lambda: np.add(X, X), 50, a.repeats) * 1e6,
    }
    figures["rhs_batch_per_state_ns"] = figures["rhs_batch_10000_us"] * 1e3 / 10_000
    for k, v in figures.items():
        print(f"{k:28} {v:10.1f}")
    if a.json:
        with open(a.json, "w") as f:
            json.dump(figures, f, indent=2)


if __name__ == "__main__":
    main()
