#!/usr/bin/env python3
"""Combine the per-bed results of validate/run.sh into the validation report.

    validate/report.py --smoke DIR                 check one smoke bed; exit 1 if a stage is missing or implausible
    validate/report.py --full OUT --docs DOCS      write DOCS/table1_dem.json, table1_profiles.csv,
                                                   table1_blocking.csv and table1_profiles.png (gnuplot)

Python 3, standard library only (gnuplot for the picture; installed as gnuplot-nox if missing and root).
"""
import argparse
import datetime
import json
import math
import os
import re
import shutil
import subprocess
import sys

# The paper's Table 1 (Martin, Huntley & Wildman 2005): PEPT experiment and the paper's own model (Brey).
TABLE1 = {
    0.740: {"pept_zm": 3.03, "pept_Tm": 1.73, "paper_zm": 2.69, "paper_Tm": 1.72},
    1.142: {"pept_zm": 4.94, "pept_Tm": 3.45, "paper_zm": 4.76, "paper_Tm": 3.71},
    1.544: {"pept_zm": 7.16, "pept_Tm": 5.23, "paper_zm": 7.45, "paper_Tm": 6.41},
}
BEDS = ["V0.740", "V1.142", "V1.544"]
SENS = "V1.142_ew0.91"


def load(path, first_line=False):
    with open(path) as f:
        return json.loads(f.readline()) if first_line else json.load(f)


def finite(*xs):
    return all(isinstance(x, (int, float)) and math.isfinite(x) for x in xs)


def lammps_version(log):
    try:
        with open(log) as f:
            m = re.match(r"LAMMPS \((.*)\)", f.readline())
            return m.group(1) if m else None
    except OSError:
        return None


def vb_version(path):
    try:
        return load(path, True).get("version")
    except (OSError, ValueError):
        return None


def bed_record(dirpath):
    """One bed's numbers: DEM, model (hydrodynamic top at z* = 50; open cell if it ran), settings, costs."""
    dem = load(os.path.join(dirpath, "dem.json"))
    sol = load(os.path.join(dirpath, "solve.json"), True)
    ini = load(os.path.join(dirpath, "init.json"), True)
    inp = load(os.path.join(dirpath, "input.json"), True)
    opn = None
    if os.path.exists(os.path.join(dirpath, "open.json")):
        try:
            opn = load(os.path.join(dirpath, "open.json"), True)
        except (ValueError, OSError):
            opn = None
    sine = None
    if os.path.exists(os.path.join(dirpath, "sine.json")):
        try:
            sine = load(os.path.join(dirpath, "sine.json"), True)
        except (ValueError, OSError):
            sine = None
        if sine and sine.get("status") != "ok":
            sine = None
    with open(os.path.join(dirpath, "wall_seconds")) as f:
        wall = float(f.read())
    settings = {}
    with open(os.path.join(dirpath, "in.lmp")) as f:
        for line in f:
            m = re.match(r"#\s*vibrobed-setting:\s*(\S+)\s+(.*\S)\s*$", line)
            if m:
                try:
                    settings[m.group(1)] = float(m.group(2))
                except ValueError:
                    settings[m.group(1)] = m.group(2)
    V = round(settings["V"], 3)
    rec = {
        "name": os.path.basename(dirpath),
        "V": settings["V"],
        "amp_m": settings["amp"],
        "e_w": settings["e_w"],
        "N": dem["N"],
        "dem_zm_centre": dem["dem_zm_centre"],
        "dem_zm": dem["dem_zm"],
        "dem_zm_err": dem["dem_zm_err"],
        "dem_Tm": dem["dem_Tm"],
        "dem_Tm_err": dem["dem_Tm_err"],
        "dem_Tm_phase": dem["dem_Tm_phase"],
        "dem_Tm_phase_err": dem["dem_Tm_phase_err"],
        "dem_Tm_horizontal": dem.get("dem_Tm_horizontal"),
        "dem_Tm_horizontal_err": dem.get("dem_Tm_horizontal_err"),
        "zm": sol["zm"],
        "Tm": sol["Tm"],
        "eta0": sol["eta0"],
        "T0": sol["T0"],
        "zm_open": opn.get("zm") if opn else None,
        "Tm_open": opn.get("Tm") if opn else None,
        "open_cell": ("solved with --ztop auto (vibrobed %s)" % (vb_version(os.path.join(dirpath, "open_version.json"))
                                                                 or vb_version(os.path.join(dirpath, "version.json"))))
                     if opn else "skipped: the CLI refuses --ztop auto",
        "zm_sine_base": sine.get("zm") if sine else None,
        "Tm_sine_base": sine.get("Tm") if sine else None,
        "dem_vs_model_zm": dem["dem_zm"] / sol["zm"] - 1.0,
        "dem_vs_model_Tm": dem["dem_Tm"] / sol["Tm"] - 1.0,
        "plateau": dem["plateau"],
        "tau_int_s": dem["tau_int_s"],
        "drift": dem["drift"],
        "max_overlap": dem["overlaps"],
        "settings": {
            "d_m": settings["d"], "rho": settings["rho"], "R_m": settings["R"], "freq_Hz": settings["freq"],
            "amp_m": settings["amp"], "g": settings["g"], "e": settings["e"], "e_w": settings["e_w"],
            "e_b": settings["e_b"], "mu": settings["mu"], "lid_m": settings["H"],
            "contact": "pair_style granular hooke, damping mass_velocity (velocity-independent e), frictionless",
            "kn_N_per_m": settings["kn"], "gamma_pp_per_s": settings["gamma_pp"], "gamma_wall_per_s": settings["gamma_w"],
            "gamma_base_per_s": settings["gamma_b"], "contact_time_pp_s": settings["tc_pp"], "dt_s": settings["dt"],
            "steps_per_contact_pp": settings["tc_pp"] / settings["dt"], "T_ref": settings["T_ref"],
            "predicted_max_overlap_pp_base_wall": [settings["ov_pp_pred"], settings["ov_b_pred"], settings["ov_w_pred"]],
            "settle_s": settings["settle_steps"] * settings["dt"], "sample_s": settings["sample_steps"] * settings["dt"],
            "settle_steps": int(settings["settle_steps"]), "sample_steps": int(settings["sample_steps"]),
            "dump_interval_s": dem["frame_interval_s"], "frames": dem["frames"], "bin_width_d": dem["bin_width"],
            "init_seed": int(settings["seed"]), "init_V": ini.get("V"), "model_ztop": 50,
            "lammps": lammps_version(os.path.join(dirpath, "log.lmp")),
            "vibrobed": vb_version(os.path.join(dirpath, "version.json")),
            "lammps_loop_s": dem["lammps_loop_s"], "wall_s": wall,
            "steps_per_s": (dem["lammps_steps"] / dem["lammps_loop_s"]) if dem["lammps_loop_s"] > 0 else None,
        },
    }
    if V in TABLE1:
        rec.update(TABLE1[V])
    return rec, dem


def smoke(d):
    problems = []
    need = ["solve.json", "model_profile.csv", "init.json", "bed.data", "in.lmp", "input.json", "log.lmp", "bed.dump",
            "dem.json", "dem_profile.csv", "blocking.csv", "contacts.json", "wall_seconds"]
    for n in need:
        if not os.path.exists(os.path.join(d, n)) or os.path.getsize(os.path.join(d, n)) == 0:
            problems.append("stage output missing or empty: %s" % n)
    if problems:
        print("\n".join("validate-smoke: " + p for p in problems))
        return 1
    rec, dem = bed_record(d)
    con = load(os.path.join(d, "contacts.json"))
    sol = load(os.path.join(d, "solve.json"), True)
    if sol.get("status") != "ok":
        problems.append("the model did not solve: %s" % sol)
    if not dem["lammps_done"]:
        problems.append("LAMMPS did not reach the end of its input")
    M = load(os.path.join(d, "init.json"), True).get("M")
    if dem["N"] != M:
        problems.append("the dump has %s atoms, the data file %s" % (dem["N"], M))
    nums = [rec[k] for k in ("dem_zm_centre", "dem_zm", "dem_zm_err", "dem_Tm", "dem_Tm_err", "zm", "Tm")]
    if not finite(*nums):
        problems.append("a number is not finite: %s" % nums)
    else:
        if not (0.5 < rec["dem_zm"] / rec["zm"] < 2.0):
            problems.append("z_m* %.4g (DEM) is not within a factor 2 of the model's %.4g" % (rec["dem_zm"], rec["zm"]))
        if not (1.0 / 3.0 < rec["dem_Tm"] / rec["Tm"] < 3.0):
            problems.append("T_m* %.4g (DEM) is not within a factor 3 of the model's %.4g" % (rec["dem_Tm"], rec["Tm"]))
        if not (0 < rec["dem_zm_err"] < 0.5 * rec["dem_zm"] and 0 < rec["dem_Tm_err"] < 0.5 * rec["dem_Tm"]):
            problems.append("implausible statistical errors: %.3g, %.3g" % (rec["dem_zm_err"], rec["dem_Tm_err"]))
    ov = rec["max_overlap"].get("sample", {})
    if not ov or not all(finite(v) and v < 0.03 for v in ov.values()):
        problems.append("largest overlaps missing or above 3 %% of d: %s" % ov)
    if not con.get("ok"):
        problems.append("the contact check failed (restitution or overlap off; see contacts.json)")
    print("validate-smoke: N %d, z_m* DEM %.3f +- %.3f vs model %.3f; T_m* DEM %.3f +- %.3f vs model %.3f; "
          "largest overlap %.3g d; LAMMPS %.0f s"
          % (rec["N"], rec["dem_zm"], rec["dem_zm_err"], rec["zm"], rec["dem_Tm"], rec["dem_Tm_err"], rec["Tm"],
             max(ov.values()) if ov else float("nan"), rec["settings"]["wall_s"]))
    for p in problems:
        print("validate-smoke: FAILED: " + p)
    return 1 if problems else 0


def read_csv(path):
    """Header and rows of a CSV; '#' lines (the comments vibrobed profile writes above its header) skipped."""
    with open(path) as f:
        lines = [ln.strip() for ln in f if ln.strip() and not ln.startswith("#")]
    return lines[0].split(","), [ln.split(",") for ln in lines[1:]]


def ensure_gnuplot():
    if shutil.which("gnuplot"):
        return True
    if hasattr(os, "geteuid") and os.geteuid() == 0:
        env = dict(os.environ, DEBIAN_FRONTEND="noninteractive")
        subprocess.run(["apt-get", "update", "-q"], env=env)
        subprocess.run(["apt-get", "install", "-y", "-q", "gnuplot-nox"], env=env)
    return bool(shutil.which("gnuplot"))


def full(out, docs, wall_total, stiffness=None):
    recs, dems = [], {}
    for name in BEDS:
        r, dm = bed_record(os.path.join(out, name))
        recs.append(r)
        dems[name] = dm
    sens = None
    if os.path.isdir(os.path.join(out, SENS)):
        s, dm = bed_record(os.path.join(out, SENS))
        dems[SENS] = dm
        base = recs[1]
        sens = dict(s)
        sens["compared_with"] = base["name"]
        sens["dem_zm_change"] = s["dem_zm"] - base["dem_zm"]
        sens["dem_zm_change_err"] = math.hypot(s["dem_zm_err"], base["dem_zm_err"])
        sens["dem_Tm_change"] = s["dem_Tm"] - base["dem_Tm"]
        sens["dem_Tm_change_err"] = math.hypot(s["dem_Tm_err"], base["dem_Tm_err"])
        sens["model_zm_change"] = s["zm"] - base["zm"]
        sens["model_Tm_change"] = s["Tm"] - base["Tm"]
    stiff = None
    if stiffness:  # the V* = 0.740 bed again with another overlap_max: the stiffness's effect
        st, _ = bed_record(stiffness)
        ref = recs[0]
        stiff = {"name": st["name"], "kn_N_per_m": st["settings"]["kn_N_per_m"], "dt_s": st["settings"]["dt_s"],
                 "max_overlap": st["max_overlap"], "dem_zm": st["dem_zm"], "dem_zm_err": st["dem_zm_err"],
                 "dem_Tm": st["dem_Tm"], "dem_Tm_err": st["dem_Tm_err"], "wall_s": st["settings"]["wall_s"],
                 "compared_with": ref["name"], "ref_kn_N_per_m": ref["settings"]["kn_N_per_m"],
                 "zm_change": ref["dem_zm"] - st["dem_zm"], "zm_change_err": math.hypot(ref["dem_zm_err"], st["dem_zm_err"]),
                 "Tm_change": ref["dem_Tm"] - st["dem_Tm"], "Tm_change_err": math.hypot(ref["dem_Tm_err"], st["dem_Tm_err"])}
    report = {
        "what": "vibrobed's hydrodynamic model (Brey flux, Warr-Huntley input, Carnahan-Starling, z_top = 50) against "
                "soft-sphere DEM (LAMMPS) of the Table 1 beds of Martin, Huntley & Wildman, J. Fluid Mech. 535, "
                "325-345 (2005), and the paper's PEPT experiment",
        "generated": datetime.datetime.now().strftime("%Y-%m-%d %H:%M"),
        "definitions": {
            "dem_zm_centre": "mean particle-centre height above the mean base plane, in d",
            "dem_zm": "dem_zm_centre - 1/2: the model's z* (z* = 0 is a centre touching the base at its mean "
                      "position; vb_dem_init places centres at (z* + 1/2) d)",
            "dem_Tm": "eta-weighted mean of T* = <(v_z - <v_z>_bin)^2>/(g d), bins of 0.5 d, bin means over the sample",
            "dem_Tm_phase": "the same with the mean v_z removed per height bin and per eighth of the base cycle",
            "dem_Tm_horizontal": "<v_x^2 + v_y^2>/(2 g d), number-weighted: the model's T is isotropic, the bed's is not",
            "zm_sine_base, Tm_sine_base": "the model with the exact sinusoidal base (--input sine) instead of Warr-Huntley's "
                                          "triangle at equal mean-square velocity",
            "errors": "one standard error, block averaging (Flyvbjerg-Petersen) at the plateau; see table1_blocking.csv",
            "zm, Tm": "the model for the same bed: vibrobed solve --d 0.005 --Rdim 0.07 --freq 50 --amp A0 --ew E_W --ztop 50",
            "amp": "A0 = sqrt(2) V* sqrt(g d) / (2 pi f) (vb_amplitude_from_V), g = 9.81",
        },
        "beds": recs,
        "sensitivity_ew": sens,
        "stiffness_check": stiff,
        "wall_seconds_total": wall_total,
    }
    os.makedirs(docs, exist_ok=True)
    with open(os.path.join(docs, "table1_dem.json"), "w") as f:
        json.dump(report, f, indent=1)
        f.write("\n")
    # profiles: model (every 0.25) and DEM (bins) for every bed, long format
    with open(os.path.join(docs, "table1_profiles.csv"), "w") as f:
        f.write("bed,name,V,e_w,source,z,eta,eta_err,T,T_err,count\n")
        allb = BEDS + ([SENS] if sens else [])
        for k, name in enumerate(allb):
            r = recs[k] if k < len(recs) else sens
            hdr, rows = read_csv(os.path.join(out, name, "model_profile.csv"))
            for row in rows:
                z, eta, T = row[:3]  # vibrobed profile's further columns (kn_v, kn_r, mfp, SI) are not used here
                f.write("%d,%s,%.4g,%.4g,model,%s,%s,,%s,,\n" % (k, name, r["V"], r["e_w"], z, eta, T))
            hdr, rows = read_csv(os.path.join(out, name, "dem_profile.csv"))
            for row in rows:
                z, eta, eeta, T, eT, cnt = row[:6]
                f.write("%d,%s,%.4g,%.4g,dem,%s,%s,%s,%s,%s,%s\n" % (k, name, r["V"], r["e_w"], z, eta, eeta, T, eT, cnt))
    with open(os.path.join(docs, "table1_blocking.csv"), "w") as f:
        f.write("bed,name,quantity,block_s,block_frames,n_blocks,err,err_err,rel_err\n")
        for k, name in enumerate(BEDS + ([SENS] if sens else [])):
            dm = dems[name]
            for q, mean in (("zm", dm["dem_zm_centre"]), ("Tm", dm["dem_Tm"])):
                for t in dm["blocking"][q]:
                    f.write("%d,%s,%s,%.6g,%d,%d,%.6g,%.4g,%.6g\n" % (k, name, q, t["block_s"], t["block_frames"],
                                                                     t["n_blocks"], t["err"], t["err_err"], t["err"] / mean))
    # the summary against V* for the picture
    with open(os.path.join(out, "summary.csv"), "w") as f:
        f.write("V,dem_zm,dem_zm_err,dem_Tm,dem_Tm_err,zm,Tm,pept_zm,pept_Tm,paper_zm,paper_Tm,e_w\n")
        for r in recs + ([sens] if sens else []):
            f.write("%.4g,%.6g,%.4g,%.6g,%.4g,%.6g,%.6g,%s,%s,%s,%s,%.4g\n" % (
                r["V"], r["dem_zm"], r["dem_zm_err"], r["dem_Tm"], r["dem_Tm_err"], r["zm"], r["Tm"],
                r.get("pept_zm", ""), r.get("pept_Tm", ""), r.get("paper_zm", ""), r.get("paper_Tm", ""), r["e_w"]))
    print("%-14s %8s %16s %9s %7s %16s %9s %7s" % ("bed", "V*", "z_m* DEM", "model", "PEPT", "T_m* DEM", "model", "PEPT"))
    for r in recs + ([sens] if sens else []):
        print("%-14s %8.3f %8.4f+-%.4f %9.4f %7s %8.4f+-%.4f %9.4f %7s" % (
            r["name"], r["V"], r["dem_zm"], r["dem_zm_err"], r["zm"], r.get("pept_zm", ""), r["dem_Tm"],
            r["dem_Tm_err"], r["Tm"], r.get("pept_Tm", "")))
    if ensure_gnuplot():
        gp = os.path.join(os.path.dirname(os.path.abspath(__file__)), "table1_profiles.gp")
        p = subprocess.run(["gnuplot", "-e", "prof='%s'; summ='%s'; blk='%s'; outfile='%s'" % (
            os.path.join(docs, "table1_profiles.csv"), os.path.join(out, "summary.csv"),
            os.path.join(docs, "table1_blocking.csv"), os.path.join(docs, "table1_profiles.png")), gp],
            capture_output=True, text=True)
        if p.returncode != 0:
            print(p.stderr)
            return 1
        print("report: %s" % os.path.join(docs, "table1_profiles.png"))
    else:
        print("report: gnuplot is missing (apt-get install -y gnuplot-nox): no picture")
    return 0


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--smoke")
    ap.add_argument("--full")
    ap.add_argument("--docs", default="docs/validation")
    ap.add_argument("--wall-total", type=float, default=None)
    ap.add_argument("--stiffness", help="a bed dir run with another overlap_max (optional; see README)")
    a = ap.parse_args()
    if a.smoke:
        return smoke(a.smoke)
    if a.full:
        return full(a.full, a.docs, a.wall_total, a.stiffness)
    ap.error("give --smoke DIR or --full OUT")
    return 2


if __name__ == "__main__":
    sys.exit(main())
