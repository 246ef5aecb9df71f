//! Multi-rank check of `porofrac::output`: writes a tri6 rectangle and a tet10 box with rows
//! split across ranks (on 3 ranks, rank 1 owns no cells), three steps of analytic point and cell
//! fields, and `<name>_expected.json` for `check_values.py`. The output must not depend on the
//! number of ranks:
//!
//! ```text
//! export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
//! cargo build -p porofrac --example output_mpi
//! mpirun -n 1 target/debug/examples/output_mpi /tmp/om1
//! mpirun -n 3 --oversubscribe target/debug/examples/output_mpi /tmp/om3
//! for m in tri6 tet10; do
//!   /usr/bin/python3 tests/python/check_values.py /tmp/om3/$m.xdmf /tmp/om1/$m.xdmf --rtol 0  # bitwise
//!   /usr/bin/python3 tests/python/check_values.py /tmp/om3/$m.xdmf /tmp/om3/${m}_expected.json
//! done
//! xvfb-run -a pvbatch tests/python/check_paraview.py /tmp/om3/tet10.xdmf --points 125 --cells 48 \
//!   --point-fields displacement,pressure --cell-fields stress,von_mises --steps 3 --volume 2 \
//!   --png /tmp/om3/tet10.png
//! xvfb-run -a pvbatch tests/python/check_paraview.py /tmp/om3/tri6.xdmf --points 63 --cells 24 \
//!   --point-fields displacement,pressure --cell-fields stress,von_mises --steps 3 --volume 2 \
//!   --png /tmp/om3/tri6.png
//! ```

use mpi::traits::*;
use petsc::Petsc;
use porofrac::output::{CellType, CrackGrid, OutputError, Writer};
use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// A replicated mesh in gmsh node order.
struct Mesh {
    coords: Vec<[f64; 3]>,
    cells: Vec<usize>,
    cell_type: CellType,
}

/// Adds one midside node per edge (numbered after the vertices, in order of first use).
fn quadratic(
    vertices: Vec<[f64; 3]>,
    linear: &[Vec<usize>],
    edges: &[(usize, usize)],
    ct: CellType,
) -> Mesh {
    let mut coords = vertices;
    let mut mid: HashMap<(usize, usize), usize> = HashMap::new();
    let mut cells = Vec::new();
    for c in linear {
        cells.extend_from_slice(c);
        for &(a, b) in edges {
            let key = (c[a].min(c[b]), c[a].max(c[b]));
            let id = *mid.entry(key).or_insert_with(|| {
                let (p, q) = (coords[key.0], coords[key.1]);
                coords.push([
                    0.5 * (p[0] + q[0]),
                    0.5 * (p[1] + q[1]),
                    0.5 * (p[2] + q[2]),
                ]);
                coords.len() - 1
            });
            cells.push(id);
        }
    }
    Mesh {
        coords,
        cells,
        cell_type: ct,
    }
}

/// [0, 2] x [0, 1] in 4 x 3 squares, two tri6 each: 63 nodes, 24 cells, area 2.
fn tri6_rectangle() -> Mesh {
    let (nx, ny) = (4, 3);
    let id = |i: usize, j: usize| j * (nx + 1) + i;
    let mut v = Vec::new();
    for j in 0..=ny {
        for i in 0..=nx {
            v.push([2.0 * i as f64 / nx as f64, j as f64 / ny as f64, 0.0]);
        }
    }
    let mut tris = Vec::new();
    for j in 0..ny {
        for i in 0..nx {
            tris.push(vec![id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
            tris.push(vec![id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
        }
    }
    quadratic(v, &tris, &[(0, 1), (1, 2), (2, 0)], CellType::Tri6)
}

/// [0, 1] x [0, 2] x [0, 1] in 2 x 2 x 2 cells, 6 positively oriented tet10 each (Kuhn):
/// 125 nodes, 48 cells, volume 2.
fn tet10_box() -> Mesh {
    let n = 2;
    let id = |i: usize, j: usize, k: usize| (k * (n + 1) + j) * (n + 1) + i;
    let mut v = Vec::new();
    for k in 0..=n {
        for j in 0..=n {
            for i in 0..=n {
                v.push([
                    i as f64 / n as f64,
                    2.0 * j as f64 / n as f64,
                    k as f64 / n as f64,
                ]);
            }
        }
    }
    let perms = [
        [0, 1, 2],
        [0, 2, 1],
        [1, 0, 2],
        [1, 2, 0],
        [2, 0, 1],
        [2, 1, 0],
    ];
    let mut tets = Vec::new();
    for k in 0..n {
        for j in 0..n {
            for i in 0..n {
                for p in perms {
                    let mut corner = [0usize; 3];
                    let mut t = vec![id(i, j, k)];
                    for axis in p {
                        corner[axis] = 1;
                        t.push(id(i + corner[0], j + corner[1], k + corner[2]));
                    }
                    let d = |a: usize, b: usize| -> [f64; 3] {
                        [v[b][0] - v[a][0], v[b][1] - v[a][1], v[b][2] - v[a][2]]
                    };
                    let (e1, e2, e3) = (d(t[0], t[1]), d(t[0], t[2]), d(t[0], t[3]));
                    let det = e1[0] * (e2[1] * e3[2] - e2[2] * e3[1])
                        - e1[1] * (e2[0] * e3[2] - e2[2] * e3[0])
                        + e1[2] * (e2[0] * e3[1] - e2[1] * e3[0]);
                    if det < 0.0 {
                        t.swap(1, 2);
                    }
                    tets.push(t);
                }
            }
        }
    }
    let gmsh_edges = [(0, 1), (1, 2), (2, 0), (3, 0), (3, 2), (3, 1)];
    quadratic(v, &tets, &gmsh_edges, CellType::Tet10)
}

fn displacement(p: [f64; 3], t: f64) -> [f64; 3] {
    [
        p[0] + 2.0 * p[1],
        (p[2] + 1.0).ln() + t,
        t * p[0] * p[1] - p[2],
    ]
}

fn pressure(p: [f64; 3], t: f64) -> f64 {
    1e6 * (1.0 + p[0] * p[0] + p[1] + t)
}

fn centroid(m: &Mesh, c: usize) -> [f64; 3] {
    let npc = m.cell_type.nodes_per_cell();
    let nv = if npc == 6 { 3 } else { 4 };
    let mut s = [0.0; 3];
    for &n in &m.cells[c * npc..c * npc + nv] {
        for (sd, xd) in s.iter_mut().zip(m.coords[n]) {
            *sd += xd / nv as f64;
        }
    }
    s
}

fn von_mises(m: &Mesh, c: usize, t: f64) -> f64 {
    let x = centroid(m, c);
    1e5 * (x[0] + 10.0 * x[1] + 100.0 * x[2]) + t
}

fn stress(m: &Mesh, c: usize, t: f64) -> [f64; 9] {
    let x = centroid(m, c);
    std::array::from_fn(|i| i as f64 * x[0] - x[1] * t + c as f64)
}

/// Contiguous block `(offset, count)` of `n` rows for `rank` out of `size`; with
/// `skip_middle`, rank 1 of 3 or more owns nothing (exercises an empty rank).
fn block(n: usize, rank: usize, size: usize, skip_middle: bool) -> (usize, usize) {
    let owns = |r: usize| !(skip_middle && size >= 3 && r == 1);
    let owners = (0..size).filter(|&r| owns(r)).count();
    let before = (0..rank).filter(|&r| owns(r)).count();
    let lo = n * before / owners;
    if !owns(rank) {
        return (lo, 0);
    }
    (lo, n * (before + 1) / owners - lo)
}

fn write(
    world: &mpi::topology::SimpleCommunicator,
    petsc: &Petsc,
    dir: &Path,
    name: &str,
    m: &Mesh,
) -> Result<(), OutputError> {
    let (rank, size) = (world.rank() as usize, world.size() as usize);
    let npc = m.cell_type.nodes_per_cell();
    let (n, nc) = (m.coords.len(), m.cells.len() / npc);
    let (n0, nn) = block(n, rank, size, false);
    let (c0, cn) = block(nc, rank, size, true);
    let mut w = Writer::create(
        world,
        petsc,
        dir,
        name,
        m.cell_type,
        n,
        n0,
        &m.coords[n0..n0 + nn],
        nc,
        c0,
        &m.cells[c0 * npc..(c0 + cn) * npc],
    )?;
    let times = [0.0, 0.1, 0.2];
    for &t in &times {
        w.begin_step(t)?;
        let u: Vec<f64> = m.coords[n0..n0 + nn]
            .iter()
            .flat_map(|&p| displacement(p, t))
            .collect();
        w.point_field("displacement", 3, &u)?;
        let p: Vec<f64> = m.coords[n0..n0 + nn]
            .iter()
            .map(|&x| pressure(x, t))
            .collect();
        w.point_field("pressure", 1, &p)?;
        let s: Vec<f64> = (c0..c0 + cn).flat_map(|c| stress(m, c, t)).collect();
        w.cell_field("stress", 9, &s)?;
        let vm: Vec<f64> = (c0..c0 + cn).map(|c| von_mises(m, c, t)).collect();
        w.cell_field("von_mises", 1, &vm)?;
        w.end_step()?;
    }
    w.close()?;
    println!(
        "rank {rank}/{size}: {name}: nodes {n0}..{} of {n}, cells {c0}..{} of {nc}",
        n0 + nn,
        c0 + cn
    );

    if rank == 0 {
        let t = times[2];
        let node_rows: Vec<usize> = (0..n).step_by(7).collect();
        let cell_rows: Vec<usize> = (0..nc).step_by(5).collect();
        let row = |i: usize, v: &[f64]| {
            let mut r = vec![serde_json::json!(i)];
            r.extend(v.iter().map(|x| serde_json::json!(x)));
            serde_json::Value::Array(r)
        };
        let expected = serde_json::json!({
            "rtol": 1e-14,
            "steps": times.len(),
            "times": times,
            "points": n,
            "cells": nc,
            "coordinates": node_rows.iter().map(|&i| row(i, &m.coords[i])).collect::<Vec<_>>(),
            "fields": {
                "displacement": {"step": 2, "rows": node_rows.iter().map(|&i| row(i, &displacement(m.coords[i], t))).collect::<Vec<_>>()},
                "pressure": {"time": t, "rows": node_rows.iter().map(|&i| row(i, &[pressure(m.coords[i], t)])).collect::<Vec<_>>()},
                "stress": {"step": -1, "rows": cell_rows.iter().map(|&c| row(c, &stress(m, c, t))).collect::<Vec<_>>()},
                "von_mises": [
                    {"step": 0, "rows": cell_rows.iter().map(|&c| row(c, &[von_mises(m, c, 0.0)])).collect::<Vec<_>>()},
                    {"step": 2, "center": "cell", "rows": cell_rows.iter().map(|&c| row(c, &[von_mises(m, c, t)])).collect::<Vec<_>>()}
                ]
            }
        });
        let path = dir.join(format!("{name}_expected.json"));
        std::fs::write(&path, serde_json::to_string_pretty(&expected).unwrap()).unwrap();
    }
    Ok(())
}

/// Errors on one rank must surface on every rank (no deadlock) and leave the writer usable.
fn fault_checks(world: &mpi::topology::SimpleCommunicator, petsc: &Petsc, dir: &Path) {
    let (rank, size) = (world.rank() as usize, world.size() as usize);
    let m = tri6_rectangle();
    let (n, nc) = (m.coords.len(), m.cells.len() / 6);
    let (n0, nn) = block(n, rank, size, false);
    let (c0, cn) = block(nc, rank, size, false);
    let mut w = Writer::create(
        world,
        petsc,
        dir,
        "faults",
        m.cell_type,
        n,
        n0,
        &m.coords[n0..n0 + nn],
        nc,
        c0,
        &m.cells[c0 * 6..(c0 + cn) * 6],
    )
    .unwrap();
    w.begin_step(0.0).unwrap();
    // The last rank passes one value too few.
    let short = usize::from(rank + 1 == size);
    let err = w.point_field("p", 1, &vec![0.0; nn - short]).unwrap_err();
    match (&err, short) {
        (OutputError::Invalid { .. }, 1) => {}
        (OutputError::OtherRank { rank: r, .. }, 0) if *r == size - 1 => {}
        _ if size == 1 => {}
        _ => panic!("rank {rank}: unexpected {err}"),
    }
    // Field names that differ between ranks.
    if size > 1 {
        let name = if rank == 0 { "a" } else { "b" };
        let err = w.point_field(name, 1, &vec![0.0; nn]).unwrap_err();
        assert!(err.to_string().contains("differ"), "rank {rank}: {err}");
    }
    w.point_field("p", 1, &vec![rank as f64; nn]).unwrap();
    // A crack grid on rank 0 only: an error everywhere, not a deadlock; then one on every rank
    // (rank 0's line3 cell only).
    let lip = [[0.0, 0.5, 0.0], [0.5, 0.5, 0.0], [0.25, 0.5, 0.0]];
    let n_lip = if rank == 0 { 3 } else { 0 };
    let opening = [1e-3];
    let fields = [("opening", 1, &opening[..n_lip / 3])];
    let grid = CrackGrid {
        coords: &lip[..n_lip],
        nodes_per_cell: 3,
        cell_fields: &fields,
    };
    if size > 1 {
        let err = w.crack_grid((rank == 0).then_some(&grid)).unwrap_err();
        assert!(err.to_string().contains("differ"), "rank {rank}: {err}");
    }
    w.crack_grid(Some(&grid)).unwrap();
    w.end_step().unwrap();
    // The index cannot be replaced: every rank gets the error, the old index stays.
    let squatter = dir.join("faults.xdmf.tmp");
    if rank == 0 {
        std::fs::create_dir(&squatter).unwrap();
    }
    w.begin_step(1.0).unwrap();
    let err = w.end_step().unwrap_err();
    assert!(
        err.to_string().contains("faults.xdmf.tmp"),
        "rank {rank}: {err}"
    );
    if rank == 0 {
        std::fs::remove_dir(&squatter).unwrap();
    }
    w.begin_step(2.0).unwrap();
    w.end_step().unwrap();
    w.close().unwrap();
    println!("rank {rank}/{size}: fault checks OK ({err})");
}

fn main() {
    let universe = mpi::initialize().expect("MPI initialised twice");
    let world = universe.world();
    // The writer goes through PETSc's HDF5 viewer: PETSc lives on the same communicator.
    let petsc = Petsc::init(&world, &[]).expect("PetscInitialize failed");
    let dir: PathBuf = std::env::args_os()
        .nth(1)
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("output_mpi"));
    let written = write(&world, &petsc, &dir, "tri6", &tri6_rectangle())
        .and_then(|()| write(&world, &petsc, &dir, "tet10", &tet10_box()));
    if let Err(e) = written {
        // Every rank gets the error. After an HDF5 failure (e.g. disk full) parallel HDF5 cannot
        // close the file consistently and MPI_Finalize would deadlock in HDF5's cleanup, so a
        // multi-rank run reports and aborts (the .xdmf still lists the completed steps).
        eprintln!("rank {}: {e}", world.rank());
        if world.size() > 1 {
            world.abort(1);
        }
        std::process::exit(1);
    }
    fault_checks(&world, &petsc, &dir);
    drop(petsc); // PetscFinalize before the MPI universe drops
}
