#!/usr/bin/python3
"""Compare the data of a porofrac .xdmf/.h5 output with expected values.

Usage (Debian's python, which has h5py, numpy and meshio):

    /usr/bin/python3 tests/python/check_values.py OUT/case.xdmf EXPECTED.json
    /usr/bin/python3 tests/python/check_values.py OUT/case.xdmf OTHER/case.xdmf [--rtol R] [--atol A]

The first form checks the values listed in EXPECTED.json:

    {
      "rtol": 1e-9, "atol": 0.0,            # defaults for every check (these values if absent)
      "steps": 2,                           # number of time steps
      "times": [0.0, 0.5],                  # their times
      "points": 9, "cells": 2,              # rows of the mesh at every step (or a list per step)
      "coordinates": [[i, x, y, z], ...],   # node rows of the mesh of step 0 (or
                                            #   {"step": k, "rows": [...]})
      "fields": {
        "displacement": {"step": 0, "rows": [[i, ux, uy, uz], ...]},
        "von_mises": [{"step": -1, "rows": [[0, 1.5]], "rtol": 1e-6},
                      {"time": 0.5, "center": "cell", "grid": "bulk", "rows": [[1, 2.0]]}]
      },
      "norms": {                            # over all rows and components of a field
        "displacement": {"step": 0, "max_abs": 7.6e-4, "l2": 1.2e-2}
      }
    }

A field entry picks the step by "step" (index, negative counts from the end) or "time"; rows are
[global row index, component values...]; "center" ("node"/"cell") and "grid" (name of a grid
inside a spatial collection, default the first) disambiguate; "rtol"/"atol" override the
defaults. A value passes when |got - expected| <= atol + rtol * |expected|.

The second form compares two outputs (e.g. the same case on 1 and 3 ranks): same steps and
times, the same mesh up to the numbering of nodes and cells (matched by coordinates and centroids,
since each rank writes its own rows), and the same fields: max|a - b| <= atol + rtol * max|b| per
field (defaults 1e-12 / 0).

The time series read is the last temporal collection of the Domain, as meshio reads it (porofrac
writes the bulk last, after its `crack` collection of interface cells); --collection NAME picks
another by name (e.g. --collection crack; steps with an empty crack grid then have no rows).
Nodes at the same place (the copies of a node split by a crack, one per side) are told apart by
the mean centroid of their cells.

When all steps share one mesh, the file is also opened with meshio's XDMF TimeSeriesReader and
its step count and array names must agree with this script's own reading.

Exit status 0 when everything matches, 1 with one "FAIL:" line per mismatch otherwise, 2 for
unreadable input.
"""

import argparse
import json
import math
import os
import sys
import xml.etree.ElementTree as ET

import h5py
import numpy as np

XI_INCLUDE = "{http://www.w3.org/2001/XInclude}include"
FAILURES = []
MAX_REPORTS = 10


def fail(msg):
    FAILURES.append(msg)
    print(f"check_values: FAIL: {msg}", file=sys.stderr)


class InputError(Exception):
    pass


# ------------------------------------------------------------------------ reading the xdmf


class Output:
    """An XDMF time series read with ElementTree and h5py (no XDMF library involved)."""

    def __init__(self, path, collection_name=None):
        self.path = path
        self.dir = os.path.dirname(os.path.abspath(path))
        self.h5 = {}
        try:
            root = ET.parse(path).getroot()
        except (OSError, ET.ParseError) as e:
            raise InputError(f"{path}: cannot parse XML: {e}")
        if root.tag != "Xdmf":
            raise InputError(f"{path}: root element is <{root.tag}>, not <Xdmf>")
        domain = root.find("Domain")
        if domain is None:
            raise InputError(f"{path}: no <Domain>")
        collections = [
            g for g in domain.findall("Grid")
            if g.get("GridType") == "Collection" and g.get("CollectionType") == "Temporal"
        ]
        if collection_name is not None:
            collections = [g for g in collections if g.get("Name") == collection_name]
            if not collections:
                raise InputError(f"{path}: no temporal collection named {collection_name!r}")
        if not collections:
            raise InputError(f"{path}: no temporal collection grid")
        # meshio's choice: the last one.
        collection = collections[-1]
        self.collection_name = collection_name
        # meshio-style files keep the mesh in a uniform grid outside the collection.
        self.fallback_mesh = next(
            (g for g in domain.findall("Grid") if g.get("GridType", "Uniform") == "Uniform"), None
        )
        self.steps = [g for g in collection if g.tag == "Grid"]
        self.times = []
        for k, g in enumerate(self.steps):
            t = g.find("Time")
            if t is None:
                raise InputError(f"{path}: step {k} has no <Time>")
            self.times.append(float(t.get("Value")))

    def close(self):
        for f in self.h5.values():
            f.close()

    def grid(self, k, name=None):
        """The uniform grid of step k (inside a spatial collection: the one named `name`)."""
        g = self.steps[k]
        if g.get("GridType") == "Collection":
            subs = [s for s in g if s.tag == "Grid"]
            if not subs:
                raise InputError(f"{self.path}: step {k} is an empty collection")
            if name is None:
                return subs[0]
            for s in subs:
                if s.get("Name") == name:
                    return s
            raise InputError(f"{self.path}: step {k} has no grid {name!r} ({[s.get('Name') for s in subs]})")
        if name is not None and g.get("Name") != name:
            raise InputError(f"{self.path}: step {k} has one grid, {g.get('Name')!r}, not {name!r}")
        return g

    def data_item(self, item, where):
        fmt = item.get("Format", "XML")
        dims = [int(d) for d in item.get("Dimensions").split()]
        text = (item.text or "").strip()
        if fmt == "XML":
            return np.array(text.split(), dtype=float).reshape(dims)
        if fmt != "HDF":
            raise InputError(f"{self.path}: {where}: unsupported DataItem Format {fmt!r}")
        if ":" not in text:
            raise InputError(f"{self.path}: {where}: HDF reference {text!r} is not file:path")
        fname, h5path = text.split(":", 1)
        full = os.path.join(self.dir, fname)
        if full not in self.h5:
            try:
                self.h5[full] = h5py.File(full, "r")
            except OSError as e:
                raise InputError(f"{self.path}: {where}: cannot open {full}: {e}")
        f = self.h5[full]
        if h5path not in f:
            raise InputError(f"{self.path}: {where}: {fname} has no dataset {h5path}")
        data = f[h5path][()]
        if list(data.shape) != dims:
            raise InputError(f"{self.path}: {where}: {fname}:{h5path} has shape {list(data.shape)}, xdmf says {dims}")
        return data

    def _mesh_part(self, g, tag, k):
        part = g.find(tag)
        if part is None and g.find(XI_INCLUDE) is not None and self.fallback_mesh is not None:
            part = self.fallback_mesh.find(tag)
        if part is None:
            raise InputError(f"{self.path}: step {k} has no <{tag}>")
        item = part.find("DataItem")
        if item is None:
            # An empty grid (a step without crack cells): no data.
            top = g.find("Topology")
            if top is not None and top.get("NumberOfElements") == "0":
                npc = int(top.get("NodesPerElement", "1"))
                return part, np.zeros((0, npc if tag == "Topology" else 3))
            raise InputError(f"{self.path}: step {k} <{tag}> has no DataItem")
        return part, self.data_item(item, f"step {k} {tag}")

    def mesh(self, k, grid=None):
        """(points N x 3, topology type, connectivity M x npc, mesh key) of step k."""
        g = self.grid(k, grid)
        geo, points = self._mesh_part(g, "Geometry", k)
        if geo.get("GeometryType", "XYZ") == "XY":
            points = np.column_stack([points, np.zeros(len(points))])
        top, cells = self._mesh_part(g, "Topology", k)
        ttype = top.get("TopologyType") or top.get("Type")
        key = tuple((getattr(p.find("DataItem"), "text", None) or "").strip() for p in (geo, top))
        return points, ttype, cells, key

    def fields(self, k, grid=None):
        """{(name, center): array} of step k."""
        out = {}
        for a in self.grid(k, grid).findall("Attribute"):
            center = a.get("Center", "Node").lower()
            out[(a.get("Name"), center)] = self.data_item(a.find("DataItem"), f"step {k} attribute {a.get('Name')}")
        return out


# ------------------------------------------------------------------------ checks


def as_rows(a):
    a = np.asarray(a, dtype=float)
    return a.reshape(len(a), -1) if a.ndim != 2 else a


def compare_rows(what, got, rows, rtol, atol):
    """got: N x c array; rows: [[i, v0, v1, ...], ...]."""
    got = as_rows(got)
    bad = 0
    for r in rows:
        i, expected = int(r[0]), np.asarray(r[1:], dtype=float)
        if not 0 <= i < len(got):
            fail(f"{what}: row {i} out of range (0..{len(got) - 1})")
            bad += 1
            continue
        if expected.size != got.shape[1]:
            fail(f"{what}: row {i}: {expected.size} expected values but the data has {got.shape[1]} components")
            bad += 1
            continue
        ok = np.abs(got[i] - expected) <= atol + rtol * np.abs(expected)
        if not np.all(ok):
            bad += 1
            if bad <= MAX_REPORTS:
                fail(f"{what}: row {i}: got {got[i].tolist()}, expected {expected.tolist()} (rtol {rtol}, atol {atol})")
    if bad > MAX_REPORTS:
        fail(f"{what}: {bad} rows differ in total")
    return bad == 0


def pick_step(out, spec, what):
    if "time" in spec:
        t = float(spec["time"])
        for k, tk in enumerate(out.times):
            if math.isclose(tk, t, rel_tol=1e-12, abs_tol=1e-300):
                return k
        raise InputError(f"{what}: no step at time {t} (times {out.times})")
    k = int(spec.get("step", 0))
    if not -len(out.steps) <= k < len(out.steps):
        raise InputError(f"{what}: step {k} out of range ({len(out.steps)} steps)")
    return k % len(out.steps)


def per_step(value, n):
    return value if isinstance(value, list) else [value] * n


def check_expected(out, exp):
    rtol = float(exp.get("rtol", 1e-9))
    atol = float(exp.get("atol", 0.0))
    n = len(out.steps)
    if "steps" in exp and n != int(exp["steps"]):
        fail(f"{out.path}: {n} steps, expected {exp['steps']}")
    if "times" in exp:
        want = [float(t) for t in exp["times"]]
        if len(want) != n or not all(math.isclose(a, b, rel_tol=1e-12, abs_tol=1e-300) for a, b in zip(out.times, want)):
            fail(f"{out.path}: times {out.times}, expected {want}")
    for key, idx in (("points", 0), ("cells", 2)):
        if key in exp:
            counts = per_step(exp[key], n)
            if len(counts) != n:
                fail(f"{out.path}: '{key}' lists {len(counts)} values for {n} steps")
                continue
            for k in range(n):
                have = len(out.mesh(k)[idx])
                if have != int(counts[k]):
                    fail(f"{out.path}: step {k}: {have} {key}, expected {counts[k]}")
    if "coordinates" in exp:
        spec = exp["coordinates"]
        spec = spec if isinstance(spec, dict) else {"step": 0, "rows": spec}
        k = pick_step(out, spec, "coordinates")
        compare_rows(f"coordinates (step {k})", out.mesh(k, spec.get("grid"))[0], spec["rows"],
                     float(spec.get("rtol", rtol)), float(spec.get("atol", atol)))
    for name, specs in exp.get("fields", {}).items():
        for spec in specs if isinstance(specs, list) else [specs]:
            k = pick_step(out, spec, name)
            fields = out.fields(k, spec.get("grid"))
            center = spec.get("center")
            matches = [(n_, c) for (n_, c) in fields if n_ == name and (center is None or c == center)]
            if not matches:
                fail(f"{name}: not in step {k} (fields: {sorted(fields)})")
                continue
            if len(matches) > 1:
                fail(f"{name}: ambiguous in step {k} (give \"center\"): {matches}")
                continue
            compare_rows(f"{name} (step {k}, t = {out.times[k]})", fields[matches[0]], spec["rows"],
                         float(spec.get("rtol", rtol)), float(spec.get("atol", atol)))
    check_norms(out, exp.get("norms", {}), rtol)


def canonical_order(points, cells):
    """Node order by coordinates and cell order by centroid, plus the connectivity in canonical
    node numbers: two runs on different numbers of ranks number nodes and cells differently (each
    rank writes its own block of rows), but the same mesh gives the same canonical form. Nodes at
    the same place (copies of a node split by a crack) are ordered by the mean centroid of their
    cells, which lie on different sides of the crack."""
    conn = cells.astype(np.int64)
    if conn.ndim == 1:
        conn = conn.reshape(len(conn), 1)
    centroids = points[conn].mean(axis=1) if len(conn) else np.zeros((0, 3))
    side = np.zeros((len(points), 3))
    count = np.zeros(len(points))
    np.add.at(side, conn.ravel(), np.repeat(centroids, conn.shape[1], axis=0))
    np.add.at(count, conn.ravel(), 1.0)
    side = np.round(side / np.maximum(count, 1.0)[:, None], 10)
    key = np.hstack([np.round(points, 10), side])
    node_order = np.lexsort(key.T[::-1])
    canonical = np.empty(len(points), dtype=np.int64)
    canonical[node_order] = np.arange(len(points))
    cell_order = np.lexsort(np.round(centroids, 10).T[::-1])
    return node_order, cell_order, np.sort(canonical[conn][cell_order], axis=1)


def check_same(a, b, rtol, atol):
    """Same steps, mesh and fields; a field passes when max|x - y| <= atol + rtol * max|y| (normwise,
    so values near zero are judged on the field's scale)."""
    if len(a.steps) != len(b.steps):
        fail(f"{a.path} has {len(a.steps)} steps, {b.path} has {len(b.steps)}")
    for k in range(min(len(a.steps), len(b.steps))):
        where = f"step {k}"
        if not math.isclose(a.times[k], b.times[k], rel_tol=rtol, abs_tol=atol):
            fail(f"{where}: time {a.times[k]} vs {b.times[k]}")
        pa, ta, ca, _ = a.mesh(k)
        pb, tb, cb, _ = b.mesh(k)
        if ta != tb or ca.shape != cb.shape or pa.shape != pb.shape:
            fail(f"{where}: meshes differ ({ta} {pa.shape} {ca.shape} vs {tb} {pb.shape} {cb.shape})")
            continue
        na, cella, conna = canonical_order(pa, ca)
        nb, cellb, connb = canonical_order(pb, cb)
        if not np.allclose(pa[na], pb[nb], rtol=0, atol=1e-9 * max(1.0, np.abs(pa).max(initial=0.0))):
            fail(f"{where}: geometry differs")
            continue
        if not np.array_equal(conna, connb):
            fail(f"{where}: topology differs")
            continue
        fa, fb = a.fields(k), b.fields(k)
        if sorted(fa) != sorted(fb):
            fail(f"{where}: fields {sorted(fa)} vs {sorted(fb)}")
        for key in sorted(set(fa) & set(fb)):
            order_a, order_b = (na, nb) if key[1] == "node" else (cella, cellb)
            x, y = as_rows(fa[key])[order_a], as_rows(fb[key])[order_b]
            if x.shape != y.shape:
                fail(f"{where}: {key[0]} has shape {x.shape} vs {y.shape}")
                continue
            diff, scale = np.abs(x - y).max(initial=0.0), np.abs(y).max(initial=0.0)
            print(f"check_values: {where} {key[0]} ({key[1]}): max difference {diff:.3e}, relative {diff / max(scale, 1e-300):.3e}")
            if diff > atol + rtol * scale:
                fail(f"{where}: {key[0]} ({key[1]}): max difference {diff:.3e} exceeds {atol} + {rtol} * {scale:.3e}")


def check_norms(out, norms, rtol):
    """norms: {field: {"step": k, "max_abs": v, "l2": v}}: the largest absolute value and the
    Euclidean norm over all rows and components, as the solver computed them."""
    for name, spec in norms.items():
        k = pick_step(out, spec, name)
        fields = out.fields(k, spec.get("grid"))
        matches = [key for key in fields if key[0] == name]
        if len(matches) != 1:
            fail(f"{name}: {len(matches)} arrays of that name in step {k}")
            continue
        data = as_rows(fields[matches[0]])
        got = {"max_abs": float(np.abs(data).max()), "l2": float(np.sqrt((data * data).sum()))}
        for what in ("max_abs", "l2"):
            if what in spec:
                want = float(spec[what])
                if not abs(got[what] - want) <= float(spec.get("rtol", rtol)) * abs(want):
                    fail(f"{name} (step {k}): {what} {got[what]!r} in the file, the solver computed {want!r}")


def check_meshio(out):
    """meshio must read the file the same way (only possible when the mesh never changes)."""
    if out.collection_name is not None:
        return
    keys = {out.mesh(k)[3] for k in range(len(out.steps))}
    if len(keys) != 1 or any(g.get("GridType") == "Collection" for g in out.steps):
        return
    try:
        import meshio
    except ImportError:
        return
    try:
        with meshio.xdmf.TimeSeriesReader(out.path) as reader:
            points, cells = reader.read_points_cells()
            if reader.num_steps != len(out.steps):
                fail(f"meshio reads {reader.num_steps} steps, expected {len(out.steps)}")
            n_points = len(out.mesh(0)[0])
            if len(points) != n_points:
                fail(f"meshio reads {len(points)} points, expected {n_points}")
            for k in range(reader.num_steps):
                t, pd, cd = reader.read_data(k)
                ours = out.fields(k)
                want_p = sorted(n for n, c in ours if c == "node")
                want_c = sorted(n for n, c in ours if c == "cell")
                if abs(t - out.times[k]) > 1e-12 * max(1.0, abs(t)) or sorted(pd) != want_p or sorted(cd) != want_c:
                    fail(f"meshio step {k}: t = {t}, point data {sorted(pd)}, cell data {sorted(cd)}; "
                         f"expected t = {out.times[k]}, {want_p}, {want_c}")
    except Exception as e:  # meshio raises assorted exception types
        fail(f"meshio cannot read {out.path}: {type(e).__name__}: {e}")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("xdmf")
    ap.add_argument("expected", help="EXPECTED.json, or another .xdmf to compare with")
    ap.add_argument("--rtol", type=float, default=1e-12, help="for .xdmf comparison")
    ap.add_argument("--atol", type=float, default=0.0, help="for .xdmf comparison")
    ap.add_argument("--collection", help="the temporal collection to read (default: the last)")
    args = ap.parse_args()
    try:
        out = Output(args.xdmf, args.collection)
        print(f"check_values: {args.xdmf}: {len(out.steps)} steps, times {out.times}")
        if args.expected.endswith(".xdmf"):
            other = Output(args.expected, args.collection)
            check_same(out, other, args.rtol, args.atol)
            other.close()
        else:
            try:
                with open(args.expected) as f:
                    exp = json.load(f)
            except (OSError, ValueError) as e:
                raise InputError(f"{args.expected}: {e}")
            check_expected(out, exp)
        check_meshio(out)
        out.close()
    except InputError as e:
        print(f"check_values: ERROR: {e}", file=sys.stderr)
        return 2
    if FAILURES:
        print(f"check_values: {len(FAILURES)} check(s) failed for {args.xdmf}", file=sys.stderr)
        return 1
    print(f"check_values: OK {args.xdmf} ({args.expected})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
