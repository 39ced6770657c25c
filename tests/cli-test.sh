#!/usr/bin/env bash
# The CLI's behaviour that needs a file system, a terminal or other programs (tests/test_cli.c has the rest):
#   1. init --out: refuses an existing file or symbolic link without --force; --force replaces a link, not its
#      target; the file appears by rename (no temporary left, an old file survives a failed write: ulimit -f);
#      the new file gets the umask's permissions; a directory is refused
#   2. scaling --csv / --fit-json follow the same rules
#   3. the progress lines of scaling and of the sine table's build, and bare vibrobed's usage: on a terminal
#      only (script(1) gives one; skipped without it)
#   4. outputs parsed by python3's json module (skipped without python3)
#   5. man/vibrobed.1 is `vibrobed help --man` (make man rewrites it), and man renders it without warnings
#   6. --input sine's table cache ($VIBROBED_CACHE): written once, read back to the same numbers, a damaged
#      file rebuilt, an empty VIBROBED_CACHE writes nothing; never trusted when it could be another's: a
#      symbolic link or FIFO at the cache path, a forged table (valid checksum), a file others can write or
#      another user owns, a directory others can write (unless sticky) or another user owns, a table of a
#      -ffast-math build: each gives the numbers of a run without a cache
#   7. the documented route from profile to a picture, examples/figures/profile.gp (skipped without gnuplot);
#      init --lammps-in writes the LAMMPS input beside the data file, its geometry and time step checked
#      against the data file for beads of 0.1-10 mm, amplitudes to 4 d, N to 1e5, with and without a lid
#   8. outputs: all or none (a refusal of one leaves no other), two names of one file refused, --force never
#      over a FIFO, device, socket, dangling link or descriptor link (/dev/stdout), - for stdout in each
#      output, a rename failing half-way undone where it can be, a 250-byte name
#   9. results beyond what can be stated: a scaling fit without one axis's slope ranges (null), and inputs whose
#      result overflows (invalid_argument, exit 2, as for every command)
#  10. a CLI that helps: did you mean for a mistyped command or option, an option of other commands named as
#      such (--rho explained), each missing required input named; bare vibrobed's usage (3: on a terminal only)
# Usage: tests/cli-test.sh [path/to/vibrobed]. Ends with "cli-test: N passed, M failed"; exits non-zero on a failure.
set -u
root=$(cd "$(dirname "$0")/.." && pwd)
cli=${1:-$root/build/vibrobed}
case $cli in /*) ;; *) cli=$PWD/$cli ;; esac
pass=0
fail=0
work=$(mktemp -d "${TMPDIR:-/tmp}/vibrobed-cli-test.XXXXXX")
trap 'rm -rf "$work"' EXIT
cd "$work" || exit 1 # a stray relative output (an output named -, say) lands in the scratch directory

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
  # the sine table's build (no cache, an e_b of its own: built every time), and bare vibrobed's usage
  script -qec "VIBROBED_CACHE= '$cli' ie --input sine --eb 0.77 --T 2 --V 1 2>&1 >/dev/null" /dev/null >"$work/tty" 2>&1
  check "the sine table's build shows a line on a terminal (stderr), and its time when done" \
    'grep -q "sine table: building it for e_b 0.77" "$work/tty" && grep -q "sine table: built in [0-9.]* s" "$work/tty"'
  script -qec "'$cli' >'$work/bare.out'" /dev/null >"$work/tty" 2>&1
  brc=$?
  check "bare vibrobed on a terminal: the usage and the commands, then the usage error line (exit 2, stdout empty)" \
    '[ "$brc" -eq 2 ] && grep -q "^Usage: vibrobed COMMAND" "$work/tty" && grep -q "^  solve " "$work/tty" &&
     grep -q "^  scaling " "$work/tty" && tail -n 1 "$work/tty" | grep -q "^{\"status\":\"usage\"" && [ ! -s "$work/bare.out" ]'
else
  echo "cli-test: skip - progress on a terminal (no script(1))"
fi
check "... and not when stderr is not a terminal" 'runv 0 scaling $grid && [ ! -s "$work/err" ]'
check "the sine table's build prints nothing in a pipe" \
  'VIBROBED_CACHE= runv 0 ie --input sine --eb 0.77 --T 2 --V 1 && [ ! -s "$work/err" ]'
check "bare vibrobed in a pipe: the usage error line alone (exit 2, stdout empty)" \
  'runv 2 && [ ! -s "$work/out" ] && [ "$(wc -l <"$work/err")" -eq 1 ] && grep -q "^{\"status\":\"usage\"" "$work/err"'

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

# The attacks on the cache, with e_b 1 (the cheapest table, ~0.5 s a build). ref: the numbers without a cache;
# same: a run's stdout is those numbers; name: the cache file's name; fresh DIR: DIR holding a valid file.
s1="$sine --eb 1"
VIBROBED_CACHE= "$cli" $s1 >"$work/ref1.raw" 2>/dev/null
strip "$work/ref1.raw" >"$work/ref1"
same() { strip "$work/out" | cmp -s - "$work/ref1"; }
c1=$work/cache1
mkdir -p "$c1"
check "e_b 1: a table built into an empty cache gives the numbers of a run without one, silently" \
  'VIBROBED_CACHE=$c1 runv 0 $s1 && same && [ ! -s "$work/err" ] && [ "$(ls -A "$c1" | wc -l)" -eq 1 ]'
name=$(ls "$c1" | head -1)
cp "$c1/$name" "$work/valid.bin"
fresh() { rm -rf "$1" && mkdir -p "$1" && cp "$work/valid.bin" "$1/$name"; }
inode() { stat -c %i "$1"; }

check "the cache file's header names the build (version, table size, floating-point model, compiler)" \
  'head -c 176 "$work/valid.bin" | tr "\0" "\n" | grep -q "^vibrobed .*; table [0-9]* bytes; fast-math 0; FLT_EVAL_METHOD -\{0,1\}[0-9]; FP_FAST_FMA [01]; cc "'

# a symbolic link planted at the cache path, and at the name the temporary had before (path.tmp)
cs=$work/cache-link
mkdir -p "$cs"
echo "victim" >"$work/victim"
ln -s "$work/victim" "$cs/$name"
ln -s "$work/victim" "$cs/$name.tmp"
check "a symbolic link at the cache path (and at path.tmp) is not followed: the victim untouched, the numbers right" \
  'VIBROBED_CACHE=$cs runv 0 $s1 && same && [ "$(cat "$work/victim")" = victim ] && [ ! -L "$cs/$name" ] &&
   [ -f "$cs/$name" ] && cmp -s "$cs/$name" "$work/valid.bin" && grep -q "symbolic link" "$work/err" &&
   [ "$(ls -A "$cs" | grep -c "^\.vb")" -eq 0 ]'

# a FIFO at the cache path: never opened for reading (it would block) and replaced by the table
cf=$work/cache-fifo
mkdir -p "$cf"
mkfifo "$cf/$name"
check "a FIFO at the cache path: the run finishes (timeout 20 s) with the right numbers" \
  'VIBROBED_CACHE=$cf timeout 20 "$cli" $s1 >"$work/out" 2>"$work/err" && same && [ -f "$cf/$name" ] &&
   grep -q "not a regular file" "$work/err"'

# a forged table: a valid file with coefficients changed and the checksum recomputed, so that only the
# table's own check (vb_ie_table_check) can tell
if command -v python3 >/dev/null 2>&1; then
  forge() {
    python3 - "$1" <<'PY'
import struct, sys
p = sys.argv[1]
b = bytearray(open(p, "rb").read())
for i in range(20, 36):  # the pieces this bed reads (theta ~1e-3 to 1e3): without the check, other numbers
    off = 16 + 160 + 4 + 56 + 8 * (i * 19)  # header, then the table: kind, six doubles, coef[i][0]
    struct.pack_into("=d", b, off, struct.unpack_from("=d", b, off)[0] + 0.5)
h = 14695981039346656037
for x in b[:-8]:
    h = ((h ^ x) * 1099511628211) & 0xFFFFFFFFFFFFFFFF
struct.pack_into("=Q", b, len(b) - 8, h)
open(p, "wb").write(b)
PY
  }
  cg=$work/cache-forged
  fresh "$cg"
  forge "$cg/$name"
  check "a forged table (coefficients changed, the checksum recomputed) is rebuilt: the numbers of a run without cache" \
    '! cmp -s "$cg/$name" "$work/valid.bin" && VIBROBED_CACHE=$cg runv 0 $s1 && same && grep -q "vb_ie_table_check" "$work/err" &&
     cmp -s "$cg/$name" "$work/valid.bin"'
else
  echo "cli-test: skip - a forged cache table (no python3 to recompute its checksum)"
fi

cm=$work/cache-mode
fresh "$cm"
chmod 666 "$cm/$name"
check "a cache file others can write is not trusted: rebuilt and replaced by the user's own (mode 600)" \
  'VIBROBED_CACHE=$cm runv 0 $s1 && same && grep -q "writable by other users" "$work/err" && [ "$(stat -c %a "$cm/$name")" = 600 ]'

cw=$work/cache-open
fresh "$cw"
chmod 777 "$cw"
ino=$(inode "$cw/$name")
check "a cache directory others can write (not sticky) is not used at all: built in memory, nothing read or written" \
  'VIBROBED_CACHE=$cw runv 0 $s1 && same && grep -q "not sticky" "$work/err" && [ "$(inode "$cw/$name")" = "$ino" ] &&
   [ "$(ls -A "$cw" | wc -l)" -eq 1 ] && [ "$(wc -l <"$work/err")" -eq 1 ]'
chmod 1777 "$cw"
check "... a sticky one is: the user's own file is read (not rewritten, no note)" \
  'VIBROBED_CACHE=$cw runv 0 $s1 && same && [ ! -s "$work/err" ] && [ "$(inode "$cw/$name")" = "$ino" ]'

# a table from a -ffast-math build of the CLI: another build's identity, rebuilt by this one
cc=${CC:-cc}
if "$cc" -std=c99 -O1 -ffast-math -I"$root" -o "$work/vibrobed-fastmath" "$root"/cli/*.c -lm 2>"$work/cc.err"; then
  cx=$work/cache-fastmath
  mkdir -p "$cx"
  VIBROBED_CACHE=$cx "$work/vibrobed-fastmath" $s1 >/dev/null 2>&1
  check "a table written by a -ffast-math build (its header says so) is not read by this build: rebuilt, rewritten" \
    'head -c 176 "$cx/$name" | grep -q "fast-math 1" && VIBROBED_CACHE=$cx runv 0 $s1 && same &&
     head -c 176 "$cx/$name" | grep -q "fast-math 0" && cmp -s "$cx/$name" "$work/valid.bin"'
else
  echo "cli-test: skip - a -ffast-math build's table ($cc -ffast-math failed: $(head -1 "$work/cc.err"))"
fi

# ownership: another user's file or directory (needs root to make them, and setpriv to run as another user)
if [ "$(id -u)" = 0 ]; then
  co=$work/cache-owner
  fresh "$co"
  chown nobody "$co/$name"
  check "a cache file owned by another user is not trusted: rebuilt and replaced by the user's own" \
    'VIBROBED_CACHE=$co runv 0 $s1 && same && grep -q "belongs to another user" "$work/err" && [ "$(stat -c %u "$co/$name")" = 0 ]'
  cd2=$work/cache-theirs
  fresh "$cd2"
  chown -R nobody "$cd2"
  ino=$(inode "$cd2/$name")
  check "a cache directory owned by another user (not root) is not used: built in memory, nothing written" \
    'VIBROBED_CACHE=$cd2 runv 0 $s1 && same && grep -q "directory .* belongs to another user" "$work/err" &&
     [ "$(inode "$cd2/$name")" = "$ino" ]'
  if command -v setpriv >/dev/null 2>&1 && setpriv --reuid=nobody --regid=nogroup --clear-groups true 2>/dev/null; then
    pub=$(mktemp -d "${TMPDIR:-/tmp}/vibrobed-cli-pub.XXXXXX")
    chmod 755 "$pub"
    cp "$cli" "$pub/vibrobed"
    mkdir "$pub/sticky"
    chmod 1777 "$pub/sticky"
    cp "$work/valid.bin" "$pub/sticky/$name" # root's file in a sticky directory
    sum=$(cksum <"$pub/sticky/$name")
    ino=$(inode "$pub/sticky/$name")
    (cd "$pub" && VIBROBED_CACHE=$pub/sticky setpriv --reuid=nobody --regid=nogroup --clear-groups ./vibrobed $s1 \
      >"$work/out" 2>"$work/err")
    rc=$?
    check "another user's file in a sticky directory: not trusted, left alone (no write), the numbers right" \
      '[ $rc -eq 0 ] && same && grep -q "belongs to another user" "$work/err" && [ "$(cksum <"$pub/sticky/$name")" = "$sum" ] &&
       [ "$(inode "$pub/sticky/$name")" = "$ino" ] && [ "$(ls -A "$pub/sticky" | wc -l)" -eq 1 ]'
    rm -rf "$pub"
  else
    echo "cli-test: skip - another user's file in a sticky directory (setpriv cannot run as nobody)"
  fi
else
  echo "cli-test: skip - cache files and directories of another user (needs root to chown them)"
fi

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
# the generated input's geometry against its data file, without LAMMPS: the box floor below the base's lowest
# point -A0 with a margin of at least d/2, no centre below the base at t = 0, every centre below the lid's
# lowest point H - A0 - d/2, the time step at most 1/20 of every contact time, a grain at the fastest design
# speed (which holds the base's peak speed A0 omega) moving at most 2 % of d a step, and the phases' lengths
lmp_geometry() { # DATA IN SETTLE SAMPLE
  awk -v settle="$3" -v sample="$4" '
    FNR == 1 { file++ }
    file == 1 && /^# vibrobed-setting:/ { s[$3] = $4 }
    file == 2 && / zlo zhi$/ { zlo = $1 }
    file == 2 && /^Atoms/ { atoms = 1; next }
    file == 2 && /^Velocities/ { atoms = 0 }
    file == 2 && atoms && NF >= 7 { n++; z = $7; if (n == 1 || z < zmin) zmin = z; if (n == 1 || z > zmax) zmax = z }
    END {
      d = s["d"]; A = s["amp"]; H = s["H"]; dt = s["dt"]; pi = 3.14159265358979
      bad = 0
      if (n != s["N"]) { print "atoms " n " != N " s["N"]; bad = 1 }
      if (!(zlo <= -A - 0.5 * d)) { print "floor " zlo " not below -A0 - d/2 = " (-A - 0.5 * d); bad = 1 }
      if (!(zmin >= -A + 0.49 * d)) { print "a centre " zmin " below the base at t = 0 (-A0 = " (-A) ")"; bad = 1 }
      if (H > 0 && !(zmax <= H - A - 0.5 * d + 1e-12)) { print "a centre " zmax " above the lid at t = 0"; bad = 1 }
      tmin = s["tc_pp"]; if (s["tc_b"] < tmin) tmin = s["tc_b"]; if (s["tc_w"] < tmin) tmin = s["tc_w"]
      if (H > 0 && s["tc_lid"] < tmin) tmin = s["tc_lid"]
      if (!(dt > 0 && dt <= tmin / 20)) { print "dt " dt " above contact time / 20 (" tmin / 20 ")"; bad = 1 }
      if (!(s["v_base"] >= A * 2 * pi * s["freq"])) { print "design speed " s["v_base"] " below the base peak speed"; bad = 1 }
      if (!(s["v_base"] * dt <= 0.02 * d && s["v_pp"] * dt <= 0.02 * d)) { print "a step moves over 2 % of d"; bad = 1 }
      if (settle != "" && (s["settle_steps"] * dt < settle || (s["settle_steps"] - 1) * dt >= settle)) { print "settle steps"; bad = 1 }
      if (sample != "" && (s["sample_steps"] * dt < sample || (s["sample_steps"] - 1) * dt >= sample)) { print "sample steps"; bad = 1 }
      exit bad
    }' "$2" "$1"
}
lmp_bed() { # NAME SETTLE SAMPLE init-options...: write the bed, check its geometry
  local name=$1 settle=$2 sample=$3
  shift 3
  runv 0 init --out "$d/$name.data" --lammps-in "$d/$name.in" --settle "$settle" --sample "$sample" "$@" &&
    lmp_geometry "$d/$name.data" "$d/$name.in" "$settle" "$sample" && grep -q "^processors " "$d/$name.in" &&
    ! grep -q "validate/README\|a few hundred grains" "$d/$name.in"
}
check "init --lammps-in, 2 mm beads at A0 = d/2 (60 Hz): floor below -A0, dt against the contact times" \
  'lmp_bed g2 0.01 0.02 --N 2000 --d 0.002 --rho 2500 --Rdim 0.04 --freq 60 --amp 0.001 &&
   grep -q "^# This bed: N = 2000 grains, d = 2 mm" "$d/g2.in" && grep -q "estimated wall time on one core" "$d/g2.in"'
check "init --lammps-in, 1 mm beads under a lid at 10 mm (--elid 0.5): every centre below the lid at t = 0" \
  'lmp_bed l1 0.01 0.01 --N 2000 --d 0.001 --rho 2500 --Rdim 0.02 --freq 60 --amp 0.0008 --Hdim 0.010 --elid 0.5 &&
   grep -q "^# vibrobed-setting: e_lid 0.5$" "$d/l1.in" && grep -q "^fix  *wall_lid .*zplane NULL 0.0092 wiggle" "$d/l1.in"'
check "init --lammps-in, 0.1 mm beads shaken 2 d at 200 Hz, and 10 mm beads 0.4 d at 30 Hz" \
  'lmp_bed s01 0.001 0.001 --N 500 --d 0.0001 --rho 2500 --Rdim 0.003 --freq 200 --amp 0.0002 &&
   lmp_bed b10 0.1 0.1 --N 300 --d 0.01 --rho 2500 --Rdim 0.1 --freq 30 --amp 0.004'
check "init --lammps-in, 1 mm beads shaken 4 d under a lid 60 mm up (a tall cell: processors 1 1 *), N 1e5 (wide: * * 1)" \
  'lmp_bed a4 0.001 0.001 --N 1000 --d 0.001 --rho 2500 --Rdim 0.01 --freq 30 --amp 0.004 --Hdim 0.06 &&
   grep -q "^processors  *1 1 \*$" "$d/a4.in" &&
   lmp_bed n5 0.001 0.001 --N 100000 --d 0.001 --rho 2500 --Rdim 0.1 --freq 60 --amp 0.001 &&
   grep -q "^processors  *\* \* 1$" "$d/n5.in"'
check "init --dump-every sets the dump interval; --settle without --lammps-in is refused (exit 2)" \
  'lmp_bed de 0.01 0.02 --N 200 --d 0.002 --rho 2500 --Rdim 0.02 --freq 60 --amp 0.001 --dump-every 0.005 &&
   awk "/vibrobed-setting: dt /{dt=\$4} /vibrobed-setting: dump_every /{n=\$4} END{x=n*dt; exit !(x > 0.00499 && x < 0.00501)}" "$d/de.in" &&
   runv 2 init --out "$d/x.data" --settle 1 --d 0.002 --rho 2500 $fast && [ ! -e "$d/x.data" ]'
check "init --lammps-in refuses an existing input without --force (exit 2)" \
  'runv 2 init --out "$d/bed2.data" --lammps-in "$d/bed.in" --d 0.005 --rho 2500 $fast'

# ---- 8. outputs: all or none, never the same file twice, --force only over files, - for stdout -------------------
# Devices and descriptor links are made in the scratch directory (mknod, ln -s /proc/self/fd/1): a regression
# run as root then replaces a scratch entry, never the system's /dev/null or /dev/stdout.
o=$work/outputs
mkdir -p "$o"
ini="init --d 0.005 --rho 2500 $fast"
grid="--N 350,700 --V 1,1.5 --rtol 1e-6"
nonew() { [ -z "$(ls -A "$o" | grep -v -x -e keep.in -e keep.json -e x -e L -e H -e fifo -e dev -e fdlink -e stdlink -e dangling -e sock)" ]; }
echo "keep" >"$o/keep.in"
echo "keep" >"$o/keep.json"
check "init --out new --lammps-in EXISTING: refused before the solve (exit 2), no new data file, the input untouched" \
  'runv 2 $ini --out "$o/new.data" --lammps-in "$o/keep.in" && [ ! -e "$o/new.data" ] && [ "$(cat "$o/keep.in")" = keep ] && nonew'
check "scaling --csv new --fit-json EXISTING: refused (exit 2), no CSV left behind" \
  'runv 2 scaling $grid --csv "$o/new.csv" --fit-json "$o/keep.json" && [ ! -e "$o/new.csv" ] && nonew'
check "scaling --csv a --fit-json ./a --force: the same file, refused (exit 2) before any work" \
  'runv 2 scaling $grid --csv "$o/a" --fit-json "$o/./a" --force && grep -q "same file" "$work/err" && [ ! -e "$o/a" ]'
check "init --out x --lammps-in x --force: the same file, refused" \
  'runv 2 $ini --out "$o/x" --lammps-in "$o/x" --force && grep -q "same file" "$work/err" && [ ! -e "$o/x" ]'
echo "x" >"$o/x"
ln -s x "$o/L"
ln "$o/x" "$o/H"
check "... and by another name: a symbolic link to it, a hard link to it (the file untouched)" \
  'runv 2 $ini --out "$o/x" --lammps-in "$o/L" --force && grep -q "same file" "$work/err" &&
   runv 2 $ini --out "$o/H" --lammps-in "$o/x" --force && grep -q "same file" "$work/err" && [ "$(cat "$o/x")" = x ] && [ -L "$o/L" ]'

mkfifo "$o/fifo"
check "--force never replaces a FIFO (exit 2, no hang, the FIFO still there)" \
  'timeout 20 "$cli" $ini --out "$o/fifo" --force >"$work/out" 2>"$work/err"; [ $? -eq 2 ] && grep -q "FIFO" "$work/err" && [ -p "$o/fifo" ]'
if mknod "$o/dev" c 1 3 2>/dev/null; then devpath=$o/dev; else devpath=/dev/null; fi # a scratch /dev/null as root
check "--force never replaces a device (exit 2, still a device)" \
  'runv 2 scaling $grid --csv "$devpath" --force && grep -q "character device" "$work/err" && [ -c "$devpath" ]'
ln -s /proc/self/fd/1 "$o/fdlink"
ln -s /dev/stdout "$o/stdlink"
check "--force never replaces a link to an open descriptor (/proc/self/fd/1, or a link to /dev/stdout): the links stay" \
  'runv 2 scaling $grid --csv "$o/fdlink" --force >"$o/stdout.txt" && grep -q "open file descriptor" "$work/err" &&
   runv 2 $ini --out "$o/stdlink" --force >"$o/stdout.txt" && grep -q "open file descriptor" "$work/err" &&
   [ -L "$o/fdlink" ] && [ -L "$o/stdlink" ] && rm -f "$o/stdout.txt"'
check "/dev/stdout by name, without --force: refused (it is not a regular file), the message suggests -" \
  'runv 2 scaling $grid --csv /dev/stdout && grep -q "give - for stdout" "$work/err" && [ ! -s "$work/out" ]'
ln -s nowhere "$o/dangling"
check "--force does not replace a dangling symbolic link (it is not a link to a file)" \
  'runv 2 $ini --out "$o/dangling" --force && [ -L "$o/dangling" ] && [ ! -e "$o/nowhere" ]'
if command -v python3 >/dev/null 2>&1; then
  python3 -c 'import socket, sys; socket.socket(socket.AF_UNIX).bind(sys.argv[1])' "$o/sock" 2>/dev/null
  check "--force never replaces a socket" '[ -S "$o/sock" ] && runv 2 $ini --out "$o/sock" --force && [ -S "$o/sock" ]'
fi

check "init --out -: the data file on stdout, alone (no JSON line)" \
  'runv 0 $ini --out - && head -1 "$work/out" | grep -q "^LAMMPS data file" && ! grep -q "\"status\"" "$work/out" && nonew'
check "init --out FILE --lammps-in -: the input on stdout, reading FILE; FILE written" \
  'runv 0 $ini --out "$o/s.data" --lammps-in - && grep -q "^read_data *$o/s.data" "$work/out" && ! grep -q "\"status\"" "$work/out" &&
   head -1 "$o/s.data" | grep -q "^LAMMPS data file" && rm -f "$o/s.data"'
check "init: two outputs on stdout, or --lammps-in with --out -, are refused" \
  'runv 2 $ini --out - --lammps-in - && runv 2 $ini --out - --lammps-in "$o/n.in" && [ ! -e "$o/n.in" ]'
check "scaling --csv - --fit-json FILE: the grid on stdout, the fit in FILE" \
  'runv 0 scaling $grid --csv - --fit-json "$o/f.json" && head -1 "$work/out" | grep -qx "N,V,status,zm,Tm,eta0,T0,zc" &&
   grep -q "^{\"status\":\"ok\"" "$o/f.json" && rm -f "$o/f.json"'
check "scaling --csv FILE --fit-json -: the fit on stdout; both on stdout refused" \
  'runv 0 scaling $grid --csv "$o/g.csv" --fit-json - && grep -q "^{\"status\":\"ok\"" "$work/out" && [ -s "$o/g.csv" ] &&
   rm -f "$o/g.csv" && runv 2 scaling $grid --csv - --fit-json -'

# a rename that fails half-way (an LD_PRELOAD shim fails link() and rename() onto one name): what was placed
# new is removed again, what was replaced is said so; skipped where the shim cannot be built or preloaded
cat >"$work/failmove.c" <<'C'
#define _GNU_SOURCE
#include <dlfcn.h>
#include <errno.h>
#include <stdlib.h>
#include <string.h>
typedef int (*two_paths)(const char *, const char *);
static int hit(const char *p)
{
    const char *n = getenv("VB_FAIL_NAME"), *b = strrchr(p, '/');
    return n && strcmp(b ? b + 1 : p, n) == 0;
}
int link(const char *a, const char *b)
{
    if (hit(b)) return errno = EIO, -1;
    return ((two_paths)dlsym(RTLD_NEXT, "link"))(a, b);
}
int rename(const char *a, const char *b)
{
    if (hit(b)) return errno = EIO, -1;
    return ((two_paths)dlsym(RTLD_NEXT, "rename"))(a, b);
}
C
if "${CC:-cc}" -shared -fPIC -o "$work/failmove.so" "$work/failmove.c" -ldl 2>/dev/null &&
   LD_PRELOAD=$work/failmove.so "$cli" --version >/dev/null 2>&1; then # (an ASan build refuses a preload)
  m=$work/midway
  mkdir -p "$m"
  check "a rename failing half-way: exit 3, the new file placed before it removed again, no temporary left" \
    'LD_PRELOAD=$work/failmove.so VB_FAIL_NAME=b.in runv 3 $ini --out "$m/a.data" --lammps-in "$m/b.in" &&
     grep -q "a.data.* was removed again" "$work/err" && [ -z "$(ls -A "$m")" ]'
  echo "old" >"$m/a.data"
  check "... and with --force: a file already replaced is named as such" \
    'LD_PRELOAD=$work/failmove.so VB_FAIL_NAME=b.in runv 3 $ini --out "$m/a.data" --lammps-in "$m/b.in" --force &&
     grep -q "a.data.* was already replaced" "$work/err" && [ "$(ls -A "$m")" = a.data ]'
else
  echo "cli-test: skip - a rename failing half-way (no LD_PRELOAD shim)"
fi

long=$(printf 'n%.0s' $(seq 250)) # a legal name (NAME_MAX is 255): its temporary must fit too
check "a 250-byte file name works (init --out, scaling --csv), no temporary left" \
  'runv 0 $ini --out "$o/$long" && [ -s "$o/$long" ] && runv 0 scaling $grid --csv "$o/$long.csv" && [ -s "$o/$long.csv" ] &&
   rm -f "$o/$long" "$o/$long.csv" && [ -z "$(ls -A "$o" | grep "^\.")" ]'

# ---- 9. absent and overflowing results -------------------------------------------------------------------------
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

# every warning comes with its message, which names the alternatives (the radial criterion: a narrow cell)
check "solve: a knudsen warning with its message naming the Knudsen tops" \
  'runv 0 solve --bulk --d 0.001 --Rdim 0.02 --N 1000 --freq 50 --amp 0.004 &&
   grep -q "\"warnings\":\[\"knudsen\"\]" "$work/out" && grep -q "\"warning_messages\":{\"knudsen\":\"[^\"]*knudsen-v" "$work/out"'

# sensitivities and the fit: the controller's gain in SI, an input from a measured height, an ill-conditioned pair
check "solve --sensitivity V with SI inputs: dz_m/dA0 in m/m under physical_sensitivity" \
  'runv 0 solve --bulk --d 0.005 --Rdim 0.07 --freq 50 --amp 0.0011385 --sensitivity V &&
   grep -q "\"sensitivity\":{\"V\":{\"zm\":" "$work/out" && grep -q "\"physical_sensitivity\":{\"amp\":{\"zm_m\":" "$work/out"'
check "fit --fit ew from a measured z_m*: e_w above the default (a taller bed), with its sigma" \
  'runv 0 fit --fit ew --zm 4.9 --zm-err 0.05 &&
   awk -F"\"ew\":" "{split(\$2, a, \"}\"); exit !(a[1] > 0.68 && a[1] < 1)}" "$work/out" && grep -q "\"sigma\":{\"ew\":" "$work/out"'
check "fit --fit e,ew from z_m* and T_m*: flagged ill_conditioned" \
  'runv 0 fit --fit e,ew --zm 4.9 --zm-err 0.05 --Tm 3.8 --Tm-err 0.05 && grep -q "\"fit_warnings\":\[\"ill_conditioned\"\]" "$work/out"'
check "fit with more inputs than measurements: invalid_argument (exit 2)" \
  'runv 2 fit --fit e,ew --zm 4.9 --zm-err 0.05 && grep -q "at most as many" "$work/err"'
check "fit --profile-data: the profile command's own CSV as the measurement gives e_w back (to 1e-6: its rows carry 10 digits)" \
  'runv 0 profile --ew 0.75 --rtol 1e-12 --dz 0.5 && awk -F, "/^#/ || \$1 == \"z\" || \$1 <= 8" "$work/out" >"$work/measured.csv" &&
   runv 0 fit --fit ew --profile-data "$work/measured.csv" --eta-err 0.002 --T-err 0.05 &&
   awk -F"\"ew\":" "{split(\$2, a, \"}\"); exit !((a[1] - 0.75)^2 < 1e-12)}" "$work/out" &&
   grep -q "\"measurements\":34," "$work/out" && grep -q "\"fit_warnings\":\[\]" "$work/out"'
check "fit --profile-data in SI (height_m, T_m2_s2): the fitted V* as an amplitude; heights above z_kn flagged" \
  'runv 0 profile --d 0.005 --Rdim 0.07 --freq 50 --amp 0.00102 --rtol 1e-12 --dz 0.5 --no-header &&
   awk -F, "{print \$7 \",\" \$2 \",\" \$8}" "$work/out" | head -41 >"$work/si.csv" &&
   runv 0 fit --fit V --profile-data "$work/si.csv" --eta-err 0.002 --T-err 0.05 --d 0.005 --Rdim 0.07 --freq 50 --amp 0.001 &&
   awk -F"\"amp_m\":" "{split(\$2, a, \"}\"); exit !((a[1] / 0.00102 - 1)^2 < 1e-12)}" "$work/out" &&
   grep -q "collisionless_data" "$work/out" && runv 2 fit --fit V --profile-data "$work/si.csv" --eta-err 0.002 &&
   grep -q "is in SI: give --d" "$work/err"'
check "fit --profile-data reads what users write: a byte-order mark, CRLF, an empty error falling back to --eta-err, 70000 rows" \
  'printf "\357\273\277z,eta,eta_err\r\n0,0.0902,\r\n0.5,0.0885,0.002\r\n1,0.0866,0.002\r\n" >"$work/bom.csv" &&
   runv 0 fit --fit ew --profile-data "$work/bom.csv" --eta-err 0.002 && grep -q "\"measurements\":3," "$work/out" &&
   awk "BEGIN {print \"z,eta\"; for (i = 0; i < 70000; ++i) printf \"%.6f,0.05\\n\", i * 1e-4}" >"$work/many.csv" &&
   runv 0 fit --fit V --profile-data "$work/many.csv" --eta-err 0.05 && grep -q "\"measurements\":70000," "$work/out" &&
   printf "z,eta,T,T_m2_s2_err\n0,0.09,4.5,0.01\n" >"$work/sierr.csv" &&
   runv 2 fit --fit ew --profile-data "$work/sierr.csv" --eta-err 0.002 && grep -q "T_m2_s2_err is in SI" "$work/err"'
check "fit --profile-data refusals: no error for the values, a row outside a lid, a bad number, both kinds of measurement" \
  'printf "z,eta\n0,0.1\n1,x\n" >"$work/bad.csv" && printf "z,eta\n0,0.1\n30,0.01\n" >"$work/high.csv" &&
   runv 2 fit --fit ew --profile-data "$work/high.csv" && grep -q "no value with an error" "$work/err" &&
   runv 2 fit --fit ew --profile-data "$work/high.csv" --eta-err 0.01 --ztop 20 --lid && grep -q "outside the cell" "$work/err" &&
   runv 2 fit --fit ew --profile-data "$work/bad.csv" --eta-err 0.01 && grep -q "is not a finite number" "$work/err" &&
   runv 2 fit --fit ew --profile-data "$work/high.csv" --zm 4 --zm-err 0.1 && grep -q "give the measurements once" "$work/err" &&
   runv 2 fit --fit V,N,e,ew --profile-data "$work/high.csv" --eta-err 0.01 && grep -q "at most three" "$work/err"'

# SI everywhere, one origin for heights (z* = 0, a resting grain's centre: zm_m = z_m* d)
check "profile with physical inputs: SI columns height_m = z* d, T_m2_s2 = T* g d beside the dimensionless ones" \
  'runv 0 profile --no-header --d 0.005 --Rdim 0.07 --freq 50 --amp 0.0011385 --dz-m 0.005 &&
   head -1 "$work/out" | grep -q "^z,eta,T,kn_v,kn_r,mfp,height_m,T_m2_s2,mfp_m$" &&
   awk -F, "NR == 3 {exit !(\$1 == 1 && \$7 == 0.005 && (\$8 / (\$3 * 9.81 * 0.005) - 1)^2 < 1e-16)}" "$work/out"'
check "profile --dz 0.0005 with --d: refused, pointing to --dz-m" \
  'runv 2 profile --d 0.002 --Rdim 0.04 --freq 60 --amp 0.001 --dz 0.0005 && grep -q -- "--dz-m" "$work/err"'
check "target --zm-m H: the height in metres from zm_m's origin, answered with the amplitude" \
  'runv 0 target --zm-m 0.0237854 --d 0.005 --Rdim 0.07 --freq 50 &&
   awk -F"\"zm_m\":" "{split(\$2, a, \",\"); exit !((a[1] / 0.0237854 - 1)^2 < 1e-14)}" "$work/out" && grep -q "\"amp\":" "$work/out"'
check "target out of reach: the nearest reachable bed as keys (V_nearest, amp_nearest, zm_nearest), which side in words" \
  'runv 1 target --zm 1 --freq 50 --d 0.005 && grep -q "\"zm_nearest\":" "$work/err" && grep -q "\"amp_nearest\":" "$work/err" &&
   grep -q "is lower than any" "$work/err" && grep -q "\"side\":\"below\"" "$work/err"'
check "target out of reach: the reachable range, both ends (zm_min at the nearest end, zm_max above it), also far above" \
  'runv 1 target --zm 1e5 && grep -q "\"side\":\"above\"" "$work/err" &&
   awk -F"\"zm_min\":" "{split(\$2, a, \",\"); lo = a[1]} END {exit !(lo > 1 && lo < 2)}" "$work/err" &&
   awk -F"\"zm_max\":" "{split(\$2, a, \",\"); hi = a[1]} END {exit !(hi > 3000)}" "$work/err" && grep -q "reachable: " "$work/err"'

check "--R with physical inputs points to --Rdim" \
  'runv 2 solve --d 0.005 --R 0.07 --freq 50 --amp 0.001 && grep -q "did you mean --Rdim 0.07" "$work/err"'

check "a mistyped --help or --version, before a command or after one, is suggested" \
  'runv 2 --hlep && grep -q "did you mean --help" "$work/err" && runv 2 --verison && grep -q "did you mean --version" "$work/err" &&
   runv 2 solve --hlep && grep -q "did you mean --help" "$work/err"'

check "fit with physical inputs: the base from --freq and --amp, as the same bed in dimensionless inputs" \
  'runv 0 fit --fit ew --zm 6 --zm-err 0.05 --d 0.005 --Rdim 0.05 --freq 30 --amp 0.003 && cp "$work/out" "$work/fit_si" &&
   runv 0 fit --fit ew --zm 6 --zm-err 0.05 --R 10 --V 1.8054600126395828 &&
   a=$(sed "s/.*\"value\":{\"ew\":\([0-9.e-]*\).*/\1/" "$work/fit_si") &&
   b=$(sed "s/.*\"value\":{\"ew\":\([0-9.e-]*\).*/\1/" "$work/out") &&
   awk -v a="$a" -v b="$b" "BEGIN {exit !(a > 0.9 && a < 1 && (a / b - 1)^2 < 1e-14)}"'

check "scaling --freq F --amp LIST --d D: the grid's V* = A0 omega / sqrt(2 g d), and its SI columns (zm_m = z_m* d)" \
  'runv 0 scaling --N 350,700 --d 0.005 --Rdim 0.07 --freq 50 --amp 0.0008,0.0015 &&
   head -1 "$work/out" | grep -q "^N,V,status,zm,Tm,eta0,T0,zc,freq_Hz,amp_m,zm_m$" &&
   awk -F, "NR == 2 {exit !(\$9 == 50 && \$10 == 0.0008 && (\$11 / (\$4 * 0.005) - 1)^2 < 1e-16)}" "$work/out" &&
   awk -F, "NR == 2 {exit !((\$2 / (0.0008 * 2 * 3.141592653589793 * 50 / sqrt(2 * 9.81 * 0.005)) - 1)^2 < 1e-16)}" "$work/out"'
check "a refusal names the capacity in close-packed layers too (N_max_layers = N_max / (2 pi / sqrt 3 R*^2))" \
  'runv 1 solve --N 2000 && awk -F"\"N_max_layers\":" "{split(\$2, a, \",\"); exit !(a[1] > 2.14 && a[1] < 2.16)}" "$work/err"'

check "init with nothing names every missing input at once; --dz-m below a hundredth of a grain refused" \
  'runv 2 init && grep -q -- "--out FILE.*--rho.*--d" "$work/err" &&
   runv 2 profile --d 0.005 --Rdim 0.07 --freq 50 --amp 0.001 --dz-m 1e-7 && grep -q "hundredth" "$work/err"'

# a Knudsen top under a lid: the collisionless tail stops at the lid (z_m* 2.45 below the lid at 5; it was 37.2),
# and init places every centre at most half a grain below the lid (H = (5 + 1) d = 12 mm: centres <= 11 mm)
check "solve --top knudsen-v --ztop 5 --lid: z_m* below the lid" \
  'runv 0 solve --bulk --top knudsen-v --ztop 5 --lid --N 10 --V 3 &&
   awk -F"\"zm\":" "{split(\$2, a, \",\"); exit !(a[1] > 0 && a[1] < 5)}" "$work/out"'
check "init --top knudsen-v --ztop 5 --lid: no grain above the lid" \
  'runv 0 init --out "$d/kl.data" --rho 2500 --d 0.002 --top knudsen-v --ztop 5 --lid --N 200 --V 3 &&
   awk "/Atoms/{f=1; next} /Velocities/{f=0} f && NF >= 7 && \$7 > 0.011 + 1e-12 {bad=1} END{exit bad}" "$d/kl.data"'

# ---- 10. a CLI that helps: the name meant, the input missing, the command an option belongs to --------------------
# $1 the expected status, $2 a fixed string the error must hold, then the arguments: exit 2, stdout empty, one line
says() {
  local status=$1 text=$2
  shift 2
  runv 2 "$@" && [ ! -s "$work/out" ] && [ "$(wc -l <"$work/err")" -eq 1 ] &&
    grep -q "^{\"status\":\"$status\",\"error\":" "$work/err" && grep -qF -- "$text" "$work/err" ||
    { echo "    vibrobed $*: $(cat "$work/err")"; return 1; }
}
check "a mistyped command: did you mean (sovle, prfile, scalign; help sovle)" \
  'says unknown_option "did you mean solve?" sovle && says unknown_option "did you mean profile?" prfile &&
   says unknown_option "did you mean scaling?" scalign && says unknown_option "did you mean solve?" help sovle'
check "a word far from every command: the commands listed, no guess" \
  'says unknown_option "the commands are solve, profile" dance && ! grep -q "did you mean" "$work/err"'
check "an option before the command: the command comes first" \
  'says unknown_option "the command comes first, as in vibrobed solve --N" --N 700 &&
   says unknown_option "vibrobed init --rho" --rho 2500'
check "a mistyped option: did you mean (--freqency, --frequency, --ampl, --Rdm, --lamps-in)" \
  'says unknown_option "did you mean --freq?" solve --freqency 50 && says unknown_option "did you mean --freq?" solve --frequency 50 &&
   says unknown_option "did you mean --amp?" solve --ampl 0.001 && says unknown_option "did you mean --Rdim?" profile --Rdm 0.04 &&
   says unknown_option "did you mean --lammps-in?" init --lamps-in x.in'
check "an option in the wrong letter case: did you mean (--n, --tm, --rdim=0.04)" \
  'says unknown_option "did you mean --N?" solve --n 700 && says unknown_option "did you mean --Tm?" target --tm 2 &&
   says unknown_option "did you mean --Rdim?" solve --rdim=0.04'
check "an option without its dashes: did you mean --N" 'says unknown_option "options start with --, did you mean --N?" solve N 700'
check "an option far from every name: no guess" \
  'says unknown_option "unknown option '"'"'--frobnicate'"'"' for solve (see" solve --frobnicate 2 && ! grep -q "did you mean" "$work/err"'
check "--rho for solve: an option of init, and the model does not depend on the density" \
  'says unknown_option "--rho is an option of init, not of solve: the grains'"'"' density matters only for the LAMMPS files; the model does not depend on it" solve --rho 2500 &&
   says unknown_option "--rho is an option of init, not of profile" profile --rho=2500'
check "an option of other commands names them (ie --N, scaling --sensitivity)" \
  'says unknown_option "--N is an option of solve, profile, target, fit, init, scaling, not of ie: ie gives the base'"'"'s energy input at one (T*, V*) and solves no bed" ie --T 2 --V 1 --N 3 &&
   says unknown_option "--sensitivity is an option of solve, not of scaling" scaling --sensitivity V'
check "--rho is taken where it means something: init" \
  'runv 0 init --out "$work/rho.data" --d 0.005 --rho 2500 $fast && grep -q "\"rho\":2500" "$work/out"'
check "physical inputs in part: the one missing named (solve --d 0.002 --Rdim 0.04 --freq 60: --amp)" \
  'says invalid_argument "--amp (the base amplitude) is missing (given: --d --Rdim --freq)" solve --d 0.002 --Rdim 0.04 --freq 60'
check "... each of them, and several at once (solve, profile, init)" \
  'says invalid_argument ": --d (the grain diameter) is missing" solve --Rdim 0.04 --freq 60 --amp 0.001 &&
   says invalid_argument ": --Rdim (the cell radius) is missing" solve --d 0.002 --freq 60 --amp 0.001 &&
   says invalid_argument ": --freq (the base frequency) is missing" profile --d 0.002 --Rdim 0.04 --amp 0.001 &&
   says invalid_argument "--Rdim (the cell radius), --freq (the base frequency), --amp (the base amplitude) are missing" solve --d 0.002 &&
   says invalid_argument "--Rdim (the cell radius), --amp (the base amplitude) are missing" init --out "$work/p.data" --d 0.005 --rho 2500 --freq 50'
check "the other commands' required inputs named (ie, target, init, fit, scaling)" \
  'says invalid_argument "--V (the base velocity V*) is missing" ie --T 2 && says invalid_argument "--T (the base temperature T*) is missing" ie --V 1 &&
   says invalid_argument "both are missing" ie && says invalid_argument "neither is given" target &&
   says invalid_argument "--d (the grain diameter) is missing" target --zm 4 --freq 50 &&
   says invalid_argument "--Rdim needs --d (the grain diameter): --d is missing" scaling --Rdim 0.05 &&
   says invalid_argument "init needs --out" init --d 0.005 --rho 2500 && says invalid_argument "init needs --rho" init --out "$work/q.data" --d 0.005 &&
   says invalid_argument "init needs --d" init --out "$work/q.data" --rho 2500 && says invalid_argument "fit needs --fit" fit --zm 3 --zm-err 0.1 &&
   says invalid_argument "fit needs a measurement" fit --fit ew && says invalid_argument "--zm-err" fit --fit ew --zm 3'

echo "cli-test: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
