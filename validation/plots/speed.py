"""The jet's centre pressure over 1/2 rho u0^2 against u0, on a log axis (gannet validate speed):
the long jet's plateau and the case jet's p_S, which are checked, and, open and faint, each jet's
other measure."""

import numpy as np

import gannet_plot as gp

(path,), png = gp.args(1)
meta, c = gp.read_csv(path)
jet = np.array(c["jet"]) if len(c["u0_m_s"]) else np.array([], dtype=str)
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
# (jet, column, label, marker, colour, checked)
series = [("long", "plateau_ratio", "plateau, long jet H = 10L (checked)", "o", "tab:blue", True),
          ("standard", "p_S_ratio", "p_S, jet H = 5L (checked)", "s", "tab:orange", True),
          ("standard", "plateau_ratio", "plateau, jet H = 5L", "o", "tab:blue", False),
          ("long", "p_S_ratio", "p_S, long jet H = 10L", "s", "tab:orange", False)]
shown = []
for which, key, label, marker, color, checked in series:
    m = jet == which
    if not m.any():
        continue
    x, y = u0[m], c[key][m]
    order = np.argsort(x)
    x, y = x[order], y[order]
    if checked:
        ax.plot(x, y, marker=marker, color=color, lw=1.2, ms=7, label=label)
        for xv, yv in zip(x, y):
            dy = 9 if key == "plateau_ratio" else -16
            ax.annotate(f"{100 * (yv - 1):+.1f}%", (xv, yv), textcoords="offset points",
                        xytext=(0, dy), ha="center", fontsize=9, color=color)
    else:
        ax.plot(x, y, marker=marker, color=color, lw=0.8, ls="-", ms=6, mfc="none", alpha=0.55,
                label=label)
    shown.append(y)
ax.set_xscale("log")
ax.set_xlim(*span)
ticks = np.unique(u0) if len(u0) else np.array([10.0, 400.0])
ax.set_xticks(ticks)
ax.set_xticklabels([f"{v:g}" for v in ticks])
values = np.concatenate(shown + [[1 - tol_ps, 1 + tol_ps]])
pad = 0.25 * (values.max() - values.min())
ax.set_ylim(values.min() - pad, values.max() + pad)
ax.set_xlabel("jet speed u0 (m/s), log scale")
ax.set_ylabel("centre pressure / (½ ρ u0²)")
ax.set_title("Water jet on a rigid plate: stagnation pressure against speed")
ax.legend(loc="best", framealpha=0.9, fontsize=9)
gp.save(fig, png)
