"""The pressure along the plate at T/2 over the exact planar jet (gannet validate profile)."""

import numpy as np

import gannet_plot as gp

(path, ref_path, no_slip_path), png = gp.args(3)
meta, c = gp.read_csv(path)
_, r = gp.read_csv(ref_path)
no_slip_meta, n = gp.read_csv(no_slip_path)
x_range = meta.get("x_range", 1.5)
tol = meta.get("tolerance", 0.05)
tol_no_slip = no_slip_meta.get("tolerance", 0.1)
fig, ax = gp.figure()
ax.axvspan(-x_range, x_range, color="0.9", alpha=0.7, label=f"compared: |x| < {x_range:g} L")
xr, pr = r["x_over_L"], r["p_over_p0"]
ax.fill_between(xr, pr - tol_no_slip, pr + tol_no_slip, color="tab:orange", alpha=0.08,
                label=f"± {tol_no_slip:g} p0: no-slip tolerance")
ax.fill_between(xr, pr - tol, pr + tol, color="tab:blue", alpha=0.12,
                label=f"± {tol:g} p0: free-slip tolerance")
ax.plot(xr, pr, "k-", lw=1.6, label="exact steady planar jet (Milne-Thomson)")


def when(m):
    return f", t − t0 = {1e3 * m['t_minus_t0_s']:.3g} ms" if "t_minus_t0_s" in m else ""


shown = []
if len(n["x_over_L"]):
    ax.plot(n["x_over_L"], n["p_over_p0"], "s-", color="tab:orange", ms=2.5, lw=0.8, alpha=0.8,
            label="gannet, no slip (the case's wall)" + when(no_slip_meta))
    shown.append(n["p_over_p0"][np.abs(n["x_over_L"]) < 2.5])
x, p = c["x_over_L"], c["p_over_p0"]
ax.plot(x, p, "o-", color="tab:blue", ms=3.5, lw=1.0,
        label="gannet, free slip" + when(meta))
shown.append(p[np.abs(x) < 2.5])
values = np.concatenate(shown) if shown else np.array([])
ax.set_xlim(-2.5, 2.5)
top = max(1.15, float(values.max()) * 1.1 if len(values) else 1.15)
ax.set_ylim(min(-0.05, float(values.min()) - 0.05 if len(values) else -0.05), top)
ax.set_xlabel("x / L (L = jet width)")
ax.set_ylabel("wall pressure / (½ ρ u0²)")
ax.set_title("Long water jet (H = 10L) at 10 m/s: pressure along the plate at t0 + T/2")
ax.legend(loc="lower center", fontsize="small")
gp.save(fig, png)
