#!/usr/bin/env python3
"""Check the contact model of a generated LAMMPS input: restitution and largest overlap against impact speed.

    validate/check_contacts.py --input in.lmp [--lmp "nice -n 19 lmp"] [--json out.json]

Reads the stiffness, damping and time step from the input's vibrobed-setting lines, and runs LAMMPS on single
collisions with exactly those coefficients: grain-grain head on, grain-base (a flat wall, e_b) and grain-side
wall (the cylinder, e_w), each at impact speeds from 0.05 to 4 m/s, without gravity. It measures the
restitution (the ratio of normal speeds after and before) and the largest overlap, and compares them with the
linear spring-dashpot's e (velocity independent) and (v/omega0) exp(-(L/pi) atan(pi/L)), L = -ln e.
Exit status 1 if a mean restitution (over the onset phases of a time step) is off by more than 0.3 %, a single
collision's by more than 1.5 %, or an overlap by more than 3 %.
Python 3, standard library only; one LAMMPS process at a time.
"""
import argparse
import json
import math
import os
import re
import shlex
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from analyse import read_settings  # noqa: E402

SPEEDS = (0.05, 0.5, 1.5, 4.0)
PHASES = 8  # collisions per case, with initial gaps spread over a time step's travel: the contact starts at
            # every phase of the step, as in the bed (a single collision's e depends on that phase by ~0.5 %)


def lammps_case(s, kind, v):
    """A LAMMPS input for PHASES simultaneous, independent collisions at impact speed v; at the end it writes
    the velocities to vel.txt and prints 'RESULT max_overlap'. Returns (input text, list of the atoms' roles)."""
    d, rho, kn, R, dt = s["d"], s["rho"], s["kn"], s["R"], s["dt"]
    r = 0.5 * d
    tang = "tangential linear_nohistory 0.0 0.0"
    L = ["units si", "dimension 3", "atom_style sphere", "atom_modify map array", "boundary f f f",
         "comm_modify vel yes",
         "region box block %.10g %.10g %.10g %.10g %.10g %.10g" % (-2 * R, 2 * R, -2 * R, 2 * R, -2 * R, 2 * R),
         "create_box 1 box"]
    base_gap = 0.02 * d
    gaps = [base_gap + v * dt * (j + 0.5) / PHASES for j in range(PHASES)]  # onsets spread over one step
    sep = 3.0 * d
    if kind == "pp":
        for j, gp in enumerate(gaps):
            y = (j - PHASES / 2) * sep
            L += ["create_atoms 1 single %.12g %.12g 0" % (-(r + 0.5 * gp), y),
                  "create_atoms 1 single %.12g %.12g 0" % (r + 0.5 * gp, y)]
        L += ["set atom * diameter %.10g density %.10g" % (d, rho),
              "variable vx0 atom %.10g*(2*(id%%2)-1)" % (0.5 * v),  # odd ids +v/2, even ids -v/2
              "velocity all set v_vx0 0 0",
              "compute pairs all pair/local dist",
              "compute dmin all reduce min c_pairs",
              "variable ov equal (%.10g-c_dmin)/%.10g" % (d, d)]
        gap_max = max(gaps)
        tflight = gap_max / v
    elif kind == "base":
        for j, gp in enumerate(gaps):
            L.append("create_atoms 1 single %.12g 0 %.12g" % ((j - PHASES / 2) * sep, r + gp))
        L += ["set atom * diameter %.10g density %.10g" % (d, rho),
              "velocity all set 0 0 %.10g" % (-v),
              "fix w all wall/gran granular hooke %.10g %.10g damping mass_velocity %s zplane 0.0 NULL"
              % (kn, s["gamma_b"], tang),
              "compute zlow all reduce min z",
              "variable ov equal (%.10g-c_zlow)/%.10g" % (r, d)]
        tflight = max(gaps) / v
    else:  # side wall: the cylinder; grains moving radially outwards at angles spread round the axis
        for j, gp in enumerate(gaps):
            th = 2.0 * math.pi * j / PHASES
            rr = R - r - gp
            L.append("create_atoms 1 single %.12g %.12g 0" % (rr * math.cos(th), rr * math.sin(th)))
        L += ["set atom * diameter %.10g density %.10g" % (d, rho),
              "variable vx0 atom %.10g*x/sqrt(x*x+y*y)" % v,
              "variable vy0 atom %.10g*y/sqrt(x*x+y*y)" % v,
              "velocity all set v_vx0 v_vy0 0",
              "fix w all wall/gran granular hooke %.10g %.10g damping mass_velocity %s zcylinder %.10g"
              % (kn, s["gamma_w"], tang, R),
              "variable rxy atom sqrt(x*x+y*y)",
              "compute rmax all reduce max v_rxy",
              "variable ov equal (c_rmax+%.10g-%.10g)/%.10g" % (r, R, d)]
        tflight = max(gaps) / v
    # flight to contact, the contact (several contact times: walls last longer), and a little flight away
    steps = int(math.ceil((tflight + 8.0 * s["tc_pp"]) / dt))
    L += ["pair_style granular",
          "pair_coeff * * hooke %.10g %.10g damping mass_velocity %s" % (kn, s["gamma_pp"], tang),
          "neighbor %.10g bin" % (0.2 * d),
          "neigh_modify delay 0 every 1 check yes",
          "timestep %.10g" % dt,
          "fix integrate all nve/sphere",
          "fix ovmax all ave/histo 1 1 1 0 0.05 1 v_ov mode scalar ave running beyond ignore",
          "thermo 0",
          "run %d" % steps,
          "write_dump all custom vel.txt id x y z vx vy vz modify sort id format float %.12g",
          'print "RESULT $(f_ovmax[4])"']
    return "\n".join(L) + "\n"


def restitutions(kind, v, rows):
    """The normal restitution of each collision from the final velocities (rows: id x y z vx vy vz)."""
    out = []
    if kind == "pp":
        for j in range(0, len(rows), 2):
            out.append(-(rows[j][4] - rows[j + 1][4]) / v)
    elif kind == "base":
        out = [rw[6] / v for rw in rows]
    else:
        for rw in rows:
            rr = math.hypot(rw[1], rw[2])
            out.append(-(rw[4] * rw[1] + rw[5] * rw[2]) / rr / v)
    return out


def predicted(s, kind, v):
    e = {"pp": s["e"], "base": s["e_b"], "wall": s["e_w"]}[kind]
    m = s["mass"]
    meff = 0.5 * m if kind == "pp" else m
    w0 = math.sqrt(s["kn"] / meff)
    L = -math.log(e)
    fac = 1.0 if L == 0 else math.exp(-(L / math.pi) * math.atan(math.pi / L))
    return e, v / w0 * fac / s["d"]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--input", required=True)
    ap.add_argument("--lmp", default=os.environ.get("LMP_RUN", "nice -n 19 lmp"))
    ap.add_argument("--json")
    a = ap.parse_args()
    s = read_settings(a.input)
    for k in ("kn", "gamma_pp", "gamma_w", "gamma_b", "mass", "rho", "e", "e_w", "e_b", "tc_pp"):
        if k not in s:
            sys.exit("check_contacts.py: %s lacks vibrobed-setting %s" % (a.input, k))
    rows, bad = [], 0
    with tempfile.TemporaryDirectory() as tmp:
        for kind in ("pp", "base", "wall"):
            for v in SPEEDS:
                path = os.path.join(tmp, "in.%s" % kind)
                with open(path, "w") as f:
                    f.write(lammps_case(s, kind, v))
                p = subprocess.run(shlex.split(a.lmp) + ["-in", path, "-log", "none", "-echo", "none"],
                                   capture_output=True, text=True, cwd=tmp)
                m = re.search(r"^RESULT (\S+)", p.stdout, re.M)
                if p.returncode != 0 or not m:
                    print(p.stdout[-3000:], p.stderr[-2000:])
                    sys.exit("check_contacts.py: LAMMPS failed on the %s case at %g m/s" % (kind, v))
                with open(os.path.join(tmp, "vel.txt")) as f:
                    lines = f.read().split("ITEM: ATOMS")[1].splitlines()[1:]
                vel = [[float(x) for x in ln.split()] for ln in lines if ln.strip()]
                es = restitutions(kind, v, vel)
                e_mean = sum(es) / len(es)
                ov_meas = float(m.group(1))
                e_pred, ov_pred = predicted(s, kind, v)
                ok = (abs(e_mean / e_pred - 1.0) <= 0.003 and max(abs(x / e_pred - 1.0) for x in es) <= 0.015
                      and abs(ov_meas / ov_pred - 1.0) <= 0.03)
                bad += not ok
                rows.append({"contact": kind, "speed": v, "e_mean": e_mean, "e_min": min(es), "e_max": max(es),
                             "e_pred": e_pred, "overlap": ov_meas, "overlap_pred": ov_pred, "ok": ok})
                print("  %-4s v = %4.2f m/s: e = %.5f (%.5f..%.5f over %d onset phases; set %.5f), largest overlap "
                      "%.5f d (predicted %.5f)%s" % (kind, v, e_mean, min(es), max(es), len(es), e_pred, ov_meas,
                                                     ov_pred, "" if ok else "  <-- OFF"))
    if a.json:
        with open(a.json, "w") as f:
            json.dump({"cases": rows, "ok": bad == 0}, f, indent=1)
            f.write("\n")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
