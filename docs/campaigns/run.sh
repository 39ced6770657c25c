#!/bin/sh
# The random campaigns of docs/robustness.md section 7: cold tops (checked by validate/independent_shot.py),
# capacities across N, error estimates against rtol 1e-12, and the worst case in time over the accepted
# domain (two seeds). Run from the repository's root:
#     sh docs/campaigns/run.sh [COUNT_COLD COUNT_CAPACITY COUNT_ERRORS COUNT_TIME]   (defaults 2000 200 1000 600)
# Writes build/campaigns/*.txt and prints the summaries; about a minute and a half on a 2-core machine.
set -eu
NC=${1:-2000}; NK=${2:-200}; NE=${3:-1000}; NT=${4:-600}
D=build/campaigns
mkdir -p $D
${CC:-cc} -std=c99 -O2 -I. -o $D/campaigns docs/campaigns/campaigns.c -lm
$D/campaigns cold "$NC" 7 > $D/cold.txt &
$D/campaigns errors "$NE" 4242 > $D/errors.txt &
$D/campaigns sides 300 5 > $D/sides.txt &
$D/campaigns capacity "$NK" 300 > $D/capacity.txt
wait
# one process per core, so that CPU times are not shared
$D/campaigns time "$NT" 11 > $D/time1.txt &
$D/campaigns time "$NT" 12 > $D/time2.txt
wait
# the cold tops, one JSON line each, for the independent shot
python3 - "$D/cold.txt" > $D/cold.jsonl <<'PY'
import json, sys
for l in open(sys.argv[1]):
    t = l.split(); d = {t[i]: t[i + 1] for i in range(len(t) - 1)}
    if d.get('status') != 'ok' or float(d['minT']) >= 1e-2: continue
    inp = {'wh': 'warr-huntley'}.get(t[1], t[1])
    print(json.dumps(dict(flux=t[0], input=inp, eos='cs' if d['eos'] == '0' else 'ideal', R=float(d['R']), V=float(d['V']),
                          e=float(d['e']), ew=float(d['ew']), eb=float(d['eb']), ztop=float(d['ztop']),
                          eta0=float(d['eta0']), T0=float(d['T0']))))
PY
python3 validate/independent_shot.py < $D/cold.jsonl > $D/cold_check.jsonl
echo "# $(date -u), $(nproc) cores, $(${CC:-cc} --version | head -1)"
python3 docs/campaigns/analyse.py cold $D/cold.txt $D/cold_check.jsonl
python3 docs/campaigns/analyse.py capacity $D/capacity.txt
python3 docs/campaigns/analyse.py capacity $D/sides.txt
python3 docs/campaigns/analyse.py errors $D/errors.txt
python3 docs/campaigns/analyse.py time $D/time1.txt $D/time2.txt
