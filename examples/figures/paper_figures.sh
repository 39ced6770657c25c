#!/usr/bin/env bash
# The paper's Figures 2-8 and Table 2 from build/vibrobed (profile, solve, scaling): CSV data, markdown tables
# and PNGs in $OUT (default build/figures). `make figures` runs it. Needs bash, awk and gnuplot (pngcairo).
#
#   VB=build/vibrobed OUT=build/figures examples/figures/paper_figures.sh
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
VB=${VB:-build/vibrobed}
OUT=${OUT:-build/figures}
[ -x "$VB" ] || { echo "paper_figures: $VB not built (run make)" >&2; exit 1; }
mkdir -p "$OUT"

VSTAR="0.74 1.142 1.544"                 # Table 1 / Figures 2-3
GRID_N="350,500,700,1000"                # Figures 5-8 and Table 2
GRID_V_FIG="0.74:1.544:9"                # Figures 5-8: a finer V* grid for the curves
GRID_V_TAB="0.74:1.544:6"                # Table 2 and the Knudsen summary: the paper's grid
ZTOP=50                                  # the paper's z_top (the CLI's default is the open cell)

json() { sed -n "s/.*\"$2\":\([^,}]*\).*/\1/p" <<<"$1"; } # json LINE KEY -> value
# the CLI with the paper's truncation at z_top = 50 (an explicit --ztop later on the line wins)
vbp() { local cmd=$1; shift; "$VB" "$cmd" --ztop "$ZTOP" "$@"; }

# ---- Figures 2-3: profiles, Brey and Jenkins, at the three V*: the paper's z_top = 50 and the open cell -------
# The CLI's open-cell rows stop at z_tail, where the library's profile turns analytic (docs/model.md, 5.4):
# T* = T_l + s (z - z_l), eta = eta_l (T*/T_l)^(-(1+s)/s) (eta_l exp(-(z - z_l)/T_l) as s -> 0), with s = T*'
# from the last two rows. Appending it to z* = $ZTOP lets the open cell be drawn over the paper's whole range.
open_tail() { # open_tail FILE: extend FILE's rows to z* = ZTOP with the analytic tail (dz 0.1)
  local f=$1 last last2
  last=$(tail -1 "$f" | cut -d, -f1)
  awk -v l="$last" -v t="$ZTOP" 'BEGIN { exit !(l < t - 1e-9) }' || return 0
  last2=$(tail -2 "$f") # read before appending to the same file
  awk -F, -v zt="$ZTOP" -v dz=0.1 '
    NR == 1 { z1 = $1; T1 = $3 } NR == 2 { zl = $1; el = $2; Tl = $3 }
    END {
      s = (Tl - T1) / (zl - z1)
      for (k = 1; zl + k * dz <= zt + 1e-9; k++) {
        z = zl + k * dz; T = Tl + s * (z - zl)
        e = (s > -1e-9 && s < 1e-9) ? el * exp(-(z - zl) / Tl) : el * exp(-(1 + s) / s * log(T / Tl))
        printf "%.6g,%.10g,%.10g\n", z, e, T
      }
    }' <<<"$last2" >>"$f"
}
echo "flux,V,z_tail" >"$OUT/prof_ztail.csv" # where each open-cell profile turns analytic, for the markers
for flux in brey jenkins; do
  for V in $VSTAR; do
    echo "$flux,$V,$(json "$("$VB" solve --flux "$flux" --V "$V" --bulk)" z_tail)" >>"$OUT/prof_ztail.csv"
    p50="$OUT/prof_${flux}_${V}.csv" popen="$OUT/prof_${flux}_${V}_open.csv"
    vbp profile --flux "$flux" --V "$V" --dz 0.1 >"$p50"
    "$VB" profile --flux "$flux" --V "$V" --dz 0.1 >"$popen"
    open_tail "$popen"
    # open cell against z_top = 50, row by row (both files start at z* = 0 with the same dz): percent
    paste -d, <(grep -v '^#' "$popen") <(grep -v '^#' "$p50") | awk -F, '
      NR == 1 { print "z,dT_pct,deta_pct"; next }
      $4 != "" && $1 == $4 { printf "%s,%.6g,%.6g\n", $1, 100 * ($3 / $6 - 1), 100 * ($2 / $5 - 1) }' \
      >"$OUT/profdiff_${flux}_${V}.csv"
  done
done

# ---- Figure 4: the two Knudsen criteria against the hydrodynamic top at V* = 1.142 ------------------------
echo "top,zc,zm,Tm" >"$OUT/fig4_zc.csv"
for top in hydro knudsen-v knudsen-r; do
  f="$OUT/fig4_${top}.csv"
  vbp profile --V 1.142 --top "$top" --dz 0.05 >"$f"
  s=$(vbp solve --V 1.142 --top "$top" --bulk)
  zc=$(json "$s" zc)
  echo "$top,$zc,$(json "$s" zm),$(json "$s" Tm)" >>"$OUT/fig4_zc.csv"
  last=$(tail -1 "$f" | cut -d, -f1)
  if [ "$zc" != null ] && awk -v l="$last" -v t="$ZTOP" 'BEGIN { exit !(l < t - 1e-9) }'; then
    # The CLI's profile stops at z_c for a Knudsen top (the library's profile covers [0, z_c]; above it the
    # tail is analytic): draw the tail from its definition: T* = T_c (the last two rows
    # extrapolated to z_c), eta = eta_c exp(-(z - z_c)/T_c) with eta_c the criterion at z_c.
    echo "paper_figures: $top profile ends at z = $last < z_top (CLI stops at z_c = $zc): tail appended from its definition" >&2
    last2=$(tail -2 "$f")
    awk -F, -v zc="$zc" -v top="$top" -v R=14 -v zt="$ZTOP" -v dz=0.05 '
      NR == 1 { z1 = $1; T1 = $3 } NR == 2 { z2 = $1; T2 = $3 }
      END {
        Tc = T2 + (T2 - T1) / (z2 - z1) * (zc - z2)
        ec = sqrt(3.14159265358979) / (24 * (top == "knudsen-v" ? Tc : R))
        printf "%.6g,%.10g,%.10g\n", zc, ec, Tc
        for (z = (int(zc / dz) + 1) * dz; z <= zt + 1e-9; z += dz) printf "%.6g,%.10g,%.10g\n", z, ec * exp(-(z - zc) / Tc), Tc
      }' <<<"$last2" >>"$f"
  fi
done

# ---- Figures 5-8: grids of (N, V*) for each top and without wall dissipation --------------------------------
scal() { # scal NAME VLIST [options]: the grid as CSV, the exponents as JSON
  local name=$1 vl=$2; shift 2
  vbp scaling --N "$GRID_N" --V "$vl" "$@" --csv "$OUT/$name.csv" --force >"$OUT/$name.json"
}
for top in hydro knudsen-v knudsen-r; do scal "grid_$top" "$GRID_V_FIG" --top "$top"; done
scal grid_ew1 "$GRID_V_FIG" --ew 1
# percentage changes against the hydrodynamic top with walls (rows are in the same order in every grid)
paste -d, "$OUT/grid_hydro.csv" "$OUT/grid_knudsen-v.csv" "$OUT/grid_knudsen-r.csv" "$OUT/grid_ew1.csv" | awk -F, '
  NR == 1 { print "N,V,dzm_v,dTm_v,dzm_r,dTm_r,dzm_ew1,dTm_ew1"; next }
  $3 == "ok" && $11 == "ok" && $19 == "ok" && $27 == "ok" {
    printf "%s,%s,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g\n", $1, $2, 100 * ($12 / $4 - 1), 100 * ($13 / $5 - 1),
      100 * ($20 / $4 - 1), 100 * ($21 / $5 - 1), 100 * ($28 / $4 - 1), 100 * ($29 / $5 - 1) }' >"$OUT/changes.csv"

# ---- Table 2: exponents with and without wall dissipation on the paper's grid ------------------------------
scal table2_walls "$GRID_V_TAB"
scal table2_nowalls "$GRID_V_TAB" --ew 1
{
  echo "# Table 2: scaling exponents, vibrobed beside the paper"
  echo
  echo "Log-log least-squares fit ln y = a + b ln N + c ln V* over the grid N = $GRID_N x V* = $GRID_V_TAB"
  echo "(start:stop:count), Brey heat flux, Warr-Huntley input, hydrodynamic top, z_top = $ZTOP. +- is the fit's standard"
  echo "error; [lo, hi] the range of local slopes between grid neighbours. The paper does not say what its +- is."
  echo
  echo "| property | wall dissipation | exponent | vibrobed | local slopes | paper | within the paper's range? |"
  echo "|---|---|---|---|---|---|---|"
  for w in walls nowalls; do
    j=$(cat "$OUT/table2_$w.json")
    if [ $w = walls ]; then wl=Y; paper=(-0.47 0.14 1.29 0.20 -0.87 0.04 1.69 0.06)
    else wl="N (e_w = 1)"; paper=(-0.58 0.17 1.40 0.24 -0.99 0.09 1.85 0.11); fi
    k=0
    for q in zm_N zm_V Tm_N Tm_V; do
      v=$(json "$j" "$q"); e=$(json "$j" "err_$q")
      rng=$(sed -n "s/.*\"${q}_range\":\[\([^]]*\)\].*/\1/p" <<<"$j")
      p=${paper[$k]}; pm=${paper[$((k + 1))]}; k=$((k + 2))
      prop=${q%_*}; prop=${prop/zm/z_m*}; prop=${prop/Tm/T_m*}; ex=${q#*_}; ex=${ex/V/V*}
      awk -v prop="$prop" -v wl="$wl" -v ex="$ex" -v v="$v" -v e="$e" -v rng="$rng" -v p="$p" -v pm="$pm" 'BEGIN {
        d = v - p; miss = (d > pm) ? d - pm : (d < -pm ? -d - pm : 0)
        split(rng, r, ",")
        verdict = miss == 0 ? sprintf("yes (%+.3f of %.2f)", d, pm) : sprintf("**no**: outside by %.3f", miss)
        printf "| %s | %s | %s | %.3f +- %.3f | [%.2f, %.2f] | %.2f +- %.2f | %s |\n", prop, wl, ex, v, e, r[1], r[2], p, pm, verdict }'
    done
  done
} >"$OUT/table2.md"

# ---- Knudsen summary over the paper's grid -----------------------------------------------------------------
scal knudsen_hydro "$GRID_V_TAB"
scal knudsen_v "$GRID_V_TAB" --top knudsen-v
scal knudsen_r "$GRID_V_TAB" --top knudsen-r
paste -d, "$OUT/knudsen_hydro.csv" "$OUT/knudsen_v.csv" "$OUT/knudsen_r.csv" | awk -F, -v out="$OUT" -v grid="N = $GRID_N x V* = $GRID_V_TAB" '
  function upd(k, x, n, v) {
    if (!(k in lo) || x < lo[k]) { lo[k] = x; lon[k] = n; lov[k] = v }
    if (!(k in hi) || x > hi[k]) { hi[k] = x; hin[k] = n; hiv[k] = v }
    if (!(k in am) || (x < 0 ? -x : x) > am[k]) am[k] = (x < 0 ? -x : x)
  }
  function row(lab, k) {
    printf "| %s | %+.2f %% (N %s, V* %s) | %+.2f %% (N %s, V* %s) | %.2f %% |\n", lab, lo[k], lon[k], lov[k], hi[k], hin[k], hiv[k], am[k]
  }
  NR == 1 { next }
  $3 == "ok" && $11 == "ok" && $19 == "ok" {
    n = $1; v = $2
    c["v_zm"] = 100 * ($12 / $4 - 1); c["v_Tm"] = 100 * ($13 / $5 - 1)
    c["r_zm"] = 100 * ($20 / $4 - 1); c["r_Tm"] = 100 * ($21 / $5 - 1)
    for (k in c) { upd("all_" k, c[k], n, v); if (n + 0 >= 700) upd("700_" k, c[k], n, v) }
    if (n + 0 == 350 && v + 0 == 0.74) { p350v = c["v_zm"]; p350t = c["v_Tm"] }
    if ($16 != "" && $16 + 0 > maxzc) maxzc = $16 + 0
  }
  END {
    print "# What the Knudsen criteria change"
    print ""
    print "Percentage change of z_m* and T_m* against the hydrodynamic top (J = 0 at z_top = 50), over the grid " grid ","
    print "Brey heat flux, Warr-Huntley input, e_w = 0.68. The tail above z_c is isothermal and counted in N, z_m* and"
    print "T_m*; grain-grain loss above z_c is neglected (docs/model.md, section 8)."
    print ""
    print "| criterion, quantity | smallest change | largest change | largest magnitude |"
    print "|---|---|---|---|"
    row("vertical eta_v, z_m*, all N", "all_v_zm"); row("vertical eta_v, T_m*, all N", "all_v_Tm")
    row("radial eta_r, z_m*, all N", "all_r_zm"); row("radial eta_r, T_m*, all N", "all_r_Tm")
    row("vertical eta_v, z_m*, N >= 700", "700_v_zm"); row("vertical eta_v, T_m*, N >= 700", "700_v_Tm")
    row("radial eta_r, z_m*, N >= 700", "700_r_zm"); row("radial eta_r, T_m*, N >= 700", "700_r_Tm")
    print ""
    r700 = am["700_r_zm"] > am["700_r_Tm"] ? am["700_r_zm"] : am["700_r_Tm"]
    rall = am["all_r_zm"] > am["all_r_Tm"] ? am["all_r_zm"] : am["all_r_Tm"]
    printf "- The paper: the radial limit changes these properties by less than 3 %%. For N >= 700: %s (largest %.2f %%).\n", r700 < 3 ? "**yes**" : "**no**", r700
    printf "  Over the whole grid the largest radial change is %.2f %% (z_m* at N = %s, V* = %s).\n", rall, hin["all_r_zm"], hiv["all_r_zm"]
    print hin["all_r_zm"], hiv["all_r_zm"], hi["all_r_zm"] > (out "/knudsen_maxr.txt")
    printf "- The paper: the vertical limit changes up to 8 %% at N = 350, V* = 0.74. Here at that point: z_m* %+.2f %%, T_m* %+.2f %%\n", p350v, p350t
    print "  (docs/model.md, section 8, expects about -2.5 % in z_m* with the tail counted and grain-grain loss above z_c neglected)."
  }' >"$OUT/knudsen.md"
# how much of that largest change is the hydrodynamic top's z_top: the same bed with J = 0 imposed at 120
read -r mn mv mc <"$OUT/knudsen_maxr.txt"
h50=$(json "$(vbp solve --N "$mn" --V "$mv" --bulk)" zm)
h120=$(json "$(vbp solve --N "$mn" --V "$mv" --bulk --ztop 120)" zm)
awk -v n="$mn" -v v="$mv" -v c="$mc" -v a="$h50" -v b="$h120" 'BEGIN {
  printf "- At N = %s, V* = %s the hydrodynamic z_m* itself rises by %.2f %% when z_top goes from 50 to 120 (the radial\n", n, v, 100 * (b / a - 1)
  printf "  criterion: %+.2f %%): the Knudsen tail runs to infinity, the hydrodynamic bed is cut off at z_top, and in this\n", c
  print "  dilute, hot bed the grains above z* = 50 weigh in z_m*. The change is mostly the cut, not the criterion." }' >>"$OUT/knudsen.md"
rm -f "$OUT/knudsen_maxr.txt"

# ---- z_top: z_m* and T_m* against the height where J = 0 is imposed, over their open-cell values -----------
# the paper's beds at V* = 1.142 and 1.544, and 1 mm beads in a 7 cm cell at 50 Hz, 1.5 mm (V* = 3.364, R* = 70)
echo "bed,ztop,zm,Tm,zm_open,Tm_open,top_weight" >"$OUT/ztop.csv"
for bed in "paper_1.142:--V 1.142" "paper_1.544:--V 1.544" "beads_1mm:--d 0.001 --Rdim 0.07 --freq 50 --amp 0.0015"; do
  name=${bed%%:*}; args=${bed#*:}
  o=$("$VB" solve $args --bulk)
  zo=$(json "$o" zm); To=$(json "$o" Tm)
  for zt in 10 15 20 30 50 70 100 150 200 300 500 700 1000 1500 2000 3000 5000; do
    s=$("$VB" solve $args --bulk --ztop "$zt")
    echo "$name,$zt,$(json "$s" zm),$(json "$s" Tm),$zo,$To,$(json "$s" top_weight)" >>"$OUT/ztop.csv"
  done
done

# ---- the pictures ------------------------------------------------------------------------------------------
command -v gnuplot >/dev/null 2>&1 || { echo "paper_figures: gnuplot missing (make figures installs gnuplot-nox)" >&2; exit 1; }
for fig in fig2 fig3 fig4 fig5 fig6 fig7 fig8 ztop; do
  gnuplot -e "dir='$OUT'; src='$here'" "$here/$fig.gp"
done
echo "paper_figures: wrote fig2-fig8 and ztop PNGs, table2.md and knudsen.md in $OUT"
