#!/usr/bin/env python3
"""Summaries of the campaigns of docs/robustness.md section 7 (docs/campaigns/run.sh runs them).

    analyse.py cold OUT.txt CHECK.jsonl   cold tops: the library's solutions against the independent shot
    analyse.py capacity OUT.txt           refusals: coherence across N, statuses near the capacity, times
    analyse.py errors OUT.txt             error estimates (rtol 1e-6, 1e-8, 1e-10) against rtol 1e-12: bound, within 100 times
    analyse.py time OUT.txt...            the time campaign: CPU time quantiles of solves and targets, statuses, the slowest
Standard library only."""
import collections
import json
import sys


def fields(line):
    t = line.split()
    return {t[i]: t[i + 1] for i in range(len(t) - 1)}, t


def cold(out, check):
    rows = [fields(l)[0] for l in open(out)]
    ok = [r for r in rows if r['status'] == 'ok']
    coldr = [r for r in ok if float(r['minT']) < 1e-2]
    res = [json.loads(l) for l in open(check)]
    worst = dict(J=0.0, N=0.0)
    for r, c in zip(coldr, res):
        if c['status'] != 'reached':
            print('  NOT REACHED by the independent shot:', r)
            continue
        worst['J'] = max(worst['J'], abs(c['J_top_over_J0']))
        worst['N'] = max(worst['N'], abs(c['N'] / float(r['N']) - 1.0))
    print('cold: %d beds, %d solved, %d of them with T* below 1 %% of T0* (coldest %.2e of T0*)'
          % (len(rows), len(ok), len(coldr), min(float(r['minT']) for r in coldr)))
    print('  statuses:', dict(collections.Counter(r['status'] for r in rows)))
    print('  independent shot from each cold solution: max |J_top/J0| %.2e, max |N/N - 1| %.2e'
          % (worst['J'], worst['N']))


def capacity(out):
    beds, cur = [], None
    for line in open(out):
        if line.startswith('BED'):
            cur = dict(head=line.strip(), rows=[], cap=float(line.split()[-1]))
            beds.append(cur)
        elif line.startswith('  f') and cur is not None:
            d, _ = fields(line)
            cur['rows'].append(dict(f=float(d['f']), N=float(d['N']), st=d['status'], Nmax=float(d['N_max']),
                                    err=float(d['err']), kind=int(d['kind']), ms=float(d['ms'])))
    st = collections.Counter()
    bad = collections.Counter()
    spread, ms = [], []
    for b in beds:
        rs = b['rows']
        if not rs:
            continue
        st['beds'] += 1
        ref = [r for r in rs if r['st'] == 'too_dense']
        ok = [r for r in rs if r['st'] == 'ok']
        for r in rs:
            st[(r['f'], r['st'])] += 1
        for r in ref:
            ms.append(r['ms'])
            if not r['Nmax'] < r['N']:
                bad['a refusal names a capacity at or above its N'] += 1
        if ok and ref:
            if min(r['N'] for r in ref) < max(r['N'] for r in ok):
                bad['a refusal below a solved N'] += 1
        folds = [(r['Nmax'], r['err']) for r in ref if r['kind'] == 1]
        if any(abs(a[0] - b[0]) > a[1] + b[1] for i, a in enumerate(folds) for b in folds[i + 1:]):
            bad['capacities differ by more than their error bars'] += 1
            print('  beyond error bars: %s' % b['head'])
        caps = [r['Nmax'] for r in ref if r['kind'] == 1]
        if len(caps) > 1:
            s = (max(caps) - min(caps)) / sorted(caps)[len(caps) // 2]
            spread.append(s)
            if s > 1e-3:
                bad['capacities differ by more than 1e-3 across N'] += 1
                print('  spread %.2e: %s' % (s, b['head']))
    print('capacity: %d beds with a capacity, %d solves' % (st['beds'], sum(len(b['rows']) for b in beds)))
    print('  violations:', dict(bad) if bad else 'none')
    spread.sort()
    if spread:
        print('  spread of N_max across the N asked: median %.2e, max %.2e' % (spread[len(spread) // 2], spread[-1]))
    pairs = {k: v for k, v in st.items() if isinstance(k, tuple)}
    for f in sorted(set(k[0] for k in pairs)):
        print('  at %.4f N_max: %s' % (f, ', '.join('%s %d' % (k[1], v) for k, v in sorted(pairs.items()) if k[0] == f)))
    ms.sort()
    if ms:
        print('  refusal time: median %.2f ms, 90 %% %.2f ms, max %.2f ms' % (ms[len(ms) // 2], ms[int(0.9 * len(ms))], ms[-1]))


def errors(out):
    per = collections.defaultdict(list)
    for line in open(out):
        d, t = fields(line)
        law = t[0]
        zm, Tm = float(d['zm']), float(d['Tm'])
        iw = t.index('warn')
        warn = [int(x) for x in t[iw + 1:iw + 4]]
        ib = t.index('branch')
        if len(set(t[ib + 1:ib + 5])) != 1:
            continue  # a different solution of the same bed: not an error
        if int(d.get('refwarn', 0)) & 2:
            continue  # the reference's open cell has no limit either (top_unconverged): it measures no true error
        for k, tag in enumerate(('1e-06', '1e-08', '1e-10')):
            if warn[k] & 2:
                continue  # top_unconverged: the open cell has no limit
            i = t.index(tag)
            tz, ez, tT, eT = (float(x) for x in t[i + 1:i + 5])
            per[(tag, law)].append((tz, ez, tT, eT, zm, Tm))
            per[(tag, 'all')].append((tz, ez, tT, eT, zm, Tm))
    print('errors: estimate against the true error (rtol 1e-12 reference), open cells')
    print('  %-5s %-13s %5s %8s %10s %8s %8s %12s' % ('rtol', 'law', 'n', 'bound', 'within100', 'median', 'p90',
                                                     'per quantity'))
    for key in sorted(per):
        v = per[key]
        bound = sum(1 for tz, ez, tT, eT, _, _ in v if tz <= ez and tT <= eT) / len(v)
        true = [max(tz / abs(zm), tT / abs(Tm)) for tz, ez, tT, eT, zm, Tm in v]
        est = [max(ez / abs(zm), eT / abs(Tm)) for tz, ez, tT, eT, zm, Tm in v]
        ratio = sorted(e / max(tr, 1e-300) for e, tr in zip(est, true))
        within = sum(1 for e, tr in zip(est, true) if e <= 100 * tr) / len(v)
        q = [(tz, ez) for tz, ez, _, _, _, _ in v] + [(tT, eT) for _, _, tT, eT, _, _ in v]
        within_q = sum(1 for a, e in q if e <= 100 * a) / len(q)
        print('  %-5s %-13s %5d %7.1f%% %9.1f%% %8.3g %8.3g %11.1f%%' % (key[0], key[1], len(v), 100 * bound, 100 * within,
                                                                   ratio[len(ratio) // 2], ratio[int(0.9 * len(ratio))],
                                                                   100 * within_q))


def timing(outs):
    rows = []
    for out in outs:
        for l in open(out):
            d, t = fields(l)
            if t and t[0] in ('SOLVE', 'TARGET'):
                rows.append((t[0], float(d['ms']), d['status'], int(d['shots']), int(d['rhs']), l.strip()))
    for kind in ('SOLVE', 'TARGET'):
        v = sorted(r for r in rows if r[0] == kind)
        v.sort(key=lambda r: r[1])
        ms = [r[1] for r in v]
        q = lambda f: ms[min(len(ms) - 1, int(f * len(ms)))]
        st = collections.Counter(r[2] for r in v)
        print('time %s: %d calls, CPU ms median %.3g, 90 %% %.3g, 99 %% %.3g, max %.3g; most right-hand sides %d, shots %d'
              % (kind.lower(), len(v), q(0.5), q(0.9), q(0.99), ms[-1], max(r[4] for r in v), max(r[3] for r in v)))
        print('  statuses: ' + ', '.join('%s %d' % kv for kv in sorted(st.items())))
        for r in v[-3:]:
            print('  slow: ' + r[5])


if __name__ == '__main__':
    mode = sys.argv[1]
    if mode == 'cold':
        cold(sys.argv[2], sys.argv[3])
    elif mode == 'capacity':
        capacity(sys.argv[2])
    elif mode == 'errors':
        errors(sys.argv[2])
    elif mode == 'time':
        timing(sys.argv[2:])
