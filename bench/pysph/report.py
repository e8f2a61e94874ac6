#!/usr/bin/env python3
"""Side-by-side table of SPH dam-break throughput lines (JSON, one a line).

    python3 bench/pysph/report.py bench/pysph/results.jsonl [millsim.jsonl ...]

Reads every line with a "code" key (pysph, millsim, ...) and the keys
threads, fluid_particles, wall_particles, steps, seconds,
particle_steps_per_s, total_particle_steps_per_s; optional keys
rhs_evals_per_step (force/RHS evaluations per time step), tag, cpu_seconds.
For each thread count, prints each code's throughput, the throughput per RHS
evaluation (particle-steps/s x evals/step) where known, and the ratio to the
fastest PySPH "default" line at the same thread count (on a shared machine
the fastest run is the least disturbed one). Only the standard library.
"""
import json
import sys


def load(paths):
    rows = []
    for path in paths:
        with open(path) as fp:
            for n, line in enumerate(fp, 1):
                line = line.strip()
                if not line.startswith('{'):
                    continue
                try:
                    d = json.loads(line)
                except ValueError:
                    sys.stderr.write('%s:%d: not JSON, skipped\n' % (path, n))
                    continue
                if 'code' in d and 'particle_steps_per_s' in d:
                    rows.append(d)
    return rows


def main(argv):
    if len(argv) < 2:
        sys.stderr.write(__doc__)
        return 2
    rows = load(argv[1:])
    if not rows:
        sys.stderr.write('no result lines found\n')
        return 1
    ref = {}
    for d in rows:
        if d['code'] == 'pysph' and d.get('tag', 'default') in ('', 'default'):
            r = ref.get(d['threads'])
            if r is None or d['particle_steps_per_s'] > r['particle_steps_per_s']:
                ref[d['threads']] = d  # fastest default line per thread count
    hdr = ('code', 'tag', 'thr', 'fluid', 'wall', 'steps', 'seconds',
           'cpu_s', 'fluid p-steps/s', 'all p-steps/s', 'evals', 'fluid p-evals/s',
           'x best pysph')
    fmt = '%-8s %-22s %3s %7s %7s %5s %8s %8s %15s %14s %5s %15s %12s'
    print(fmt % hdr)
    for d in sorted(rows, key=lambda r: (r['threads'], r['code'] != 'pysph',
                                         r['code'], r.get('tag', ''))):
        ev = d.get('rhs_evals_per_step')
        per_eval = d['particle_steps_per_s'] * ev if ev else None
        r = ref.get(d['threads'])
        ratio = d['particle_steps_per_s'] / r['particle_steps_per_s'] if r else None
        print(fmt % (
            d['code'], (d.get('tag') or 'default')[:22], d['threads'],
            d['fluid_particles'], d['wall_particles'], d['steps'],
            '%.2f' % d['seconds'],
            '%.1f' % d['cpu_seconds'] if 'cpu_seconds' in d else '-',
            '%.4g' % d['particle_steps_per_s'],
            '%.4g' % d['total_particle_steps_per_s'],
            ev if ev else '?',
            '%.4g' % per_eval if per_eval else '-',
            '%.2f' % ratio if ratio else '-'))
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv))
