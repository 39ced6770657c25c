#!/usr/bin/env bash
# The validation pipeline against LAMMPS (called by `make validate` and `make validate-smoke`, mk/validate.mk).
#
#   validate/run.sh full    the three Table 1 beds (N 700, d 5 mm, R 70 mm, f 50 Hz, e = e_b 0.91, e_w 0.68) and
#                           the V* = 1.142 bed with e_w = 0.91, each 2 s settling and 32 s sampled (about an
#                           hour of one core in all); writes docs/validation/table1_dem.json,
#                           table1_profiles.csv, table1_blocking.csv, table1_profiles.png, table1_blocking.png
#   validate/run.sh matrix  the validation matrix: the beds of validate/matrix_beds.txt (small beads, a dense
#                           bed, a lid, strong shaking, other restitutions, a narrow and a collisionless bed,
#                           and two stiffer-spring checks); writes docs/validation/matrix.json,
#                           matrix_profiles.csv, matrix_profiles.png (validate/matrix.py)
#   validate/run.sh smoke   one tiny, short bed (N 100, R 30 mm, V* = 1.142): every stage, plausibility checks;
#                           then a few thousand steps each of a small-bead bed (0.5 mm, A0 = d), a lidded bed
#                           and, where mpirun is installed, a bed on 2 MPI processes: no atom may be lost;
#                           then the matrix's machinery on the two tiny beds of validate/matrix_smoke.txt
#
# For each bed: the model's solution (vibrobed solve, profile), its steady state as a LAMMPS data file
# with its LAMMPS input (vibrobed init --lammps-in, i.e. cli/lammps.c), one LAMMPS run (one process, at the
# lowest priority), the analysis (validate/analyse.py), then the report (validate/report.py or
# validate/matrix.py). The beds of `full` and `matrix` run in parallel, at most JOBS LAMMPS processes at a time
# (default: the number of cores, nproc); a bed whose input is unchanged since a completed run (its
# lammps.ok) is not run again (FORCE=1 runs it anyway). Environment: VB (the CLI), LMP_RUN (how to run
# LAMMPS), MPIRUN (how to start the MPI case), JOBS, OUT (work directory), DOCS (where the results go), PYTHON,
# OVERLAP (default 0.015), SETTLE and SAMPLE (full run, seconds), FORCE. Run times: validate/README.md.
set -euo pipefail
cd "$(dirname "$0")/.."
mode=${1:-smoke}
VB=${VB:-./build/vibrobed}
case $VB in /*) ;; *) VB=$PWD/$VB ;; esac # init runs in each bed's directory (the input reads bed.data by name)
LMP=${LMP:-lmp}
LMP_RUN=${LMP_RUN:-nice -n 19 $LMP}
JOBS=${JOBS:-$(nproc)}
PYTHON=${PYTHON:-python3}
OUT=${OUT:-build/validation/$mode}
DOCS=${DOCS:-docs/validation}
export LMP_RUN

if ! command -v "$LMP" >/dev/null 2>&1; then
    echo "validate: LAMMPS ($LMP) is not installed: apt-get install -y lammps (Debian's package, binary lmp)" >&2
    exit 1
fi
[ -x "$VB" ] || { echo "validate: $VB is missing (make build/vibrobed)" >&2; exit 1; }
mkdir -p "$OUT"

# at most JOBS beds at a time: `job NAME CMD...` runs CMD in the background, its output in $OUT/NAME.out,
# printed when it ends; `jobs_done` waits for all and fails if one failed
job_fail=0
job_reap() { # wait for one job; print the oldest finished ones' output
    wait -n || job_fail=1
}
job() {
    local name=$1
    shift
    while [ "$(jobs -rp | wc -l)" -ge "$JOBS" ]; do job_reap; done
    echo "-- started $name ($(date -u +%H:%M:%S) UTC; output in $OUT/$name.out)"
    ( "$@" > "$OUT/$name.out" 2>&1; rc=$?; cat "$OUT/$name.out"; exit $rc ) < /dev/null &
}
jobs_done() {
    while [ "$(jobs -rp | wc -l)" -gt 0 ]; do job_reap; done
    wait || job_fail=1
    [ "$job_fail" = 0 ] || { echo "validate: a bed failed (see its output above)" >&2; exit 1; }
}

D=0.005 RHO=2500 FREQ=50 G=9.81
# the largest overlap allowed at the design speeds (4 thermal speeds plus the base's peak speed), fraction of d
OVERLAP=${OVERLAP:-0.015}
amp_of() { "$PYTHON" -c "import math,sys; V=float(sys.argv[1]); print(repr(math.sqrt(2)*V*math.sqrt($G*$D)/(2*math.pi*$FREQ)))" "$1"; }
jget() { "$PYTHON" -c "import json,sys; print(json.loads(open(sys.argv[1]).readline())[sys.argv[2]])" "$1" "$2"; }

# run_lammps DIR NAME: LAMMPS on DIR/in.lmp, unless DIR/lammps.ok records a completed run of the same input
# and data file (then reused; FORCE=1 runs it again); the wall time in DIR/wall_seconds
run_lammps() {
    local dir=$1 name=$2 t0 t1 sum
    sum=$(cat "$dir/in.lmp" "$dir/bed.data" | cksum)
    if [ "${FORCE:-0}" != 1 ] && [ -f "$dir/lammps.ok" ] && [ "$(cat "$dir/lammps.ok")" = "$sum" ] && [ -f "$dir/bed.dump" ]; then
        echo "   LAMMPS: reused the completed run of this input ($(cat "$dir/wall_seconds") s wall when run; FORCE=1 reruns)"
        return 0
    fi
    rm -f "$dir/lammps.ok"
    t0=$(date +%s)
    (cd "$dir" && $LMP_RUN -in in.lmp -log log.lmp > screen.txt 2>&1) || {
        echo "validate: LAMMPS failed for $name (see $dir/log.lmp):" >&2; tail -20 "$dir/log.lmp" >&2; exit 1; }
    t1=$(date +%s)
    echo "$((t1 - t0))" > "$dir/wall_seconds"
    echo "$sum" > "$dir/lammps.ok"
    echo "   LAMMPS: $((t1 - t0)) s wall"
}

# matrix_bed LINE...: one bed of validate/matrix_beds.txt (the fields of its line): the input from
# vibrobed init --lammps-in (with the model's default top: the open cell, or the lid), LAMMPS, the analysis.
# The model's numbers (every closure) are solved by validate/matrix.py.
matrix_bed() {
    local name=$1 tags=$2 N=$3 d=$4 Rdim=$5 freq=$6 amp=$7 e=$8 ew=$9 eb=${10} H=${11} settle=${12} \
        sample=${13} overlap=${14} seed=${16:-1} dir="$OUT/$1"
    local model=(--N "$N" --d "$d" --Rdim "$Rdim" --freq "$freq" --amp "$amp" --e "$e" --ew "$ew" --eb "$eb")
    [ "$H" = - ] || model+=(--Hdim "$H")
    mkdir -p "$dir"
    echo "== $name ($tags): ${model[*]}; settle $settle s, sample $sample s, overlap $overlap, seed $seed"
    "$VB" --version > "$dir/version.json"
    (cd "$dir" && "$VB" init "${model[@]}" --out bed.data --lammps-in in.lmp --force --rho $RHO --seed "$seed" \
        --settle "$settle" --sample "$sample" --overlap "$overlap" > init.json)
    echo "   input: $(sed -n 's/.*"lammps":\({[^}]*}\).*/\1/p' "$dir/init.json" | cut -c1-200)"
    run_lammps "$dir" "$name"
    "$PYTHON" validate/analyse.py --input "$dir/in.lmp" --dump "$dir/bed.dump" --log "$dir/log.lmp" \
        --json "$dir/dem.json" --profile "$dir/dem_profile.csv" --blocking "$dir/blocking.csv" --label "$name" \
        | sed 's/^/   /'
}

# run_bed NAME N RDIM V EW SETTLE SAMPLE [extra init options...]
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
    # the data file and its LAMMPS input, as a user makes them (the model's T0* sets the spring's design speeds)
    (cd "$dir" && "$VB" init "${model[@]}" --out bed.data --lammps-in in.lmp --force --rho $RHO --seed 1 \
        --settle "$settle" --sample "$sample" --overlap "$OVERLAP" "$@" > init.json)
    "$PYTHON" -c "import json,sys; print(json.dumps(json.loads(open(sys.argv[1]).readline())['lammps']))" \
        "$dir/init.json" > "$dir/input.json"
    echo "   model: z_m* $(jget "$dir/solve.json" zm), T_m* $(jget "$dir/solve.json" Tm); input: $(cut -c1-160 "$dir/input.json")"
    run_lammps "$dir" "$name"
    "$PYTHON" validate/analyse.py --input "$dir/in.lmp" --dump "$dir/bed.dump" --log "$dir/log.lmp" \
        --json "$dir/dem.json" --profile "$dir/dem_profile.csv" --blocking "$dir/blocking.csv" --label "$name" \
        | sed 's/^/   /'
}

# run_short NAME NP init-options...: a bed's input from the CLI, run as written for a few thousand steps on NP
# processes (1: $LMP_RUN; more: $MPIRUN -np NP $LMP at nice 19); it must end with every atom kept
MPIRUN=${MPIRUN:-mpirun$([ "$(id -u)" = 0 ] && echo " --allow-run-as-root") --oversubscribe}
run_short() {
    local name=$1 np=$2 dir="$OUT/$1" t0 n steps
    shift 2
    mkdir -p "$dir"
    (cd "$dir" && "$VB" init --out bed.data --lammps-in in.lmp --force --rho $RHO --seed 1 "$@" > init.json)
    n=$(jget "$dir/init.json" M)
    steps=$("$PYTHON" -c "import json,sys; j=json.loads(open(sys.argv[1]).readline())['lammps']; print(j['settle_steps']+j['sample_steps'])" "$dir/init.json")
    echo "== $name: $n grains, $steps steps on $np process(es): $*"
    t0=$(date +%s)
    if [ "$np" = 1 ]; then
        (cd "$dir" && $LMP_RUN -in in.lmp -log log.lmp > screen.txt 2>&1) || true
    else
        (cd "$dir" && nice -n 19 $MPIRUN -np "$np" "$LMP" -in in.lmp -log log.lmp > screen.txt 2>&1) || true
    fi
    # the last "Loop time ... with K atoms" and the input's own end line
    local kept
    kept=$(sed -n 's/^Loop time of .* with \([0-9]*\) atoms$/\1/p' "$dir/log.lmp" | tail -1)
    if ! grep -q "^vibrobed-check: done" "$dir/log.lmp" || [ "$kept" != "$n" ] || grep -q "^ERROR" "$dir/log.lmp"; then
        echo "validate: $name did not run as written ($kept of $n atoms at the end; see $dir/log.lmp):" >&2
        grep -E "ERROR|vibrobed-check" "$dir/log.lmp" | tail -5 >&2
        exit 1
    fi
    [ "$np" = 1 ] || echo "   $(grep -m1 "MPI processor grid" "$dir/log.lmp" | sed 's/^ *//')"
    echo "   ok: $kept atoms at the end, $(grep "^vibrobed-check: sample" "$dir/log.lmp" | cut -c1-120) ($(( $(date +%s) - t0 )) s)"
}

# run_matrix BEDS DOCS START: every bed of BEDS (validate/matrix_beds.txt's format), at most JOBS at a time,
# then validate/matrix.py writes DOCS/matrix.json and its tables and picture
run_matrix() {
    local beds=$1 docs=$2 start=$3 f
    echo "validate matrix: the beds of $beds, at most $JOBS at a time"
    while read -r -a f; do
        case ${f[0]:-#} in \#*) continue ;; esac
        job "${f[0]}" matrix_bed "${f[@]}"
    done < "$beds"
    jobs_done
    mkdir -p "$docs"
    "$PYTHON" validate/matrix.py --beds "$beds" --runs "$OUT" --vb "$VB" --docs "$docs" \
        --wall-total $(( $(date +%s) - start )) --jobs "$JOBS"
}

case "$mode" in
smoke)
    start=$(date +%s)
    run_bed smoke 100 0.03 1.142 0.68 0.2 0.5
    echo "== contact model of the smoke input (restitution against impact speed, overlaps)"
    "$PYTHON" validate/check_contacts.py --input "$OUT/smoke/in.lmp" --json "$OUT/smoke/contacts.json" | sed 's/^/   /'
    "$PYTHON" validate/report.py --smoke "$OUT/smoke"
    # inputs that must run as written: small beads shaken one diameter, a lid, and MPI
    run_short small_beads 1 --N 400 --d 0.0005 --Rdim 0.006 --freq 100 --amp 0.0005 --settle 0.0012 --sample 0.0006 \
        --dump-every 0.0003
    run_short lid 1 --N 500 --d 0.001 --Rdim 0.01 --freq 60 --amp 0.0008 --Hdim 0.008 --elid 0.5 --settle 0.002 \
        --sample 0.001 --dump-every 0.0005
    if command -v mpirun >/dev/null 2>&1; then
        run_short mpi2 2 --N 1000 --d 0.002 --Rdim 0.03 --freq 60 --amp 0.001 --settle 0.003 --sample 0.0015 \
            --dump-every 0.0005
    else
        echo "== mpi2: skipped (no mpirun: apt-get install -y openmpi-bin)"
    fi
    # the matrix's machinery (parallel jobs, every closure, a spring check, a repeat, the JSON) on tiny beds
    run_matrix validate/matrix_smoke.txt "$OUT/matrix_docs" "$(date +%s)" > "$OUT/matrix.log" 2>&1 || {
        tail -30 "$OUT/matrix.log" >&2; echo "validate: the smoke matrix failed (see $OUT/matrix.log)" >&2; exit 1; }
    "$PYTHON" - "$OUT/matrix_docs/matrix.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
assert len(j["beds"]) == 2 and j["numerical_checks"] and j["repeats"], "smoke matrix: beds, checks or repeats missing"
for b in j["beds"]:
    for k in ("zm", "zm_err", "Tz", "Tz_err", "T3", "T3_err", "anisotropy"):
        assert b["dem"][k] > 0, (b["name"], k)
    assert len(b["model"]["options"]) == len(j["flux_laws"]) * len(j["wall_loss_laws"]), b["name"]
    assert b["model"]["default"]["status"] == "ok", b["name"]
print("== smoke matrix: %d beds, %d options each, a spring check and a repeat: ok" % (
    len(j["beds"]), len(j["beds"][0]["model"]["options"])))
PY
    echo "validate-smoke: ok in $(( $(date +%s) - start )) s"
    ;;
full)
    start=$(date +%s)
    SETTLE=${SETTLE:-2} SAMPLE=${SAMPLE:-32}
    job V1.544 run_bed V1.544 700 0.07 1.544 0.68 "$SETTLE" "$SAMPLE"
    job V1.142_ew0.91 run_bed V1.142_ew0.91 700 0.07 1.142 0.91 "$SETTLE" "$SAMPLE"
    job V1.142 run_bed V1.142 700 0.07 1.142 0.68 "$SETTLE" "$SAMPLE"
    job V0.740 run_bed V0.740 700 0.07 0.740 0.68 "$SETTLE" "$SAMPLE"
    jobs_done
    echo "== contact model of the V* = 0.740 input"
    "$PYTHON" validate/check_contacts.py --input "$OUT/V0.740/in.lmp" --json "$OUT/V0.740/contacts.json" | sed 's/^/   /'
    mkdir -p "$DOCS"
    "$PYTHON" validate/report.py --full "$OUT" --docs "$DOCS" --wall-total $(( $(date +%s) - start ))
    echo "validate: done in $(( $(date +%s) - start )) s; results in $DOCS/table1_dem.json"
    ;;
matrix)
    start=$(date +%s)
    run_matrix "${BEDS:-validate/matrix_beds.txt}" "$DOCS" "$start"
    echo "validate: done in $(( $(date +%s) - start )) s; results in $DOCS/matrix.json"
    ;;
*)
    echo "usage: validate/run.sh smoke|full|matrix" >&2
    exit 2
    ;;
esac
