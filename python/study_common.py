#!/usr/bin/python3
"""What python/study.py (which runs a study) and python/plot_study.py (which
plots it) share: the study's scenes and the reader of its CSV.  Both import
this module; neither imports the other at module level.

Run as a script it prints the scenes.
"""

import csv
import os
import sys

#: The study's scenes: options file (options/), Noh symmetry index nu,
#: particles per h and the default smoothing length h (cm).
SCENES = {
    "noh1d": {"opts": "noh-cylindrical-1d.opts", "nu": 2, "ppp": 2, "h": 2.0},
    "nohrz": {"opts": "noh-spherical-rz.opts", "nu": 3, "ppp": 1, "h": 1.4},
}


def read_csv(path):
    """Rows of a study CSV (dicts of strings), the last row of each key kept,
    in first-seen order.  Missing file -> []."""
    if not os.path.exists(path):
        return []
    rows = {}
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            if row.get("key") and None not in row and all(v is not None for v in row.values()):
                rows[row["key"]] = row
    return list(rows.values())


def main(argv=None):
    import argparse
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.parse_args(argv)
    for name, scene in SCENES.items():
        print(f"{name}: options/{scene['opts']}, nu = {scene['nu']}, {scene['ppp']} particles per h, "
              f"h = {scene['h']} cm")
    return 0


if __name__ == "__main__":
    sys.exit(main())
