"""Design envelope of the built-in deck: peak g against the drop angle for every tolerance case.

    pip install ./python matplotlib
    python examples/python/plot_envelope.py [--step 1] [--model planar|paper] [--out envelope.png]

Runs the design study (the CLI's `caskdrop design`) and plots the peak deceleration at the CG
(the accelerometer reading, g) of every design point against its drop angle, one line per
tolerance case, with the deck's acceptance limit and the points that bottom out; the verdict is
in the title.
"""

from __future__ import annotations

import argparse
import time

import matplotlib

matplotlib.use("Agg")  # files only, no display needed
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import caskdrop  # noqa: E402


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("deck", nargs="?", help="deck (TOML); the built-in example when omitted")
    ap.add_argument("--step", type=float, default=1.0, help="sweep step, deg (divides 90)")
    ap.add_argument("--model", default="planar", choices=["planar", "paper"])
    ap.add_argument("--out", default="envelope.png", help="PNG file to write")
    a = ap.parse_args()

    deck = caskdrop.load_deck(a.deck)
    t0 = time.perf_counter()
    res = deck.design(theta_step=a.step, model=a.model)
    took = time.perf_counter() - t0
    pts = res.points
    print(f"{len(pts)} drops in {took:.1f} s: {res.verdict}")
    for f in res.failures:
        print("  FAIL:", f)

    fig, ax = plt.subplots(figsize=(11.5, 5.5), dpi=110)
    case = np.asarray(pts["case_index"])
    theta = np.asarray(pts["theta [deg]"], dtype=float)
    peak = np.asarray(pts["peak g"], dtype=float)
    labels = np.asarray(pts["case"], dtype=object)
    cmap = plt.get_cmap("viridis")
    n = case.max() + 1
    for c in range(n):
        sel = case == c
        order = np.argsort(theta[sel])
        ax.plot(theta[sel][order], peak[sel][order], lw=1.0, color=cmap(c / max(n - 1, 1)),
                label=labels[sel][0])
    bottom = np.asarray(pts["bottoming"], dtype=bool)
    if bottom.any():
        ax.plot(theta[bottom], peak[bottom], "x", color="crimson", ms=6, label="bottoms out")
    ax.axhline(res.limit_g, color="crimson", ls="--", lw=1.2, label=f"limit {res.limit_g:.0f} g")
    if res.slapdown_critical_deg is not None:
        ax.axvline(res.slapdown_critical_deg, color="grey", ls=":", lw=1,
                   label=f"slapdown-critical {res.slapdown_critical_deg:.2f} deg")
    ax.set_xlim(0, 90)
    ax.set_xlabel("drop angle theta [deg] (0 side, 90 end)")
    ax.set_ylabel("peak deceleration at the CG [g]")
    ax.set_title(f"{deck.package_name}: design envelope, {res.verdict} ({a.model} model)",
                 fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=6.5, loc="upper left", bbox_to_anchor=(1.01, 1.0), frameon=False)
    fig.tight_layout()
    fig.savefig(a.out)
    print("wrote", a.out)


if __name__ == "__main__":
    main()
