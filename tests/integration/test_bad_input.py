#!/usr/bin/python3
# labels: integration;badinput
# timeout: 300
"""A corpus of bad inputs: each must make csph fail cleanly.

Every case asserts that the run
  * exits with the expected status (2: user error; 3: stopped by a detector),
    not by a signal, within a time bound;
  * prints exactly one line on stderr, starting "csph: error:" (or
    "csph: stopped:"), that contains a substring naming the offending option
    or file; no PETSc traceback ("-----" banners, "PETSC ERROR");
  * leaves files that existed untouched: every input-error case points
    -csph_output at a file of known content (an input error must be found
    before any output is opened) and checks its bytes afterwards, and no
    .xmf is written beside it; cases about checkpoints, restarts and options
    files guard those files in the same way.
The run-time detectors (dt collapse, a particle reaching the axis with
-csph_axis stop) must exit 3 with a "csph: stopped:" line and leave the last
good state in the output, its snapshot attribute "note" saying why.
Small scenes: the 1D Noh (100 shells) to t = 0.5 and the RZ Noh at h = 10
(158 rings). One line per case.
"""
import os
import re
import shutil
import subprocess

import h5py

import csph_run

C = csph_run.Checks("bad_input")
W = os.path.join(csph_run.WORK, "bad_input")
shutil.rmtree(W, ignore_errors=True)
os.makedirs(W)
TIME_LIMIT = 30.0
SENTINEL = b"csph bad-input test: this file existed before the run and must survive it\n"

CYL = ["-options_file", csph_run.options("noh-cylindrical-1d"), "-ts_max_time", 0.5]
RZ = ["-options_file", csph_run.options("noh-spherical-rz"), "-csph_h", 10, "-ts_max_time", 0.5]
COPPER = ["-csph_body0_material", "copper", "-csph_body0_density", 8.93]


def path(name):
    return os.path.join(W, name)


def sentinel(p):
    with open(p, "wb") as f:
        f.write(SENTINEL)
    return p


def write(p, text):
    with open(p, "w") as f:
        f.write(text)
    return p


def read_bytes(p):
    with open(p, "rb") as f:
        return f.read()


def last_note(h5):
    with h5py.File(h5, "r") as f:
        snaps = f["snapshots"]
        last = snaps[sorted(snaps)[-1]]
        note = last.attrs.get("note", b"")
        return note.decode() if isinstance(note, bytes) else str(note)


# Without Open MPI's singleton daemon (csph_run.singleton_mpi_env says why).
FAST_MPI = csph_run.singleton_mpi_env()
FAST_MPI = {k: v for k, v in FAST_MPI.items() if k not in os.environ}


def attempt(args, timeout=TIME_LIMIT):
    """(returncode or None on timeout, stdout, stderr, seconds)."""
    try:
        return csph_run.run(args, timeout=timeout, check=False, env=FAST_MPI)
    except subprocess.TimeoutExpired as e:
        out = e.stdout.decode() if isinstance(e.stdout, bytes) else (e.stdout or "")
        err = e.stderr.decode() if isinstance(e.stderr, bytes) else (e.stderr or "")
        return None, out, err, timeout


def case(name, args, expect, code=2, guards=(), output="sentinel", extra_checks=None):
    """Runs one bad input. expect: substrings the last stderr line must contain.
    output: "sentinel" (a file of known content at -csph_output, which must
    survive) or None (args set -csph_output themselves).
    guards: more paths whose current bytes must survive (a directory: must
    stay a directory with the same entries)."""
    if isinstance(expect, str):
        expect = [expect]
    full, out, xmf = list(args), None, None
    if output == "sentinel":
        out = sentinel(path(name + ".h5"))
        full = _with_output(args, out)
        xmf = path(name + ".xmf")
        if os.path.exists(xmf):
            os.remove(xmf)
    guarded = {}
    for g in ([out] if out else []) + list(guards):
        guarded[g] = sorted(os.listdir(g)) if os.path.isdir(g) else read_bytes(g)

    rc, stdout, stderr, wall = attempt(full)
    lines = [l for l in stderr.splitlines() if l.strip()]
    last = lines[-1] if lines else ""
    problems = []
    if rc is None:
        problems.append("did not finish within %g s" % TIME_LIMIT)
    elif rc < 0:
        problems.append("killed by signal %d" % -rc)
    elif rc != code:
        problems.append("exit %d, expected %d" % (rc, code))
    prefix = "csph: stopped:" if code == 3 else "csph: error:"
    if not last.startswith(prefix):
        problems.append("last stderr line does not start with '%s'" % prefix)
    if len(lines) != 1:
        problems.append("%d lines on stderr, expected 1" % len(lines))
    if "-----" in stderr or "PETSC ERROR" in stderr or "PETSC ERROR" in stdout:
        problems.append("PETSc traceback")
    for s in expect:
        if s not in last:
            problems.append("message lacks '%s'" % s)
    if wall > TIME_LIMIT:
        problems.append("took %.1f s" % wall)
    for g, before in guarded.items():
        if isinstance(before, list):
            if not os.path.isdir(g) or sorted(os.listdir(g)) != before:
                problems.append("directory %s changed" % g)
        elif not os.path.isfile(g) or read_bytes(g) != before:
            problems.append("%s damaged" % g)
    if xmf and os.path.exists(xmf):
        problems.append("%s written" % os.path.basename(xmf))
    if extra_checks:
        problems += extra_checks()
    C.check(not problems, "%-28s exit %s, %5.2f s: %s%s" % (name, rc, wall, last.strip()[:200] or "(no stderr)",
                                                            ("  <-- " + "; ".join(problems)) if problems else ""))


def _with_output(args, out):
    # -csph_output before the case's own options, so that a case's last option
    # stays last (the cases of an option given without a value need that)
    scene_end = args.index("-options_file") + 2 if "-options_file" in args[:-1] else 0
    return list(args[:scene_end]) + ["-csph_output", out] + list(args[scene_end:])


# --- Numbers: out of range, zero, NaN, infinite, not a number, no value ----------------
numbers = [
    ("h", "-csph_h", ["0", "-1", "nan", "inf", "abc", "2cm", "1,2"]),
    ("ppp", "-csph_body0_particles_per_h", ["0", "-2", "nan", "abc"]),
    ("cutoff", "-csph_cutoff", ["0", "-3", "nan", "100", "abc"]),
    ("gamma", "-csph_gamma", ["1", "0.5", "nan", "abc"]),
    ("cfl", "-csph_cfl", ["-0.1", "nan", "10", "abc"]),
    ("alpha", "-csph_alpha", ["-1", "nan", "inf", "abc"]),
    ("beta", "-csph_beta", ["-1"]),
    ("eta", "-csph_eta", ["0"]),
    ("g1", "-csph_g1", ["-1"]),
    ("density", "-csph_body0_density", ["0", "nan", "inf"]),
    ("energy", "-csph_body0_energy", ["-1"]),
    ("dt_max", "-csph_dt_max", ["0"]),
    ("dt_min", "-csph_dt_min", ["-1", "inf"]),
    ("snapshot_dt", "-csph_snapshot_dt", ["-1", "1e-9", "abc"]),   # 1e-9: below 2 * -csph_dt_min
    ("checkpoint_dt", "-csph_checkpoint_dt", ["-1"]),
    ("bodies", "-csph_bodies", ["0", "65", "2.5", "99999999999", "abc"]),
    ("threads", "-csph_threads", ["-1", "100000000", "abc"]),   # 1e8 threads would not start
    ("speed", "-csph_body0_speed", ["inf", "abc"]),
    ("center", "-csph_body0_center", ["nan", "1e400"]),
    ("mirror", "-csph_mirror_z", ["abc"]),
    ("no_hoop", "-csph_no_hoop", ["maybe"]),
    ("ts_max_time", "-ts_max_time", ["-1", "nan", "abc"]),
    ("ts_dt", "-ts_dt", ["abc", "-1"]),
    ("ts_max_steps", "-ts_max_steps", ["abc"]),
]
for tag, opt, values in numbers:
    for v in values:
        case("%s_%s" % (tag, re.sub(r"\W", "_", v)), CYL + [opt, v], opt)
for opt in ("-csph_h", "-csph_body0_particles_per_h", "-csph_cutoff", "-csph_bodies", "-ts_max_time"):
    case("%s_no_value" % opt.lstrip("-"), CYL + [opt], opt)   # the option last, without a value
case("dt_max_below_dt_min", CYL + ["-csph_dt_min", 1e-3, "-csph_dt_max", 1e-4], "-csph_dt_max")

# --- Names: unknown choices ----------------------------------------------------------------
choices = [
    ("-csph_geometry", ["foo", "3d"]),
    ("-csph_body0_shape", ["cube"]),
    ("-csph_body0_velocity_mode", ["radial"]),
    ("-csph_density", ["foo"]),
    ("-csph_bessel", ["fast"]),
    ("-csph_axis", ["bounce"]),  # (absorb is a value since -csph_axis absorb)
    ("-csph_body0_axis_lattice", ["foo"]),
    ("-csph_body0_grading", ["boxes"]),
    ("-ts_type", ["beuler", "foo"]),
    ("-ts_rk_type", ["foo"]),
    ("-ts_ssp_type", ["foo"]),
    ("-ts_adapt_type", ["cfl"]),
]
for opt, values in choices:
    for v in values:
        case("%s_%s" % (opt.lstrip("-"), v), CYL + [opt, v], [opt, v])
case("csph_geometry_no_value", CYL + ["-csph_geometry"], "-csph_geometry")
case("axis_lattice_quiet_planar2d", CYL + ["-csph_geometry", "planar2d", "-csph_body0_center", "0,0", "-csph_h", 4,
                                          "-csph_body0_axis_lattice", "quiet"], ["-csph_body0_axis_lattice", "cylindrical"])
case("axis_lattice_quiet_off_axis", ["-options_file", csph_run.options("noh-cylindrical-rz-periodic"), "-ts_max_time", 0.5,
                                     "-csph_body0_lo", "1,0", "-csph_body0_axis_lattice", "quiet"],
     ["-csph_body0_axis_lattice", "touching the axis"])
case("unknown_option", CYL + ["-csph_hh", 2], "-csph_hh")
case("unknown_body_option", CYL + ["-csph_body0_radiu", 50], "-csph_body0_radiu")
# A typo in a scene file: the option it misspells is missing too (radius 0), but the
# unknown name is what is reported, before any value is validated.
typo_scene = write(path("typo_scene.opts"), open(csph_run.options("noh-cylindrical-1d")).read()
                   .replace("-csph_body0_radius", "-csph_body0_raduis"))
case("scene_file_typo", ["-options_file", typo_scene, "-ts_max_time", 0.5], ["-csph_body0_raduis", "unknown option"],
     guards=[typo_scene])
case("surplus_body_option", CYL + ["-csph_body1_radius", 3], ["-csph_body1_radius", "no body 1"])
case("two_unknown_options", CYL + ["-csph_hh", 2, "-csph_alpah", 1], ["-csph_hh", "-csph_alpah"])
# PETSc options no one reads (misspelt): refused at start-up, all in one line.
case("petsc_option_typo", CYL + ["-ts_tpye", "rk"], ["-ts_tpye", "-csph_unused_options"])
case("petsc_options_typos", CYL + ["-ts_tpye", "rk", "-ts_rk_tpye", "3"], ["-ts_tpye", "-ts_rk_tpye"])
case("unused_options_bad_mode", CYL + ["-csph_unused_options", "maybe"], ["-csph_unused_options", "maybe"])
case("checkpoint_keep_0", CYL + ["-csph_checkpoint_keep", 0], "-csph_checkpoint_keep")
case("progress_interval_negative", CYL + ["-csph_progress_interval", -1], "-csph_progress_interval")

# --- Options files -------------------------------------------------------------------------
case("options_file_missing", ["-options_file", "/nonexistent.opts"], ["-options_file", "/nonexistent.opts"])
case("options_file_directory", ["-options_file", W], ["-options_file", W])
case("options_file_no_name", CYL + ["-options_file"], "-options_file")
nested = write(path("nested.opts"), "-options_file /nonexistent_nested.opts\n")
case("options_file_nested_missing", ["-options_file", nested], "/nonexistent_nested.opts")
# Syntax PETSc cannot read: one line naming the file and the line, not PETSc's trace.
for tag, text in (("equals", "-csph_h = 5"), ("no_dash", "csph_h 5"), ("two_options", "-csph_h 5 -csph_alpha 1"),
                  ("two_names", "-csph_h -csph_alpha")):
    bad = write(path("syntax_%s.opts" % tag), "# a comment\n\n" + text + "\n")
    case("options_file_syntax_" + tag, CYL + ["-options_file", bad], [bad + " line 3", "-options_file"], guards=[bad])
scene_copy = path("scene_copy.opts")
shutil.copy(csph_run.options("noh-cylindrical-1d"), scene_copy)
case("checkpoint_is_the_options_file", ["-options_file", scene_copy, "-ts_max_time", 0.5, "-csph_checkpoint", scene_copy],
     "-csph_checkpoint", guards=[scene_copy])
case("output_is_the_options_file", ["-options_file", scene_copy, "-ts_max_time", 0.5, "-csph_output", scene_copy],
     "-csph_output", output=None, guards=[scene_copy])

# --- Output ----------------------------------------------------------------------------------
case("output_in_missing_directory", CYL + ["-csph_output", "/nonexistent_dir/x.h5"], ["-csph_output", "/nonexistent_dir/x.h5"],
     output=None, extra_checks=lambda: ["/nonexistent_dir created"] if os.path.exists("/nonexistent_dir") else [])
outdir = path("outdir")
os.makedirs(outdir)
case("output_is_a_directory", CYL + ["-csph_output", outdir], ["-csph_output", outdir], output=None, guards=[outdir])
case("output_no_value", CYL + ["-csph_output"], "-csph_output", output=None)

# --- Materials ------------------------------------------------------------------------------
case("materials_file_missing", RZ + COPPER + ["-csph_materials_file", "/nonexistent_materials.opts"],
     ["-csph_materials_file", "/nonexistent_materials.opts"])
case("materials_file_directory", RZ + COPPER + ["-csph_materials_file", W], ["-csph_materials_file", W])
case("material_unknown", RZ + ["-csph_body0_material", "unobtainium"], ["-csph_body0_material", "unobtainium"])
case("material_no_value", RZ + ["-csph_body0_material"], "-csph_body0_material")
copper = open(csph_run.options("materials")).read()
nokey_early = write(path("materials_copy.opts"), copper)
badmat = write(path("bad_number.opts"), copper.replace("-csph_material_copper_rho0           8.93",
                                                       "-csph_material_copper_rho0           8.93g"))
case("output_is_the_materials_file", RZ + COPPER + ["-csph_materials_file", nokey_early, "-csph_output", nokey_early],
     "-csph_output", output=None, guards=[nokey_early])
case("material_not_a_number", RZ + COPPER + ["-csph_materials_file", badmat], "-csph_material_copper_rho0",
     guards=[badmat])
nokey = write(path("missing_key.opts"), "-csph_material_copper_eos mie_gruneisen\n-csph_material_copper_rho0 8.93\n"
              "-csph_material_copper_s 1.5\n-csph_material_copper_gamma0 2\n")
case("material_missing_c0", RZ + COPPER + ["-csph_materials_file", nokey], "-csph_material_copper_c0")
badeos = write(path("bad_eos.opts"), "-csph_material_copper_eos tillotson\n")
case("material_unknown_eos", RZ + COPPER + ["-csph_materials_file", badeos], ["-csph_material_copper_eos", "tillotson"])
case("material_rho0_negative", RZ + COPPER + ["-csph_material_copper_rho0", -1], "-csph_material_copper_rho0")
case("material_c0_negative", RZ + COPPER + ["-csph_material_copper_c0", -1], "-csph_material_copper_c0")
case("material_s_negative", RZ + COPPER + ["-csph_material_copper_s", -1], "-csph_material_copper_s")
case("material_gamma0_nan", RZ + COPPER + ["-csph_material_copper_gamma0", "nan"], "-csph_material_copper_gamma0")
case("material_yield_inf", RZ + COPPER + ["-csph_material_copper_yield", "inf"], "-csph_material_copper_yield")
case("material_key_typo", RZ + COPPER + ["-csph_material_copper_yeild", 1], ["-csph_material_copper_yeild", "material key"])
case("material_key_typo_unused_material", RZ + ["-csph_material_lead_yeild", 1], ["-csph_material_lead_yeild", "material key"])
typo_materials = write(path("typo_materials.opts"), copper.replace("-csph_material_copper_yield", "-csph_material_copper_yeild"))
case("material_key_typo_in_file", RZ + COPPER + ["-csph_materials_file", typo_materials],
     ["-csph_material_copper_yeild", typo_materials], guards=[typo_materials])
case("material_spall_positive", RZ + COPPER + ["-csph_material_copper_spall", 0.1], "-csph_material_copper_spall")
case("material_gas_gamma_one", RZ + ["-csph_body0_material", "noh_gas", "-csph_material_noh_gas_gamma", 1],
     "-csph_material_noh_gas_gamma")
# Flow stress models (-csph_material_NAME_strength, options/materials.opts)
case("material_strength_unknown", RZ + COPPER + ["-csph_material_copper_strength", "zerilli"],
     ["-csph_material_copper_strength", "zerilli", "johnson-cook"])
case("material_jc_n_negative", RZ + COPPER + ["-csph_material_copper_strength", "johnson-cook", "-csph_material_copper_jc_n", -0.3],
     "-csph_material_copper_jc_n")
case("material_jc_melt_below_room", RZ + COPPER + ["-csph_material_copper_strength", "johnson-cook", "-csph_material_copper_jc_T_melt", 200],
     "-csph_material_copper_jc_T_melt")
case("material_sg_heat_capacity_zero", RZ + COPPER + ["-csph_material_copper_strength", "steinberg-guinan",
                                                      "-csph_material_copper_heat_capacity", 0], "-csph_material_copper_heat_capacity")
case("material_jc_missing", RZ + ["-csph_body0_material", "aluminum", "-csph_body0_density", 2.71,
                                  "-csph_material_aluminum_strength", "johnson-cook"], ["-csph_material_aluminum_jc_A", "missing"])
case("scheme_unknown", RZ + ["-csph_scheme", "modern"], ["-csph_scheme", "modern", "limited", "paper1993"])
case("adaptive_h_with_default_limiter", RZ + ["-csph_h_mode", "adaptive", "-csph_density", "summation"],
     ["-csph_h_mode adaptive", "-csph_av_limiter vanleer", "-csph_av_limiter none"])
case("material_jc_summation_density", RZ + COPPER + ["-csph_material_copper_strength", "johnson-cook", "-csph_density", "summation"],
     ["-csph_material_copper_strength", "continuity"])
case("material_jc_gas", RZ + ["-csph_body0_material", "noh_gas", "-csph_material_noh_gas_strength", "johnson-cook"],
     ["-csph_material_noh_gas_strength", "solid"])
case("material_jc_key_typo", RZ + COPPER + ["-csph_material_copper_jc_AA", 1], ["-csph_material_copper_jc_AA", "material key"])
case("av_sound_unknown", RZ + ["-csph_av_sound", "shear"], ["-csph_av_sound", "shear"])
case("damage_length_negative", RZ + COPPER + ["-csph_damage", "-csph_damage_length", -0.01], ["-csph_damage_length", ">= 0"])
case("damage_length_nan", RZ + COPPER + ["-csph_damage", "-csph_damage_length", "nan"], ["-csph_damage_length", "finite"])
MMA = ["-csph_av_alpha_mode", "morris-monaghan"]
case("av_alpha_mode_unknown", RZ + ["-csph_av_alpha_mode", "cullen-dehnen"], ["-csph_av_alpha_mode", "morris-monaghan"])
case("av_alpha_min_negative", RZ + MMA + ["-csph_av_alpha_min", -0.1], ["-csph_av_alpha_min", ">= 0"])
case("av_alpha_min_above_max", RZ + MMA + ["-csph_av_alpha_min", 1.5, "-csph_av_alpha_max", 1], ["-csph_av_alpha_min", "-csph_av_alpha_max"])
case("av_alpha_min_above_alpha", RZ + MMA + ["-csph_alpha", 0.05], ["-csph_av_alpha_min", "-csph_av_alpha_max"])  # default alpha_max = alpha
case("av_alpha_max_zero", RZ + MMA + ["-csph_av_alpha_max", 0, "-csph_av_alpha_min", 0], ["-csph_av_alpha_max", "> 0"])
case("av_decay_zero", RZ + MMA + ["-csph_av_decay", 0], ["-csph_av_decay", "> 0"])
case("av_decay_negative", RZ + MMA + ["-csph_av_decay", -0.2], ["-csph_av_decay", "> 0"])
case("av_decay_nan", RZ + MMA + ["-csph_av_decay", "nan"], ["-csph_av_decay"])
case("av_alpha_min_without_mode", RZ + ["-csph_av_alpha_min", 0.2], ["-csph_av_alpha_min", "morris-monaghan"])
case("av_alpha_mm_adaptive_h", RZ + MMA + ["-csph_h_mode", "adaptive", "-csph_density", "summation", "-csph_av_limiter", "none"],
     ["-csph_h_mode", "morris-monaghan"])
case("strength_in_planar2d", RZ + COPPER + ["-csph_geometry", "planar2d"], ["-csph_geometry", "planar2d"])
case("strength_in_cyl1d", CYL + COPPER, ["-csph_geometry", "cyl1d"])
case("strength_in_cart3d", RZ + COPPER + ["-csph_geometry", "cart3d", "-csph_body0_center", "0,0,0"],
     ["-csph_geometry", "cart3d"])

# --- Bodies: components, sizes, emptiness, overlap --------------------------------------------
case("center_3_values_in_rz", RZ + ["-csph_body0_center", "0,0,0"], "-csph_body0_center")
case("center_1_value_in_rz", RZ + ["-csph_body0_center", "0"], "-csph_body0_center")
case("center_2_values_in_cyl1d", CYL + ["-csph_body0_center", "0,0"], "-csph_body0_center")
case("center_off_axis_in_rz", RZ + ["-csph_body0_center", "5,0"], "-csph_body0_center")
case("center_not_a_number", RZ + ["-csph_body0_center", "0,abc"], "-csph_body0_center")
case("center_4_values_in_cart3d", RZ + ["-csph_geometry", "cart3d", "-csph_body0_center", "0,0,0,0",
                                        "-csph_body0_radius", 30], "-csph_body0_center")
case("velocity_1_value_in_rz", RZ + ["-csph_body0_velocity", "1"], "-csph_body0_velocity")
case("velocity_infinite", RZ + ["-csph_body0_velocity", "0,inf"], "-csph_body0_velocity")
case("velocity_3_values_in_rz", RZ + ["-csph_body0_velocity", "1,2,3"], "-csph_body0_velocity")
case("rectangle_without_corners", RZ + ["-csph_body0_shape", "rectangle"], "-csph_body0_lo")
case("rectangle_inverted", RZ + ["-csph_body0_shape", "rectangle", "-csph_body0_lo", "0,10", "-csph_body0_hi", "50,0"],
     "-csph_body0_hi")
case("rectangle_negative_r", RZ + ["-csph_body0_shape", "rectangle", "-csph_body0_lo", "-10,0", "-csph_body0_hi", "50,50"],
     "-csph_body0_lo")
case("sphere_radius_0", RZ + ["-csph_body0_radius", 0], "-csph_body0_radius")
case("sphere_radius_negative", RZ + ["-csph_body0_radius", -5], "-csph_body0_radius")
case("sphere_radius_nan", RZ + ["-csph_body0_radius", "nan"], "-csph_body0_radius")
case("shell_inner_equals_radius", RZ + ["-csph_body0_inner_radius", 100], "-csph_body0_inner_radius")
case("shell_inner_above_radius", RZ + ["-csph_body0_inner_radius", 150], "-csph_body0_inner_radius")
case("shell_inner_negative", RZ + ["-csph_body0_inner_radius", -1], "-csph_body0_inner_radius")
case("sphere_without_particles", RZ + ["-csph_body0_radius", 1], ["no particle", "-csph_body0"])
case("shell_without_particles", RZ + ["-csph_body0_inner_radius", 99.9], ["no particle", "-csph_body0"])
case("bodies_overlap", RZ + ["-csph_bodies", 2, "-csph_body1_center", "0,0", "-csph_body1_radius", 100,
                             "-csph_body1_particles_per_h", 1], "overlap")
case("body1_undescribed", RZ + ["-csph_bodies", 2], "-csph_body1_")
case("too_many_particles", RZ + ["-csph_h", 1e-3], ["1e8", "-csph_h"])  # 1e5 x 2e5 lattice points: would not end

# --- Graded bodies (-csph_bodyK_grading box) ---------------------------------------------------
RECT = RZ + ["-csph_body0_shape", "rectangle", "-csph_body0_lo", "0,0", "-csph_body0_hi", "50,50"]
GRADED = RECT + ["-csph_body0_grading", "box"]
case("grading_ratio_0", GRADED + ["-csph_body0_grading_box", "0,20,30,50", "-csph_body0_grading_ratio", 0],
     ["-csph_body0_grading_ratio", "from 1 to 16"])
case("grading_ratio_17", GRADED + ["-csph_body0_grading_box", "0,20,30,50", "-csph_body0_grading_ratio", 17],
     ["-csph_body0_grading_ratio", "from 1 to 16"])
case("grading_ratio_not_integer", GRADED + ["-csph_body0_grading_box", "0,20,30,50", "-csph_body0_grading_ratio", 1.5],
     ["-csph_body0_grading_ratio", "not an integer"])
case("grading_without_box", GRADED, ["-csph_body0_grading box", "needs -csph_body0_grading_box"])
case("grading_box_without_grading", RECT + ["-csph_body0_grading_box", "0,20,30,50"],
     ["-csph_body0_grading_box", "needs -csph_body0_grading box"])
case("grading_box_outside_body", GRADED + ["-csph_body0_grading_box", "0,60,30,50"],
     ["-csph_body0_grading_box", "inside the body"])
case("grading_box_empty", GRADED + ["-csph_body0_grading_box", "0,20,50,30"], ["-csph_body0_grading_box", "non-empty"])
case("grading_box_3_values", GRADED + ["-csph_body0_grading_box", "0,20,30"],
     ["-csph_body0_grading_box", "needs 4 comma-separated values"])
case("grading_box_nan", GRADED + ["-csph_body0_grading_box", "0,20,nan,50"], ["-csph_body0_grading_box", "finite"])
case("grading_sphere", RZ + ["-csph_body0_grading", "box", "-csph_body0_grading_box", "0,20,-20,20"],
     ["-csph_body0_grading", "rectangle"])
case("grading_quiet_axis", GRADED + ["-csph_body0_grading_box", "0,20,30,50", "-csph_body0_axis_lattice", "quiet"],
     ["-csph_body0_grading", "-csph_body0_axis_lattice quiet"])

# --- Periodic and mirror boundaries ------------------------------------------------------------
case("periodic_zmax_below_zmin", RZ + ["-csph_periodic_z", "10,5"], "-csph_periodic_z")
case("periodic_zmax_equals_zmin", RZ + ["-csph_periodic_z", "5,5"], "-csph_periodic_z")
case("periodic_one_value", RZ + ["-csph_periodic_z", "10"], "-csph_periodic_z")
case("periodic_three_values", RZ + ["-csph_periodic_z", "-100,100,200"], "-csph_periodic_z")
case("periodic_infinite", RZ + ["-csph_periodic_z", "-inf,inf"], "-csph_periodic_z")
case("periodic_not_a_number", RZ + ["-csph_periodic_z", "0,abc"], "-csph_periodic_z")
case("periodic_shorter_than_2_cutoffs", RZ + ["-csph_periodic_z", "-25,25"], "-csph_periodic_z")  # 50 < 2 * 3 * 10
case("periodic_with_mirror", RZ + ["-csph_periodic_z", "-100,100", "-csph_mirror_z", 0], "-csph_periodic_z")
case("periodic_in_cyl1d", CYL + ["-csph_periodic_z", "0,100"], ["-csph_periodic_z", "cyl1d"])
case("periodic_body_outside_period", RZ + ["-csph_periodic_z", "-50,50"], "-csph_periodic_z")
case("periodic_not_whole_spacings", RZ + ["-csph_body0_shape", "rectangle", "-csph_body0_lo", "0,0", "-csph_body0_hi", "50,65",
                                          "-csph_periodic_z", "0,65"], "-csph_periodic_z")
case("mirror_in_cyl1d", CYL + ["-csph_mirror_z", 0], ["-csph_mirror_z", "cyl1d"])
case("mirror_in_planar2d", RZ + ["-csph_geometry", "planar2d", "-csph_mirror_z", 0], ["-csph_mirror_z", "planar2d"])
case("mirror_through_a_body", RZ + ["-csph_mirror_z", 0], "-csph_mirror_z")

# --- Checkpoints and restarts ------------------------------------------------------------------
good_out = path("good.h5")
good_ck = path("good_ck.h5")
rc, _, err, _ = attempt(CYL + ["-csph_output", good_out, "-csph_checkpoint", good_ck])
C.check(rc == 0 and os.path.isfile(good_ck), "a good run writes a checkpoint (exit %s)%s" % (rc, "" if rc == 0 else ": " + err.strip()[-200:]))
existing_ck = sentinel(path("existing_ck.h5"))
case("checkpoint_kept_on_input_error", CYL + ["-csph_checkpoint", existing_ck, "-csph_h", 0], "-csph_h",
     guards=[existing_ck])
case("checkpoint_in_missing_directory", CYL + ["-csph_checkpoint", "/nonexistent_dir/ck.h5"], "-csph_checkpoint")
ckdir = path("ckdir")
os.makedirs(ckdir)
case("checkpoint_is_a_directory", CYL + ["-csph_checkpoint", ckdir], ["-csph_checkpoint", ckdir], guards=[ckdir])
same = sentinel(path("same.h5"))
case("checkpoint_equals_output", CYL + ["-csph_checkpoint", same, "-csph_output", same], "-csph_checkpoint",
     output=None, guards=[same])
case("restart_missing", CYL + ["-csph_restart", "/nonexistent_ck.h5"], ["-csph_restart", "/nonexistent_ck.h5"])
case("restart_directory", CYL + ["-csph_restart", W], "-csph_restart")
text = write(path("text.h5"), "not an HDF5 file\n")
case("restart_not_hdf5", CYL + ["-csph_restart", text], "-csph_restart", guards=[text])
if os.path.isfile(good_out):
    case("restart_from_an_output_file", CYL + ["-csph_restart", good_out], "-csph_restart", guards=[good_out])
if os.path.isfile(good_ck):
    truncated = path("truncated_ck.h5")
    with open(truncated, "wb") as f:
        f.write(read_bytes(good_ck)[:600])
    case("restart_truncated", CYL + ["-csph_restart", truncated], "-csph_restart", guards=[truncated])
    case("restart_other_scene", RZ + ["-csph_restart", good_ck], "-csph_restart", guards=[good_ck])
    case("restart_kept_on_input_error", CYL + ["-csph_restart", good_ck, "-csph_cutoff", 0], "-csph_cutoff",
         guards=[good_ck])
    case("restart_output_is_checkpoint", CYL + ["-csph_restart", good_ck, "-csph_output", good_ck], "-csph_output",
         output=None, guards=[good_ck])

# --- Run-time detectors: exit 3, one "csph: stopped:" line, the last good state written --------
def stopped_output(h5, words):
    def checks():
        if not os.path.isfile(h5):
            return ["no output file"]
        try:
            note = last_note(h5)
        except Exception as e:  # noqa: BLE001 - any unreadable file is a failure
            return ["output unreadable: %s" % e]
        return [] if note and all(w in note for w in words) else ["last snapshot note %r lacks %s" % (note, words)]
    return checks


dt_out = path("dt_collapse.h5")
case("dt_collapse", CYL + ["-csph_dt_min", 1, "-csph_output", dt_out], ["dt", "-csph_dt_min"], code=3, output=None,
     extra_checks=stopped_output(dt_out, ["stopped", "-csph_dt_min"]))
# -csph_axis stop: the innermost shell of the 1D Noh reaches the axis near t = 1. With the
# default -csph_cfl_axis the step shrinks as it approaches; with a larger one it crosses.
for tag, extra in (("axis_stop", []), ("axis_stop_cfl_axis_2", ["-csph_cfl_axis", 2])):
    out = path(tag + ".h5")
    case(tag, CYL + ["-ts_max_time", 5, "-csph_axis", "stop", "-csph_output", out] + extra,
         ["axis", "particle id", "t = "], code=3, output=None, extra_checks=stopped_output(out, ["stopped", "axis"]))

C.finish()
