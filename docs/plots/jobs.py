#!/usr/bin/env python3
"""Writes the job documents behind the figures of docs/validation.md.

    python3 docs/plots/jobs.py OUTDIR

Run from the repository root (docs/plots/make_plots.sh does). Every job is
built from the project's own example files, so a change to examples/grounds,
examples/tracks or the example jobs changes the figures:

  dispersion_softer, dispersion_ledsgard   examples/dispersion_*.json as they are
  receptance_<ground>_<track>              examples/grounds + examples/tracks, receiver y = z = 0
  receptance_ledsgard_<contact>            Ledsgard (tables 8.1, 8.2) on the three contacts, 1..100 Hz
  sweep_<ground>_<track>                   the same sites, speeds 40..180 m/s, a fixed small grid
  field_x2000_70kmh, field_x2000_200kmh    examples/ledsgard_x2000_*_field.json as they are

The grids are chosen to keep each job well under a minute; the sampling is
written into each job's "notes".
"""
import json
import math
import os
import sys


def load(path):
    with open(path) as f:
        return json.load(f)


def site(ground, track):
    return {"ground": load("examples/grounds/%s.json" % ground),
            "track": load("examples/tracks/%s.json" % track)}


GROUNDS = {"stiffer": "stiffer_table_1_6", "softer": "softer_table_1_7"}
TRACKS = {"lighter": "lighter_table_1_8", "heavier": "heavier_table_1_9"}

# Receptance (thesis fig 6.10): 1 Hz below 10 Hz, 0.5 Hz from 10 to 30 Hz where
# the three peaks are (thesis 16, 18, 22 Hz), 2 Hz from 30 to 50 Hz.
RECEPTANCE_FREQUENCIES = ([float(f) for f in range(1, 10)]
                          + [10 + 0.5 * i for i in range(41)]
                          + [float(f) for f in range(32, 51, 2)])
RECEPTANCE_SITES = [("stiffer", "lighter"), ("stiffer", "heavier"), ("softer", "lighter")]

# Speed sweep (thesis fig 6.22): every 10 m/s; one small grid for every site
# (period 200 m, spacing 0.098 m) so that the four sweeps take ~15 s each.
SWEEP_SPEEDS = [float(v) for v in range(40, 181, 10)]
SWEEP_GRID = {"n": 2048, "dbeta": 2 * math.pi / 200,
              "notes": "period 200 m, n = 2048: chosen for the figure's run time"}
SWEEP_SITES = [("stiffer", "lighter"), ("stiffer", "heavier"),
               ("softer", "lighter"), ("softer", "heavier")]


def jobs():
    out = {
        "dispersion_softer": load("examples/dispersion_softer_table_1_7.json"),
        "dispersion_ledsgard": load("examples/dispersion_ledsgard_table_8_1.json"),
        "field_x2000_70kmh": load("examples/ledsgard_x2000_70kmh_field.json"),
        "field_x2000_200kmh": load("examples/ledsgard_x2000_200kmh_field.json"),
    }
    for g, t in RECEPTANCE_SITES:
        out["receptance_%s_%s" % (g, t)] = {
            "kind": "receptance",
            "notes": "docs/plots (thesis fig 6.10): %s ground, %s track, ground under the track" % (g, t),
            "site": site(GROUNDS[g], TRACKS[t]),
            "frequencies": RECEPTANCE_FREQUENCIES,
            "receivers": [{"y": 0.0, "z": 0.0}],
        }
    # Ledsgård's rail receptance on the three contacts (docs/model.md, "The
    # contact"): the centre line is active at 70-80 Hz; the rigid strip is
    # drawn beside the others in docs/validation.md §7 (docs/plots/contacts.gp)
    for contact in ("centre_line", "strip_mean", "rigid"):
        track = dict(load("examples/tracks/ledsgard_table_8_2.json"), contact=contact)
        out["receptance_ledsgard_%s" % contact] = {
            "kind": "receptance",
            "notes": "docs/plots (docs/model.md, the contact): Ledsgard, %s contact" % contact,
            "site": {"ground": load("examples/grounds/ledsgard_table_8_1.json"), "track": track},
            "frequencies": [float(f) for f in range(1, 101)],
            "receivers": [{"y": 0.0, "z": 0.0}],
        }
    for g, t in SWEEP_SITES:
        out["sweep_%s_%s" % (g, t)] = {
            "kind": "speed_sweep",
            "notes": "docs/plots (thesis fig 6.22): %s ground, %s track" % (g, t),
            "site": site(GROUNDS[g], TRACKS[t]),
            "speeds": SWEEP_SPEEDS,
            "grid": SWEEP_GRID,
        }
    return out


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: jobs.py OUTDIR")
    outdir = sys.argv[1]
    os.makedirs(outdir, exist_ok=True)
    for name, job in jobs().items():
        path = os.path.join(outdir, name + ".json")
        text = json.dumps(job, indent=1) + "\n"
        # rewrite only when changed, so make_plots.sh can reuse up-to-date results
        try:
            with open(path) as f:
                if f.read() == text:
                    print(path)
                    continue
        except FileNotFoundError:
            pass
        with open(path, "w") as f:
            f.write(text)
        print(path)


if __name__ == "__main__":
    main()
