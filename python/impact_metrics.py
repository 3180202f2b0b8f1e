#!/usr/bin/python3
"""Metrics of the csph impact scenes (Petschek & Libersky 1993, Figs. 3 and 4).

Usage::

    impact_metrics.py FILE.h5 --kind debris|penetration [--target NAME]
                      [--out JSON] [--bin-h B] [--axis-h A]
                      [--threshold F] [--n-dense K] [--weighting section|volume]

writes one JSON object to ``--out`` (default: FILE with ``.h5`` replaced by
``.json``) and prints it.  ``--kind penetration`` also writes a CSV
(``time_us,depth_mm``) beside the JSON (same name, ``.csv``).

Input: a csph ``rz`` output file read with :mod:`csph_h5` -- positions r, z
(cm), velocities v_r, v_z (cm/us), densities rho (g/cm^3) and whole-torus
particle masses (g).  Output lengths are in mm, times in us and velocities
in km/s (1 cm/us = 10 km/s; also 1 mm/us = 1 km/s).

Materials
    The target is the material named by ``--target`` (case-insensitive;
    "aluminium" matches "aluminum"); by default the last name of the file's
    ``material_names``.  Every other material is projectile.  Material ids
    are never hard-coded.

Reference state (from the first snapshot's target particles)
    ``rho_ref``: median target density; ``spacing`` s: the particle spacing,
    sqrt(median(m / (2 pi r rho))) -- the (r, z) area per particle of a
    torus of mass m; ``z_front`` = max target z + s/2 (the front face,
    0 in the paper's set-ups); ``z_rear`` = min target z - s/2 (the plate's
    rear face; plate thickness = z_front - z_rear); ``r_outer`` = max target
    r + s/2.  Particle-centre extents are widened by half a spacing so that
    a face is where the material ends, not where its last row of particles
    sits.  When a body's size is not a whole number of spacings the lattice
    does not reach its nominal face exactly, so the inferred faces can
    differ from the options file's by up to half a spacing (e.g. z_front =
    -0.2 mm for the rod-w-steel block at h = 1.41 mm).

Binned target density
    Target particles are binned on an (r, z) grid, r edges k*dr from the
    axis, z edges z_front + k*dz (default dr = dz = h, ``--bin-h``).  A
    bin's density is the cross-section (planar) density: the sum over its
    target particles of m / (2 pi r) (= rho times the particle's area in the
    (r, z) plane) divided by the bin's area dr dz.  Every particle thus
    counts by its area in the cross-section, as in the particle plots,
    whatever its radius; the volume density of an annulus (mass over
    pi (r2^2 - r1^2) dz, ``--weighting volume``) would weight the outer part
    of a bin by r, which biases the axis column towards its outer edge.
    Intact target has density ~ rho_ref either way; a bin is "dense" when
    its density is >= F * rho_ref (F = 0.5, ``--threshold``).
    Projectile material (e.g. tungsten plated on the crater walls, the rod
    residue at the crater bottom) is ignored: the crater is where the TARGET
    is absent.

Edge search (used for every edge below)
    Bins are scanned in one direction (from above down, or from the axis
    outwards).  The edge lies in front of the first bin that starts a run
    of K consecutive dense bins (K = 3, ``--n-dense``), which rejects
    isolated clumps of target ejecta; its position is where the density,
    interpolated linearly between the centres of that bin and the previous
    one (a virtual empty bin before the first), crosses F * rho_ref.  For a
    sharp material edge this is accurate to a fraction of a bin.

Penetration (``--kind penetration``, every snapshot)
    ``depth_mm``: z_front minus the crater bottom, the vertical edge of the
    target in the axis column r < A*h (A = 1, ``--axis-h``), scanned from
    the top of the target downwards.  ``bottom_vz_km_s``: mean v_z of the
    target particles in the axis column within one bin below the bottom
    (the penetration velocity of the crater floor).  ``rate_km_s``: the
    time derivative of depth (mm/us = km/s).  ``projectile_zmin_mm`` /
    ``projectile_zmax_mm``: projectile particle-centre extents.
    At the final snapshot only:

    * ``hole``: for each z slab (width dz) from the front face down to the
      crater bottom, the hole radius = the horizontal edge of the target
      scanned from the axis outwards; diameter = twice that.  Also
      ``min_target_r_mm``, the smallest r of any target particle in the
      slab (a less robust alternative).  Summaries (mean, min, max diameter)
      are over the slabs whose centre depth is between 10% and 90% of the
      final depth; ``mouth_diameter_mm`` is the top slab's.
    * ``surface``: for each annulus (width dr) the height of the target
      surface (vertical edge scanned from above), i.e. the crater profile
      z_s(r).
    * ``lip``: lip height = max over annuli outside the hole mouth of
      z_s(r) - z_front, and the radius of that annulus.

Debris cloud (``--kind debris``, last snapshot)
    Debris is every particle (any material) with z < z_rear, i.e. material
    that has left the plate through its rear face.  With "the most advanced
    1%" = the debris particles at or below the 1st percentile of their z
    (by count):

    * ``leading_z_mm``: that 1st-percentile z; ``leading_vz_km_s``: the mean
      v_z of the most advanced 1%; ``min_z_mm`` the raw extreme;
    * ``length_mm``: axial extent of the cloud, z_rear - leading_z (from the
      plate's rear face); ``span_mm``: max z - leading_z of the set itself;
    * ``max_radius_mm``: 99th percentile of the debris r (``max_r_raw_mm``
      the raw maximum);
    * the same per material (``by_material``), using each material's own
      debris particles;
    * ``hole_radius_mm``: the hole in the plate = the horizontal edge of the
      target, scanned from the axis outwards, in the single slab
      z_rear <= z <= z_front (the original plate position; bins of dr);
      ``hole_min_target_r_mm``: the smallest r of any target particle in
      that slab;
    * ``projectile``: the projectile's remaining extent (particle centres):
      z range, length, max radius (raw and 99th percentile), and its
      mass-weighted mean v_z; with its initial extent for comparison.

Importing this module has no side effects.
"""

import argparse
import json
import math
import os
import sys

import numpy as np

import csph_h5

CM_TO_MM = 10.0
#: 1 cm/us = 10 km/s.
CMUS_TO_KMS = 10.0

#: Paper values (Petschek & Libersky 1993, "Long Rod Penetration").
PAPER_ROD = {"depth_mm": 46.0, "experiment_depth_mm": 48.0, "hole_diameter_mm": 12.0}

#: Defaults of the binning and edge search (see the module docstring).
DEFAULTS = {"bin_h": 1.0, "axis_h": 1.0, "threshold": 0.5, "n_dense": 3,
            "weighting": "section"}

_ALIASES = {"aluminium": "aluminum"}


# --------------------------------------------------------------------------
# Materials and reference state
# --------------------------------------------------------------------------

def _canonical(name):
    name = name.strip().lower()
    return _ALIASES.get(name, name)


def material_roles(material_names, target=None):
    """(target_id, projectile_ids) from the file's material names.

    ``target`` is a material name (case-insensitive, "aluminium" ==
    "aluminum"); None means the last material.  Projectile ids are all
    other materials.  Raises ValueError for an unknown name.
    """
    names = [_canonical(n) for n in material_names]
    if not names:
        raise ValueError("file has no material_names")
    if target is None:
        tid = len(names) - 1
    else:
        want = _canonical(target)
        if want not in names:
            raise ValueError(f"target {target!r} is none of the materials {material_names}")
        tid = names.index(want)
    return tid, [k for k in range(len(names)) if k != tid]


def particle_spacing(r, mass, rho):
    """Particle spacing (cm) of an rz lattice: sqrt(median(m / (2 pi r rho))).

    m is the whole-torus mass, so m / (2 pi r rho) is the particle's area in
    the (r, z) plane.  Particles on the axis (r = 0) are skipped.
    """
    r, mass, rho = (np.asarray(a, dtype=float) for a in (r, mass, rho))
    ok = (r > 0) & (rho > 0) & (mass > 0)
    if not np.any(ok):
        return math.nan
    return float(np.sqrt(np.median(mass[ok] / (2.0 * np.pi * r[ok] * rho[ok]))))


class Reference:
    """Reference state of a run from its first snapshot (see module docstring).

    Attributes: ``target_id``, ``projectile_ids``, ``target_name``,
    ``projectile_names``, ``h`` (cm), ``rho_ref`` (g/cm^3), ``spacing``,
    ``z_front``, ``z_rear``, ``r_outer`` (cm), ``projectile0`` (initial
    projectile extents, dict, mm).
    """

    def __init__(self, run, target=None):
        if run.geometry != "rz":
            raise ValueError(f"{run.path}: impact metrics need geometry 'rz', not {run.geometry!r}")
        self.target_id, self.projectile_ids = material_roles(run.material_names, target)
        self.target_name = run.material_names[self.target_id]
        self.projectile_names = [run.material_names[k] for k in self.projectile_ids]
        self.h = run.h
        first = run.snapshot("first")
        tgt = first["material"] == self.target_id
        if not np.any(tgt):
            raise ValueError(f"{run.path}: no {self.target_name} particles in the first snapshot")
        r, z = first["r"][tgt], first["z"][tgt]
        self.rho_ref = float(np.median(first["rho"][tgt]))
        self.spacing = particle_spacing(r, first["mass"][tgt], first["rho"][tgt])
        if not math.isfinite(self.spacing):
            self.spacing = 0.5 * self.h
        half = 0.5 * self.spacing
        self.z_front = float(z.max()) + half
        self.z_rear = float(z.min()) - half
        self.r_outer = float(r.max()) + half
        self.projectile0 = projectile_extent(first, self.projectile_ids)

    def as_dict(self):
        """JSON-friendly summary, lengths in mm."""
        return {"target": self.target_name, "projectile": self.projectile_names,
                "h_mm": self.h * CM_TO_MM, "spacing_mm": self.spacing * CM_TO_MM,
                "rho_ref": self.rho_ref, "z_front_mm": self.z_front * CM_TO_MM,
                "z_rear_mm": self.z_rear * CM_TO_MM,
                "thickness_mm": (self.z_front - self.z_rear) * CM_TO_MM,
                "r_outer_mm": self.r_outer * CM_TO_MM}


def projectile_extent(snap, projectile_ids):
    """Projectile particle-centre extents of a snapshot (mm, km/s).

    Returns z_min, z_max, length = z_max - z_min, r_max (raw) and
    r_p99 (99th percentile of r), mean_vz (mass-weighted) and the count.
    """
    sel = np.isin(snap["material"], projectile_ids)
    if not np.any(sel):
        return {"n": 0}
    z, r, m = snap["z"][sel], snap["r"][sel], snap["mass"][sel]
    return {"n": int(sel.sum()),
            "z_min_mm": float(z.min()) * CM_TO_MM,
            "z_max_mm": float(z.max()) * CM_TO_MM,
            "length_mm": float(z.max() - z.min()) * CM_TO_MM,
            "r_max_mm": float(r.max()) * CM_TO_MM,
            "r_p99_mm": float(np.percentile(r, 99.0)) * CM_TO_MM,
            "mean_vz_km_s": float(np.sum(m * snap["v_z"][sel]) / np.sum(m)) * CMUS_TO_KMS}


# --------------------------------------------------------------------------
# Binned density and edge search
# --------------------------------------------------------------------------

def section_mass(r, mass, rho, spacing):
    """Per-particle cross-section weight m / (2 pi r) (g/cm) of rz particles.

    It is rho times the particle's area in the (r, z) plane; a particle at
    r <= 0 gets rho * spacing^2.
    """
    r, mass, rho = (np.asarray(a, dtype=float) for a in (r, mass, rho))
    with np.errstate(divide="ignore", invalid="ignore"):
        q = mass / (2.0 * np.pi * r)
    return np.where(r > 0, q, rho * spacing * spacing)


def density_grid(r, z, weight, r_edges, z_edges, weighting="section"):
    """Binned density (g/cm^3) of the given particles on an (r, z) grid.

    r_edges, z_edges increasing (cm).  weighting="section": ``weight`` is
    :func:`section_mass` and D[i, j] = (sum of weights in bin i, j) /
    ((r_{i+1} - r_i) (z_{j+1} - z_j)); weighting="volume": ``weight`` is
    the torus mass and D[i, j] = (mass in annulus i, slab j) /
    (pi (r_{i+1}^2 - r_i^2) (z_{j+1} - z_j)).
    """
    W, _, _ = np.histogram2d(r, z, bins=(r_edges, z_edges), weights=weight)
    re = np.asarray(r_edges, dtype=float)
    if weighting == "section":
        base = np.diff(re)
    elif weighting == "volume":
        base = np.pi * np.diff(re ** 2)
    else:
        raise ValueError(f"weighting must be 'section' or 'volume', not {weighting!r}")
    return W / (base[:, None] * np.diff(np.asarray(z_edges, dtype=float))[None, :])


def binning_weight(r, mass, rho, spacing, weighting):
    """The per-particle weight :func:`density_grid` expects for ``weighting``."""
    if weighting == "section":
        return section_mass(r, mass, rho, spacing)
    return np.asarray(mass, dtype=float)


def find_edge(centres, density, threshold, n_dense):
    """Position of the first material edge along a scan (see module docstring).

    ``centres`` and ``density`` are bin centres and densities in scan order
    (centres may decrease).  Returns (position, index of the first bin of
    the first run of ``n_dense`` consecutive bins with density >=
    ``threshold``), interpolating the threshold crossing between that bin's
    centre and the previous one's (a virtual empty bin before the first).
    Returns (nan, -1) when there is no such run.
    """
    centres = np.asarray(centres, dtype=float)
    density = np.asarray(density, dtype=float)
    n = len(density)
    dense = density >= threshold
    k = n_dense if n_dense >= 1 else 1
    for i in range(n - k + 1):
        if dense[i:i + k].all():
            break
    else:
        return math.nan, -1
    if i == 0:
        step = centres[1] - centres[0] if n > 1 else 1.0
        c_prev, d_prev = centres[0] - step, 0.0
    else:
        c_prev, d_prev = centres[i - 1], density[i - 1]
    frac = (threshold - d_prev) / (density[i] - d_prev) if density[i] > d_prev else 1.0
    return float(c_prev + frac * (centres[i] - c_prev)), i


class TargetGrid:
    """Target density of one snapshot on the aligned grid of a :class:`Reference`.

    z edges are z_front + k dz covering all target particles (plus a bin),
    r edges k dr from 0 to beyond r_outer.  ``D[i, j]``: density of annulus
    i, slab j; ``rc``, ``zc``: bin centres (cm).
    """

    def __init__(self, snap, ref, dr, dz, weighting=DEFAULTS["weighting"]):
        tgt = snap["material"] == ref.target_id
        self.r, self.z = snap["r"][tgt], snap["z"][tgt]
        self.v_z = snap["v_z"][tgt]
        self.weighting = weighting
        self.w = binning_weight(self.r, snap["mass"][tgt], snap["rho"][tgt], ref.spacing,
                                weighting)
        self.dr, self.dz = dr, dz
        zmax = max(float(self.z.max()) if self.z.size else ref.z_front, ref.z_front)
        zmin = min(float(self.z.min()) if self.z.size else ref.z_rear, ref.z_rear)
        k_hi = int(math.ceil((zmax - ref.z_front) / dz)) + 1
        k_lo = int(math.floor((zmin - ref.z_front) / dz)) - 1
        self.z_edges = ref.z_front + dz * np.arange(k_lo, k_hi + 1)
        rmax = max(float(self.r.max()) if self.r.size else 0.0, ref.r_outer)
        self.r_edges = dr * np.arange(0, int(math.ceil(rmax / dr)) + 2)
        self.D = density_grid(self.r, self.z, self.w, self.r_edges, self.z_edges, weighting)
        self.rc = 0.5 * (self.r_edges[1:] + self.r_edges[:-1])
        self.zc = 0.5 * (self.z_edges[1:] + self.z_edges[:-1])

    def column(self, r_in, r_out):
        """Density of the annulus r_in <= r < r_out in each z slab."""
        return density_grid(self.r, self.z, self.w, [r_in, r_out], self.z_edges,
                            self.weighting)[0]

    def surface_from_above(self, density_column, threshold, n_dense):
        """(z of the target surface scanned from the top down, slab index)."""
        z, j = find_edge(self.zc[::-1], density_column[::-1], threshold, n_dense)
        return z, (len(self.zc) - 1 - j if j >= 0 else -1)

    def edge_from_axis(self, density_row, threshold, n_dense):
        """Radius (cm) of the target edge scanned from the axis outwards (>= 0)."""
        r, _ = find_edge(self.rc, density_row, threshold, n_dense)
        return max(r, 0.0) if math.isfinite(r) else math.nan


def _params(run, bin_h, axis_h, threshold, n_dense, weighting):
    h = run.h
    if not (math.isfinite(h) and h > 0):
        raise ValueError(f"{run.path}: smoothing length h missing")
    return {"bin_h": bin_h, "axis_h": axis_h, "threshold": threshold, "weighting": weighting,
            "n_dense": int(n_dense), "bin_mm": bin_h * h * CM_TO_MM,
            "axis_radius_mm": axis_h * h * CM_TO_MM}


# --------------------------------------------------------------------------
# Penetration
# --------------------------------------------------------------------------

def crater_bottom(snap, ref, dz, axis_radius, threshold_density, n_dense,
                  weighting=DEFAULTS["weighting"]):
    """Crater bottom of one snapshot on the axis.

    Returns (z_bottom in cm, mean v_z in cm/us of the target particles of
    the axis column within one bin below the bottom, or nan).
    """
    grid = TargetGrid(snap, ref, dz, dz, weighting)
    col = grid.column(0.0, axis_radius)
    zb, _ = grid.surface_from_above(col, threshold_density, n_dense)
    vz = math.nan
    if math.isfinite(zb):
        sel = (grid.r < axis_radius) & (grid.z <= zb) & (grid.z > zb - dz)
        if np.any(sel):
            vz = float(np.mean(grid.v_z[sel]))
    return zb, vz


def hole_profile(grid, ref, z_bottom, threshold_density, n_dense):
    """Hole radius in each z slab from the front face down to z_bottom.

    Returns a dict of lists (mm): slab centre z, depth, hole radius and
    diameter (density edge from the axis) and the smallest target r.
    """
    out = {"z_mm": [], "depth_mm": [], "radius_mm": [], "diameter_mm": [],
           "min_target_r_mm": []}
    for j in range(len(grid.zc) - 1, -1, -1):
        zc = grid.zc[j]
        if zc > ref.z_front or not (zc > z_bottom):
            continue
        radius = grid.edge_from_axis(grid.D[:, j], threshold_density, n_dense)
        in_slab = (grid.z >= grid.z_edges[j]) & (grid.z < grid.z_edges[j + 1])
        rmin = float(grid.r[in_slab].min()) if np.any(in_slab) else math.nan
        out["z_mm"].append(zc * CM_TO_MM)
        out["depth_mm"].append((ref.z_front - zc) * CM_TO_MM)
        out["radius_mm"].append(radius * CM_TO_MM)
        out["diameter_mm"].append(2.0 * radius * CM_TO_MM)
        out["min_target_r_mm"].append(rmin * CM_TO_MM)
    return out


def _summary(values):
    v = np.asarray([x for x in values if math.isfinite(x)], dtype=float)
    if v.size == 0:
        return {"mean": math.nan, "min": math.nan, "max": math.nan, "n": 0}
    return {"mean": float(v.mean()), "min": float(v.min()), "max": float(v.max()),
            "n": int(v.size)}


def penetration_metrics(path, target=None, bin_h=DEFAULTS["bin_h"],
                        axis_h=DEFAULTS["axis_h"], threshold=DEFAULTS["threshold"],
                        n_dense=DEFAULTS["n_dense"], weighting=DEFAULTS["weighting"]):
    """Penetration depth against time plus the final crater (module docstring).

    ``path`` is a file name or a :class:`csph_h5.Run`.  Lengths in the
    result are mm, times us, velocities km/s.
    """
    run = path if isinstance(path, csph_h5.Run) else csph_h5.open_run(path)
    run.require_impact("impact_metrics.py")
    ref = Reference(run, target)
    params = _params(run, bin_h, axis_h, threshold, n_dense, weighting)
    dz = bin_h * run.h
    axis_radius = axis_h * run.h
    thr = threshold * ref.rho_ref
    times, depth, zbot, vz, pzmin, pzmax = [], [], [], [], [], []
    snap = None
    for i in range(len(run.snapshots())):
        snap = run.snapshot(i)
        zb, v = crater_bottom(snap, ref, dz, axis_radius, thr, n_dense, weighting)
        ext = projectile_extent(snap, ref.projectile_ids)
        times.append(snap.time)
        zbot.append(zb * CM_TO_MM)
        d = (ref.z_front - zb) * CM_TO_MM
        depth.append(0.0 if abs(d) < 1e-9 else d)      # no "-0.0" from round-off
        vz.append(v * CMUS_TO_KMS)
        pzmin.append(ext.get("z_min_mm", math.nan))
        pzmax.append(ext.get("z_max_mm", math.nan))
    t = np.asarray(times, dtype=float)
    d = np.asarray(depth, dtype=float)
    rate = (np.gradient(d, t) if len(t) > 1 else np.full_like(d, math.nan))

    # Final crater.
    grid = TargetGrid(snap, ref, dz, dz, weighting)
    z_b = zbot[-1] / CM_TO_MM
    hole = hole_profile(grid, ref, z_b, thr, n_dense) if math.isfinite(z_b) else {}
    final_depth = depth[-1]
    if hole:
        dep = np.asarray(hole["depth_mm"])
        mid = (dep >= 0.1 * final_depth) & (dep <= 0.9 * final_depth)
        summ = _summary(np.asarray(hole["diameter_mm"])[mid])
        hole.update(mean_diameter_mm=summ["mean"], min_diameter_mm=summ["min"],
                    max_diameter_mm=summ["max"], n_slabs_summarised=summ["n"],
                    mouth_diameter_mm=hole["diameter_mm"][0] if hole["diameter_mm"] else math.nan)
    surf_r, surf_z = [], []
    for i in range(len(grid.rc)):
        zs, _ = grid.surface_from_above(grid.D[i, :], thr, n_dense)
        surf_r.append(grid.rc[i] * CM_TO_MM)
        surf_z.append(zs * CM_TO_MM)
    mouth = hole.get("radius_mm", [math.nan])[0] if hole else math.nan
    lip = {"height_mm": math.nan, "radius_mm": math.nan}
    if math.isfinite(mouth):
        outside = [(z, r) for r, z in zip(surf_r, surf_z) if r > mouth and math.isfinite(z)]
        if outside:
            zl, rl = max(outside)
            lip = {"height_mm": zl - ref.z_front * CM_TO_MM, "radius_mm": rl}

    return {
        "file": run.path, "scene": run.scene, "kind": "penetration",
        "reference": ref.as_dict(), "params": params,
        "time_us": list(t), "depth_mm": depth, "bottom_z_mm": zbot,
        "bottom_vz_km_s": vz, "rate_km_s": [float(x) for x in rate],
        "projectile_zmin_mm": pzmin, "projectile_zmax_mm": pzmax,
        "final": {"time_us": times[-1], "depth_mm": final_depth,
                  "hole_mean_diameter_mm": hole.get("mean_diameter_mm", math.nan),
                  "lip_height_mm": lip["height_mm"],
                  "projectile": projectile_extent(snap, ref.projectile_ids)},
        "hole": hole, "surface": {"r_mm": surf_r, "z_mm": surf_z}, "lip": lip,
        "paper": PAPER_ROD,
    }


# --------------------------------------------------------------------------
# Debris cloud
# --------------------------------------------------------------------------

def cloud_extent(z, r, v_z, z_rear):
    """Extent of a set of debris particles (cm, cm/us in; mm, km/s out).

    leading_z = 1st percentile of z; leading_vz = mean v_z of the particles
    with z <= leading_z (the most advanced 1%); length = z_rear - leading_z;
    span = max z - leading_z (the set's own axial extent); max_radius =
    99th percentile of r.
    """
    if z.size == 0:
        return {"n": 0}
    zl = float(np.percentile(z, 1.0))
    lead = z <= zl
    return {"n": int(z.size),
            "leading_z_mm": zl * CM_TO_MM,
            "leading_vz_km_s": float(np.mean(v_z[lead])) * CMUS_TO_KMS,
            "min_z_mm": float(z.min()) * CM_TO_MM,
            "max_z_mm": float(z.max()) * CM_TO_MM,
            "length_mm": (z_rear - zl) * CM_TO_MM,
            "span_mm": (float(z.max()) - zl) * CM_TO_MM,
            "max_radius_mm": float(np.percentile(r, 99.0)) * CM_TO_MM,
            "max_r_raw_mm": float(r.max()) * CM_TO_MM}


def debris_metrics(path, target=None, bin_h=DEFAULTS["bin_h"],
                   threshold=DEFAULTS["threshold"], n_dense=DEFAULTS["n_dense"],
                   weighting=DEFAULTS["weighting"]):
    """Debris cloud and plate hole at the last snapshot (module docstring).

    ``path`` is a file name or a :class:`csph_h5.Run`.  Lengths in the
    result are mm, velocities km/s.
    """
    run = path if isinstance(path, csph_h5.Run) else csph_h5.open_run(path)
    run.require_impact("impact_metrics.py")
    ref = Reference(run, target)
    params = _params(run, bin_h, DEFAULTS["axis_h"], threshold, n_dense, weighting)
    del params["axis_h"], params["axis_radius_mm"]
    snap = run.snapshot("last")
    z, r, vz, mat = snap["z"], snap["r"], snap["v_z"], snap["material"]
    deb = z < ref.z_rear
    result = {"file": run.path, "scene": run.scene, "kind": "debris",
              "time_us": snap.time, "reference": ref.as_dict(), "params": params}
    result["cloud"] = cloud_extent(z[deb], r[deb], vz[deb], ref.z_rear)
    result["by_material"] = {
        name: cloud_extent(z[deb & (mat == k)], r[deb & (mat == k)], vz[deb & (mat == k)],
                           ref.z_rear)
        for k, name in enumerate(run.material_names)}

    # Hole in the plate: one slab spanning the original plate.
    dr = bin_h * run.h
    tgt = mat == ref.target_id
    rt, zt = r[tgt], z[tgt]
    wt = binning_weight(rt, snap["mass"][tgt], snap["rho"][tgt], ref.spacing, weighting)
    r_edges = dr * np.arange(0, int(math.ceil(max(rt.max(initial=0.0), ref.r_outer) / dr)) + 2)
    D = density_grid(rt, zt, wt, r_edges, [ref.z_rear, ref.z_front], weighting)[:, 0]
    rc = 0.5 * (r_edges[1:] + r_edges[:-1])
    rh, _ = find_edge(rc, D, threshold * ref.rho_ref, n_dense)
    in_plate = (zt >= ref.z_rear) & (zt <= ref.z_front)
    result["hole_radius_mm"] = max(rh, 0.0) * CM_TO_MM if math.isfinite(rh) else math.nan
    result["hole_diameter_mm"] = 2.0 * result["hole_radius_mm"]
    result["hole_min_target_r_mm"] = (float(rt[in_plate].min()) * CM_TO_MM
                                      if np.any(in_plate) else math.nan)
    result["projectile"] = projectile_extent(snap, ref.projectile_ids)
    result["projectile_initial"] = ref.projectile0
    return result


# --------------------------------------------------------------------------
# Output
# --------------------------------------------------------------------------

def json_safe(obj):
    """Turn numpy scalars into Python ones and NaN/inf into None (strict JSON)."""
    if isinstance(obj, dict):
        return {k: json_safe(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple, np.ndarray)):
        return [json_safe(v) for v in obj]
    if isinstance(obj, np.generic):
        obj = obj.item()
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    return obj


def default_json_path(h5_path):
    """FILE.h5 -> FILE.json (any other suffix: append .json)."""
    root, ext = os.path.splitext(h5_path)
    return (root if ext.lower() in (".h5", ".hdf5") else h5_path) + ".json"


def write_depth_csv(path, metrics):
    """CSV with header ``time_us,depth_mm``, one row per snapshot (nan if none)."""
    with open(path, "w") as f:
        f.write("time_us,depth_mm\n")
        for t, d in zip(metrics["time_us"], metrics["depth_mm"]):
            f.write(f"{t:.9g},{d:.9g}\n")


def main(argv=None):
    """Command-line entry point: writes the JSON (and CSV) and prints the JSON."""
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("file", help="csph HDF5 output file (rz)")
    ap.add_argument("--kind", required=True, choices=("debris", "penetration"))
    ap.add_argument("--target", help="target material name (default: the last material)")
    ap.add_argument("--out", help="output JSON (default FILE.json)")
    ap.add_argument("--bin-h", type=float, default=DEFAULTS["bin_h"],
                    help="bin width in units of h (default %(default)s)")
    ap.add_argument("--axis-h", type=float, default=DEFAULTS["axis_h"],
                    help="penetration: axis column radius in units of h (default %(default)s)")
    ap.add_argument("--threshold", type=float, default=DEFAULTS["threshold"],
                    help="dense bin: density >= this fraction of rho_ref (default %(default)s)")
    ap.add_argument("--n-dense", type=int, default=DEFAULTS["n_dense"],
                    help="consecutive dense bins that make an edge (default %(default)s)")
    ap.add_argument("--weighting", choices=("section", "volume"), default=DEFAULTS["weighting"],
                    help="bin density: cross-section or annulus volume (default %(default)s)")
    args = ap.parse_args(argv)
    if args.kind == "penetration":
        result = penetration_metrics(args.file, args.target, args.bin_h, args.axis_h,
                                     args.threshold, args.n_dense, args.weighting)
    else:
        result = debris_metrics(args.file, args.target, args.bin_h, args.threshold,
                                args.n_dense, args.weighting)
    out = args.out or default_json_path(args.file)
    text = json.dumps(json_safe(result), indent=2)
    with open(out, "w") as f:
        f.write(text + "\n")
    if args.kind == "penetration":
        write_depth_csv(os.path.splitext(out)[0] + ".csv", result)
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(csph_h5.cli(main))
