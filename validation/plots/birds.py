"""The birds' centre pressure over P_s against t u0/L (gannet validate birds)."""

import numpy as np

import gannet_plot as gp

(path,), png = gp.args(1)
meta, c = gp.read_csv(path)
fig, ax = gp.figure()
a, b = meta.get("plateau_from", 0.3), meta.get("plateau_to", 0.7)
ax.axvspan(a, b, color="0.85", alpha=0.6, label=f"plateau window [{a:g}, {b:g}]")
ax.axhline(1.0, color="k", lw=1.2, label="P_s = ½ ρ u0² (Wilbeck's steady level)")
ax.axvline(1.0, color="k", lw=1.0, ls="--", label="t u0/L = 1 (Wilbeck's duration)")
tau, y = c["t_u0_over_L"], c["p_over_Ps"]
colors = {"hemispherical": "tab:blue", "flat": "tab:red"}
for shape, mask in gp.groups(c, "shape"):
    peak = y[mask].max()
    ax.plot(tau[mask], y[mask], color=colors.get(shape, None), lw=1.4,
            label=f"{shape}-ended bird (peak {peak:.3g} P_s)")
ax.set_xlim(tau.min() if len(tau) else 0.0, tau.max() if len(tau) else 1.3)
gp.fit_y(ax, tau, y, 0.2, 1.0)
ax.set_xlabel("t u0 / L (t from first contact, L = bird length)")
ax.set_ylabel("centre pressure / P_s")
ax.set_title("Birds on a rigid plate at 100 m/s: centre pressure")
n = gp.legend_below(fig, ax, ncol=2)
gp.save(fig, png, legend_rows=(n + 1) // 2)
