#!/usr/bin/env bash
# The CLI's behaviour that needs a file system, a terminal or other programs (tests/test_cli.c has the rest):
#   1. init --out: refuses an existing file or symbolic link without --force; --force replaces a link, not its
#      target; the file appears by rename (no temporary left, an old file survives a failed write: ulimit -f);
#      the new file gets the umask's permissions; a directory is refused
#   2. scaling --csv / --fit-json follow the same rules
#   3. the progress line of scaling: on a terminal only (script(1) gives one; skipped without it)
#   4. outputs parsed by python3's json module (skipped without python3)
#   5. man/vibrobed.1 is `vibrobed help --man` (make man rewrites it), and man renders it without warnings
#   6. --input sine's table cache ($VIBROBED_CACHE): written once, read back to the same numbers, a damaged
#      file rebuilt, an empty VIBROBED_CACHE writes nothing
#   7. init --lammps-in writes the LAMMPS input beside the data file
#   7. the documented route from profile to a picture, examples/figures/profile.gp (skipped without gnuplot)
#   8. results beyond what can be stated: a scaling fit without one axis's slope ranges (null), and inputs whose
#      result overflows (invalid_argument, exit 2, as for every command)
# Usage: tests/cli-test.sh [path/to/vibrobed]. Ends with "cli-test: N passed, M failed"; exits non-zero on a failure.
set -u
root=$(cd "$(dirname "$0")/.." && pwd)
cli=${1:-$root/build/vibrobed}
case $cli in /*) ;; *) cli=$PWD/$cli ;; esac
pass=0
fail=0
work=$(mktemp -d "${TMPDIR:-/tmp}/vibrobed-cli-test.XXXXXX")
trap 'rm -rf "$work"' EXIT

ok() { pass=$((pass + 1)); echo "cli-test: ok   - $1"; }
bad() { fail=$((fail + 1)); echo "cli-test: FAIL - $1"; }
check() { if eval "$2"; then ok "$1"; else bad "$1"; fi; } # check LABEL CONDITION

# $1: expected exit code, then the arguments; stdout in $work/out, stderr in $work/err, exit code in $rc
runv() {
  local want=$1
  shift
  "$cli" "$@" >"$work/out" 2>"$work/err"
  rc=$?
  [ "$rc" -eq "$want" ] || { echo "    vibrobed $*: exit $rc, expected $want; stderr: $(cat "$work/err")"; return 1; }
}
fast="--N 50 --rtol 1e-5" # a small bed: quick to solve and to write

# ---- 1. init --out --------------------------------------------------------------------------------------------
d=$work/init
mkdir -p "$d"
check "init writes a new file, no temporary left beside it" \
  'runv 0 init --out "$d/bed.data" --d 0.005 --rho 2500 $fast && [ -s "$d/bed.data" ] && [ "$(ls -A "$d")" = bed.data ]'
sum=$(cksum <"$d/bed.data")
check "init refuses an existing file without --force (exit 2, the file untouched, stdout empty)" \
  'runv 2 init --out "$d/bed.data" --d 0.005 --rho 2500 $fast --seed 7 && grep -q -- --force "$work/err" &&
   [ ! -s "$work/out" ] && [ "$(cksum <"$d/bed.data")" = "$sum" ]'
check "init --force replaces it" \
  'runv 0 init --out "$d/bed.data" --d 0.005 --rho 2500 $fast --seed 7 --force && [ "$(cksum <"$d/bed.data")" != "$sum" ]'
(umask 027 && "$cli" init --out "$d/mode.data" --d 0.005 --rho 2500 $fast >/dev/null 2>&1)
check "the new file has the umask's permissions (027: 640), not mkstemp's 600" \
  '[ "$(stat -c %a "$d/mode.data")" = 640 ]'

echo "precious" >"$d/target"
ln -s target "$d/link"
ln -s nowhere "$d/dangling"
check "init refuses a symbolic link at FILE without --force, and does not follow it" \
  'runv 2 init --out "$d/link" --d 0.005 --rho 2500 $fast && [ "$(cat "$d/target")" = precious ] && [ -L "$d/link" ]'
check "init refuses a dangling symbolic link without --force (no file created where it points)" \
  'runv 2 init --out "$d/dangling" --d 0.005 --rho 2500 $fast && [ ! -e "$d/nowhere" ]'
check "init --force replaces the link itself: the link's target is untouched" \
  'runv 0 init --out "$d/link" --d 0.005 --rho 2500 $fast --force && [ ! -L "$d/link" ] && [ -f "$d/link" ] &&
   [ "$(cat "$d/target")" = precious ]'
check "init refuses a directory" 'runv 2 init --out "$d" --d 0.005 --rho 2500 $fast --force'
check "init into a missing directory is an I/O error (exit 3)" \
  'runv 3 init --out "$d/no/such/dir/bed.data" --d 0.005 --rho 2500 $fast && grep -q io_error "$work/err"'

# a write that fails half-way (the file size limit: SIGXFSZ ignored, so write() fails with EFBIG)
sum=$(cksum <"$d/bed.data")
(trap '' XFSZ && ulimit -f 8 && "$cli" init --out "$d/bed.data" --d 0.005 --rho 2500 --N 700 --rtol 1e-5 --force \
  >"$work/out" 2>"$work/err")
rc=$?
check "a failed write (ulimit -f) exits 3 with io_error, leaves the old file untouched and no temporary" \
  '[ $rc -eq 3 ] && grep -q io_error "$work/err" && [ ! -s "$work/out" ] && [ "$(cksum <"$d/bed.data")" = "$sum" ] &&
   [ -z "$(ls -A "$d" | grep "^\.")" ]'

# ---- 2. scaling's files ----------------------------------------------------------------------------------------
s=$work/scaling
mkdir -p "$s"
grid="--N 350,700 --V 1,1.5 --rtol 1e-6"
check "scaling --csv FILE: the grid in the file, the fit alone on stdout" \
  'runv 0 scaling $grid --csv "$s/grid.csv" && head -1 "$s/grid.csv" | grep -qx "N,V,status,zm,Tm,eta0,T0,zc" &&
   [ "$(wc -l <"$work/out")" -eq 1 ] && grep -q "^{\"status\":\"ok\",\"zm_N\":" "$work/out" && [ ! -s "$work/err" ]'
check "scaling --csv refuses an existing file without --force" 'runv 2 scaling $grid --csv "$s/grid.csv"'
check "scaling --csv FILE --fit-json FILE2 --force: nothing on stdout" \
  'runv 0 scaling $grid --csv "$s/grid.csv" --fit-json "$s/fit.json" --force && [ ! -s "$work/out" ] &&
   grep -q "^{\"status\":\"ok\"" "$s/fit.json" && [ "$(ls -A "$s" | tr "\n" " ")" = "fit.json grid.csv " ]'

# ---- 3. the progress line -------------------------------------------------------------------------------------
if command -v script >/dev/null 2>&1 && script -qec true /dev/null >/dev/null 2>&1; then
  script -qec "'$cli' scaling $grid --csv '$s/tty.csv' --fit-json '$s/tty.json' 2>&1 >/dev/null" /dev/null >"$work/tty" 2>&1
  check "scaling shows its progress on a terminal (stderr)" 'grep -q "scaling: bed 4 of 4" "$work/tty" && grep -q "4 of 4 beds solved" "$work/tty"'
else
  echo "cli-test: skip - progress on a terminal (no script(1))"
fi
check "... and not when stderr is not a terminal" 'runv 0 scaling $grid && [ ! -s "$work/err" ]'

# ---- 4. JSON parsed by python ---------------------------------------------------------------------------------
if command -v python3 >/dev/null 2>&1; then
  pyjson() { python3 -c 'import json, sys; d = json.loads(sys.stdin.buffer.read().decode("utf-8", "strict"), parse_constant=lambda c: sys.exit("bad constant " + c)); sys.exit(0 if isinstance(d, dict) and "status" in d else 1)'; }
  check "python3 parses solve's JSON (physical inputs)" \
    '"$cli" solve --bulk --d 0.005 --Rdim 0.07 --freq 50 --amp 0.0011385 | pyjson'
  check "python3 parses profile --format json, with arrays of n_rows" \
    '"$cli" profile --format json --dz 1 | python3 -c "import json,sys; d=json.load(sys.stdin); assert len(d[\"z\"])==len(d[\"eta\"])==len(d[\"T\"])==d[\"n_rows\"]>10"'
  check "python3 parses the scaling fit" '"$cli" scaling $grid --csv "$s/py.csv" | pyjson'
  check "python3 parses an error line with a long multi-byte argument" \
    '"$cli" solve --N "$(printf "é%.0s" $(seq 500))" 2>&1 >/dev/null | pyjson'
  check "python3 parses an error line with control and invalid bytes" \
    '"$cli" solve --flux "$(printf "a\001\033[31m\377b")" 2>&1 >/dev/null | pyjson'
  check "python3 reads the profile CSV (comment lines, then a header and float rows)" \
    '"$cli" profile --dz 5 | python3 -c "import csv,sys; r=[l for l in sys.stdin if not l.startswith(\"# \")]; rows=list(csv.DictReader(r)); assert rows and all(float(x[\"eta\"])>0 for x in rows)"'
else
  echo "cli-test: skip - python3 JSON checks (no python3)"
fi

# ---- 5. the manual page ---------------------------------------------------------------------------------------
check "man/vibrobed.1 is the output of 'vibrobed help --man' (run make man after changing the help)" \
  '"$cli" help --man | cmp -s - "$root/man/vibrobed.1"'
if command -v man >/dev/null 2>&1; then
  check "man renders man/vibrobed.1 without warnings" \
    'MANWIDTH=80 man --warnings -l "$root/man/vibrobed.1" >"$work/man.txt" 2>"$work/man.err" && [ ! -s "$work/man.err" ] &&
     grep -q "vibrobed solve" "$work/man.txt" && grep -q -- "--fit-json" "$work/man.txt"'
else
  echo "cli-test: skip - man rendering (no man)"
fi

# ---- 6. the sinusoidal base's table cache ----------------------------------------------------------------------
c=$work/cache
sine="solve --input sine --bulk --rtol 1e-5"
strip() { sed 's/"time_us":[^,]*,//' "$1"; }
check "--input sine builds its table and writes one cache file" \
  'VIBROBED_CACHE=$c runv 0 $sine && strip "$work/out" >"$work/built" && [ "$(ls "$c" | grep -c "^vibrobed-ie-1-.*\.bin$")" = 1 ]'
check "a second run reads the cache and prints the same numbers" \
  'VIBROBED_CACHE=$c runv 0 $sine && strip "$work/out" | cmp -s - "$work/built"'
f=$(ls "$c"/vibrobed-ie-1-*.bin 2>/dev/null | head -1)
if [ -n "$f" ]; then printf '\377' | dd of="$f" bs=1 seek=100 conv=notrunc 2>/dev/null; fi
check "a damaged cache file is rebuilt: the same numbers again" \
  'VIBROBED_CACHE=$c runv 0 $sine && strip "$work/out" | cmp -s - "$work/built"'
check "VIBROBED_CACHE empty: no cache written (HOME elsewhere stays empty)" \
  'mkdir -p "$work/home" && HOME=$work/home XDG_CACHE_HOME= VIBROBED_CACHE= runv 0 $sine && [ -z "$(ls -A "$work/home")" ]'

# ---- 7. profile -> gnuplot (the route docs/figures.md gives) ------------------------------------------------------
# gnuplot is optional for the library: without it (or without its pngcairo terminal) the route is not testable here
if command -v gnuplot >/dev/null 2>&1 && gnuplot -e 'set terminal pngcairo' >/dev/null 2>&1; then
  g=$work/plot
  mkdir -p "$g"
  gp=$root/examples/figures/profile.gp
  png() { [ -s "$1" ] && [ "$(head -c 4 "$1" | od -An -c | tr -d ' ')" = '211PNG' ]; } # a PNG signature
  check "profile > my.csv, then gnuplot profile.gp: a PNG, gnuplot silent" \
    '"$cli" profile --V 1.5 >"$g/my.csv" && (cd "$g" && gnuplot -e "in='"'"'my.csv'"'"'; out='"'"'my.png'"'"'" "$gp") 2>"$g/err" &&
     png "$g/my.png" && [ ! -s "$g/err" ]'
  check "... with --no-header, a Knudsen top, logeta=1 and zmax" \
    '"$cli" profile --no-header --top knudsen-v --N 350 >"$g/k.csv" &&
     gnuplot -e "in='"'"'$g/k.csv'"'"'; out='"'"'$g/k.png'"'"'; logeta=1; zmax=30" "$gp" 2>"$g/err" && png "$g/k.png" && [ ! -s "$g/err" ]'
  check "... and without in=, a usage message and a non-zero exit" \
    '! gnuplot "$gp" 2>"$g/err" >/dev/null && grep -q "give the CSV" "$g/err"'
else
  echo "cli-test: skip - profile.gp route (no gnuplot with pngcairo)"
fi

# ---- 7. init --lammps-in: the LAMMPS input beside the data file ------------------------------------------------
d=$work/lmp
mkdir -p "$d"
check "init --lammps-in writes a LAMMPS input that reads the data file, with the base, the wall and the pair style" \
  'runv 0 init --out "$d/bed.data" --lammps-in "$d/bed.in" --d 0.005 --rho 2500 $fast && grep -q "^read_data *$d/bed.data" "$d/bed.in" && grep -q "^pair_style *granular" "$d/bed.in" && grep -q "wiggle z" "$d/bed.in" && grep -q "zcylinder" "$d/bed.in"'
check "init --lammps-in refuses an existing input without --force (exit 2)" \
  'runv 2 init --out "$d/bed2.data" --lammps-in "$d/bed.in" --d 0.005 --rho 2500 $fast'

# ---- 8. absent and overflowing results -------------------------------------------------------------------------
d=$work/absent
mkdir -p "$d"
# N = 3000 is too dense at V* = 1 and 1.5 in this cell: no two N neighbours (in the order given) both solve, the fit
# still has two N and two V* values
check "scaling with an unsorted N list whose middle row fails: ok, the N slope ranges null, the V* ranges given" \
  'runv 0 scaling --N 350,3000,700 --V 1,1.5 --rtol 1e-6 --csv "$d/grid.csv" && [ "$(grep -c ",too_dense," "$d/grid.csv")" = 2 ] &&
   grep -q "\"zm_N_range\":null,\"zm_V_range\":\[[-0-9.e]*,[-0-9.e]*\],\"Tm_N_range\":null,\"Tm_V_range\":\[" "$work/out" &&
   grep -q "\"n_points\":4}" "$work/out"'
if command -v python3 >/dev/null 2>&1; then
  check "... and python3 parses that fit" 'pyjson <"$work/out"'
fi
for args in "--T 1e300 --V 1e300" "--T 1e300 --V 0" "--T 1e300 --V 1e300 --input kumaran" "--T 1e300 --V 1e300 --input richman"; do
  check "ie $args: I_e* overflows: invalid_argument (exit 2) saying so, stdout empty" \
    'runv 2 ie $args && grep -q "\"status\":\"invalid_argument\"" "$work/err" && grep -q "overflows" "$work/err" && [ ! -s "$work/out" ]'
done
check "ie --T -1: out of its domain, invalid_argument naming the ranges" \
  'runv 2 ie --T -1 --V 1 && grep -q "\"status\":\"invalid_argument\"" "$work/err" && grep -q -- "--T > 0" "$work/err"'

echo "cli-test: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
