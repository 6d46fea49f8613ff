"""The collapse of a water column against Martin and Moyce (1952): the surge front and the
residual column (gannet validate dam_break)."""

import gannet_plot as gp

(path,), png = gp.args(1)
meta, c = gp.read_csv(path)
fig, ax = gp.figure()
T, v = c["T"], c["value"]
series = dict(gp.groups(c, "series"))
styles = [
    ("gannet_front", "tab:blue", dict(lw=1.6), "gannet, front Z = x/a against t √(2g/a)"),
    ("mm_front", "tab:blue", dict(ls="none", marker="o", ms=6, mfc="white", mew=1.4),
     "Martin & Moyce 1952, front"),
    ("gannet_height", "tab:red", dict(lw=1.6), "gannet, column H = y/(2a) against t √(g/a)"),
    ("mm_height", "tab:red", dict(ls="none", marker="s", ms=6, mfc="white", mew=1.4),
     "Martin & Moyce 1952, column"),
]
for name, color, style, label in styles:
    mask = series.get(name)
    if mask is None or not mask.any():
        continue
    ax.plot(T[mask], v[mask], color=color, label=label, **style)
ax.axhline(4.0, color="0.5", lw=0.8, ls="--", label="the right wall, Z = 4")
# As far as the experiment goes, and a little more.
measured = [T[m] for name, m in series.items() if name.startswith("mm_") and m.any()]
ax.set_xlim(0.0, 1.1 * max(float(t.max()) for t in measured) if measured else 4.0)
ax.set_ylim(0.0, 4.3)
ax.set_xlabel("T (dimensionless time)")
ax.set_ylabel("Z = x/a (front), H = y/(2a) (column)")
ax.set_title(f"Dam break, a = {1e3 * meta.get('a_m', 0.146):.0f} mm: front and column")
ax.legend(loc="center right", fontsize="small", framealpha=0.9)
gp.save(fig, png)
