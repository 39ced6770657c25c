#!/usr/bin/env python3
"""The closures against the particles: every heat-flux law and side-wall loss law the CLI offers, solved for the
beds of docs/validation/table1_dem.json (soft-sphere DEM of the paper's Table 1 beds and an e_w = 0.91 variant,
open cells as in the simulations), compared with the particles' z_m*, vertical T_z* and isotropic
T* = (T_z + 2 T_x)/3 (the model's T* is isotropic), and the response to e_w (0.68 -> 0.91 at V* 1.142).

    python3 validate/closures.py [path/to/vibrobed]     (default build/vibrobed; writes docs/validation/closures.json
                                                          and prints the tables that docs/validation.md quotes)
Standard library only. A law pair takes a few solves of a millisecond each."""
import json
import re
import subprocess
import sys

CLI = sys.argv[1] if len(sys.argv) > 1 else "build/vibrobed"
DEM = "docs/validation/table1_dem.json"
OUT = "docs/validation/closures.json"


def choices(option, vb=None):
    """The values an option accepts, from the CLI's own help (a new law is compared without editing this); vb: the
    CLI (default CLI). validate/matrix.py uses it too."""
    text = subprocess.run([vb or CLI, "solve", "--help"], capture_output=True, text=True, check=True).stdout
    flat = " ".join(text.split())
    m = re.search(r"--%s \S+ .*?\(accepted values: ([^;)]*)" % re.escape(option), flat)
    if not m:
        sys.exit("validate: no accepted values for --%s in solve --help" % option)
    return [w.strip() for w in m.group(1).split(",")]


def solve(bed, flux, wall):
    args = [CLI, "solve", "--bulk", "--d", "0.005", "--Rdim", "0.07", "--freq", "50", "--amp", repr(bed["amp_m"]),
            "--N", str(bed["N"]), "--e", "0.91", "--eb", "0.91", "--ew", repr(bed["e_w"]), "--flux", flux,
            "--wall-loss", wall, "--rtol", "1e-8"]
    r = subprocess.run(args, capture_output=True, text=True)
    out = r.stdout if r.returncode == 0 else r.stderr
    try:
        return json.loads(out)
    except ValueError:
        return {"status": "unparsable", "error": out[:200]}


def main():
    dem = json.load(open(DEM))
    beds = dem["beds"] + [dem["sensitivity_ew"]]  # the three Table 1 beds, then V* 1.142 at e_w 0.91
    fluxes, walls = choices("flux"), choices("wall-loss")
    rows = []
    for flux in fluxes:
        for wall in walls:
            row = {"flux": flux, "wall_loss": wall, "beds": []}
            for b in beds:
                r = solve(b, flux, wall)
                t_iso = (b["dem_Tm"] + 2.0 * b["dem_Tm_horizontal"]) / 3.0
                e = {"name": b["name"], "status": r.get("status")}
                if r.get("status") == "ok":
                    e.update(zm=r["zm"], Tm=r["Tm"], warnings=r.get("warnings", []),
                             zm_vs_dem=r["zm"] / b["dem_zm"] - 1.0, Tm_vs_Tz=r["Tm"] / b["dem_Tm"] - 1.0,
                             Tm_vs_Tiso=r["Tm"] / t_iso - 1.0)
                row["beds"].append(e)
            ok = [e for e in row["beds"] if e["status"] == "ok"]
            if len(ok) == len(beds):
                by = {e["name"]: e for e in ok}
                hi, lo = beds[3], beds[1]
                row["ew_response_zm"] = (by[hi["name"]]["zm"] - by[lo["name"]]["zm"]) / (hi["dem_zm"] - lo["dem_zm"])
                row["ew_response_Tm"] = (by[hi["name"]]["Tm"] - by[lo["name"]]["Tm"]) / (hi["dem_Tm"] - lo["dem_Tm"])
                row["max_zm"] = max(abs(e["zm_vs_dem"]) for e in ok)
                row["max_Tiso"] = max(abs(e["Tm_vs_Tiso"]) for e in ok)
                row["max_Tz"] = max(abs(e["Tm_vs_Tz"]) for e in ok)
            rows.append(row)
    version = json.loads(subprocess.run([CLI, "--version"], capture_output=True, text=True).stdout)["version"]
    json.dump({"what": "vibrobed's heat-flux and side-wall laws against the DEM beds of table1_dem.json (open cells, "
                       "rtol 1e-8); *_vs_* are model/particles - 1; ew_response: the model's change of z_m* (T_m*) "
                       "from e_w 0.68 to 0.91 at V* 1.142 over the particles' (T_z)",
               "vibrobed": version, "rows": rows}, open(OUT, "w"), indent=1)
    print("| flux | wall loss | " + " | ".join("z_m* %s" % b["name"] for b in beds) + " | max z_m* | max T* (iso) | "
          "max T_z | e_w response z_m* |")
    print("|" + "---|" * (6 + len(beds)))
    for row in rows:
        cells = []
        for e in row["beds"]:
            cells.append("%+.1f %%" % (100 * e["zm_vs_dem"]) if e["status"] == "ok" else e["status"])
        if "max_zm" in row:
            tail = "%.1f %% | %.1f %% | %.1f %% | %.2f" % (100 * row["max_zm"], 100 * row["max_Tiso"],
                                                          100 * row["max_Tz"], row["ew_response_zm"])
        else:
            tail = "- | - | - | -"
        print("| %s | %s | %s | %s |" % (row["flux"], row["wall_loss"], " | ".join(cells), tail))
    best = [r for r in rows if "max_zm" in r]
    best.sort(key=lambda r: max(r["max_zm"] / 0.03, r["max_Tiso"] / 0.05, abs(r["ew_response_zm"] - 1.0) / 0.2))
    if best:
        b = best[0]
        print("\nclosest (by the goal's yardsticks, 3 %% in z_m*, 5 %% in T*, 20 %% in the e_w response): %s + %s: "
              "z_m* within %.1f %%, T* (iso) within %.1f %%, e_w response %.2f of the particles'" %
              (b["flux"], b["wall_loss"], 100 * b["max_zm"], 100 * b["max_Tiso"], b["ew_response_zm"]))
    print("wrote %s" % OUT)


if __name__ == "__main__":
    main()
