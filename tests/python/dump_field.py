#!/usr/bin/python3
"""Print the node coordinates and one point field of a porofrac .h5 time series as JSON.

    /usr/bin/python3 dump_field.py OUT/case.h5 FIELD

Output: {"coords": [[x, y, z], ...], "steps": [{"time": t, "values": [...]}, ...]} with the
steps in order (scalars as numbers, vectors and tensors as lists). "coords" are the nodes of a
point field, and for a cell field (one row per cell) the cell centroids, the mean of the cell's
nodes (the centroid of a straight-sided tri6 / tet10).
"""
import json
import sys

import h5py


def main():
    path, field = sys.argv[1], sys.argv[2]
    with h5py.File(path, "r") as f:
        coords = f["mesh/geometry"][...].tolist()
        names = sorted((k for k in f if k.startswith("step_")), key=lambda k: int(k[5:]))
        steps = [{"time": float(f[k].attrs["time"]), "values": f[k][field][...].tolist()} for k in names]
        topology = f["mesh/topology"][...]
        if steps and len(steps[0]["values"]) == len(topology) != len(coords):
            nodes = f["mesh/geometry"][...]
            coords = nodes[topology].mean(axis=1).tolist()
    json.dump({"coords": coords, "steps": steps}, sys.stdout)


if __name__ == "__main__":
    main()
