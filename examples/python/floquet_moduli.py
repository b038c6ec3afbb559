"""The study's Fig. 7: the Floquet moduli of the turning gait of the two-link sleigh along its
branch in the forcing frequency Omega (A = 1), stable solid, unstable dashed, the special
points labelled (LP fold, PD flip, NS torus), from ``sleigh.continue_orbit``. The same branch
as section 3 of ``sleigh reproduce`` (figure ``floquet_moduli_omega``).

    python examples/python/floquet_moduli.py [--out floquet_moduli.png]
"""

from __future__ import annotations

import argparse

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import sleigh  # noqa: E402

# The turning gait at A = 1, Omega = 21 (docs/model.md), refined by Newton before continuing.
GUESS = [23.0852, 20.3774, 2.6547, 1.8896]


def branch() -> sleigh.OrbitBranch:
    m = sleigh.load("two_link_sleigh")
    return sleigh.continue_orbit(m, GUESS, param="Omega", range=(17.0, 27.0))


def draw(b: sleigh.OrbitBranch, out: str) -> None:
    # In the order the analysis gives them, the three leading moduli, as `sleigh reproduce` draws
    # them (the fourth is tiny: the strong contraction of the knife edge).
    moduli = np.abs(b.multipliers)
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for j in range(min(3, moduli.shape[1])):
        for stable, style in ((True, "-"), (False, "--")):
            y = np.where(b.stable == stable, moduli[:, j], np.nan)
            ax.plot(b.params, y, style, color=f"C{j}", label=f"|mu{j + 1}|" if stable else None)
    for s in b.special_points:
        if s.kind != "EP":
            top = np.abs(s.multipliers).max()
            ax.plot([s.param], [top], "ko", ms=4)
            ax.annotate(s.kind, (s.param, top), textcoords="offset points", xytext=(4, 4))
    ax.axhline(1.0, color="grey", lw=0.8)
    ax.set_xlabel("Omega (rad/s)")
    ax.set_ylabel("|mu|")
    ax.set_title("Turning gait: Floquet moduli along the Omega branch")
    ax.legend()
    fig.tight_layout()
    fig.savefig(out, dpi=120)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", default="floquet_moduli.png")
    a = ap.parse_args()
    b = branch()
    draw(b, a.out)
    for s in b.special_points:
        print(f"{s.kind:2} at Omega = {s.param:.9f}" + (f"  ({s.note})" if s.note else ""))
    stable = b.params[b.stable]
    print(f"{len(b.params)} orbits; stable for Omega in [{stable.min():.4f}, {stable.max():.4f}]; figure {a.out}")


if __name__ == "__main__":
    main()
