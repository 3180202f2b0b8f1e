#!/usr/bin/python3
"""Plots of the csph impact scenes (Petschek & Libersky 1993, Figs. 3 and 4).

Usage::

    impact_plot.py OUT.png FILE.h5 [--snapshot last|first|INDEX] [--field NAME]
                   [--xlim A B] [--ylim A B] [--title TEXT] [--horizontal]
        Particle plot like Figs. 3 and 4: every particle is a dot coloured by
        material (legend with the material names and counts), or with
        ``--field rho|p|eps_p|...`` by that field (colour bar; a
        multi-component field such as velocity by its norm), mirrored about
        the axis (drawn at r and -r) so the full cross-section shows, with
        equal axis scales.  Horizontal axis r (mm), vertical axis z (mm); with
        ``--horizontal`` the flight direction -z points to the right
        (horizontal axis -z, vertical axis r).  ``--xlim``/``--ylim`` are in
        mm on the axes as drawn (default: all particles plus a margin).
        Title: TEXT (default the scene), time (us) and particle count.
        (``impact_plot.py particles OUT.png FILE.h5 ...`` is the same.)

    impact_plot.py depth OUT.png FILE.json [--title TEXT]
        Penetration depth (mm) against time (us) from the JSON written by
        ``impact_metrics.py --kind penetration``, with horizontal lines at
        the paper's SPH depth (46 mm) and the experiment's (48 mm).

Input units are those of the file (cm, us); plots use mm and us.
"""

import argparse
import json
import math
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import csph_h5  # noqa: E402
import impact_metrics  # noqa: E402

CM_TO_MM = impact_metrics.CM_TO_MM

#: Fixed colours of the paper's materials; others cycle through FALLBACK.
MATERIAL_COLOURS = {"copper": "#d95f02", "aluminum": "#1f78b4",
                    "tungsten": "#e31a1c", "steel": "#525252"}
FALLBACK = ["#33a02c", "#6a3d9a", "#b15928", "#a6cee3", "#fb9a99", "#fdbf6f"]


def material_colour(name, index):
    """Colour of a material: fixed for the paper's metals, else by index."""
    key = impact_metrics._canonical(name)
    return MATERIAL_COLOURS.get(key, FALLBACK[index % len(FALLBACK)])


def _limits(values, margin=0.04):
    lo, hi = float(np.min(values)), float(np.max(values))
    pad = margin * max(hi - lo, 1e-6)
    return lo - pad, hi + pad


def particle_figure(out, path, which="last", xlim=None, ylim=None, title=None,
                    horizontal=False, field=None):
    """Particle cross-section of one snapshot (see module docstring),
    coloured by material or, given ``field``, by that field."""
    run = csph_h5.open_run(path)
    run.require_impact("impact_plot.py")
    snap = run.snapshot(which)
    values, label = csph_h5.field_values(snap, field, run.path) if field else (None, None)
    r = np.asarray(snap["r"], dtype=float) * CM_TO_MM
    z = np.asarray(snap["z"], dtype=float) * CM_TO_MM
    mat = np.asarray(snap["material"])
    # Mirror about the axis.
    if horizontal:
        x, y = np.concatenate([-z, -z]), np.concatenate([r, -r])
        xlabel, ylabel = "-z (mm)", "r (mm)"
    else:
        x, y = np.concatenate([r, -r]), np.concatenate([z, z])
        xlabel, ylabel = "r (mm)", "z (mm)"
    xlim = tuple(xlim) if xlim else _limits(x)
    ylim = tuple(ylim) if ylim else _limits(y)

    width = 8.0
    aspect = (ylim[1] - ylim[0]) / max(xlim[1] - xlim[0], 1e-9)
    height = float(np.clip(width * aspect, 3.0, 11.0)) + 1.0
    fig, ax = plt.subplots(figsize=(width, height))
    ax.set_xlim(*xlim)
    ax.set_ylim(*ylim)
    ax.set_aspect("equal")
    fig.tight_layout()
    # Dot diameter ~ 0.8 particle spacing in data units, converted to points.
    fig.canvas.draw()
    bbox = ax.get_window_extent()
    pts_per_mm = bbox.width / (xlim[1] - xlim[0]) * 72.0 / fig.dpi
    first = run.snapshot("first")
    spacing = impact_metrics.particle_spacing(first["r"], first["mass"], first["rho"])
    if not math.isfinite(spacing):
        spacing = 0.5 * run.h
    diam = float(np.clip(0.8 * spacing * CM_TO_MM * pts_per_mm, 0.4, 6.0))
    if field:
        csph_h5.draw_field(ax, x, y, np.concatenate([values, values]), label, diam ** 2)
    else:
        draw_materials(ax, run, x, y, mat, diam)
    if horizontal:
        ax.axhline(0.0, color="k", lw=0.4, ls=":")
    else:
        ax.axvline(0.0, color="k", lw=0.4, ls=":")
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    head = title if title else (run.scene or os.path.basename(path))
    sub = f"t = {snap.time:.3g} us, N = {snap.n} particles" + (f", colour: {label}" if field else "")
    if title and run.scene:
        sub = f"{run.scene}: " + sub
    ax.set_title(f"{head}\n{sub}")
    fig.tight_layout()
    fig.savefig(out, dpi=150)
    plt.close(fig)


def draw_materials(ax, run, x, y, mat, diam):
    """One colour per material with a legend of names and counts; the most
    numerous material first, so smaller bodies (the projectile) stay
    visible on top; legend in material-id order.  x, y: the mirrored
    particles (twice the snapshot's), mat: the snapshot's material ids."""
    m2 = np.concatenate([mat, mat])
    ids, counts = np.unique(mat, return_counts=True)
    handles = {}
    for k, count in sorted(zip(ids.tolist(), counts.tolist()), key=lambda kc: -kc[1]):
        sel = m2 == k
        name = run.material_names[k] if k < len(run.material_names) else f"material {k}"
        handles[k] = ax.scatter(x[sel], y[sel], s=diam ** 2, c=material_colour(name, k),
                                marker="o", linewidths=0, label=f"{name} ({count})",
                                rasterized=True)
    ax.legend(handles=[handles[k] for k in sorted(handles)], loc="best",
              markerscale=max(1.0, 6.0 / diam), fontsize="small", framealpha=0.85)


def depth_figure(out, json_path, title=None):
    """Penetration depth against time from an impact_metrics JSON."""
    with open(json_path) as f:
        m = json.load(f)
    t = np.array([np.nan if v is None else v for v in m["time_us"]], dtype=float)
    d = np.array([np.nan if v is None else v for v in m["depth_mm"]], dtype=float)
    paper = m.get("paper", impact_metrics.PAPER_ROD)
    fig, ax = plt.subplots(figsize=(7, 4.8))
    ax.plot(t, d, "o-", ms=3, lw=1.2, color="C0", label="csph")
    ax.axhline(paper["depth_mm"], color="C3", ls="--", lw=1.0,
               label=f"paper SPH, {paper['depth_mm']:g} mm")
    ax.axhline(paper["experiment_depth_mm"], color="k", ls=":", lw=1.2,
               label=f"experiment, {paper['experiment_depth_mm']:g} mm")
    ax.set_xlabel("time (us)")
    ax.set_ylabel("penetration depth (mm)")
    finite = np.isfinite(d)
    top = max(paper["experiment_depth_mm"], float(np.max(d[finite])) if finite.any() else 0.0)
    ax.set_ylim(0, 1.1 * top)
    ax.set_xlim(0, max(float(np.nanmax(t)) if t.size else 1.0, 1e-9) * 1.02)
    ax.grid(alpha=0.3)
    scene = title or m.get("scene") or os.path.basename(json_path)
    final = m.get("final", {}).get("depth_mm")
    extra = f": final depth {final:.1f} mm" if final is not None else ""
    ax.set_title(f"{scene}{extra}")
    ax.legend(loc="lower right")
    fig.tight_layout()
    fig.savefig(out, dpi=150)
    plt.close(fig)


def main(argv=None):
    """Command-line entry point (two forms, see the module docstring)."""
    argv = list(sys.argv[1:] if argv is None else argv)
    if argv and argv[0] == "depth":
        ap = argparse.ArgumentParser(prog="impact_plot.py depth",
                                     description="penetration depth against time")
        ap.add_argument("out", help="output PNG")
        ap.add_argument("json", help="impact_metrics.py --kind penetration JSON")
        ap.add_argument("--title")
        args = ap.parse_args(argv[1:])
        depth_figure(args.out, args.json, args.title)
    else:
        if argv and argv[0] == "particles":
            argv = argv[1:]
        ap = argparse.ArgumentParser(prog="impact_plot.py",
                                     description=__doc__.split("\n\n")[0])
        ap.add_argument("out", help="output PNG")
        ap.add_argument("file", help="csph HDF5 file (rz)")
        ap.add_argument("--snapshot", default="last", help="last, first or an index")
        ap.add_argument("--field", help="colour by this field (rho, p, eps_p, s_rr, velocity, ...) "
                        "instead of by material")
        ap.add_argument("--xlim", type=float, nargs=2, metavar=("A", "B"), help="mm")
        ap.add_argument("--ylim", type=float, nargs=2, metavar=("A", "B"), help="mm")
        ap.add_argument("--title")
        ap.add_argument("--horizontal", action="store_true",
                        help="flight direction (-z) to the right")
        args = ap.parse_args(argv)
        particle_figure(args.out, args.file, args.snapshot, args.xlim,
                        args.ylim, args.title, args.horizontal, args.field)
    print(os.path.abspath(args.out))
    return 0


if __name__ == "__main__":
    sys.exit(csph_h5.cli(main))
