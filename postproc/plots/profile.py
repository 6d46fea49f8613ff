"""The pressure along the plate at T/2 over the exact planar jet (gannet validate profile)."""

import numpy as np

import gannet_plot as gp

(path, ref_path), png = gp.args(2)
meta, c = gp.read_csv(path)
_, r = gp.read_csv(ref_path)
x_range = meta.get("x_range", 1.5)
tol = meta.get("tolerance", 0.1)
fig, ax = gp.figure()
ax.axvspan(-x_range, x_range, color="0.9", alpha=0.7, label=f"compared: |x| < {x_range:g} L")
xr, pr = r["x_over_L"], r["p_over_p0"]
ax.fill_between(xr, pr - tol, pr + tol, color="k", alpha=0.08, label=f"reference ± {tol:g} p0")
ax.plot(xr, pr, "k-", lw=1.6, label="exact steady planar jet (Milne-Thomson)")
x, p = c["x_over_L"], c["p_over_p0"]
label = "gannet, wall nodes"
if "t_minus_t0_s" in meta:
    label += f", t − t0 = {1e3 * meta['t_minus_t0_s']:.3g} ms"
ax.plot(x, p, "o-", color="tab:blue", ms=3.5, lw=1.0, label=label)
ax.set_xlim(-2.5, 2.5)
top = max(1.15, float(p[np.abs(x) < 2.5].max()) * 1.1 if len(p) else 1.15)
ax.set_ylim(min(-0.05, float(p.min()) - 0.05 if len(p) else -0.05), top)
ax.set_xlabel("x / L (L = jet width)")
ax.set_ylabel("wall pressure / (½ ρ u0²)")
ax.set_title("Water jet at 10 m/s: pressure along the plate at t0 + T/2")
ax.legend(loc="lower center")
gp.save(fig, png)
