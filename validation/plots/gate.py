"""The gate tip's displacement against time: gannet over Antoci et al.'s experiment and SPH
(gannet validate gate)."""

import gannet_plot as gp

(path,), png = gp.args(1)
meta, c = gp.read_csv(path)
fig, ax = gp.figure()
t, d = c["t_s"], c["disp_mm"]
series = dict(gp.groups(c, "series"))
styles = [
    ("gannet_x", "tab:blue", dict(lw=1.6), "gannet, horizontal"),
    ("gannet_y", "tab:red", dict(lw=1.6), "gannet, vertical"),
    ("exp_x", "tab:blue", dict(ls="none", marker="o", ms=6, mfc="white", mew=1.4),
     "experiment, horizontal"),
    ("exp_y", "tab:red", dict(ls="none", marker="s", ms=6, mfc="white", mew=1.4),
     "experiment, vertical"),
    ("sph_x", "tab:blue", dict(lw=1.1, ls="--", alpha=0.7), "SPH (Antoci et al.), horizontal"),
    ("sph_y", "tab:red", dict(lw=1.1, ls="--", alpha=0.7), "SPH (Antoci et al.), vertical"),
]
for name, color, style, label in styles:
    mask = series.get(name)
    if mask is None or not mask.any():
        continue
    ax.plot(t[mask], d[mask], color=color, label=label, **style)
ax.axhline(0.0, color="k", lw=0.8)
if len(t):
    ax.set_xlim(0.0, max(0.4, float(t.max())))
ax.set_xlabel("t (s)")
ax.set_ylabel("gate-tip displacement (mm)")
ax.set_title("Dam break through an elastic gate (Antoci et al. 2007): gate-tip displacement")
n = gp.legend_below(fig, ax, ncol=3)
gp.save(fig, png, legend_rows=(n + 2) // 3)
