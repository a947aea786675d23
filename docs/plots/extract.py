#!/usr/bin/env python3
"""Turns railvib result documents into gnuplot data files.

    python3 docs/plots/extract.py RESULTS_DIR DATA_DIR

Reads RESULTS_DIR/<job>.json (written by make_plots.sh) and writes, in DATA_DIR,
whitespace-separated columns with a '#' header naming each column and its unit,
and one <job>.gp per job of gnuplot variables (wave speeds, cut-ons, peaks,
core_version) that the .gp files load. Standard library only.
"""
import glob
import json
import math
import os
import sys


def cabs(z):
    return math.hypot(z[0], z[1])


def write_columns(path, header, rows):
    with open(path, "w") as f:
        f.write("# " + header + "\n")
        for row in rows:
            if row is None:
                f.write("\n")  # a blank line: gnuplot starts a new line segment
            else:
                f.write(" ".join("%.10g" % v for v in row) + "\n")


def write_vars(path, pairs):
    with open(path, "w") as f:
        for k, v in pairs:
            f.write('%s = "%s"\n' % (k, v) if isinstance(v, str) else "%s = %.10g\n" % (k, v))


def dispersion(name, r, data):
    ws = r["wave_speeds"]
    base = ws["base"]
    pairs = [("core_version", r["core_version"]), ("max_frequency", r["max_frequency"]),
             ("n_layers", len(ws["layers"]))]
    if base is not None:
        pairs += [("cs_base", base["shear"]), ("cr_base", base["rayleigh"])]
    for i, layer in enumerate(ws["layers"], 1):
        pairs += [("cs_layer%d" % i, layer["shear"]), ("cr_layer%d" % i, layer["rayleigh"])]
    for fam in ("psv", "sh"):
        if fam not in r:
            continue
        rows = []
        for c in r[fam]["curves"]:
            rows += [(f, k, c["mode"]) for f, k in zip(c["frequency"], c["wavenumber"])]
            rows.append(None)
        write_columns(os.path.join(data, "%s_%s.dat" % (name, fam)),
                      "frequency (Hz)  wavenumber (rad/m)  mode", rows)
        # cut-ons lie on the half-space shear line k = 2 pi f / c_s
        cs = base["shear"] if base is not None else float("inf")
        cut = [(f, 2 * math.pi * f / cs) for f in r[fam]["cut_on_frequencies"]]
        write_columns(os.path.join(data, "%s_%s_cut_on.dat" % (name, fam)),
                      "cut-on frequency (Hz)  wavenumber on the half-space shear line (rad/m)", cut)
        pairs += [("n_modes_%s" % fam, len(r[fam]["curves"])), ("n_cut_on_%s" % fam, len(cut))]
    write_vars(os.path.join(data, name + ".gp"), pairs)


def peak_of_samples(xs, ys):
    """Largest sample, refined by the parabola through it and its neighbours."""
    i = max(range(len(ys)), key=lambda j: ys[j])
    if 0 < i < len(ys) - 1:
        x0, x1, x2 = xs[i - 1], xs[i], xs[i + 1]
        y0, y1, y2 = ys[i - 1], ys[i], ys[i + 1]
        d = (x0 - x1) * (x0 - x2) * (x1 - x2)
        a = (x2 * (y1 - y0) + x1 * (y0 - y2) + x0 * (y2 - y1)) / d
        b = (x2 * x2 * (y0 - y1) + x1 * x1 * (y2 - y0) + x0 * x0 * (y1 - y2)) / d
        if a < 0:
            return -b / (2 * a), ys[i]
    return xs[i], ys[i]


def receptance(name, r, data):
    f = r["frequencies"]
    ground = [cabs(z) for z in r["ground"][0]]
    rail = [cabs(z) for z in r["rail"]]
    write_columns(os.path.join(data, name + ".dat"),
                  "frequency (Hz)  |ground receptance| at y = 0 (m/N)  |rail receptance| (m/N)  "
                  "Re, Im rail receptance (m/N)",
                  zip(f, ground, rail, [z[0] for z in r["rail"]], [z[1] for z in r["rail"]]))
    fp, gp = peak_of_samples(f, ground)
    write_vars(os.path.join(data, name + ".gp"),
               [("core_version", r["core_version"]), ("peak_frequency", fp), ("peak_value", gp),
                ("n_warnings", len(r["warnings"]))])
    for w in r["warnings"]:
        print("%s: warning: %s" % (name, w), file=sys.stderr)


def sweep(name, r, data):
    c = r["speeds"]
    g = r["max_ground_displacement"]
    write_columns(os.path.join(data, name + ".dat"),
                  "speed (m/s)  max ground displacement (m/N)  max rail displacement (m/N)",
                  zip(c, g, r["max_rail_displacement"]))
    cp = r["peak_response_speed"]
    # the height of the drawn (piecewise linear) curve at the peak speed
    gp = max(g)
    for j in range(len(c) - 1):
        if c[j] <= cp <= c[j + 1]:
            gp = g[j] + (g[j + 1] - g[j]) * (cp - c[j]) / (c[j + 1] - c[j])
    write_vars(os.path.join(data, name + ".gp"),
               [("core_version", r["core_version"]), ("peak_speed", cp), ("peak_value", gp),
                ("grid_n", r["grid"]["n"]), ("grid_period", r["grid"]["period"])])
    for w in r["warnings"]:
        print("%s: warning: %s" % (name, w), file=sys.stderr)


def field(name, r, data):
    names = r["node_names"]
    cols = [r["x"]] + [[v * 1e3 for v in r["nodes"][i]] for i in range(len(names))]
    write_columns(os.path.join(data, name + ".dat"),
                  "x (m)  " + "  ".join("%s (mm, downwards)" % n for n in names), zip(*cols))
    write_columns(os.path.join(data, name + "_axles.dat"), "axle position (m)  load (kN)",
                  [(a["position"], a["load"] / 1e3) for a in r["axles"]])
    pos = [a["position"] for a in r["axles"]]
    pairs = [("core_version", r["core_version"]), ("speed", r["speed"]),
             ("speed_kmh", r["speed"] * 3.6), ("first_axle", max(pos)), ("last_axle", min(pos)),
             ("grid_period", r["grid"]["period"])]
    for i, n in enumerate(names):
        v = r["nodes"][i]
        pairs += [("col_%s" % n, i + 2), ("max_%s" % n, max(v) * 1e3), ("min_%s" % n, min(v) * 1e3)]
    write_vars(os.path.join(data, name + ".gp"), pairs)
    for w in r["warnings"]:
        print("%s: warning: %s" % (name, w), file=sys.stderr)


KINDS = {"dispersion": dispersion, "receptance": receptance, "speed_sweep": sweep,
         "moving_load_field": field}


def main():
    if len(sys.argv) != 3:
        sys.exit("usage: extract.py RESULTS_DIR DATA_DIR")
    results, data = sys.argv[1:]
    os.makedirs(data, exist_ok=True)
    for path in sorted(glob.glob(os.path.join(results, "*.json"))):
        name = os.path.splitext(os.path.basename(path))[0]
        with open(path) as f:
            r = json.load(f)
        KINDS[r["kind"]](name, r, data)


if __name__ == "__main__":
    main()
