#!/usr/bin/env bash
# The validation pipeline against LAMMPS (called by `make validate` and `make validate-smoke`, mk/validate.mk).
#
#   validate/run.sh full    the three Table 1 beds (N 700, d 5 mm, R 70 mm, f 50 Hz, e = e_b 0.91, e_w 0.68) and
#                           the V* = 1.142 bed with e_w = 0.91, each 2 s settling and 32 s sampled (about an
#                           hour on one core in all); writes docs/validation/table1_dem.json,
#                           table1_profiles.csv, table1_blocking.csv, table1_profiles.png, table1_blocking.png
#   validate/run.sh smoke   one tiny, short bed (N 100, R 30 mm, V* = 1.142): every stage, plausibility checks
#
# For each bed: the model's solution (vibrobed solve, profile), its steady state as a LAMMPS data file
# (vibrobed init), the LAMMPS input (build/lammps_input, i.e. cli/lammps.c), one LAMMPS run on one
# core at the lowest priority (nice -n 19 taskset -c 1; a lock keeps it to one LAMMPS process at a time), the
# analysis (validate/analyse.py), then the report (validate/report.py). Environment: VB (the CLI),
# LAMMPS_INPUT (the input writer), LMP_RUN (how to run LAMMPS), OUT (work directory), DOCS (where the results
# go), PYTHON, OVERLAP (default 0.015), SETTLE and SAMPLE (full run, seconds). Run times: validate/README.md.
set -euo pipefail
cd "$(dirname "$0")/.."
mode=${1:-smoke}
VB=${VB:-./build/vibrobed}
LAMMPS_INPUT=${LAMMPS_INPUT:-./build/lammps_input}
LMP=${LMP:-lmp}
core=1; [ "$(nproc)" -gt 1 ] || core=0
LMP_RUN=${LMP_RUN:-nice -n 19 taskset -c $core $LMP}
PYTHON=${PYTHON:-python3}
OUT=${OUT:-build/validation/$mode}
DOCS=${DOCS:-docs/validation}
export LMP_RUN

if ! command -v "$LMP" >/dev/null 2>&1; then
    echo "validate: LAMMPS ($LMP) is not installed: apt-get install -y lammps (Debian's package, binary lmp)" >&2
    exit 1
fi
for t in "$VB" "$LAMMPS_INPUT"; do
    [ -x "$t" ] || { echo "validate: $t is missing (make $t)" >&2; exit 1; }
done
mkdir -p "$OUT"
# one LAMMPS process at a time on this machine, whichever make started it
exec 9>"$OUT/../.lammps.lock"
if ! flock -n 9; then
    echo "validate: another validation run holds $OUT/../.lammps.lock; waiting for it" >&2
    flock 9
fi

D=0.005 RHO=2500 FREQ=50 G=9.81
# the largest overlap allowed at the design speeds (4 thermal speeds plus the base's peak speed), fraction of d
OVERLAP=${OVERLAP:-0.015}
amp_of() { "$PYTHON" -c "import math,sys; V=float(sys.argv[1]); print(repr(math.sqrt(2)*V*math.sqrt($G*$D)/(2*math.pi*$FREQ)))" "$1"; }
jget() { "$PYTHON" -c "import json,sys; print(json.loads(open(sys.argv[1]).readline())[sys.argv[2]])" "$1" "$2"; }

# run_bed NAME N RDIM V EW SETTLE SAMPLE [extra lammps_input options...]
run_bed() {
    local name=$1 N=$2 Rdim=$3 V=$4 ew=$5 settle=$6 sample=$7
    shift 7
    local dir="$OUT/$name" amp t0 t1
    amp=$(amp_of "$V")
    mkdir -p "$dir"
    local model=(--N "$N" --d $D --Rdim "$Rdim" --freq $FREQ --amp "$amp" --ew "$ew" --ztop 50)
    echo "== $name: N $N, R $Rdim m, V* $V (A0 = $amp m), e_w $ew; settle $settle s, sample $sample s"
    "$VB" --version > "$dir/version.json"
    "$VB" solve "${model[@]}" > "$dir/solve.json"
    # the open cell, if this CLI has it (--ztop auto); skipped where it is refused
    rm -f "$dir/open_version.json"
    if "$VB" solve --N "$N" --d $D --Rdim "$Rdim" --freq $FREQ --amp "$amp" --ew "$ew" --ztop auto > "$dir/open.json" 2>/dev/null; then
        "$VB" --version > "$dir/open_version.json"
        echo "   model, open cell (--ztop auto): $(cut -c1-100 "$dir/open.json")"
    else
        echo "   model, open cell: skipped (this CLI refuses --ztop auto: $(head -c 120 "$dir/open.json"))"
        rm -f "$dir/open.json"
    fi
    "$VB" profile "${model[@]}" --dz 0.25 > "$dir/model_profile.csv"
    # the model with the exact sinusoidal base (--input sine), if this CLI has it (a diagnostic of the mapping)
    "$VB" solve "${model[@]}" --input sine --bulk > "$dir/sine.json" 2>/dev/null || rm -f "$dir/sine.json"
    rm -f "$dir/bed.data" # (a newer init refuses to replace a file without --force)
    "$VB" init "${model[@]}" --out "$dir/bed.data" --rho $RHO --seed 1 > "$dir/init.json"
    "$LAMMPS_INPUT" --out "$dir/in.lmp" --data bed.data --dump bed.dump --N "$N" --d $D --rho $RHO --R "$Rdim" \
        --freq $FREQ --amp "$amp" --g $G --e 0.91 --eb 0.91 --ew "$ew" --Tref "$(jget "$dir/solve.json" T0)" \
        --settle "$settle" --sample "$sample" --seed 1 --overlap "$OVERLAP" "$@" > "$dir/input.json"
    echo "   model: z_m* $(jget "$dir/solve.json" zm), T_m* $(jget "$dir/solve.json" Tm); input: $(cut -c1-160 "$dir/input.json")"
    t0=$(date +%s)
    (cd "$dir" && $LMP_RUN -in in.lmp -log log.lmp > screen.txt 2>&1) || {
        echo "validate: LAMMPS failed for $name (see $dir/log.lmp):" >&2; tail -20 "$dir/log.lmp" >&2; exit 1; }
    t1=$(date +%s)
    echo "$((t1 - t0))" > "$dir/wall_seconds"
    echo "   LAMMPS: $((t1 - t0)) s wall"
    "$PYTHON" validate/analyse.py --input "$dir/in.lmp" --dump "$dir/bed.dump" --log "$dir/log.lmp" \
        --json "$dir/dem.json" --profile "$dir/dem_profile.csv" --blocking "$dir/blocking.csv" --label "$name" \
        | sed 's/^/   /'
}

case "$mode" in
smoke)
    start=$(date +%s)
    run_bed smoke 100 0.03 1.142 0.68 0.2 0.5
    echo "== contact model of the smoke input (restitution against impact speed, overlaps)"
    "$PYTHON" validate/check_contacts.py --input "$OUT/smoke/in.lmp" --json "$OUT/smoke/contacts.json" | sed 's/^/   /'
    "$PYTHON" validate/report.py --smoke "$OUT/smoke"
    echo "validate-smoke: ok in $(( $(date +%s) - start )) s"
    ;;
full)
    start=$(date +%s)
    SETTLE=${SETTLE:-2} SAMPLE=${SAMPLE:-32}
    run_bed V0.740 700 0.07 0.740 0.68 "$SETTLE" "$SAMPLE"
    echo "== contact model of the V* = 0.740 input"
    "$PYTHON" validate/check_contacts.py --input "$OUT/V0.740/in.lmp" --json "$OUT/V0.740/contacts.json" | sed 's/^/   /'
    run_bed V1.142 700 0.07 1.142 0.68 "$SETTLE" "$SAMPLE"
    run_bed V1.544 700 0.07 1.544 0.68 "$SETTLE" "$SAMPLE"
    run_bed V1.142_ew0.91 700 0.07 1.142 0.91 "$SETTLE" "$SAMPLE"
    mkdir -p "$DOCS"
    "$PYTHON" validate/report.py --full "$OUT" --docs "$DOCS" --wall-total $(( $(date +%s) - start ))
    echo "validate: done in $(( $(date +%s) - start )) s; results in $DOCS/table1_dem.json"
    ;;
*)
    echo "usage: validate/run.sh smoke|full" >&2
    exit 2
    ;;
esac
