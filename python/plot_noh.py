#!/usr/bin/python3
"""Plots of csph Noh-implosion runs against the exact solution.

Usage::

    plot_noh.py fig2a OUT.png FILE1.h5 [FILE2.h5 ...]
        Paper Fig. 2a: density vs cylindrical radius r at the final time, one
        curve per file (a line through the radially sorted particles for
        cyl1d, whose particles are shells; dots otherwise), exact nu=2
        solution; r in [0, 40], rho in [0, 20].
    plot_noh.py fig2b OUT.png FILE1.h5 [FILE2.h5 ...]
        Paper Fig. 2b: density vs spherical radius R = sqrt(r^2 + z^2), one
        small dot per particle and one colour per file, exact nu=3 solution;
        R in [0, 40], rho in [0, 70].
    plot_noh.py profile OUT.png FILE.h5 [--nu N]
        Density, radial velocity and pressure vs radius at the final time with
        the exact solution (nu defaults from the geometry).

Units: r in cm, t in us, rho in g/cm^3, v in cm/us, p in Mbar.  Exact
profiles use rho0 = u0 = 1 and gamma = 5/3 (``--gamma`` to change).
"""

import argparse
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import csph_h5  # noqa: E402
import noh_exact  # noqa: E402


def final_state(path, nu):
    """Read a file's last snapshot and its radius/radial velocity for ``nu``.

    Returns (run, snap, R, v_R) with R in cm and v_R in cm/us.
    """
    run = csph_h5.open_run(path)
    run.require_noh("plot_noh.py")
    snap = run.snapshot("last")
    kind = csph_h5.KIND_FOR_NU[nu]
    return (run, snap, csph_h5.radius(snap, run.geometry, kind),
            csph_h5.radial_velocity(snap, run.geometry, kind))


def exact_curve(func, t, nu, rmax, gamma, n=4000):
    """(r, func(r)) sampled finely on (0, rmax], with points either side of the
    shock so the jump is drawn vertically."""
    rs = float(noh_exact.shock_radius(t, nu, gamma))
    r = np.linspace(rmax / n, rmax, n)
    if 0 < rs < rmax:
        r = np.sort(np.concatenate([r, [rs * (1 - 1e-9), rs * (1 + 1e-9)]]))
    return r, func(r, t, nu, gamma)


def run_label(run, snap):
    """Legend label: smoothing length and particle count."""
    return f"h={run.h:g} (N={snap.n})"


def _draw(ax, run, R, values, colour, label, dots):
    """One file's particles: a line through sorted shells (cyl1d) or dots."""
    if dots or run.geometry != "cyl1d":
        ax.plot(R, values, ".", ms=1.5, color=colour, label=label, rasterized=True)
    else:
        order = np.argsort(R)
        ax.plot(R[order], np.asarray(values)[order], "-", lw=1.0, color=colour,
                label=label)


def _times_title(states):
    times = sorted({round(s[1].time, 6) for s in states})
    return "t=" + ", ".join(f"{t:g}" for t in times) + " us"


def paper_figure(out, files, nu, rmax, rhomax, gamma, dots, title):
    """Density vs radius of several runs plus the exact solution (Fig. 2a/2b)."""
    states = [final_state(p, nu) for p in files]
    fig, ax = plt.subplots(figsize=(6.4, 4.8))
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    labels = [run_label(run, snap) for run, snap, _, _ in states]
    if len(set(labels)) < len(labels):   # same h and N: tell files apart by name
        labels = [f"{lab} {os.path.basename(p)}" for lab, p in zip(labels, files)]
    for i, ((run, snap, R, _), label) in enumerate(zip(states, labels)):
        _draw(ax, run, R, snap["rho"], colours[i % len(colours)], label, dots)
    t = states[0][1].time
    r, rho = exact_curve(noh_exact.density, t, nu, rmax, gamma)
    ax.plot(r, rho, "k-", lw=1.2, label="exact")
    ax.set_xlim(0, rmax)
    ax.set_ylim(0, rhomax)
    ax.set_xlabel("R = sqrt(r² + z²) (cm)" if nu == 3 else "r (cm)")
    ax.set_ylabel("density (g/cm³)")
    ax.set_title(f"{title}, {_times_title(states)}")
    ax.legend(loc="upper right", markerscale=6, fontsize="small")
    fig.tight_layout()
    fig.savefig(out, dpi=150)
    plt.close(fig)


def profile_figure(out, path, nu, gamma):
    """Density (large panel), radial velocity and pressure vs radius, with exact."""
    if nu is None:
        nu = csph_h5.DEFAULT_NU[csph_h5.open_run(path).geometry]
    run, snap, R, vR = final_state(path, nu)
    t = snap.time
    rmax = 1.02 * float(R.max()) if R.size else 1.0
    fig = plt.figure(figsize=(10, 5))
    grid = fig.add_gridspec(2, 2, width_ratios=(2, 1))
    ax_rho = fig.add_subplot(grid[:, 0])
    ax_v = fig.add_subplot(grid[0, 1])
    ax_p = fig.add_subplot(grid[1, 1], sharex=ax_v)
    panels = ((ax_rho, snap["rho"], noh_exact.density, "density (g/cm³)"),
              (ax_v, vR, noh_exact.velocity, "radial velocity (cm/us)"),
              (ax_p, snap["p"], noh_exact.pressure, "pressure (Mbar)"))
    for ax, values, func, ylabel in panels:
        _draw(ax, run, R, values, "C0", "csph", dots=False)
        ax.plot(*exact_curve(func, t, nu, rmax, gamma), "k-", lw=1.0, label="exact")
        ax.set_xlim(0, rmax)
        ax.set_ylabel(ylabel)
    rho_post = noh_exact.postshock_density(nu, gamma)
    ax_rho.set_ylim(0, 1.25 * max(rho_post, float(np.max(snap["rho"]))))
    ax_v.set_ylim(-1.5, 0.5)
    radius_name = "R (cm)" if nu == 3 else "r (cm)"
    ax_rho.set_xlabel(radius_name)
    ax_p.set_xlabel(radius_name)
    ax_rho.legend(loc="upper right", markerscale=6)
    kind = csph_h5.KIND_FOR_NU[nu]
    scene = f"{run.scene}, " if run.scene else ""
    fig.suptitle(f"{scene}{run.geometry}, {kind} Noh: t={t:g} us, h={run.h:g}, "
                 f"N={snap.n}")
    fig.tight_layout()
    fig.savefig(out, dpi=150)
    plt.close(fig)


def main(argv=None):
    """Command-line entry point."""
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    sub = ap.add_subparsers(dest="command", required=True)
    for name, help_text in (("fig2a", "paper Fig. 2a, cylindrical Noh"),
                            ("fig2b", "paper Fig. 2b, spherical Noh")):
        p = sub.add_parser(name, help=help_text)
        p.add_argument("out", help="output PNG")
        p.add_argument("files", nargs="+", help="csph HDF5 files")
        p.add_argument("--rmax", type=float, default=40.0, help="radius axis limit, cm")
        p.add_argument("--gamma", type=float, default=noh_exact.GAMMA)
    p = sub.add_parser("profile", help="density, velocity, pressure of one run")
    p.add_argument("out", help="output PNG")
    p.add_argument("file", help="csph HDF5 file")
    p.add_argument("--nu", type=int, choices=(2, 3),
                   help="2 cylindrical, 3 spherical (default from geometry)")
    p.add_argument("--gamma", type=float, default=noh_exact.GAMMA)
    args = ap.parse_args(argv)

    if args.command == "fig2a":
        paper_figure(args.out, args.files, 2, args.rmax, 20.0, args.gamma,
                     dots=False, title="Cylindrical Noh (Fig. 2a)")
    elif args.command == "fig2b":
        paper_figure(args.out, args.files, 3, args.rmax, 70.0, args.gamma,
                     dots=True, title="Spherical Noh (Fig. 2b)")
    else:
        profile_figure(args.out, args.file, args.nu, args.gamma)
    print(os.path.abspath(args.out))
    return 0


if __name__ == "__main__":
    sys.exit(csph_h5.cli(main))
