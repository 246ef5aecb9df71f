//! Reading gmsh meshes produced at test time from .geo strings.

mod common;

use std::f64::consts::PI;
use std::process::Command;

use common::*;
use porofrac_mesh::{gmsh, CellKind, GroupTarget, Mesh, MeshError};

const SQUARE: &str = r#"
DefineConstant[ lc = 0.1 ];
Point(1) = {0, 0, 0, lc}; Point(2) = {1, 0, 0, lc};
Point(3) = {1, 1, 0, lc}; Point(4) = {0, 1, 0, lc};
Line(1) = {1, 2}; Line(2) = {2, 3}; Line(3) = {3, 4}; Line(4) = {4, 1};
Curve Loop(1) = {LOOP};
Plane Surface(1) = {1};
Physical Surface("domain") = {1};
Physical Curve("bottom") = {1};
Physical Curve("top") = {3};
Physical Curve("boundary") = {1, 2, 3, 4};
Physical Point("origin") = {1};
"#;

fn square(ccw: bool) -> String {
    SQUARE.replace("LOOP", if ccw { "1, 2, 3, 4" } else { "-4, -3, -2, -1" })
}

const ANNULUS: &str = r#"
r = 0.5; R = 1.0; lc = 0.08;
Point(1) = {0, 0, 0, lc};
Point(2) = {r, 0, 0, lc}; Point(3) = {0, r, 0, lc}; Point(4) = {-r, 0, 0, lc}; Point(5) = {0, -r, 0, lc};
Point(6) = {R, 0, 0, lc}; Point(7) = {0, R, 0, lc}; Point(8) = {-R, 0, 0, lc}; Point(9) = {0, -R, 0, lc};
Circle(1) = {2, 1, 3}; Circle(2) = {3, 1, 4}; Circle(3) = {4, 1, 5}; Circle(4) = {5, 1, 2};
Circle(5) = {6, 1, 7}; Circle(6) = {7, 1, 8}; Circle(7) = {8, 1, 9}; Circle(8) = {9, 1, 6};
Curve Loop(1) = {5, 6, 7, 8}; Curve Loop(2) = {1, 2, 3, 4};
Plane Surface(1) = {1, 2};
Physical Surface("rock") = {1};
Physical Curve("inner") = {1, 2, 3, 4};
Physical Curve("outer") = {5, 6, 7, 8};
"#;

pub const BOX: &str = r#"
SetFactory("OpenCASCADE");
Box(1) = {0, 0, 0, 1, 1, 1};
Mesh.MeshSizeMax = 0.3;
Physical Volume("solid") = {1};
Physical Surface("bottom") = {5};
Physical Surface("boundary") = {1, 2, 3, 4, 5, 6};
"#;

fn tmp() -> tempfile::TempDir {
    tempfile::tempdir().unwrap()
}

#[test]
fn gmsh_version_is_4() {
    let v = gmsh::version().unwrap();
    assert!(v.starts_with("4."), "gmsh version '{v}'");
}

#[test]
fn unit_square_tri6() {
    let dir = tmp();
    let path = mesh_file(dir.path(), "square", &square(true), 2);
    let m = Mesh::read_msh(&path).unwrap();
    assert_eq!(m.dim, 2);
    assert_eq!(m.cells.kind, CellKind::Tri6);
    assert_eq!(m.facets.kind, CellKind::Line3);

    // gmsh's own counts, read back from the file's headers with mshio
    let raw = mshio::parse_msh_bytes(&std::fs::read(&path).unwrap()).unwrap();
    let ntri6 = raw.count_element_types()[&mshio::ElementType::Tri6];
    let nlin3 = raw.count_element_types()[&mshio::ElementType::Lin3];
    assert_eq!(m.cells.len(), ntri6);
    assert_eq!(m.facets.len(), nlin3);
    assert_eq!(
        m.coords.len() as u64,
        raw.data.nodes.as_ref().unwrap().num_nodes
    );

    let area: f64 = (0..m.cells.len()).map(|c| measure(&m, c)).sum();
    assert!((area - 1.0).abs() < 1e-12, "area {area}");
    assert!(
        (0..m.cells.len()).all(|c| measure(&m, c) > 0.0),
        "negatively oriented cell"
    );
    let (v, e, _, _, chi) = euler(&m);
    assert_eq!(chi, 1, "Euler characteristic of a disk");
    assert_eq!(
        m.coords.len(),
        v + e,
        "tri6: one node per vertex and per edge"
    );
    check_mid_nodes_straight(&m, 1e-12);
    check_facet_cells(&m);

    for name in ["domain", "bottom", "top", "boundary", "origin"] {
        assert!(m.group(name).is_some(), "group {name} missing");
    }
    let dom = m.group("domain").unwrap();
    assert_eq!(m.group_target(dom.dim), GroupTarget::Cells);
    assert_eq!(dom.entities, (0..m.cells.len()).collect::<Vec<_>>());
    let bottom = m.group("bottom").unwrap();
    let boundary = m.group("boundary").unwrap();
    assert_eq!(boundary.entities.len(), m.facets.len());
    // curve 1 is in two groups
    assert!(bottom
        .entities
        .iter()
        .all(|f| boundary.entities.contains(f)));
    assert!(!bottom.entities.is_empty());
    for &f in &bottom.entities {
        for &n in m.facets.nodes(f) {
            assert!(m.coords[n][1].abs() < 1e-14, "bottom facet {f} off y = 0");
        }
    }
    let bnodes = m.group_nodes(bottom);
    assert_eq!(bnodes.len(), 2 * bottom.entities.len() + 1);
    let origin = m.group("origin").unwrap();
    assert_eq!(origin.entities.len(), 1);
    assert_eq!(m.coords[origin.entities[0]], [0.0, 0.0, 0.0]);
    // stats
    let s = m.stats();
    assert_eq!(s.vertices, v);
    assert_eq!(s.bbox_min, [0.0, 0.0, 0.0]);
    assert_eq!(s.bbox_max, [1.0, 1.0, 0.0]);
    assert!(s.min_edge > 0.02 && s.max_edge < 0.2, "{s}");
    let text = s.to_string();
    for want in ["tri6", "bottom", "boundary", "facets", "nodes"] {
        assert!(text.contains(want), "{want} not in:\n{text}");
    }
}

#[test]
fn binary_and_ascii_give_the_same_mesh() {
    let dir = tmp();
    let geo = dir.path().join("sq.geo");
    std::fs::write(&geo, square(true)).unwrap();
    let ascii = dir.path().join("a.msh");
    let binary = dir.path().join("b.msh");
    gmsh::mesh_geo(&geo, &ascii, 2, 1.0, &[]).unwrap();
    let st = Command::new("gmsh")
        .arg(&geo)
        .args([
            "-3", "-order", "2", "-format", "msh41", "-bin", "-nopopup", "-o",
        ])
        .arg(&binary)
        .output()
        .unwrap();
    assert!(st.status.success());
    let bytes = std::fs::read(&binary).unwrap();
    assert!(
        bytes.starts_with(b"$MeshFormat\n4.1 1 8\n"),
        "not a binary msh"
    );
    let a = Mesh::read_msh(&ascii).unwrap();
    let b = Mesh::read_msh(&binary).unwrap();
    assert_eq!(a.cells, b.cells);
    assert_eq!(a.facets, b.facets);
    assert_eq!(a.groups, b.groups);
    assert_eq!(a.coords.len(), b.coords.len());
    for (p, q) in a.coords.iter().zip(&b.coords) {
        assert!(norm(sub(*p, *q)) < 1e-15);
    }
}

#[test]
fn clockwise_surface_is_reoriented() {
    let dir = tmp();
    let path = mesh_file(dir.path(), "cw", &square(false), 2);
    // the file itself has clockwise triangles ...
    let raw = mshio::parse_msh_bytes(&std::fs::read(&path).unwrap()).unwrap();
    let mut x = std::collections::HashMap::new();
    let mut tag = 0u64;
    for b in &raw.data.nodes.as_ref().unwrap().node_blocks {
        for n in &b.nodes {
            tag += 1; // gmsh numbers nodes sequentially in file order
            x.insert(tag, [n.x, n.y]);
        }
    }
    let blk = raw.data.elements.as_ref().unwrap().element_blocks.iter();
    let tri = blk
        .filter(|b| b.element_type == mshio::ElementType::Tri6)
        .flat_map(|b| &b.elements);
    let negative = tri
        .filter(|e| {
            let (a, b, c) = (x[&e.nodes[0]], x[&e.nodes[1]], x[&e.nodes[2]]);
            (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]) < 0.0
        })
        .count();
    assert!(
        negative > 0,
        "gmsh wrote counter-clockwise cells; test proves nothing"
    );
    // ... the mesh does not
    let m = Mesh::read_msh(&path).unwrap();
    assert!((0..m.cells.len()).all(|c| measure(&m, c) > 0.0));
    let area: f64 = (0..m.cells.len()).map(|c| measure(&m, c)).sum();
    assert!((area - 1.0).abs() < 1e-12);
    check_mid_nodes_straight(&m, 1e-12);
    check_facet_cells(&m);
}

#[test]
fn annulus_tri6_curved_boundaries() {
    let dir = tmp();
    let m = mesh(dir.path(), "annulus", ANNULUS, 2);
    let (v, e, _, _, chi) = euler(&m);
    assert_eq!(chi, 0, "Euler characteristic of an annulus");
    assert_eq!(m.coords.len(), v + e);
    // the centre point is not part of the mesh: compacted away
    let rmin = m
        .coords
        .iter()
        .map(|x| norm(*x))
        .fold(f64::INFINITY, f64::min);
    assert!((rmin - 0.5).abs() < 1e-9, "r min {rmin}");
    for (name, r) in [("inner", 0.5), ("outer", 1.0)] {
        let g = m.group(name).unwrap();
        assert!(g.entities.len() > 10);
        // vertices and (curvilinear) mid-edge nodes lie on the circle
        for n in m.group_nodes(g) {
            assert!((norm(m.coords[n]) - r).abs() < 1e-9, "{name} node {n}");
        }
    }
    let area: f64 = (0..m.cells.len()).map(|c| measure(&m, c)).sum();
    let exact = PI * (1.0 - 0.25);
    assert!(
        area < exact && area > 0.99 * exact,
        "straight-sided area {area}"
    );
    check_facet_cells(&m);
    assert_eq!(m.group("rock").unwrap().entities.len(), m.cells.len());
}

#[test]
fn box_tet10() {
    let dir = tmp();
    let path = mesh_file(dir.path(), "box", BOX, 2);
    let m = Mesh::read_msh(&path).unwrap();
    assert_eq!(m.dim, 3);
    assert_eq!(m.cells.kind, CellKind::Tet10);
    assert_eq!(m.facets.kind, CellKind::Tri6);
    let raw = mshio::parse_msh_bytes(&std::fs::read(&path).unwrap()).unwrap();
    assert_eq!(
        m.cells.len(),
        raw.count_element_types()[&mshio::ElementType::Tet10]
    );
    assert_eq!(
        m.coords.len() as u64,
        raw.data.nodes.as_ref().unwrap().num_nodes
    );
    let vol: f64 = (0..m.cells.len()).map(|c| measure(&m, c)).sum();
    assert!((vol - 1.0).abs() < 1e-12, "volume {vol}");
    assert!((0..m.cells.len()).all(|c| measure(&m, c) > 0.0));
    let (v, e, _, _, chi) = euler(&m);
    assert_eq!(chi, 1, "Euler characteristic of a ball");
    assert_eq!(m.coords.len(), v + e);
    // gmsh's Tet10 node order is the one CellKind::edges() documents
    check_mid_nodes_straight(&m, 1e-12);
    check_facet_cells(&m);
    let bottom = m.group("bottom").unwrap();
    let boundary = m.group("boundary").unwrap();
    assert_eq!(boundary.entities.len(), m.facets.len());
    let bottom_area: f64 = bottom
        .entities
        .iter()
        .map(|&f| {
            let n = m.facets.nodes(f);
            // local facets of the cell are oriented outward: -z on the bottom
            let c = m.facet_cell[f];
            let cn = m.cells.nodes(c);
            let lf = m.cells.kind.facets()[m.local_facet(f)];
            let (a, b, d) = (
                m.coords[cn[lf[0]]],
                m.coords[cn[lf[1]]],
                m.coords[cn[lf[2]]],
            );
            let normal = cross(sub(b, a), sub(d, a));
            assert!(normal[2] < 0.0 && normal[0].abs() < 1e-12 && normal[1].abs() < 1e-12);
            for &k in n {
                assert!(m.coords[k][2].abs() < 1e-14);
            }
            norm(normal) / 2.0
        })
        .sum();
    assert!(
        (bottom_area - 1.0).abs() < 1e-12,
        "bottom area {bottom_area}"
    );
    // every boundary facet is the face of exactly one cell
    let s = m.stats();
    assert_eq!(s.facets, m.facets.len());
    assert!(s.to_string().contains("tet10"));
}

#[test]
fn setnumber_and_clscale_reach_gmsh() {
    let dir = tmp();
    let geo = dir.path().join("tf.geo");
    std::fs::write(
        &geo,
        r#"
DefineConstant[ n = 3 ];
Point(1) = {0, 0, 0, 1}; Point(2) = {1, 0, 0, 1}; Point(3) = {1, 1, 0, 1}; Point(4) = {0, 1, 0, 1};
Line(1) = {1, 2}; Line(2) = {2, 3}; Line(3) = {3, 4}; Line(4) = {4, 1};
Curve Loop(1) = {1, 2, 3, 4}; Plane Surface(1) = {1};
Transfinite Curve{1, 2, 3, 4} = n; Transfinite Surface{1};
Physical Surface("domain") = {1};
"#,
    )
    .unwrap();
    let out = dir.path().join("tf.msh");
    gmsh::mesh_geo(&geo, &out, 1, 1.0, &[]).unwrap();
    let m = Mesh::read_msh(&out).unwrap();
    assert_eq!(m.cells.kind, CellKind::Tri3);
    assert_eq!(m.cells.len(), 2 * 2 * 2);
    gmsh::mesh_geo(&geo, &out, 1, 1.0, &[("n".to_string(), 5.0)]).unwrap();
    assert_eq!(Mesh::read_msh(&out).unwrap().cells.len(), 2 * 4 * 4);

    let sq = dir.path().join("sq.geo");
    std::fs::write(&sq, square(true)).unwrap();
    gmsh::mesh_geo(&sq, &out, 2, 1.0, &[]).unwrap();
    let coarse = Mesh::read_msh(&out).unwrap().cells.len();
    gmsh::mesh_geo(&sq, &out, 2, 0.5, &[]).unwrap();
    let fine = Mesh::read_msh(&out).unwrap().cells.len();
    assert!(
        fine as f64 > 2.5 * coarse as f64,
        "clscale 0.5: {coarse} -> {fine} cells"
    );
}

#[test]
fn broken_geo_error_names_file_and_gmsh_error() {
    let dir = tmp();
    let geo = dir.path().join("broken.geo");
    std::fs::write(
        &geo,
        "Point(1) = {0, 0, 0, 1};\nLine(1) = {1, 2};\nFoo bar;\n",
    )
    .unwrap();
    let out = dir.path().join("broken.msh");
    let e = gmsh::mesh_geo(&geo, &out, 2, 1.0, &[]).unwrap_err();
    assert!(matches!(e, MeshError::Gmsh { .. }), "{e:?}");
    let msg = e.to_string();
    assert!(msg.contains(&geo.display().to_string()), "{msg}");
    assert!(
        msg.contains("Error   : 'broken.geo', line 3: Unknown command 'Foo'")
            || msg.contains("line 3"),
        "{msg}"
    );
    assert!(msg.contains("Unknown control point 2"), "{msg}");
    assert!(msg.lines().count() < 20, "{msg}");
    assert!(!out.exists(), "gmsh's partial output was left behind");

    let e = gmsh::mesh_geo(&dir.path().join("missing.geo"), &out, 2, 1.0, &[]).unwrap_err();
    assert!(e.to_string().contains("missing.geo"), "{e}");
}

#[test]
fn read_errors_name_the_file() {
    let dir = tmp();
    // missing file
    let p = dir.path().join("nope.msh");
    let e = Mesh::read_msh(&p).unwrap_err();
    assert!(matches!(e, MeshError::Read { .. }));
    assert!(e.to_string().contains("nope.msh"), "{e}");

    // msh 2.2
    let geo = dir.path().join("sq.geo");
    std::fs::write(&geo, square(true)).unwrap();
    let old = dir.path().join("old.msh");
    let st = Command::new("gmsh")
        .arg(&geo)
        .args(["-3", "-format", "msh22", "-nopopup", "-o"])
        .arg(&old)
        .output()
        .unwrap();
    assert!(st.status.success());
    let e = Mesh::read_msh(&old).unwrap_err();
    assert!(matches!(e, MeshError::Format { .. }), "{e:?}");
    let msg = e.to_string();
    assert!(
        msg.contains("old.msh") && msg.contains("2.2") && msg.contains("msh41"),
        "{msg}"
    );

    // not a mesh
    let junk = dir.path().join("junk.msh");
    std::fs::write(&junk, "hello\n").unwrap();
    let msg = Mesh::read_msh(&junk).unwrap_err().to_string();
    assert!(
        msg.contains("junk.msh") && msg.contains("$MeshFormat"),
        "{msg}"
    );

    // truncated msh 4.1: mshio's message, short, with the file name
    let good = dir.path().join("good.msh");
    gmsh::mesh_geo(&geo, &good, 2, 1.0, &[]).unwrap();
    let bytes = std::fs::read(&good).unwrap();
    let cut = dir.path().join("cut.msh");
    std::fs::write(&cut, &bytes[..bytes.len() * 2 / 3]).unwrap();
    let e = Mesh::read_msh(&cut).unwrap_err();
    let msg = e.to_string();
    assert!(matches!(e, MeshError::Format { .. }), "{msg}");
    assert!(msg.contains("cut.msh") && msg.len() < 800, "{msg}");

    // quads: unsupported element type
    let quad = dir.path().join("quad.geo");
    std::fs::write(&quad, square(true) + "Recombine Surface{1};\n").unwrap();
    let qm = dir.path().join("quad.msh");
    gmsh::mesh_geo(&quad, &qm, 1, 1.0, &[]).unwrap();
    let msg = Mesh::read_msh(&qm).unwrap_err().to_string();
    assert!(
        msg.contains("quad.msh") && msg.contains("unsupported element type"),
        "{msg}"
    );

    // no physical surface: gmsh saves only the curves
    let nov = dir.path().join("novol.geo");
    std::fs::write(
        &nov,
        square(true).replace("Physical Surface(\"domain\") = {1};", ""),
    )
    .unwrap();
    let nm = dir.path().join("novol.msh");
    gmsh::mesh_geo(&nov, &nm, 2, 1.0, &[]).unwrap();
    let msg = Mesh::read_msh(&nm).unwrap_err().to_string();
    assert!(
        msg.contains("novol.msh") && msg.contains("no volume cells"),
        "{msg}"
    );
    assert!(msg.contains("Physical Surface"), "{msg}");
}

const HEAD: &str = "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n";

#[test]
fn mixed_kinds_are_rejected() {
    let dir = tmp();
    let p = dir.path().join("mixed.msh");
    let text = format!(
        "{HEAD}$Entities\n0 0 2 0\n1 0 0 0 1 1 0 0 0\n2 0 0 0 1 1 0 0 0\n$EndEntities\n\
         $Nodes\n1 6 1 6\n2 1 0 6\n1\n2\n3\n4\n5\n6\n0 0 0\n1 0 0\n0 1 0\n1 1 0\n0.5 0 0\n0.5 0.5 0\n$EndNodes\n\
         $Elements\n2 2 1 2\n2 1 2 1\n1 1 2 3\n2 2 9 1\n2 2 4 3 6 5 1\n$EndElements\n"
    );
    std::fs::write(&p, text).unwrap();
    let msg = Mesh::read_msh(&p).unwrap_err().to_string();
    assert!(
        msg.contains("mixed.msh") && msg.contains("mixed") && msg.contains("tri3, tri6"),
        "{msg}"
    );
}

/// Node tags that are not sequential in file order: mshio drops dense tags, the reader
/// must use the tags written in the file.
#[test]
fn permuted_and_sparse_node_tags() {
    let dir = tmp();
    for (name, tags) in [("dense", [3u64, 1, 4, 2]), ("sparse", [30, 10, 40, 20])] {
        let p = dir.path().join(format!("{name}.msh"));
        let [a, b, c, d] = tags;
        // coordinates in file order: (0,0) (1,0) (1,1) (0,1) carry tags a b c d
        let text = format!(
            "{HEAD}$PhysicalNames\n2\n1 7 \"base line\"\n2 3 \"plate\"\n$EndPhysicalNames\n\
             $Entities\n0 1 1 0\n1 0 0 0 1 0 0 1 7 0\n1 0 0 0 1 1 0 1 3 0\n$EndEntities\n\
             $Nodes\n1 4 {min} {max}\n2 1 0 4\n{a}\n{b}\n{c}\n{d}\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n$EndNodes\n\
             $Elements\n2 3 1 3\n1 1 1 1\n3 {a} {b}\n2 1 2 2\n1 {a} {b} {c}\n2 {a} {c} {d}\n$EndElements\n",
            min = tags.iter().min().unwrap(),
            max = tags.iter().max().unwrap(),
        );
        std::fs::write(&p, text).unwrap();
        let m = Mesh::read_msh(&p).unwrap();
        assert_eq!(m.coords.len(), 4);
        let area: f64 = (0..2).map(|c| measure(&m, c)).sum();
        assert!((area - 1.0).abs() < 1e-14, "{name}: area {area}");
        assert!((0..2).all(|c| measure(&m, c) > 0.0));
        // compacted by increasing tag: tag order b? -> index
        let mut order: Vec<(u64, [f64; 3])> = tags
            .iter()
            .zip([
                [0.0, 0.0, 0.0],
                [1.0, 0.0, 0.0],
                [1.0, 1.0, 0.0],
                [0.0, 1.0, 0.0],
            ])
            .map(|(t, x)| (*t, x))
            .collect();
        order.sort_by_key(|p| p.0);
        let expect: Vec<[f64; 3]> = order.into_iter().map(|p| p.1).collect();
        assert_eq!(m.coords, expect, "{name}");
        let base = m.group("base line").unwrap();
        assert_eq!(base.dim, 1);
        let f = m.facets.nodes(base.entities[0]);
        let ys: Vec<f64> = f.iter().map(|&n| m.coords[n][1]).collect();
        assert_eq!(ys, vec![0.0, 0.0], "{name}");
        assert_eq!(m.group("plate").unwrap().entities, vec![0, 1]);
        check_facet_cells(&m);
    }
}
