#!/bin/sh
# The random campaigns of docs/robustness.md section 7: cold tops (checked by validate/independent_shot.py),
# capacities across N, and error estimates against rtol 1e-12. Run from the repository's root:
#     sh docs/campaigns/run.sh [COUNT_COLD COUNT_CAPACITY COUNT_ERRORS]     (defaults 2000 200 1000)
# Writes build/campaigns/*.txt and prints the summaries; about half a minute on a 2-core machine.
set -eu
NC=${1:-2000}; NK=${2:-200}; NE=${3:-1000}
D=build/campaigns
mkdir -p $D
${CC:-cc} -std=c99 -O2 -I. -o $D/campaigns docs/campaigns/campaigns.c -lm
$D/campaigns cold "$NC" 7 > $D/cold.txt &
$D/campaigns errors "$NE" 4242 > $D/errors.txt &
$D/campaigns capacity "$NK" 300 > $D/capacity.txt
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
python3 docs/campaigns/analyse.py errors $D/errors.txt
