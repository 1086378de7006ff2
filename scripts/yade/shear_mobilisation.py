#!/usr/bin/env python3
# How much of the Coulomb limit the contacts' shear forces use, in engine states
# (polyoracle-state/1, golden/README.md, "Engine states": YADE's from scripts/yade/export_state.py
# or scripts/yade/checkpoint_state.py, ours from `polyoracle state-at`).
#
#     scripts/yade/shear_mobilisation.py --friction PHI STATE.json [STATE.json ...]
#
# For every contact with a non-zero normal force: m = |F_s| / (tan(PHI) |F_n|), PHI the friction
# angle (rad) of the materials (one for all contacts: the pair's is tan(min(phi_1, phi_2))); m = 1
# is sliding, at the cap. Prints per state: the contacts, the quantiles of m (nearest rank) and
# how many are at the cap (m > 0.999). Also, for YADE's shared shear force: the cosine between
# each contact's shear force and the one before it in the file (projected onto the contact's
# tangent plane), whose median is near 1 when each contact inherits the previous one's force.
# Standard library only.

import argparse
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from common import dot, failer, load, norm, quantile  # noqa: E402

QUANTILES = (0.0, 0.1, 0.25, 0.5, 0.75, 0.9, 1.0)
fail = failer("shear_mobilisation.py", 2)


def vec(x, what):
    if not (isinstance(x, list) and len(x) == 3):
        raise ValueError("%s: expected three numbers" % what)
    return [float(c) for c in x]


def stats(path, tan_phi):
    doc, contacts = load(path, "polyoracle-state/1", "contacts", fail)
    if not isinstance(contacts, list):
        raise ValueError("contacts: expected a list")
    m, cosines, prev = [], [], None
    for k, c in enumerate(contacts):
        where = "contacts[%d]" % k
        fn = c.get("normal_force")
        n_mag = norm(vec(fn, where + ".normal_force")) if isinstance(fn, list) else abs(float(fn))
        fs = vec(c.get("shear_force"), where + ".shear_force")
        n = vec(c.get("normal"), where + ".normal")
        s_mag = norm(fs)
        if n_mag > 0:
            m.append(s_mag / (tan_phi * n_mag))
        if prev is not None and s_mag > 0:
            p = [a - dot(prev, n) * b for a, b in zip(prev, n)]
            p_mag = norm(p)
            if p_mag > 0:
                cosines.append(dot(p, fs) / (p_mag * s_mag))
        prev = fs
    m.sort()
    cosines.sort()
    engine = doc.get("engine", {}).get("name", "?")
    line = "%s (%s, step %s): %d contacts" % (path, engine, doc.get("step"), len(m))
    if m:
        line += "; |F_s| / (tan(phi) |F_n|) at %s: %s; at the cap: %d" % (
            ", ".join("%g" % q for q in QUANTILES),
            ", ".join("%.4g" % quantile(m, q) for q in QUANTILES),
            sum(1 for x in m if x > 0.999))
    if cosines:
        line += "; cosine with the previous contact's shear force, median %.3f" % quantile(cosines, 0.5)
    return line


def main():
    ap = argparse.ArgumentParser(description="Shear mobilisation of the contacts of engine states")
    ap.add_argument("--friction", type=float, required=True, help="friction angle (rad)")
    ap.add_argument("states", nargs="+")
    a = ap.parse_args()
    if not (0 < a.friction < math.pi / 2):
        fail("--friction: expected an angle in (0, pi/2) rad")
    for path in a.states:
        try:
            print(stats(path, math.tan(a.friction)))
        except (ValueError, TypeError, AttributeError) as e:
            fail("%s: %s" % (path, e))
    return 0


if __name__ == "__main__":
    sys.exit(main())
