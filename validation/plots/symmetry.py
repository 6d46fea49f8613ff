"""The bird on the symmetric leading edge: the shares of its two largest fragments and of the
spray against (t - t0)/T, and how far the halves' centroids are from mirror images
(gannet validate symmetry)."""

import numpy as np

import gannet_plot as gp

(path,), png = gp.args(1)
meta, c = gp.read_csv(path)
h = meta.get("h_m", 6e-3)
t0, T = meta.get("t0_s", 0.0), meta.get("T_s", 1.0)
share = meta.get("half_share", 0.45)
fig, ax = gp.figure()
tau = (c["t_s"] - t0) / T
total = np.where(c["total_m2"] > 0, c["total_m2"], 1.0)
left, right = c["left_area_m2"] / total, c["right_area_m2"] / total
larger, smaller = np.maximum(left, right), np.minimum(left, right)
spray = c["spray_area_m2"] / total
split = smaller >= share  # two halves: each holds at least `share` of the fluid
ax.axhspan(share, 1.0 - share, color="0.88", alpha=0.7,
           label=f"{100 * share:g}-{100 * (1 - share):g}%: two halves")
ax.axvline(1.0, color="k", lw=1.0, ls="--", label="t − t0 = L/u0")
ax.plot(tau, larger, "o-", color="tab:blue", ms=3, lw=1.2, label="largest fragment")
ax.plot(tau, smaller, "s-", color="tab:red", ms=3, lw=1.2, label="second largest fragment")
ax.plot(tau, spray, "^-", color="0.4", ms=3, lw=1.0, label="spray (every other fragment)")
measured = np.flatnonzero(split & (tau >= 1.0 - 1e-9))
if len(measured):
    k = measured[0]
    ax.axvline(tau[k], color="tab:green", lw=1.0, ls=":",
               label=f"the frame measured, {1e3 * c['t_s'][k]:.2g} ms")
ax.set_xlabel("(t − t0) u0 / L")
ax.set_ylabel("share of the fluid area")
ax.set_ylim(-0.02, 1.02)
# The mirror mismatch of the halves' centroids, in h, on a second axis, while they are halves.
mismatch = np.hypot(c["left_cx_m"] + c["right_cx_m"], c["left_cy_m"] - c["right_cy_m"]) / h
ax2 = ax.twinx()
ax2.plot(tau[split], mismatch[split], "d", color="tab:green", ms=4,
         label="the halves' centroids: mirror mismatch (h, right axis)")
ax2.set_ylabel("mirror mismatch of the halves' centroids / h")
ax2.set_ylim(-0.05, max(2.5, float(mismatch[split].max()) * 1.2 if split.any() else 2.5))
lines = ax.get_legend_handles_labels()
lines2 = ax2.get_legend_handles_labels()
ax.legend(lines[0] + lines2[0], lines[1] + lines2[1], loc="center left", fontsize="small",
          framealpha=0.9)
ax.set_title("Bird on the symmetric leading edge: its two largest fragments and the spray")
gp.save(fig, png)
