"""Shared helpers of gannet's plot scripts (validation/plots/*.py), run by `gannet validate`.

Each script is run as `python3 script.py <csv...> <png>`. A CSV has optional leading comment lines
`# key = value` (metadata), a header line, and rows; columns that are all numbers become numpy
arrays, the others lists of strings.
"""

import csv
import sys

import matplotlib

matplotlib.use("Agg")  # no display: write PNGs only
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

FIGSIZE = (8.0, 5.0)  # in
DPI = 120

plt.rcParams.update({
    "font.size": 11,
    "axes.titlesize": 12,
    "axes.labelsize": 11,
    "legend.fontsize": 9.5,
    "axes.grid": True,
    "grid.alpha": 0.3,
    "figure.dpi": DPI,
})


def args(count):
    """The command line: `count` input files and the output PNG."""
    if len(sys.argv) != count + 2:
        name = sys.argv[0]
        sys.exit(f"usage: python3 {name} " + " ".join(["<csv>"] * count) + " <png>")
    return sys.argv[1:-1], sys.argv[-1]


def read_csv(path):
    """(meta, columns): the `# key = value` lines as floats where they parse, and the columns."""
    meta = {}
    lines = []
    with open(path, newline="") as f:
        for line in f:
            s = line.strip()
            if s.startswith("#"):
                key, sep, value = s[1:].partition("=")
                if sep:
                    value = value.strip()
                    try:
                        meta[key.strip()] = float(value)
                    except ValueError:
                        meta[key.strip()] = value
            elif s:
                lines.append(s)
    rows = list(csv.reader(lines))
    header, body = rows[0], rows[1:]
    columns = {}
    for k, name in enumerate(header):
        values = [r[k] for r in body]
        try:
            columns[name] = np.array([float(v) for v in values])
        except ValueError:
            columns[name] = values
    return meta, columns


def groups(columns, key):
    """The distinct values of column `key`, in order of appearance, each with its row mask."""
    values = columns[key]
    seen = []
    for v in values:
        if not any(v == s for s in seen):
            seen.append(v)
    return [(v, np.array([x == v for x in values])) for v in seen]


def figure():
    fig, ax = plt.subplots(figsize=FIGSIZE)
    return fig, ax


def fit_y(ax, x, y, after, reference):
    """Sets the y range to fit the curves after x = `after`, leaving the impact peak and rare
    single-step spikes (beyond the 2 and 99 percentiles) off the axes, and says so in a note.
    `reference` (> 0) is the level the plot is about, always shown."""
    late = y[x > after] if np.any(x > after) else y
    if len(late) == 0:
        return
    hi = float(np.percentile(late, 99.0))
    lo = float(np.percentile(late, 2.0))
    top = max(1.3 * hi, 1.4 * reference)
    bottom = min(-0.08 * top, lo - 0.05 * top)
    ax.set_ylim(bottom, top)
    off = []
    if float(np.max(y)) > top:
        off.append(f"up to {float(np.max(y)):.3g}")
    if float(np.min(y)) < bottom:
        off.append(f"down to {float(np.min(y)):.3g}")
    if off:
        ax.text(0.99, 0.98, "peaks off the axes: " + ", ".join(off), transform=ax.transAxes,
                ha="right", va="top", fontsize=9,
                bbox=dict(boxstyle="round", fc="white", ec="0.7", alpha=0.9))


def legend_below(fig, ax, ncol=2):
    """The legend under the axes, so that it never hides a curve."""
    handles, labels = ax.get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=ncol, frameon=False)
    return len(labels)


def save(fig, png, legend_rows=0):
    """Writes the PNG; `legend_rows` rows of a legend_below are kept clear at the bottom."""
    fig.tight_layout(rect=(0, 0.045 * legend_rows + (0.01 if legend_rows else 0), 1, 1))
    fig.savefig(png, dpi=DPI)
    plt.close(fig)
