#!/usr/bin/env python3
"""A Kt × Ke map of the paper's experiment, and the force of its best and worst cells.

Sweeps the target stiffness Kt against the wall stiffness Ke (both logarithmic), draws one
metric (the peak contact force by default) as a map, then runs the best and the worst cell of the
map in full and overlays their contact force over time. Writes the figure to OUT (PNG, or any
format matplotlib writes, by its extension).

    PYTHONPATH=build/release/app/python MPLBACKEND=Agg \\
        /usr/bin/python3 app/python/examples/sweep_map.py sweep-map.png

Options: --size N (N × N cells, default 24), --duration S (seconds per run, default the
scenario's 15 s), --metric NAME (any of impedance_lab.metrics(), default peak_force_n; lower
is better), --scenario NAME|FILE (default paper).
"""

import argparse

import matplotlib.pyplot as plt
import numpy as np

import impedance_lab as il


def log_edges(values):
    """Cell edges for log-spaced centres: geometric midpoints, extended by half a step."""
    v = np.log10(values)
    mid = (v[1:] + v[:-1]) / 2
    step = (v[1] - v[0]) if v.size > 1 else 0.5
    return 10 ** np.concatenate([[v[0] - step / 2], mid, [v[-1] + step / 2]])


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("out", help="the figure to write, e.g. sweep-map.png")
    parser.add_argument("--size", type=int, default=24, help="cells per axis (default 24)")
    parser.add_argument("--duration", type=float, default=None, help="run length [s]")
    parser.add_argument("--metric", default="peak_force_n", help="the metric drawn")
    parser.add_argument("--scenario", default="paper", help="built-in name or JSON file")
    args = parser.parse_args()

    sc = il.Scenario(args.scenario)
    if args.duration is not None:
        sc.set("sim.duration", args.duration)
    units = {m["name"]: m["unit"] for m in il.metrics()}
    if args.metric not in units:
        parser.error(f"--metric {args.metric}: not one of {', '.join(units)}")

    n = args.size
    grid = {"impedance.kt": f"log:10:1000:{n}", "wall.ke": f"log:100:100000:{n}"}
    s = il.sweep(sc, grid)  # the last key (Ke) varies fastest: row-major [Kt, Ke]
    kt = s["impedance.kt"].reshape(n, n)[:, 0]
    ke = s["wall.ke"].reshape(n, n)[0, :]
    value = s[args.metric].reshape(n, n)
    ok = (s["status"] == "ok").reshape(n, n) & np.isfinite(value)

    # Best and worst among the runs that finished.
    flat = np.where(ok.ravel(), s[args.metric], np.nan)
    best, worst = int(np.nanargmin(flat)), int(np.nanargmax(flat))

    fig, (ax_map, ax_force) = plt.subplots(1, 2, figsize=(13, 5.2), constrained_layout=True)
    mesh = ax_map.pcolormesh(log_edges(kt), log_edges(ke), np.ma.masked_where(~ok, value).T,
                             cmap="viridis", shading="flat")
    if (~ok).any():  # diverged or refused cells, drawn apart
        ax_map.pcolormesh(log_edges(kt), log_edges(ke), np.ma.masked_where(ok, ok).T,
                          cmap="Greys", vmin=0, vmax=2, shading="flat")
        ax_map.plot([], [], "s", color="0.6", label="diverged or refused")
    ax_map.set_xscale("log")
    ax_map.set_yscale("log")
    ax_map.set_xlabel("target stiffness Kt [N/m]")
    ax_map.set_ylabel("wall stiffness Ke [N/m]")
    ax_map.set_title(f"{args.metric} over Kt × Ke ({sc.name}, {n}×{n} runs)")
    fig.colorbar(mesh, ax=ax_map, label=f"{args.metric} [{units[args.metric]}]")
    base = (sc["impedance.kt"], sc["wall.ke"])
    if np.ndim(base[0]) == 0:
        ax_map.plot(*base, "o", mfc="none", mec="white", ms=10, mew=2, label="base scenario")
    for index, style, label in ((best, "*", "best"), (worst, "X", "worst")):
        ax_map.plot(s["impedance.kt"][index], s["wall.ke"][index], style, color="tab:red"
                    if label == "worst" else "tab:orange", ms=13, mec="black", label=label)
    ax_map.legend(loc="upper left", fontsize="small", framealpha=0.85)

    # The best and the worst cell, run in full: their contact force over time.
    for index, color, label in ((best, "tab:orange", "best"), (worst, "tab:red", "worst")):
        cell = sc.copy()
        cell.set("impedance.kt", float(s["impedance.kt"][index]))
        cell.set("wall.ke", float(s["wall.ke"][index]))
        r = il.run(cell, sample=1e-3)
        force = np.hypot(r["fx"], r["fy"])
        ax_force.plot(r["t"], force, color=color, lw=1.2,
                      label=f"{label}: Kt = {s['impedance.kt'][index]:.3g} N/m, "
                            f"Ke = {s['wall.ke'][index]:.3g} N/m, "
                            f"{args.metric} = {s[args.metric][index]:.3g} {units[args.metric]}")
    ax_force.set_xlabel("t [s]")
    ax_force.set_ylabel("|f| [N]")
    ax_force.set_title("contact force of the best and the worst cell")
    ax_force.grid(alpha=0.3)
    ax_force.legend(fontsize="small")
    fig.savefig(args.out, dpi=110)
    print(f"wrote {args.out}: best {args.metric} {flat[best]:.4g}, worst {flat[worst]:.4g} "
          f"{units[args.metric]}")


if __name__ == "__main__":
    main()
