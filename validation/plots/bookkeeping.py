"""Area and kinetic energy of every run against (t - t0)/T (gannet validate, bookkeeping)."""

import numpy as np

import gannet_plot as gp

(path,), png = gp.args(1)
meta, c = gp.read_csv(path)
tol = meta.get("area_tolerance", 0.01)
fig, (ax_a, ax_k) = gp.plt.subplots(1, 2, figsize=gp.FIGSIZE)
runs = gp.groups(c, "run")
# Distinct colours for up to 20 runs; the birds dashed.
colors = (gp.plt.cm.tab10 if len(runs) <= 10 else gp.plt.cm.tab20)(np.arange(len(runs)) % 20)
tau = c["t_over_T"]
ax_a.axhspan(100 * (1 - tol), 100 * (1 + tol), color="tab:green", alpha=0.12,
             label=f"±{100 * tol:g}% tolerance")
for (name, mask), color in zip(runs, colors):
    ls = "--" if name.startswith("bird") else "-"
    ax_a.plot(tau[mask], 100 * c["area_in_domain"][mask], color=color, ls=ls, lw=1.1, label=name)
    ax_k.plot(tau[mask], 100 * c["ke_over_ke0"][mask], color=color, ls=ls, lw=1.1, label=name)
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
ncol = 4
fig.legend(handles, labels, loc="lower center", ncol=ncol, frameon=False, fontsize=8.5)
gp.save(fig, png, legend_rows=0.8 * ((len(labels) + ncol - 1) // ncol))
