//! Facet loads: a constant pressure over a closed boundary gives no net force; over one
//! side of a square it gives p * length; consistent P2 nodal loads; outward orientation.
#![allow(clippy::needless_range_loop)]

mod common;

use common::{boundary_facets, cube, square, Facets, Mesh};
use porofrac_physics::assembly::{
    assemble_boundary_residual, BoundaryTerm, FacetSet, Field, Interleaved, UniformCells, Zero,
};
use porofrac_physics::fe::CellKind;
use porofrac_physics::terms::{Pressure, Traction};

/// Residual of `term` over `facets`, summed per component.
fn net(
    mesh: &Mesh,
    facets: &Facets,
    ids: &[usize],
    term: &dyn BoundaryTerm,
) -> ([f64; 3], Vec<f64>) {
    let dim = mesh.kind.dim();
    let set = FacetSet {
        coords: &mesh.coords,
        topology: facets,
        facets: ids,
    };
    let fields = [Field::vector(dim, &Interleaved)];
    let mut r = vec![0.0; mesh.coords.len() * dim];
    assemble_boundary_residual(&set, &fields, &Zero, &[term], &mut r).unwrap();
    let mut s = [0.0; 3];
    for (d, v) in r.iter().enumerate() {
        s[d % dim] += v;
    }
    (s, r)
}

/// A smooth non-affine map that curves the boundary of the unit square / cube.
fn warp(mesh: &mut Mesh) {
    let dim = mesh.kind.dim();
    for x in mesh.coords.iter_mut() {
        let (a, b, c) = (x[0], x[1], x[2]);
        x[0] = a + 0.1 * (b * 2.0).sin() + 0.05 * c * c;
        x[1] = b + 0.15 * a * a - 0.05 * (3.0 * c).cos();
        if dim == 3 {
            x[2] = c + 0.1 * a * b;
        }
    }
}

#[test]
fn closed_boundary_has_zero_net_force() {
    let p = 3.5e6;
    // Curved P2 boundaries (the isoparametric facets are curved) and straight P1 ones.
    for (mut mesh, warped) in [
        (square(4, CellKind::Tri6, true), true),
        (square(4, CellKind::Tri3, true), true),
        (cube(2, CellKind::Tet10, true), true),
        (cube(2, CellKind::Tet4, false), false),
    ] {
        if warped {
            warp(&mut mesh);
        }
        let facets = boundary_facets(&mesh);
        let ids = facets.ids();
        let pressure = Pressure::new(|_, _| p);
        let (s, r) = net(&mesh, &facets, &ids, &pressure);
        let scale = r.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        assert!(scale > 0.0);
        for c in 0..3 {
            assert!(s[c].abs() < 1e-12 * p, "{:?}: net force {s:?}", mesh.kind);
        }
        // A linearly varying pressure p0 x gives int p n = p0 e_x |volume| (divergence
        // theorem); checked on the unit cube.
        if !warped {
            let lin = Pressure::new(|_, x: &[f64; 3]| p * x[0]);
            let (s, _) = net(&mesh, &facets, &ids, &lin);
            assert!(
                (s[0] - p).abs() < 1e-12 * p && s[1].abs() < 1e-12 * p && s[2].abs() < 1e-12 * p,
                "{s:?}"
            );
        }
    }
}

#[test]
fn pressure_on_a_square_side() {
    // Side x = 1 of the unit square: R = int v . (p n) sums to p * length along +x, i.e.
    // the load -p n L pushes into the body.
    let p = 2e6;
    for kind in [CellKind::Tri3, CellKind::Tri6] {
        let mesh = square(5, kind, false);
        let all = boundary_facets(&mesh);
        let ids: Vec<usize> = all
            .ids()
            .into_iter()
            .filter(|&f| {
                all.nodes[f * all.kind.n_nodes()..(f + 1) * all.kind.n_nodes()]
                    .iter()
                    .all(|&n| (mesh.coords[n][0] - 1.0).abs() < 1e-12)
            })
            .collect();
        assert_eq!(ids.len(), 5);
        let (s, _) = net(&mesh, &all, &ids, &Pressure::new(|_, _| p));
        assert!(
            (s[0] - p * 1.0).abs() < 1e-9 * p && s[1].abs() < 1e-9 * p,
            "{kind:?}: {s:?}"
        );
        // The same as a traction vector t = -p n.
        let (t, _) = net(&mesh, &all, &ids, &Traction::new(|_, _| [-p, 0.0, 0.0]));
        assert!((t[0] - s[0]).abs() < 1e-9 * p && t[1].abs() < 1e-9 * p);
        // A shear traction: R = -t L.
        let (t, _) = net(&mesh, &all, &ids, &Traction::new(|_, _| [0.0, 1e5, 0.0]));
        assert!((t[1] + 1e5).abs() < 1e-9 * 1e5 && t[0].abs() < 1e-9 * 1e5);
    }
}

#[test]
fn consistent_p2_loads_and_orientation() {
    // One Line3 of length L = 2 on x = 0, with the inside at x > 0: outward normal -x.
    // Consistent nodal loads of a constant pressure are p L (1/6, 1/6, 2/3) times n.
    let coords = vec![[0.0, 0.0, 0.0], [0.0, 2.0, 0.0], [0.0, 1.0, 0.0]];
    let p = 6.0;
    let fields = [Field::vector(2, &Interleaved)];
    for (nodes, orient) in [
        (vec![0, 1, 2], true),
        (vec![1, 0, 2], true),
        (vec![1, 0, 2], false),
    ] {
        let facets = Facets {
            kind: CellKind::Line3,
            nodes: nodes.clone(),
            inside: vec![[1.0, 1.0, 0.0]],
        };
        let plain = UniformCells {
            kind: CellKind::Line3,
            nodes: &nodes,
        };
        let term = Pressure::new(|_, _| p);
        let mut r = vec![0.0; 6];
        let set = if orient {
            FacetSet {
                coords: &coords,
                topology: &facets,
                facets: &[0],
            }
        } else {
            // Natural normal of (1, 0, 2): tangent -y rotated clockwise = -x, already outward.
            FacetSet {
                coords: &coords,
                topology: &plain,
                facets: &[0],
            }
        };
        assemble_boundary_residual(&set, &fields, &Zero, &[&term], &mut r).unwrap();
        let expect = [
            -p * 2.0 / 6.0,
            0.0,
            -p * 2.0 / 6.0,
            0.0,
            -p * 2.0 * 2.0 / 3.0,
            0.0,
        ];
        for d in 0..6 {
            assert!(
                (r[d] - expect[d]).abs() < 1e-13,
                "{nodes:?} orient {orient}: {r:?}"
            );
        }
    }
}

#[test]
fn facets_from_cells_point_outward() {
    // Facets taken straight from CellKind::facets of positively oriented cells need no
    // inside point: the net pressure force on the closed boundary is zero and each
    // facet's load points into the body.
    let mesh = cube(1, CellKind::Tet10, false);
    let with_inside = boundary_facets(&mesh);
    let plain = UniformCells {
        kind: with_inside.kind,
        nodes: &with_inside.nodes,
    };
    let ids = with_inside.ids();
    let fields = [Field::vector(3, &Interleaved)];
    let term = Pressure::new(|_, _| 1.0);
    let (mut a, mut b) = (
        vec![0.0; mesh.coords.len() * 3],
        vec![0.0; mesh.coords.len() * 3],
    );
    let set_a = FacetSet {
        coords: &mesh.coords,
        topology: &with_inside,
        facets: &ids,
    };
    let set_b = FacetSet {
        coords: &mesh.coords,
        topology: &plain,
        facets: &ids,
    };
    assemble_boundary_residual(&set_a, &fields, &Zero, &[&term], &mut a).unwrap();
    assemble_boundary_residual(&set_b, &fields, &Zero, &[&term], &mut b).unwrap();
    assert_eq!(a, b);
    // Face x = 1 (area 1, n = +x): the x-residuals of its nodes sum to p * 1; the other
    // faces adjacent to those nodes have n_x = 0.
    let fx: f64 = (0..mesh.coords.len())
        .filter(|&n| mesh.coords[n][0] == 1.0)
        .map(|n| a[3 * n])
        .sum();
    assert!((fx - 1.0).abs() < 1e-13, "{fx}");
}
