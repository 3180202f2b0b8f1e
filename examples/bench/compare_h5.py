#!/usr/bin/python3
"""compare.py A B: every dataset of every .h5 in dir A is in B's file and equal bit for bit
(datasets B has beyond A's -- the ParaView arrays of issue 13 -- are listed, not compared)."""
import sys, os, glob, h5py
a, b = sys.argv[1], sys.argv[2]
bad = 0; n = 0; extras = set()
for fa in sorted(glob.glob(os.path.join(a, "*.h5"))):
    fb = os.path.join(b, os.path.basename(fa))
    if not os.path.exists(fb): print("MISSING", fb); bad += 1; continue
    with h5py.File(fa, "r") as A, h5py.File(fb, "r") as B:
        na, nb = [], []
        A.visit(lambda k: na.append(k) if isinstance(A[k], h5py.Dataset) else None)
        B.visit(lambda k: nb.append(k) if isinstance(B[k], h5py.Dataset) else None)
        diff = [k for k in na if k not in B or A[k].shape != B[k].shape or A[k][()].tobytes() != B[k][()].tobytes()]
        extras |= {k.split("/")[-1] for k in set(nb) - set(na)}
        n += 1
        if diff: bad += 1; print("DIFF", os.path.basename(fa), diff[:5])
        else: print("same", os.path.basename(fa), len(na), "datasets")
print(f"{n - bad} of {n} files: every dataset of the first bitwise identical in the second; extra datasets in the second: {sorted(extras)}")
sys.exit(1 if bad else 0)
