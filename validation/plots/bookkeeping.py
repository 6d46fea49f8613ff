"""Area and kinetic energy of every run against (t - t0)/T (gannet validate, bookkeeping): a
colour per family of runs, free slip dotted, and a run outside the area tolerance named."""

import numpy as np

import gannet_plot as gp

(path,), png = gp.args(1)
meta, c = gp.read_csv(path)
tol = meta.get("area_tolerance", 0.01)
fig, (ax_a, ax_k) = gp.plt.subplots(1, 2, figsize=gp.FIGSIZE)
runs = gp.groups(c, "run")
tau = c["t_over_T"]


def family(name):
    """The family of a run, by its name: one colour each."""
    for prefix, label in (("long_jet", "long jets (H = 10 L)"), ("jet", "jets (H = 5 L)"),
                          ("bird_plate", "birds on the plate"),
                          ("bird_leading_edge", "bird on the leading edge"),
                          ("dam_break", "dam break"), ("gate", "gate")):
        if name.startswith(prefix):
            return label
    return "other"


families = list(dict.fromkeys(family(name) for name, _ in runs))
palette = dict(zip(families, gp.plt.cm.tab10(np.arange(len(families)) % 10)))
ax_a.axhspan(100 * (1 - tol), 100 * (1 + tol), color="tab:green", alpha=0.12,
             label=f"±{100 * tol:g}% tolerance")
shown = set()
for name, mask in runs:
    f = family(name)
    ls = ":" if "free_slip" in name else "-"
    area_run = 100 * c["area_in_domain"][mask]
    # A run outside the tolerance is drawn thicker and named in the legend.
    out = bool(np.any(np.abs(area_run - 100) > 100 * tol))
    label = None
    if out:
        worst = area_run[np.argmax(np.abs(area_run - 100))] - 100
        label = f"{name}: {worst:+.2f}%, outside"
    elif f not in shown:
        label = f
        shown.add(f)
    ax_a.plot(tau[mask], area_run, color=palette[f], ls=ls, lw=2.2 if out else 1.0, label=label)
    ax_k.plot(tau[mask], 100 * c["ke_over_ke0"][mask], color=palette[f], ls=ls, lw=1.0)
ax_a.plot([], [], color="0.3", ls=":", lw=1.0, label="dotted: free slip")
for ax in (ax_a, ax_k):
    ax.set_xlim(tau.min() if len(tau) else 0.0, tau.max() if len(tau) else 1.2)
    ax.set_xlabel("(t − t0) / T")
area = 100 * c["area_in_domain"]
ax_a.set_ylim(min(100 * (1 - 2 * tol), area.min() - 0.5), max(100 * (1 + 2 * tol), area.max() + 0.5))
ax_a.set_ylabel("area against the fluid in the domain (%)")
ax_a.set_title("Fluid area (mass)")
ke = c["ke_over_ke0"]
ke_top = float(np.nanmax(ke)) if np.isfinite(ke).any() else 0.0  # nan: a run that starts at rest
ax_k.set_ylim(0, max(105.0, 100 * ke_top + 5))
ax_k.set_ylabel("kinetic energy / initial (%)")
ax_k.set_title("Kinetic energy")
handles, labels = ax_a.get_legend_handles_labels()
ncol = 2
fig.legend(handles, labels, loc="lower center", ncol=ncol, frameon=False, fontsize=8.5)
gp.save(fig, png, legend_rows=0.8 * ((len(labels) + ncol - 1) // ncol))
