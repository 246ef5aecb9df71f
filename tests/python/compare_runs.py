#!/usr/bin/python3
"""Compare a point field of two porofrac runs node by node, independent of the rank count.

Runs on different numbers of ranks number their nodes differently (each rank writes its own block
of rows), so nodes are matched by their coordinates.

    /usr/bin/python3 compare_runs.py A.h5 B.h5 [--field displacement] [--step 0] [--rtol 1e-8]

Prints the relative difference max|a - b| / max|a| and exits 1 when it exceeds rtol.
"""
import argparse
import sys

import h5py
import numpy as np


def load(path, field, step):
    with h5py.File(path, "r") as f:
        xyz = f["mesh/geometry"][...]
        name = f"step_{step}/{field}"
        if name not in f:
            sys.exit(f"{path}: no dataset {name}")
        data = f[name][...]
    order = np.lexsort(np.round(xyz, 9).T[::-1])
    return xyz[order], data[order]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("a")
    ap.add_argument("b")
    ap.add_argument("--field", default="displacement")
    ap.add_argument("--step", type=int, default=0)
    ap.add_argument("--rtol", type=float, default=1e-8)
    args = ap.parse_args()
    xa, ua = load(args.a, args.field, args.step)
    xb, ub = load(args.b, args.field, args.step)
    if xa.shape != xb.shape or np.abs(xa - xb).max() > 1e-9 * max(1.0, np.abs(xa).max()):
        sys.exit(f"the two runs have different meshes ({xa.shape[0]} and {xb.shape[0]} nodes)")
    rel = np.abs(ua - ub).max() / np.abs(ua).max()
    print(f"{args.field}: max relative difference {rel:.3e} over {xa.shape[0]} nodes")
    if not rel <= args.rtol:
        sys.exit(f"difference {rel:.3e} exceeds rtol {args.rtol:.1e}")


if __name__ == "__main__":
    main()
