"""p_center/(rho u0^2) against (t - t0) u0/H for every speed (gannet validate similarity)."""

import numpy as np

import gannet_plot as gp

(path,), png = gp.args(1)
meta, c = gp.read_csv(path)
fig, ax = gp.figure()
a, b = meta.get("plateau_from", 0.3), meta.get("plateau_to", 0.7)
ax.axvspan(a, b, color="0.85", alpha=0.6, label=f"plateau window [{a:g}, {b:g}]")
ax.axhline(0.5, color="k", lw=1.2, label="reference ½ (p = ½ ρ u0²)")
tau, y = c["t_u0_over_H"], c["p_over_rho_u0sq"]
colors = gp.plt.cm.viridis(np.linspace(0.0, 0.9, len(gp.groups(c, "u0_m_s"))))
for (u0, mask), color in zip(gp.groups(c, "u0_m_s"), colors):
    ax.plot(tau[mask], y[mask], color=color, lw=1.3, label=f"u0 = {u0:g} m/s")
ax.set_xlim(tau.min() if len(tau) else 0.0, tau.max() if len(tau) else 1.2)
gp.fit_y(ax, tau, y, 0.1, 0.5)
ax.set_xlabel("(t − t0) u0 / H")
ax.set_ylabel("centre pressure / (ρ u0²)")
ax.set_title("Water jet on a rigid plate: similarity across speeds")
n = gp.legend_below(fig, ax, ncol=4)
gp.save(fig, png, legend_rows=(n + 3) // 4)
