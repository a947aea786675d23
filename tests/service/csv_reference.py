#!/usr/bin/env python3
"""csv_reference.py — the CSV of a result document by the rule of docs/service.md,
from its parsed tree (the daemon makes it while sending, from an index of the
stored text: server/daemon/results.c). The test compares the two.

    csv_reference.py RESULT.json    prints the CSV, or exits 3 when it has none

The rule: every object's "frequency" (else "frequencies") array of numbers is
the axis of the arrays below it, down to the next object with an axis of its
own; an array of the axis's length is a series (numbers; [re, im] pairs give
.../re and .../im), written one row per value as series,frequency,value, depth
first in document order; an array of another length is looked into.
"""
import json
import math
import sys

PATH_CAP = 2048


def num(x):
    x = float(x)
    if not math.isfinite(x):
        return "null"
    s = "%.15g" % x
    return s if float(s) == x else "%.17g" % x


def is_number(v):
    return v is None or (isinstance(v, (int, float)) and not isinstance(v, bool))


def number_array(a):
    return all(is_number(e) for e in a)


def complex_array(a):
    return len(a) > 0 and all(isinstance(e, list) and len(e) == 2 and number_array(e) for e in a)


def own_axis(o):
    a = o["frequency"] if "frequency" in o else o.get("frequencies")
    return a if isinstance(a, list) and len(a) > 0 and number_array(a) else None


def walk(node, path, axis, out):
    if isinstance(node, dict) and own_axis(node) is not None:
        axis = own_axis(node)
    n = len(axis) if axis is not None else -1
    members = node.items() if isinstance(node, dict) else enumerate(node)
    for k, m in members:
        if m is axis or not isinstance(m, (dict, list)):
            continue
        p = (path + "/" + str(k))[: PATH_CAP - 1]
        if isinstance(m, list) and len(m) == n:
            parts = [(p, None)] if number_array(m) else \
                [(p + "/re", 0), (p + "/im", 1)] if complex_array(m) else []
            for name, part in parts:
                for x, e in zip(axis, m):
                    v = e if part is None else e[part]
                    out.append("%s,%s,%s\n" % (name, num(x or 0), "" if v is None else num(v)))
        elif len(p) + 16 < PATH_CAP:
            walk(m, p, axis, out)


def main():
    with open(sys.argv[1], encoding="utf-8") as f:
        doc = json.load(f)
    if isinstance(doc, dict) and doc.get("kind") == "greens":
        sys.exit(3)  # no series by definition (frequency x wavenumber grids)
    out = []
    walk(doc, "", None, out)
    if not out:
        sys.exit(3)
    sys.stdout.write("series,frequency,value\n" + "".join(out))


if __name__ == "__main__":
    main()
