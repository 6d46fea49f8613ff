"""The jet's centre pressure against t - t0 for each spacing (gannet validate convergence)."""

import numpy as np

import gannet_plot as gp

(path,), png = gp.args(1)
meta, c = gp.read_csv(path)
fig, ax = gp.figure()
t_ms, p_kpa = 1e3 * c["t_minus_t0_s"], 1e-3 * c["p_Pa"]
colors = ["tab:red", "tab:green", "tab:blue", "tab:purple"]
for k, (n, mask) in enumerate(gp.groups(c, "L_over_h")):
    h_mm = 1e3 * c["h_m"][mask][0]
    t0_ms = 1e3 * c["t0_s"][mask][0]
    ax.plot(t_ms[mask], p_kpa[mask], color=colors[k % len(colors)], lw=1.3,
            label=f"h = L/{n:g} = {h_mm:g} mm (t0 = {t0_ms:.3g} ms)")
dt_us = 1e6 * c["dt_s"][0] if len(c["dt_s"]) else 0.0
ax.axhline(50.0, color="k", lw=1.0, ls="--", label="½ ρ u0² = 50 kPa")
ax.set_xlim(t_ms.min() if len(t_ms) else 0.0, t_ms.max() if len(t_ms) else 12.0)
gp.fit_y(ax, t_ms, p_kpa, 0.5, 50.0)
ax.set_xlabel("t − t0 (ms)")
ax.set_ylabel("centre pressure p (kPa)")
ax.set_title(f"Water jet at 10 m/s: mesh convergence (dt = {dt_us:.3g} µs for all)")
n = gp.legend_below(fig, ax, ncol=2)
gp.save(fig, png, legend_rows=(n + 1) // 2)
