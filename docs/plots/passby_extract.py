#!/usr/bin/env python3
"""Columns for the pass-by figures: python3 passby_extract.py RESULTS_DIR DATA_DIR

For every RESULTS_DIR/NAME.json of kind passby, DATA_DIR/NAME_y<Y>.dat holds
per one-third octave band: nominal centre (Hz), quasi-static, dynamic, total
vertical velocity level (dB re 1e-9 m/s; -999 for an empty part)."""
import json, os, sys

src, dst = sys.argv[1], sys.argv[2]
os.makedirs(dst, exist_ok=True)
for name in sorted(os.listdir(src)):
    if not name.endswith('.json'):
        continue
    try:
        r = json.load(open(os.path.join(src, name)))
    except ValueError:
        continue
    if r.get('kind') != 'passby':
        continue
    for rec in r['receivers']:
        t = rec['third_octave']
        with open(os.path.join(dst, '%s_y%g.dat' % (name[:-5], rec['y'])), 'w') as f:
            for i, fc in enumerate(t['frequency']):
                v = [t[k][i] for k in ('velocity_level_quasi_static', 'velocity_level_dynamic',
                                       'velocity_level_total')]
                f.write('%g %s\n' % (fc, ' '.join('%.3f' % (x if x is not None else -999) for x in v)))
