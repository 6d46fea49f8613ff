"""Plots a gannet sweep's sweep.csv: columns against one column, one PNG (docs/sweeps.md).

    python3 scripts/plot_sweep.py SWEEP.csv X Y [Y ...] --out PNG [--log x|y|xy]
        [--reference dynamic] [--title T]

X and each Y name columns of sweep.csv (`speed`, `center.peak_p`, `fluid.spacing`, ...); a
pressure column (ending in `_p`) is drawn in MPa. `--reference dynamic` adds ½ ρ u0² for water
(ρ = 1000 kg/m³) against `speed`, the plateau a bird's impact tends to. Points whose status is
not `done` are left out, and said so. Needs Debian's python3-matplotlib.
"""

import argparse
import csv
import sys

import matplotlib

matplotlib.use("Agg")  # no display: write PNGs only
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker  # noqa: E402

LABELS = {
    "speed": "impact speed u0 [m/s]",
    "fluid.spacing": "particle spacing h [mm]",
    "momentum_balance": "momentum balance [-]",
    "fragments": "fragments at the end [-]",
    "wall_s": "wall time [s]",
}
SCALE = {"fluid.spacing": 1e3}  # shown in mm


def number(text):
    try:
        return float(text)
    except ValueError:
        return None


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("csv")
    parser.add_argument("x")
    parser.add_argument("y", nargs="+")
    parser.add_argument("--out", required=True)
    parser.add_argument("--reference", choices=["dynamic"])
    parser.add_argument("--log", choices=["x", "y", "xy"], default="")
    parser.add_argument("--title", default="")
    args = parser.parse_args()

    with open(args.csv, newline="") as f:
        rows = list(csv.DictReader(f))
    skipped = [r["point"] for r in rows if r.get("status") != "done"]
    rows = [r for r in rows if r.get("status") == "done"]
    if skipped:
        print(f"plot_sweep: left out the points not done: {', '.join(skipped)}", file=sys.stderr)
    for name in [args.x] + args.y:
        if rows and name not in rows[0]:
            sys.exit(f"plot_sweep: {args.csv} has no column '{name}'")

    fig, ax = plt.subplots(figsize=(6.4, 4.2), dpi=130)
    ax.grid(True, alpha=0.3)
    x_scale = SCALE.get(args.x, 1.0)
    for name in args.y:
        pts = [(number(r[args.x]), number(r[name])) for r in rows]
        pts = sorted((x * x_scale, y) for x, y in pts if x is not None and y is not None)
        if not pts:
            continue
        scale = 1e-6 if name.endswith("_p") else 1.0
        label = name.replace("center.", "centre ").replace("_p", "").replace("_", " ")
        ax.plot([p[0] for p in pts], [p[1] * scale for p in pts], "o-", label=label)
    if args.reference == "dynamic":  # ½ rho u0² of each point's own speed, u0 its `speed`
        pts = sorted((number(r[args.x]) * x_scale, 0.5e3 * number(r["speed"]) ** 2 * 1e-6)
                     for r in rows)
        if args.x == "speed":  # the parabola between the points
            lo, hi = pts[0][0], pts[-1][0]
            pts = [(u, 0.5e3 * u * u * 1e-6) for u in (lo + (hi - lo) * k / 100 for k in range(101))]
        ax.plot([p[0] for p in pts], [p[1] for p in pts], "k--", lw=1,
                label="½ ρ u0² (ρ = 1000 kg/m³)")
    if "x" in args.log:
        ax.set_xscale("log")
        ax.set_xticks(sorted({number(r[args.x]) * x_scale for r in rows}))
        ax.xaxis.set_major_formatter(matplotlib.ticker.ScalarFormatter())
        ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
    if "y" in args.log:
        ax.set_yscale("log")
    ax.set_xlabel(LABELS.get(args.x, args.x))
    pressures = all(name.endswith("_p") for name in args.y)
    ax.set_ylabel("pressure [MPa]" if pressures else ", ".join(args.y))
    if args.title:
        ax.set_title(args.title)
    ax.legend()
    fig.tight_layout()
    fig.savefig(args.out)


if __name__ == "__main__":
    main()
