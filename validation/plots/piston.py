"""The 1D piston of the weakly compressible fluid: the pressure up the side wall against the
Rankine-Hugoniot shock, at each probe time and speed (gannet validate piston)."""

import numpy as np

import gannet_plot as gp

(path,), png = gp.args(1)
meta, c = gp.read_csv(path)
fig, ax = gp.figure()
colors = ["tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple", "tab:brown"]
kind = np.array(c["kind"])
for s, (speed, smask) in enumerate(gp.groups(c, "speed")):
    times = [t for t, _ in gp.groups({"t": c["t"][smask]}, "t")]
    for k, t in enumerate(times):
        rows = smask & (c["t"] == t)
        color = colors[k % len(colors)]
        gan, ex = rows & (kind == "gannet"), rows & (kind == "exact")
        label = f"t = {1e6 * t:g} µs" if s == 0 else None
        ax.plot(c["y_over_H"][gan], c["p_over_p1"][gan], color=color,
                ls="-" if s == 0 else ":", lw=1.4 if s == 0 else 1.2, label=label)
        ax.plot(c["y_over_H"][ex], c["p_over_p1"][ex], color=color, ls="--", lw=0.8)
ax.axhline(1.0, color="0.5", lw=0.6)
ax.set_xlim(0.0, 1.0)
ax.set_ylim(-0.1, 1.3)
ax.set_xlabel("height over the column's length, y/H")
ax.set_ylabel("p / p1 (Rankine-Hugoniot, Tait's water)")
ax.set_title("Piston: solid 100 m/s, dotted 300 m/s, dashed the exact shock")
ax.legend(loc="upper right", fontsize="small", framealpha=0.9)
gp.save(fig, png)
