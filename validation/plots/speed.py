"""The jet's plateau and p_S over 1/2 rho u0^2 against u0, on a log axis (gannet validate speed)."""

import numpy as np

import gannet_plot as gp

(path,), png = gp.args(1)
meta, c = gp.read_csv(path)
u0 = c["u0_m_s"]
fig, ax = gp.figure()
tol_plateau = meta.get("plateau_tolerance", 0.03)
tol_ps = meta.get("p_S_tolerance", 0.10)
lo, hi = (u0.min(), u0.max()) if len(u0) else (10.0, 400.0)
span = np.array([lo / 1.5, hi * 1.5])
for sign in (-1, 1):
    ax.plot(span, [1 + sign * tol_ps] * 2, color="tab:orange", ls=":", lw=1.3,
            label=f"±{100 * tol_ps:g}%: p_S tolerance" if sign > 0 else None)
    ax.plot(span, [1 + sign * tol_plateau] * 2, color="tab:blue", ls="--", lw=1.1,
            label=f"±{100 * tol_plateau:g}%: plateau tolerance" if sign > 0 else None)
ax.plot(span, [1, 1], "k-", lw=1.4, label="reference ½ ρ u0²")
series = [("plateau_ratio", "plateau: mean over [t0+0.3T, t0+0.7T]", "o", "tab:blue"),
          ("p_S_ratio", "p_S = (1/T) ∫ p dt over [t0, t0+T]", "s", "tab:orange")]
for key, label, marker, color in series:
    ax.plot(u0, c[key], marker=marker, color=color, lw=1.2, ms=7, label=label)
# Each point's error, above the higher of the two points at its speed and below the lower one.
for k, x in enumerate(u0):
    for key, _, _, color in series:
        v = c[key][k]
        other = c["p_S_ratio" if key == "plateau_ratio" else "plateau_ratio"][k]
        dy = 9 if v >= other else -16
        ax.annotate(f"{100 * (v - 1):+.1f}%", (x, v), textcoords="offset points", xytext=(0, dy),
                    ha="center", fontsize=9, color=color)
ax.set_xscale("log")
ax.set_xlim(*span)
ax.set_xticks(u0)
ax.set_xticklabels([f"{v:g}" for v in u0])
values = np.concatenate([c["plateau_ratio"], c["p_S_ratio"], [1 - tol_ps, 1 + tol_ps]])
pad = 0.25 * (values.max() - values.min())
ax.set_ylim(values.min() - pad, values.max() + pad)
ax.set_xlabel("jet speed u0 (m/s), log scale")
ax.set_ylabel("centre pressure / (½ ρ u0²)")
ax.set_title("Water jet on a rigid plate: stagnation pressure against speed")
ax.legend(loc="best", framealpha=0.9)
gp.save(fig, png)
