#!/usr/bin/python3
"""Print the per-component minimum and maximum of a field of a porofrac .h5 file as JSON.

    /usr/bin/python3 field_range.py OUT/case.h5 FIELD [--step K]

Output: {"rows": N, "min": [...], "max": [...]} (one entry per component).
"""
import argparse
import json
import sys

import h5py
import numpy as np


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("h5")
    ap.add_argument("field")
    ap.add_argument("--step", type=int, default=0)
    args = ap.parse_args()
    name = f"step_{args.step}/{args.field}"
    with h5py.File(args.h5, "r") as f:
        if name not in f:
            sys.exit(f"{args.h5}: no dataset {name}")
        data = f[name][...]
    data = data.reshape(len(data), -1)
    print(json.dumps({"rows": len(data), "min": data.min(axis=0).tolist(), "max": data.max(axis=0).tolist()}))


if __name__ == "__main__":
    main()
