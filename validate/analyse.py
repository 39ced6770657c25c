#!/usr/bin/env python3
"""Analyse a LAMMPS dump of a vibrofluidized bed (the input from cli/lammps.c).

    validate/analyse.py --input in.lmp --dump bed.dump [--log log.lmp] [--bin 0.5] [--json out.json]
                        [--profile out.csv] [--blocking out.csv] [--label NAME]

Python 3, standard library only. What it computes (z* = z/d - 1/2, see below):

* z_m: the mean particle-centre height above the MEAN base plane, in d, per frame, then over frames:
  dem_zm_centre. The model's z* = 0 is where a centre touching the base sits (the library's DEM initializer
  puts a centre at (z* + 1/2) d, and the model's eta(z*) counts centres), so the model's z_m* compares with
  dem_zm = dem_zm_centre - 1/2. The base oscillates by +-A0 about the mean plane; z is not measured from the
  instantaneous base.
* T_m*: the eta-weighted mean of T*(z) = <(v_z - <v_z>_bin)^2>/(g d): frames are binned by centre height
  (width --bin, in d), each bin's mean v_z over the whole sample is subtracted, and the squared deviations are
  averaged over all particles of all frames, i.e. sum_bins n_b T_b / sum_bins n_b (the number in a bin is
  its eta; a bin's variance has the n/(n-1) correction). Also dem_Tm_phase: the same with the mean taken per
  height bin AND per eighth of the base cycle (removes the bed's coherent breathing at 50 Hz; a diagnostic).
* Errors: block averaging (Flyvbjerg & Petersen 1989) of the per-frame series of z_m and of T_m's per-frame
  mean square: blocks of 2^k frames, error sqrt(var(block means)/(n_blocks - 1)). The table of error against
  block length is printed and written (--blocking). The plateau starts at the first level (of those with at
  least 16 blocks) that agrees with every longer level within one combined standard error (an estimate's
  own error is err/sqrt(2 (n_blocks - 1))); the quoted error is the largest estimate on the plateau. If there
  is none, the largest estimate with at least 8 blocks is quoted and "plateau": false says the run was too
  short. A drift check compares the means of the first and second halves of the sample.
* dem_Tm_horizontal: <v_x^2 + v_y^2>/(2 g d), number-weighted (the model's temperature is isotropic; in the
  bed energy enters vertically, so the horizontal temperature is lower: a diagnostic of anisotropy).
* dem_T3: the isotropic temperature (T_x + T_y + T_z)/3 = (T_m* + 2 dem_Tm_horizontal)/3, per frame, then block
  averaged like the others (dem_T3_err); dem_anisotropy = T_m*/dem_Tm_horizontal, i.e. T_z/T_x (its error from
  the two errors, added in quadrature).
* Profiles: eta(z*) = <count in bin>/(6 R*^2 dz*) (the model's N = 6 R*^2 integral eta dz*) and T*(z*), with
  errors from 16 contiguous blocks of frames.
"""
import argparse
from array import array
import json
import math
import re
import sys


def read_settings(path):
    """The '# vibrobed-setting: key value' lines of the generated input."""
    s = {}
    with open(path) as f:
        for line in f:
            m = re.match(r"#\s*vibrobed-setting:\s*(\S+)\s+(.*\S)\s*$", line)
            if m:
                k, v = m.group(1), m.group(2)
                try:
                    s[k] = float(v)
                except ValueError:
                    s[k] = v
    for k in ("d", "g", "R", "dt", "freq"):
        if k not in s:
            sys.exit("analyse.py: %s has no vibrobed-setting for %s (not an input from cli/lammps.c?)" % (path, k))
    return s


def read_checks(path):
    """vibrobed-check lines of a LAMMPS log: atoms and the largest overlaps per phase; and LAMMPS's loop times."""
    out = {"overlaps": {}, "loop_seconds": [], "steps": [], "done": False}
    if not path:
        return out
    try:
        f = open(path)
    except OSError:
        return out
    with f:
        for line in f:
            if line.startswith("vibrobed-check:"):
                w = line.split()
                if len(w) > 2 and w[1] in ("settle", "sample"):
                    vals = {}
                    for i in range(2, len(w) - 1):
                        if w[i].startswith("max_overlap_"):
                            try:
                                vals[w[i][len("max_overlap_"):]] = float(w[i + 1])
                            except ValueError:
                                pass
                    out["overlaps"][w[1]] = vals
                elif len(w) > 2 and w[1] == "atoms":
                    out["atoms"] = int(float(w[2]))
                elif len(w) > 1 and w[1] == "done":
                    out["done"] = True
            m = re.match(r"Loop time of (\S+) on \d+ procs for (\d+) steps", line)
            if m:
                out["loop_seconds"].append(float(m.group(1)))
                out["steps"].append(int(m.group(2)))
    return out


def frames(path):
    """Yield (timestep, cols, rows) per dump frame; rows are lists of strings."""
    with open(path) as f:
        while True:
            line = f.readline()
            if not line:
                return
            if not line.startswith("ITEM: TIMESTEP"):
                continue
            step = int(f.readline())
            f.readline()  # ITEM: NUMBER OF ATOMS
            n = int(f.readline())
            f.readline()  # ITEM: BOX BOUNDS
            for _ in range(3):
                f.readline()
            hdr = f.readline().split()[2:]  # ITEM: ATOMS id x y z vx vy vz
            rows = [f.readline().split() for _ in range(n)]
            if rows and len(rows[-1]) < len(hdr):
                return  # a frame cut short (a run still writing)
            yield step, hdr, rows


def blocking(series):
    """Flyvbjerg-Petersen: [(block_len_frames, n_blocks, err, err_of_err)], mean, variance."""
    x = list(series)
    n0 = len(x)
    mean = sum(x) / n0
    var = sum((a - mean) ** 2 for a in x) / max(n0 - 1, 1)
    out = []
    b = 1
    while len(x) >= 4:
        n = len(x)
        m = sum(x) / n
        v = sum((a - m) ** 2 for a in x) / (n - 1)
        err = math.sqrt(v / n)
        out.append((b, n, err, err / math.sqrt(2.0 * (n - 1))))
        x = [0.5 * (x[2 * i] + x[2 * i + 1]) for i in range(n // 2)]
        b *= 2
    return out, mean, var


def plateau(table):
    """The quoted error from a blocking table: (err, block_frames where the plateau starts, found).

    Only levels with at least 16 blocks count. The plateau starts at the first level k whose estimate agrees
    with every later level's within one combined standard error (|err_j - err_k| <= sqrt(s_j^2 + s_k^2));
    the quoted error is the largest estimate from k on (conservative: the estimates scatter by s ~ err /
    sqrt(2 (n - 1))). No such level: the largest estimate with at least 8 blocks, and found = False."""
    lv = [t for t in table if t[1] >= 16]
    for i, (b, n, err, serr) in enumerate(lv):
        if all(abs(t[2] - err) <= math.hypot(t[3], serr) for t in lv[i + 1:]) and i < len(lv) - 1:
            return max(t[2] for t in lv[i:]), b, True
    cands = [t for t in table if t[1] >= 8] or table
    best = max(cands, key=lambda t: t[2])
    return best[2], best[0], False


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--input", required=True, help="the LAMMPS input (for its vibrobed-setting lines)")
    ap.add_argument("--dump", required=True)
    ap.add_argument("--log", help="the LAMMPS log (overlap checks, run time)")
    ap.add_argument("--bin", type=float, default=0.5, help="height bin width in d (default 0.5)")
    ap.add_argument("--json", help="write the results here")
    ap.add_argument("--profile", help="write the profiles here (CSV)")
    ap.add_argument("--blocking", help="write the block-size tables here (CSV)")
    ap.add_argument("--label", default="", help="a name for the bed in the outputs")
    ap.add_argument("--skip", type=float, default=0.0, help="discard dump frames before this time [s]")
    a = ap.parse_args()

    s = read_settings(a.input)
    d, g, R, dt, freq = s["d"], s["g"], s["R"], s["dt"], s["freq"]
    Rs = R / d
    w = a.bin
    zlo = -0.5  # z* of a centre at the mean base plane (no centre gets there: the base dips only by A0 < d/2)
    nbins = 400
    nph = 8
    gd = g * d
    omega = 2.0 * math.pi * freq

    # per frame: z_m, per-bin counts, sums of v_z and v_z^2; the base phase of the frame
    zms, times, phases = [], [], []
    fn, f1, f2, fh = [], [], [], []
    natoms = None
    for step, hdr, rows in frames(a.dump):
        t = step * dt
        if t < a.skip:
            continue
        iz, ivz, ivx, ivy = hdr.index("z"), hdr.index("vz"), hdr.index("vx"), hdr.index("vy")
        if natoms is None:
            natoms = len(rows)
        elif len(rows) != natoms:
            sys.exit("analyse.py: the number of atoms changed between frames (%d, %d)" % (natoms, len(rows)))
        cnt = array("l", [0]) * nbins  # compact per-frame storage (a long run has thousands of frames)
        s1 = array("d", [0.0]) * nbins
        s2 = array("d", [0.0]) * nbins
        sh = array("d", [0.0]) * nbins
        zsum = 0.0
        for r in rows:
            zc = float(r[iz]) / d  # centre height above the mean base plane, in d
            vz = float(r[ivz])
            zsum += zc
            b = int((zc - 0.5 - zlo) / w)
            if b < 0:
                b = 0
            if b >= nbins:
                b = nbins - 1
            cnt[b] += 1
            s1[b] += vz
            s2[b] += vz * vz
            vx, vy = float(r[ivx]), float(r[ivy])
            sh[b] += 0.5 * (vx * vx + vy * vy)
        zms.append(zsum / len(rows))
        times.append(t)
        # LAMMPS's base: -A0 cos(omega t); phase in [0, 1)
        phases.append(int(((omega * t) / (2.0 * math.pi) % 1.0) * nph) % nph)
        fn.append(cnt)
        f1.append(s1)
        f2.append(s2)
        fh.append(sh)
    nf = len(zms)
    if nf < 8:
        sys.exit("analyse.py: only %d frames in %s (need 8 or more)" % (nf, a.dump))

    # bin means of v_z over the whole sample, and per (phase, bin)
    N = [0] * nbins
    S1 = [0.0] * nbins
    S2 = [0.0] * nbins
    NP = [[0] * nbins for _ in range(nph)]
    SP = [[0.0] * nbins for _ in range(nph)]
    for k in range(nf):
        p = phases[k]
        for b in range(nbins):
            c = fn[k][b]
            if c:
                N[b] += c
                S1[b] += f1[k][b]
                S2[b] += f2[k][b]
                NP[p][b] += c
                SP[p][b] += f1[k][b]
    mean_b = [S1[b] / N[b] if N[b] else 0.0 for b in range(nbins)]
    mean_pb = [[SP[p][b] / NP[p][b] if NP[p][b] else 0.0 for b in range(nbins)] for p in range(nph)]
    # the n/(n-1) correction of each bin's variance (one mean per bin estimated; per (phase, bin) for Tm_phase)
    corr = [N[b] / (N[b] - 1.0) if N[b] > 1 else 1.0 for b in range(nbins)]
    corrp = [[NP[p][b] / (NP[p][b] - 1.0) if NP[p][b] > 1 else 1.0 for b in range(nbins)] for p in range(nph)]

    # per-frame T series: mean over the frame's particles of (v_z - bin mean)^2 / (g d)
    Ts, Tps, Ths = [], [], []
    for k in range(nf):
        p = phases[k]
        acc = accp = 0.0
        tot = 0
        for b in range(nbins):
            c = fn[k][b]
            if not c:
                continue
            m = mean_b[b]
            mp = mean_pb[p][b]
            acc += (f2[k][b] - 2.0 * m * f1[k][b] + c * m * m) * corr[b]
            accp += (f2[k][b] - 2.0 * mp * f1[k][b] + c * mp * mp) * corrp[p][b]
            tot += c
        Ts.append(acc / tot / gd)
        Ths.append(sum(fh[k]) / tot / gd)
        Tps.append(accp / tot / gd)

    tab_z, zm_c, var_z = blocking(zms)
    tab_T, Tm, var_T = blocking(Ts)
    tab_Tp, Tmp, _ = blocking(Tps)
    tab_Th, Tmh, _ = blocking(Ths)
    T3s = [(Ts[k] + 2.0 * Ths[k]) / 3.0 for k in range(nf)]
    tab_T3, T3m, _ = blocking(T3s)
    ez, bz, okz = plateau(tab_z)
    eT, bT, okT = plateau(tab_T)
    eTp, _, _ = plateau(tab_Tp)
    eTh, _, _ = plateau(tab_Th)
    eT3, bT3, okT3 = plateau(tab_T3)
    aniso = Tm / Tmh if Tmh > 0 else float("nan")
    aniso_err = aniso * math.hypot(eT / Tm, eTh / Tmh) if Tmh > 0 and Tm > 0 else float("nan")
    fdt = (times[-1] - times[0]) / (nf - 1) if nf > 1 else 0.0
    # integrated correlation times: err^2 = 2 tau var / (n frames dt) in the long-run limit
    tau_z = 0.5 * ez * ez * nf / var_z * fdt if var_z > 0 else 0.0
    tau_T = 0.5 * eT * eT * nf / var_T * fdt if var_T > 0 else 0.0

    # profiles with errors from contiguous blocks of frames
    nblk = 16 if nf >= 32 else max(2, nf // 2)
    per = nf // nblk
    prof = []
    top = max(b for b in range(nbins) if N[b] > 0)
    for b in range(top + 1):
        z_mid = zlo + (b + 0.5) * w
        etas, Tb = [], []
        for j in range(nblk):
            c = sum(fn[k][b] for k in range(j * per, (j + 1) * per))
            etas.append(c / per / (6.0 * Rs * Rs * w))
            if c > 1:
                q1 = sum(f1[k][b] for k in range(j * per, (j + 1) * per))
                q2 = sum(f2[k][b] for k in range(j * per, (j + 1) * per))
                Tb.append((q2 - q1 * q1 / c) / (c - 1) / gd)
        eta = N[b] / nf / (6.0 * Rs * Rs * w)
        eta_err = math.sqrt(sum((x - sum(etas) / len(etas)) ** 2 for x in etas) / (len(etas) - 1) / len(etas))
        if N[b] > 1:
            T = (S2[b] - S1[b] * S1[b] / N[b]) / (N[b] - 1) / gd
        else:
            T = float("nan")
        if len(Tb) >= 4:
            mT = sum(Tb) / len(Tb)
            T_err = math.sqrt(sum((x - mT) ** 2 for x in Tb) / (len(Tb) - 1) / len(Tb))
        else:
            T_err = float("nan")
        Th = sum(fh[k][b] for k in range(nf)) / N[b] / gd if N[b] else float("nan")
        prof.append((z_mid, eta, eta_err, T, T_err, N[b], mean_b[b] / math.sqrt(gd), Th))

    h = nf // 2
    drift = {"zm_halves": [sum(zms[:h]) / h, sum(zms[h:]) / (nf - h)],
             "Tm_halves": [sum(Ts[:h]) / h, sum(Ts[h:]) / (nf - h)]}
    checks = read_checks(a.log)
    res = {
        "label": a.label,
        "V": s.get("V"),
        "N": natoms,
        "dem_zm_centre": zm_c,
        "dem_zm": zm_c - 0.5,
        "dem_zm_err": ez,
        "dem_Tm": Tm,
        "dem_Tm_err": eT,
        "dem_Tm_phase": Tmp,
        "dem_Tm_phase_err": eTp,
        "dem_Tm_horizontal": Tmh,
        "dem_Tm_horizontal_err": eTh,
        "dem_T3": T3m,
        "dem_T3_err": eT3,
        "dem_anisotropy": aniso,
        "dem_anisotropy_err": aniso_err,
        "plateau": {"zm": okz, "Tm": okT, "T3": okT3, "zm_block_frames": bz, "Tm_block_frames": bT,
                    "T3_block_frames": bT3},
        "tau_int_s": {"zm": tau_z, "Tm": tau_T},
        "frames": nf,
        "frame_interval_s": fdt,
        "t_first_s": times[0],
        "t_last_s": times[-1],
        "bin_width": w,
        "blocking": {
            "zm": [{"block_s": b * fdt, "block_frames": b, "n_blocks": n, "err": e, "err_err": se} for b, n, e, se in tab_z],
            "Tm": [{"block_s": b * fdt, "block_frames": b, "n_blocks": n, "err": e, "err_err": se} for b, n, e, se in tab_T],
            "T3": [{"block_s": b * fdt, "block_frames": b, "n_blocks": n, "err": e, "err_err": se} for b, n, e, se in tab_T3],
        },
        "drift": drift,
        "overlaps": checks["overlaps"],
        "lammps_loop_s": sum(checks["loop_seconds"]),
        "lammps_steps": sum(checks["steps"]),
        "lammps_done": checks["done"],
    }
    # report
    print("bed %s: %d frames every %.4g s over %.4g s (N = %s)" % (a.label or "?", nf, fdt, times[-1] - times[0], natoms))
    print("  z_m,centre = %.4f +- %.4f d  ->  z_m* (model's z*, centre - 1/2) = %.4f" % (zm_c, ez, zm_c - 0.5))
    print("  T_m*       = %.4f +- %.4f   (mean per height and base phase removed: %.4f +- %.4f)" % (Tm, eT, Tmp, eTp))
    print("  horizontal T_m* = <v_x^2 + v_y^2>/(2 g d) = %.4f +- %.4f (the model's T is isotropic)" % (Tmh, eTh))
    print("  isotropic T* = (T_x + T_y + T_z)/3 = %.4f +- %.4f; T_z/T_x = %.4f +- %.4f" % (T3m, eT3, aniso, aniso_err))
    print("  block averaging (block length [s], blocks, error of z_m, error of T_m):")
    for i in range(min(len(tab_z), len(tab_T))):
        b, n, e1, s1_ = tab_z[i]
        e2, s2_ = tab_T[i][2], tab_T[i][3]
        print("    %9.4f %6d   %.5f +- %.5f   %.5f +- %.5f" % (b * fdt, n, e1, s1_, e2, s2_))
    print("  plateau: z_m from %d frames (%s), T_m from %d frames (%s); tau_int %.3g s (z_m), %.3g s (T_m)"
          % (bz, "ok" if okz else "NOT reached", bT, "ok" if okT else "NOT reached", tau_z, tau_T))
    print("  drift: z_m,centre %.4f / %.4f, T_m* %.4f / %.4f (first / second half)"
          % tuple(drift["zm_halves"] + drift["Tm_halves"]))
    for ph, vals in checks["overlaps"].items():
        print("  largest overlaps (%s, fractions of d): %s" % (ph, ", ".join("%s %.4g" % kv for kv in vals.items())))

    if a.json:
        with open(a.json, "w") as f:
            json.dump(res, f, indent=1)
            f.write("\n")
    if a.profile:
        with open(a.profile, "w") as f:
            f.write("z,eta,eta_err,T,T_err,count,mean_vz,T_horizontal\n")
            for r in prof:
                f.write("%.6g,%.8g,%.4g,%.8g,%.4g,%d,%.4g,%.6g\n" % r)
    if a.blocking:
        with open(a.blocking, "w") as f:
            f.write("quantity,block_s,block_frames,n_blocks,err,err_err\n")
            for q, tab in (("zm", tab_z), ("Tm", tab_T)):
                for b, n, e, se in tab:
                    f.write("%s,%.6g,%d,%d,%.6g,%.4g\n" % (q, b * fdt, b, n, e, se))
    return 0


if __name__ == "__main__":
    sys.exit(main())
