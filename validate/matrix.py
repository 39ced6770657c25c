#!/usr/bin/env python3
"""The validation matrix: particle (DEM) runs of the beds of validate/matrix_beds.txt against the model with its
default and every closure it offers (validate/run.sh matrix runs LAMMPS and analyse.py first).

    validate/matrix.py --beds validate/matrix_beds.txt --runs build/validation/matrix --vb build/vibrobed
                       --docs docs/validation [--wall-total S] [--jobs K]

Writes DOCS/matrix.json, DOCS/matrix_profiles.csv and DOCS/matrix_profiles.png (gnuplot, validate/matrix.gp;
installed as gnuplot-nox if missing and root), and prints the markdown tables docs/validation.md quotes.
Python 3, standard library only.

The JSON: {"beds": [...], "numerical_checks": [...], "systematic": {...}, ...}. Each bed has name, tags, the
inputs (N, d, rho, Rdim, freq, amp, e, ew, eb, Hdim, elid; derived V, R, Gamma, N_max, N_over_capacity), cli
(the `vibrobed solve` line of the model's default numbers, the top the simulation has: open, or the lid),
dem_cli (the `vibrobed init --lammps-in` line of the simulation), dem {zm, zm_err, Tz, Tz_err, T3, T3_err,
Tx (horizontal), anisotropy (T_z/T_x) and its error, each *_err the statistical and systematic parts added
in quadrature, which are also given apart as *_err_stat and *_err_sys}, model {default: the default solve's
numbers, options: {"FLUX+WALL": numbers} for every --flux law and every --wall-loss law}, closest (the option
nearest the particles per quantity) and run (steps, wall time, spring, time step).

Systematic errors (the spring and time step): a numerical check line of matrix_beds.txt runs a bed again with a
stiffer spring (init --overlap half the matrix's; the time step is 1/50 of the contact time, so it halves
too). For each quantity q the relative systematic error is s_q = max(|q_check - q|, sigma) / q, sigma the
two runs' statistical errors combined (a difference smaller than its own error is not resolved, so sigma is
the most that can be excluded), the largest over the checks. Every bed's error is then
sqrt(stat^2 + (s_q q)^2): every bed is run at the same largest overlap at its own design speeds, so the
spring's relative effect is carried over.
"""
import argparse
import json
import math
import os
import re
import shutil
import subprocess
import sys

from closures import choices  # validate/closures.py: the laws from solve --help

FIELDS = ["name", "tags", "N", "d", "Rdim", "freq", "amp", "e", "ew", "eb", "Hdim", "settle", "sample",
          "overlap", "check_of"]
RHO = 2500.0


def read_beds(path):
    beds = []
    for line in open(path):
        w = line.split()
        if not w or w[0].startswith("#"):
            continue
        if len(w) not in (len(FIELDS), len(FIELDS) + 1):
            sys.exit("matrix: %s: %d fields, expected %d or %d: %s" % (path, len(w), len(FIELDS), len(FIELDS) + 1,
                                                                     line.strip()))
        b = dict(zip(FIELDS, w))
        b["seed"] = int(w[len(FIELDS)]) if len(w) > len(FIELDS) else 1
        b["tags"] = b["tags"].split(",")
        for k in ("d", "Rdim", "freq", "amp", "e", "ew", "eb", "settle", "sample", "overlap"):
            b[k] = float(b[k])
        b["N"] = int(b["N"])
        b["Hdim"] = None if b["Hdim"] == "-" else float(b["Hdim"])
        b["check_of"] = None if b["check_of"] == "-" else b["check_of"]
        beds.append(b)
    return beds


def fmt(x):
    return "%.10g" % x


def model_args(b):
    a = ["--N", str(b["N"]), "--d", fmt(b["d"]), "--Rdim", fmt(b["Rdim"]), "--freq", fmt(b["freq"]),
         "--amp", fmt(b["amp"]), "--e", fmt(b["e"]), "--ew", fmt(b["ew"]), "--eb", fmt(b["eb"])]
    if b["Hdim"] is not None:
        a += ["--Hdim", fmt(b["Hdim"])]
    return a


def run_json(cmd):
    r = subprocess.run(cmd, capture_output=True, text=True)
    out = (r.stdout if r.stdout.strip() else r.stderr).strip().splitlines()
    for line in out:
        if line.startswith("{"):
            try:
                return json.loads(line)
            except ValueError:
                pass
    return {"status": "unparsable", "error": (r.stdout + r.stderr)[:300]}


def capacity(vb, b):
    """The model's capacity N_max for this bed: a solve at a huge N refuses with N_max; if that is only an upper
    bound (the densest base the model allows), a solve just below the bound finds the fold."""
    args = model_args(dict(b, N=10 ** 9))
    r = run_json([vb, "solve", "--bulk"] + args)
    if r.get("N_max") is None:
        return None, None
    nmax, kind = r["N_max"], r.get("N_max_kind")
    if kind == "bound":
        r2 = run_json([vb, "solve", "--bulk"] + model_args(dict(b, N=int(0.999 * nmax))))
        if r2.get("status") == "too_dense" and r2.get("N_max_kind") == "fold":
            nmax, kind = r2["N_max"], "fold"
    return nmax, kind


KEEP = ("status", "zm", "Tm", "eta0", "T0", "warnings", "top_weight", "lid_loss", "kn_v_zm", "kn_r_zm",
        "collisionless_share", "z_kn", "eta_max", "N_max", "N_max_kind", "ztop", "lid")


def solve(vb, b, extra=()):
    r = run_json([vb, "solve", "--bulk"] + model_args(b) + list(extra))
    out = {k: r[k] for k in KEEP if k in r}
    if r.get("status") != "ok":
        out["error"] = r.get("error", "")[:200]
    return out


def quad(*xs):
    return math.sqrt(sum(x * x for x in xs))


def read_csv(path):
    with open(path) as f:
        return read_csv_text(f.read())


def ensure_gnuplot():
    if shutil.which("gnuplot"):
        return True
    if hasattr(os, "geteuid") and os.geteuid() == 0 and shutil.which("apt-get"):
        env = dict(os.environ, DEBIAN_FRONTEND="noninteractive")
        subprocess.run(["apt-get", "install", "-y", "-q", "gnuplot-nox"], env=env, stdout=subprocess.DEVNULL)
    return bool(shutil.which("gnuplot"))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--beds", default="validate/matrix_beds.txt")
    ap.add_argument("--runs", default="build/validation/matrix")
    ap.add_argument("--vb", default="build/vibrobed")
    ap.add_argument("--docs", default="docs/validation")
    ap.add_argument("--wall-total", type=float)
    ap.add_argument("--jobs", type=int)
    a = ap.parse_args()
    vb = a.vb
    beds = read_beds(a.beds)
    fluxes, walls = choices("flux", vb), choices("wall-loss", vb)
    version = run_json([vb, "--version"]).get("version")

    dem, not_run = {}, []
    for b in list(beds):
        d = os.path.join(a.runs, b["name"])
        if not os.path.exists(os.path.join(d, "dem.json")):
            print("matrix: %s has no analysed run (%s/dem.json): left out" % (b["name"], d))
            not_run.append(b["name"])
            beds.remove(b)
            continue
        j = json.load(open(os.path.join(d, "dem.json")))
        init = json.loads(open(os.path.join(d, "init.json")).readline())
        try:
            wall = float(open(os.path.join(d, "wall_seconds")).read())
        except (OSError, ValueError):
            wall = None
        dem[b["name"]] = (j, init, wall)

    def q(j):
        return {"zm": (j["dem_zm"], j["dem_zm_err"]), "Tz": (j["dem_Tm"], j["dem_Tm_err"]),
                "T3": (j["dem_T3"], j["dem_T3_err"]), "Tx": (j["dem_Tm_horizontal"], j["dem_Tm_horizontal_err"]),
                "anisotropy": (j["dem_anisotropy"], j["dem_anisotropy_err"])}

    # repeats (another seed, the same spring) and spring checks (a stiffer spring) of a bed: its runs in groups
    QS = ("zm", "Tz", "T3", "Tx", "anisotropy")

    def group(names):
        """Mean of the runs' values; error: the quoted errors combined, or the runs' scatter if larger."""
        out = {}
        for k in QS:
            vals = [q(dem[n][0])[k] for n in names]
            n = len(vals)
            mean = sum(v for v, _ in vals) / n
            err = quad(*[e for _, e in vals]) / n
            scatter = None
            if n > 1:
                sd = math.sqrt(sum((v - mean) ** 2 for v, _ in vals) / (n - 1))
                scatter = sd / math.sqrt(n)
                err = max(err, scatter)
            out[k] = (mean, err, scatter)
        return out

    checks, repeats, srel, groups = [], [], {k: 0.0 for k in QS}, {}
    for base in beds:
        if base["check_of"]:
            continue
        kids = [b for b in beds if b["check_of"] == base["name"]]
        if not kids:
            continue
        soft = [base["name"]] + [b["name"] for b in kids if b["overlap"] == base["overlap"]]
        stiff = [b["name"] for b in kids if b["overlap"] < base["overlap"]]
        gs = group(soft)
        if len(soft) > 1:
            groups[base["name"]] = (gs, soft)
            r = {"bed": base["name"], "runs": soft, "seeds": [next(b["seed"] for b in beds if b["name"] == n) for n in soft],
                 "values": {}}
            for k in QS:
                v = [q(dem[n][0])[k] for n in soft]
                r["values"][k] = {"runs": [x for x, _ in v], "errs": [e for _, e in v], "mean": gs[k][0],
                                  "err": gs[k][1], "scatter_err": gs[k][2]}
                if len(v) == 2:
                    r["values"][k]["diff_in_errors"] = abs(v[1][0] - v[0][0]) / quad(v[0][1], v[1][1])
            repeats.append(r)
        if not stiff:
            continue
        gk = group(stiff)
        ib, ic = dem[base["name"]][1], dem[stiff[0]][1]
        c = {"name": ",".join(stiff), "check_of": base["name"], "runs_base": soft, "runs_check": stiff,
             "overlap": next(b["overlap"] for b in kids if b["name"] == stiff[0]), "overlap_base": base["overlap"],
             "kn": ic["lammps"]["kn"], "kn_base": ib["lammps"]["kn"], "dt": ic["lammps"]["dt"],
             "dt_base": ib["lammps"]["dt"], "wall_s": [dem[n][2] for n in stiff],
             "largest_overlaps": dem[stiff[0]][0].get("overlaps", {}).get("sample"),
             "largest_overlaps_base": dem[base["name"]][0].get("overlaps", {}).get("sample"), "values": {}}
        for k in QS:
            vb_, eb_, _ = gs[k]
            vc, ec, _ = gk[k]
            diff, sig = vc - vb_, quad(eb_, ec)
            rel = max(abs(diff), sig) / abs(vb_)
            c["values"][k] = {"check": vc, "check_err": ec, "base": vb_, "base_err": eb_, "diff": diff,
                              "diff_err": sig, "rel_sys": rel}
            srel[k] = max(srel[k], rel)
        checks.append(c)

    out_beds, prof_rows = [], []
    for b in beds:
        if b["check_of"]:
            continue
        j, init, wall = dem[b["name"]]
        L = init["lammps"]
        margs = model_args(b)
        default = solve(vb, b)
        options = {}
        for fl in fluxes:
            for wl in walls:
                options["%s+%s" % (fl, wl)] = solve(vb, b, ["--flux", fl, "--wall-loss", wl])
        nmax, kind = capacity(vb, b)
        ph = init.get("physical", {})
        qd = q(j)
        if b["name"] in groups:  # repeated with other seeds: the mean of the runs
            qd = {k: (v[0], v[1]) for k, v in groups[b["name"]][0].items()}
        demo = {}
        for k in ("zm", "Tz", "T3", "Tx", "anisotropy"):
            v, e = qd[k]
            sysv = srel[k] * abs(v)
            demo[k] = v
            demo[k + "_err"] = quad(e, sysv)
            demo[k + "_err_stat"] = e
            demo[k + "_err_sys"] = sysv
        demo["plateau"] = j.get("plateau")
        demo["frames"] = j.get("frames")
        demo["runs"] = groups[b["name"]][1] if b["name"] in groups else [b["name"]]
        demo["drift"] = j.get("drift")
        demo["largest_overlaps"] = j.get("overlaps")
        # closest option per quantity (the model's T* is isotropic; Tz is the paper's comparison)
        closest = {}
        for k, mk in (("zm", "zm"), ("Tz", "Tm"), ("T3", "Tm")):
            best = None
            for name, o in list(options.items()):
                if o.get("status") != "ok":
                    continue
                dev = o[mk] / demo[k] - 1.0
                if best is None or abs(dev) < abs(best[1]):
                    best = (name, dev)
            if best:
                closest[k] = {"option": best[0], "rel_diff": best[1]}
        # both at once, by the yardsticks of 3 % in z_m* and 5 % in the (isotropic) temperature
        best = None
        for name, o in options.items():
            if o.get("status") != "ok":
                continue
            dz, dt = o["zm"] / demo["zm"] - 1.0, o["Tm"] / demo["T3"] - 1.0
            score = max(abs(dz) / 0.03, abs(dt) / 0.05)
            if best is None or score < best[0]:
                best = (score, name, dz, dt)
        if best:
            closest["zm_and_T3"] = {"option": best[1], "zm_rel_diff": best[2], "T3_rel_diff": best[3],
                                    "score": best[0]}
        dflt = {}
        if default.get("status") == "ok":
            dflt = {"zm": default["zm"] / demo["zm"] - 1.0, "Tz": default["Tm"] / demo["Tz"] - 1.0,
                    "T3": default["Tm"] / demo["T3"] - 1.0}
        entry = {
            "name": b["name"], "tags": b["tags"],
            "N": b["N"], "d": b["d"], "rho": RHO, "Rdim": b["Rdim"], "freq": b["freq"], "amp": b["amp"],
            "e": b["e"], "ew": b["ew"], "eb": b["eb"], "Hdim": b["Hdim"], "elid": b["ew"] if b["Hdim"] else None,
            "V": init.get("V"), "R": b["Rdim"] / b["d"], "Gamma": ph.get("Gamma"),
            "N_max": nmax, "N_max_kind": kind, "N_over_capacity": (b["N"] / nmax) if nmax else None,
            "cli": "vibrobed solve " + " ".join(margs),
            "dem_cli": "vibrobed init " + " ".join(margs) + " --rho %g --seed 1 --out bed.data --lammps-in in.lmp "
                       "--settle %g --sample %g --overlap %g" % (RHO, b["settle"], b["sample"], b["overlap"]),
            "dem": demo,
            "model": {"default": default, "options": options},
            "default_vs_dem": dflt,
            "closest": closest,
            "run": {"settle_s": b["settle"], "sample_s": b["sample"], "steps": L["settle_steps"] + L["sample_steps"],
                    "dt_s": L["dt"], "kn_N_m": L["kn"], "overlap": b["overlap"], "wall_s": wall,
                    "est_wall_s_one_core": L.get("est_wall_s_one_core")},
        }
        out_beds.append(entry)
        # profiles: the DEM's (T_z, T_x, T3) and the model's default
        bi = len(out_beds) - 1
        for r in read_csv(os.path.join(a.runs, b["name"], "dem_profile.csv")):
            n = int(r["count"])
            if n < 20:
                continue
            T, Th = float(r["T"]), float(r["T_horizontal"])
            prof_rows.append((bi, b["name"], "dem", float(r["z"]), float(r["eta"]), float(r["eta_err"]), T,
                              float(r["T_err"]) if r["T_err"] != "nan" else float("nan"), (T + 2 * Th) / 3.0))
        p = subprocess.run([vb, "profile"] + margs + ["--dz", "0.25"], capture_output=True, text=True)
        for r in read_csv_text(p.stdout):
            prof_rows.append((bi, b["name"], "model", float(r["z"]), float(r["eta"]), float("nan"), float(r["T"]),
                              float("nan"), float(r["T"])))

    # the response to the side wall: pairs of beds that differ only in e_w
    pairs = []
    same = ("N", "d", "Rdim", "freq", "amp", "e", "eb", "Hdim")
    for i, b1 in enumerate(out_beds):
        for b2 in out_beds[i + 1:]:
            if all(b1[k] == b2[k] for k in same) and b1["ew"] != b2["ew"]:
                lo, hi = (b1, b2) if b1["ew"] < b2["ew"] else (b2, b1)
                p = {"beds": [lo["name"], hi["name"]], "ew": [lo["ew"], hi["ew"]], "dem": {}, "model": {}}
                for k in ("zm", "Tz", "T3"):
                    p["dem"][k] = hi["dem"][k] - lo["dem"][k]
                    p["dem"][k + "_err"] = quad(hi["dem"][k + "_err_stat"], lo["dem"][k + "_err_stat"])
                for n in lo["model"]["options"]:
                    ol, oh = lo["model"]["options"][n], hi["model"]["options"][n]
                    if ol.get("status") == "ok" and oh.get("status") == "ok":
                        p["model"][n] = {"zm": oh["zm"] - ol["zm"], "Tm": oh["Tm"] - ol["Tm"],
                                         "zm_over_dem": (oh["zm"] - ol["zm"]) / p["dem"]["zm"],
                                         "Tm_over_dem_Tz": (oh["Tm"] - ol["Tm"]) / p["dem"]["Tz"],
                                         "Tm_over_dem_T3": (oh["Tm"] - ol["Tm"]) / p["dem"]["T3"]}
                pairs.append(p)

    res = {
        "what": "vibrobed against soft-sphere DEM (LAMMPS) of beds beyond the paper's Table 1 (validate/run.sh matrix); "
                "z* from a centre touching the mean base plane, T* = T/(g d); Tz the vertical temperature, T3 the "
                "isotropic (T_x + T_y + T_z)/3, Tx the horizontal (T_x + T_y)/2, anisotropy T_z/T_x; errors one "
                "standard error (block averaging) and the systematic part of the spring and time step in quadrature "
                "(*_err_stat, *_err_sys apart); model: the default and every --flux and --wall-loss law "
                "(FLUX+WALL), with the top the simulation has; default_vs_dem and closest.rel_diff: model/DEM - 1",
        "vibrobed": version,
        "machine": "2-core AMD EPYC virtual machine shared with other work, gcc 12.2, Debian's LAMMPS 20220106, "
                   "one LAMMPS process per bed at nice 19, %s at a time" % (a.jobs or "2"),
        "wall_total_s": a.wall_total,
        "systematic": {"rel": srel, "how": "s_q = max(|q_check - q|, sigma)/q over the numerical checks, applied "
                       "to every bed as sqrt(stat^2 + (s_q q)^2)"},
        "numerical_checks": checks,
        "repeats": repeats,
        "ew_response": pairs,
        "not_run": not_run,
        "flux_laws": fluxes, "wall_loss_laws": walls,
        "beds": out_beds,
    }
    os.makedirs(a.docs, exist_ok=True)
    jpath = os.path.join(a.docs, "matrix.json")
    with open(jpath, "w") as f:
        json.dump(res, f, indent=1)
        f.write("\n")
    cpath = os.path.join(a.docs, "matrix_profiles.csv")
    with open(cpath, "w") as f:
        f.write("bed,name,source,z,eta,eta_err,Tz,Tz_err,T3\n")
        for r in prof_rows:
            f.write("%d,%s,%s,%.6g,%.6g,%.4g,%.6g,%.4g,%.6g\n" % r)
    print_tables(res)
    if ensure_gnuplot():
        png = os.path.join(a.docs, "matrix_profiles.png")
        tfile = os.path.join(a.runs, "matrix_titles.gp")
        with open(tfile, "w") as f:
            f.write("array TT[%d] = [%s]\n" % (len(out_beds), ", ".join(
                "'%s: %s, V* %.2f, N %d%s'" % (b["name"], ", ".join(b["tags"]), b["V"], b["N"],
                                               "" if b["Hdim"] is None else ", lid") for b in out_beds)))
            # each panel up to 3.5 z_m* (the DEM's) or the lid; its ranges from the data shown
            xm = [b["Hdim"] / b["d"] - 0.5 if b["Hdim"] else 3.5 * b["dem"]["zm"] + 3 for b in out_beds]
            ym = [0.0] * len(out_beds)
            tm = [0.0] * len(out_beds)
            for r in prof_rows:
                if r[3] <= xm[r[0]]:
                    ym[r[0]] = max(ym[r[0]], r[4] + (r[5] if r[5] == r[5] else 0.0))
                    tm[r[0]] = max(tm[r[0]], r[6])
            for name, arr in (("XM", xm), ("YM", [1.1 * y for y in ym]), ("TM", [1.1 * t for t in tm])):
                f.write("array %s[%d] = [%s]\n" % (name, len(out_beds), ", ".join("%.4g" % x for x in arr)))
        gp = os.path.join(os.path.dirname(os.path.abspath(__file__)), "matrix.gp")
        r = subprocess.run(["gnuplot", "-e", "prof='%s'; outfile='%s'; nb=%d; tfile='%s'" % (cpath, png, len(out_beds),
                                                                                           tfile), gp],
                           capture_output=True, text=True)
        if r.returncode:
            print("matrix: gnuplot failed: %s" % r.stderr[:500])
        else:
            print("wrote %s" % png)
    else:
        print("matrix: gnuplot is missing (apt-get install -y gnuplot-nox): no picture")
    print("wrote %s, %s" % (jpath, cpath))
    return 0


def read_csv_text(text):
    rows, hdr = [], None
    for line in text.splitlines():
        if line.startswith("#") or not line.strip():
            continue
        if hdr is None:
            hdr = line.strip().split(",")
            continue
        rows.append(dict(zip(hdr, line.strip().split(","))))
    return rows


def pct(x):
    return "%+.1f %%" % (100 * x)


def print_tables(res):
    print("| bed | tags | N | d [mm] | R* | V* | e, e_w | top | z_m* DEM | model | T_z* DEM | T* (iso) DEM | model T* | T_z/T_x |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for b in res["beds"]:
        m, dm = b["model"]["default"], b["dem"]
        top = "open" if b["Hdim"] is None else "lid %g mm (%.0f %%)" % (1000 * b["Hdim"], 100 * (m.get("top_weight") or 0))
        w = m.get("warnings") or []
        print("| %s | %s | %d | %g | %g | %.2f | %g, %g | %s | %.3f ± %.3f | %.3f (%s) | %.3f ± %.3f | %.3f ± %.3f | %.3f (%s%s) | %.2f |" % (
            b["name"], ", ".join(b["tags"]), b["N"], 1000 * b["d"], b["R"], b["V"], b["e"], b["ew"], top,
            dm["zm"], dm["zm_err"], m.get("zm", float("nan")), pct(b["default_vs_dem"].get("zm", float("nan"))),
            dm["Tz"], dm["Tz_err"], dm["T3"], dm["T3_err"], m.get("Tm", float("nan")),
            pct(b["default_vs_dem"].get("T3", float("nan"))), "; " + ",".join(w) if w else "", dm["anisotropy"]))
    print()
    print("| bed | closest z_m* | closest T_z* | closest T* (iso) | closest in both z_m* and T* (iso) |")
    print("|---|---|---|---|---|")
    for b in res["beds"]:
        c = b["closest"]
        both = c.get("zm_and_T3")
        print("| %s | %s | %s |" % (b["name"], " | ".join("%s (%s)" % (c[k]["option"], pct(c[k]["rel_diff"])) if k in c else "-"
                                                          for k in ("zm", "Tz", "T3")),
                                    "%s (%s, %s)" % (both["option"], pct(both["zm_rel_diff"]), pct(both["T3_rel_diff"]))
                                    if both else "-"))
    print()
    print("systematic (relative): " + ", ".join("%s %.2f %%" % (k, 100 * v) for k, v in res["systematic"]["rel"].items()))
    for r in res.get("repeats", []):
        print("repeats of %s (%s): %s" % (r["bed"], ", ".join(r["runs"]), ", ".join(
            "%s %s" % (k, " / ".join("%.4f ± %.4f" % (x, e) for x, e in zip(v["runs"], v["errs"]))) for k, v in r["values"].items())))
    for c in res["numerical_checks"]:
        print("check %s of %s (overlap %g vs %g; k %g vs %g N/m; dt %.3g vs %.3g s): %s" % (
            c["name"], c["check_of"], c["overlap"], c["overlap_base"], c["kn"], c["kn_base"], c["dt"], c["dt_base"],
            ", ".join("%s %+.4f ± %.4f" % (k, v["diff"], v["diff_err"]) for k, v in c["values"].items())))
    for p in res.get("ew_response", []):
        print("e_w response %s -> %s: DEM z_m* %+.3f ± %.3f, T_z* %+.3f ± %.3f; model/DEM for z_m*: %s" % (
            p["beds"][0], p["beds"][1], p["dem"]["zm"], p["dem"]["zm_err"], p["dem"]["Tz"], p["dem"]["Tz_err"],
            ", ".join("%s %.2f" % (n, v["zm_over_dem"]) for n, v in p["model"].items())))
    # overall: each option's largest deviation over the hydrodynamic beds
    hyd = [b for b in res["beds"] if "knudsen" not in (b["model"]["default"].get("warnings") or [])]
    print()
    print("| option | worst z_m* | worst T_z* | worst T* (iso) | z_m* within 3 % | T* (iso) within 5 % | beds solved |")
    print("|---|---|---|---|---|---|---|")
    names = list(res["beds"][0]["model"]["options"]) if res["beds"] else []
    for n in names:
        dz, dtz, dt3, ok = [], [], [], 0
        for b in hyd:
            o = b["model"]["options"][n]
            if o.get("status") != "ok":
                continue
            ok += 1
            dz.append(abs(o["zm"] / b["dem"]["zm"] - 1))
            dtz.append(abs(o["Tm"] / b["dem"]["Tz"] - 1))
            dt3.append(abs(o["Tm"] / b["dem"]["T3"] - 1))
        if ok:
            print("| %s | %.1f %% | %.1f %% | %.1f %% | %d | %d | %d of %d |" % (
                n, 100 * max(dz), 100 * max(dtz), 100 * max(dt3), sum(x <= 0.03 for x in dz),
                sum(x <= 0.05 for x in dt3), ok, len(hyd)))


if __name__ == "__main__":
    sys.exit(main())
