//! Single-rank tests of the writer. MPI can be initialised once per process, so everything that
//! needs MPI runs inside one test function; the universe lives in a `OnceLock` and is shared
//! with any other test of this binary that calls [`test_world`].
//!
//! Set `POROFRAC_OUTPUT_TEST_DIR=/some/dir` to keep the files (e.g. to open them in ParaView:
//! `xvfb-run -a pvbatch tests/python/check_paraview.py /some/dir/tet10.xdmf ...`).

use super::*;
use std::collections::BTreeMap;
use std::sync::OnceLock;

static UNIVERSE: OnceLock<Option<mpi::environment::Universe>> = OnceLock::new();

/// The world communicator, initialising MPI (thread level `Multiple`, since the test harness
/// runs tests on several threads) on first use. MPI is never finalised during the run.
pub(crate) fn test_world() -> SimpleCommunicator {
    UNIVERSE.get_or_init(|| {
        mpi::initialize_with_threading(mpi::Threading::Multiple).map(|(universe, _)| universe)
    });
    SimpleCommunicator::world()
}

// ---------------------------------------------------------------- meshes and fields

/// Unit square as two tri6 (gmsh order), area 1.
fn tri6_mesh() -> (Vec<[f64; 3]>, Vec<usize>) {
    let coords = vec![
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [1.0, 1.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.5, 0.0, 0.0],
        [1.0, 0.5, 0.0],
        [0.5, 0.5, 0.0],
        [0.5, 1.0, 0.0],
        [0.0, 0.5, 0.0],
    ];
    let cells = vec![0, 1, 2, 4, 5, 6, 0, 2, 3, 6, 7, 8];
    (coords, cells)
}

/// Unit right tetrahedron as one tet10 in gmsh order (node 8 on edge 2-3, node 9 on edge 1-3),
/// volume 1/6.
fn tet10_mesh() -> (Vec<[f64; 3]>, Vec<usize>) {
    let v = [
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, 0.0, 1.0],
    ];
    let mid = |a: usize, b: usize| {
        [
            0.5 * (v[a][0] + v[b][0]),
            0.5 * (v[a][1] + v[b][1]),
            0.5 * (v[a][2] + v[b][2]),
        ]
    };
    let mut coords = v.to_vec();
    for (a, b) in [(0, 1), (1, 2), (2, 0), (3, 0), (3, 2), (3, 1)] {
        coords.push(mid(a, b));
    }
    (coords, (0..10).collect())
}

fn displacement(c: &[[f64; 3]], step: usize) -> Vec<f64> {
    let s = step as f64;
    c.iter()
        .flat_map(|p| [0.01 * p[0] + s, 0.02 * p[1], 0.03 * p[2] - s])
        .collect()
}

fn von_mises(n_cells: usize, step: usize) -> Vec<f64> {
    (0..n_cells)
        .map(|c| 1.0 + c as f64 + 10.0 * step as f64)
        .collect()
}

fn stress(n_cells: usize, step: usize) -> Vec<f64> {
    (0..n_cells * 9)
        .map(|i| i as f64 * 0.5 - step as f64)
        .collect()
}

/// Writes a two-step series on a single rank.
fn write_series(
    world: &SimpleCommunicator,
    dir: &Path,
    name: &str,
    ct: CellType,
    coords: &[[f64; 3]],
    cells: &[usize],
) {
    let n = coords.len();
    let m = cells.len() / ct.nodes_per_cell();
    let mut w = Writer::create(world, dir, name, ct, n, 0, coords, m, 0, cells).unwrap();
    for (step, time) in [(0, 0.0), (1, 0.5)] {
        w.begin_step(time).unwrap();
        w.point_field("displacement", 3, &displacement(coords, step))
            .unwrap();
        w.point_field("pressure", 1, &vec![1e5 * (step + 1) as f64; n])
            .unwrap();
        w.cell_field("stress", 9, &stress(m, step)).unwrap();
        w.cell_field("von_mises", 1, &von_mises(m, step)).unwrap();
        w.end_step().unwrap();
        assert_eq!(w.n_steps(), step + 1);
        // After every step the index on disk lists exactly the completed steps.
        let text = std::fs::read_to_string(w.xdmf_path()).unwrap();
        check_xdmf(dir, &text, step + 1);
    }
    w.close().unwrap();
}

// ---------------------------------------------------------------- read-back helpers

fn read_f64(f: &::hdf5::File, path: &str) -> (Vec<usize>, Vec<f64>) {
    let ds = f.dataset(path).unwrap();
    (ds.shape(), ds.read_raw::<f64>().unwrap())
}

fn check_series(dir: &Path, name: &str, ct: CellType, coords: &[[f64; 3]], cells: &[usize]) {
    let npc = ct.nodes_per_cell();
    let (n, m) = (coords.len(), cells.len() / npc);
    let f = ::hdf5::File::open(dir.join(format!("{name}.h5"))).unwrap();
    let (shape, geo) = read_f64(&f, "/mesh/geometry");
    assert_eq!(shape, vec![n, 3]);
    assert_eq!(geo, coords.iter().flatten().copied().collect::<Vec<_>>());
    let topo = f.dataset("/mesh/topology").unwrap();
    assert_eq!(topo.shape(), vec![m, npc]);
    let topo = topo.read_raw::<i64>().unwrap();
    let expected: Vec<i64> = cells
        .chunks(npc)
        .flat_map(|c| ct.gmsh_of_xdmf().iter().map(|&g| c[g] as i64))
        .collect();
    assert_eq!(topo, expected);
    if ct == CellType::Tet10 {
        // XDMF/VTK order: node 8 on edge 1-3, node 9 on edge 2-3.
        assert_eq!(&topo[..], &[0, 1, 2, 3, 4, 5, 6, 7, 9, 8]);
        assert_eq!(coords[topo[8] as usize], [0.5, 0.0, 0.5]);
        assert_eq!(coords[topo[9] as usize], [0.0, 0.5, 0.5]);
    }
    for (step, time) in [(0usize, 0.0), (1, 0.5)] {
        let g = f.group(&format!("step_{step}")).unwrap();
        let t: f64 = g.attr("time").unwrap().read_scalar().unwrap();
        assert_eq!(t, time);
        let (shape, u) = read_f64(&f, &format!("/step_{step}/displacement"));
        assert_eq!(shape, vec![n, 3]);
        assert_eq!(u, displacement(coords, step));
        let (shape, p) = read_f64(&f, &format!("/step_{step}/pressure"));
        assert_eq!(shape, vec![n]);
        assert_eq!(p, vec![1e5 * (step + 1) as f64; n]);
        let (shape, s) = read_f64(&f, &format!("/step_{step}/stress"));
        assert_eq!(shape, vec![m, 9]);
        assert_eq!(s, stress(m, step));
        let (shape, vm) = read_f64(&f, &format!("/step_{step}/von_mises"));
        assert_eq!(shape, vec![m]);
        assert_eq!(vm, von_mises(m, step));
    }
    assert!(f.group("step_2").is_err());
}

/// One XML element of the minimal parser below.
#[derive(Debug)]
struct Elem {
    name: String,
    attrs: BTreeMap<String, String>,
    text: String,
    parent: Option<usize>,
}

fn unescape(s: &str) -> Result<String, String> {
    let mut out = String::new();
    let mut rest = s;
    while let Some(i) = rest.find('&') {
        out.push_str(&rest[..i]);
        let end = rest[i..].find(';').ok_or("unterminated entity")? + i;
        out.push(match &rest[i + 1..end] {
            "amp" => '&',
            "lt" => '<',
            "gt" => '>',
            "quot" => '"',
            "apos" => '\'',
            e => return Err(format!("unknown entity &{e};")),
        });
        rest = &rest[end + 1..];
    }
    out.push_str(rest);
    Ok(out)
}

/// A small XML well-formedness checker (enough for our own output: prolog, elements, attributes,
/// text, entities). Returns the elements in document order.
fn parse_xml(s: &str) -> Result<Vec<Elem>, String> {
    let mut elems: Vec<Elem> = Vec::new();
    let mut stack: Vec<usize> = Vec::new();
    let mut rest = s.trim_start();
    if let Some(r) = rest.strip_prefix("<?xml") {
        rest = &r[r.find("?>").ok_or("unterminated prolog")? + 2..];
    }
    let mut roots = 0;
    loop {
        let lt = match rest.find('<') {
            Some(i) => i,
            None => {
                if !rest.trim().is_empty() {
                    return Err("text after the root element".into());
                }
                break;
            }
        };
        let text = unescape(&rest[..lt])?;
        match stack.last() {
            Some(&top) => elems[top].text.push_str(&text),
            None if !text.trim().is_empty() => return Err("text outside the root".into()),
            None => {}
        }
        rest = &rest[lt..];
        let gt = rest.find('>').ok_or("unterminated tag")?;
        let tag = &rest[1..gt];
        rest = &rest[gt + 1..];
        if let Some(name) = tag.strip_prefix('/') {
            let top = stack.pop().ok_or("closing tag without opening")?;
            if elems[top].name != name.trim() {
                return Err(format!("</{name}> closes <{}>", elems[top].name));
            }
            continue;
        }
        let self_closing = tag.ends_with('/');
        let tag = tag.trim_end_matches('/');
        let mut parts = tag.splitn(2, char::is_whitespace);
        let name = parts.next().unwrap_or_default().to_string();
        if name.is_empty()
            || !name
                .chars()
                .all(|c| c.is_alphanumeric() || "_:-.".contains(c))
        {
            return Err(format!("bad element name {name:?}"));
        }
        let mut attrs = BTreeMap::new();
        let mut a = parts.next().unwrap_or_default().trim();
        while !a.is_empty() {
            let eq = a
                .find('=')
                .ok_or(format!("attribute without value in <{name}>"))?;
            let key = a[..eq].trim().to_string();
            let v = a[eq + 1..].trim_start();
            let v = v
                .strip_prefix('"')
                .ok_or(format!("unquoted attribute {key}"))?;
            let close = v.find('"').ok_or(format!("unterminated attribute {key}"))?;
            let value = unescape(&v[..close])?;
            if value.contains('<') && v[..close].contains('<') {
                return Err(format!("raw < in attribute {key}"));
            }
            if attrs.insert(key.clone(), value).is_some() {
                return Err(format!("duplicate attribute {key}"));
            }
            a = v[close + 1..].trim_start();
        }
        if stack.is_empty() {
            roots += 1;
        }
        elems.push(Elem {
            name,
            attrs,
            text: String::new(),
            parent: stack.last().copied(),
        });
        if !self_closing {
            stack.push(elems.len() - 1);
        }
    }
    if !stack.is_empty() {
        return Err("unclosed elements".into());
    }
    if roots != 1 {
        return Err(format!("{roots} root elements"));
    }
    Ok(elems)
}

/// Checks that `text` is well-formed XDMF 3 with `n_steps` grids whose every `DataItem` points
/// at an existing dataset of the stated dimensions in the HDF5 file next to it.
fn check_xdmf(dir: &Path, text: &str, n_steps: usize) {
    let elems = parse_xml(text).unwrap_or_else(|e| panic!("malformed xdmf: {e}\n{text}"));
    assert_eq!(elems[0].name, "Xdmf");
    assert_eq!(elems[0].attrs["Version"], "3.0");
    let grids: Vec<&Elem> = elems
        .iter()
        .filter(|e| {
            e.name == "Grid" && e.attrs.get("GridType").map(String::as_str) == Some("Uniform")
        })
        .collect();
    assert_eq!(grids.len(), n_steps);
    let collection = elems
        .iter()
        .find(|e| {
            e.name == "Grid"
                && e.attrs.get("CollectionType").map(String::as_str) == Some("Temporal")
        })
        .expect("temporal collection");
    assert_eq!(elems.iter().filter(|e| e.name == "Time").count(), n_steps);
    let _ = collection;
    let mut files: BTreeMap<String, ::hdf5::File> = BTreeMap::new();
    for item in elems.iter().filter(|e| e.name == "DataItem") {
        let (file, path) = item
            .text
            .trim()
            .split_once(':')
            .expect("file:path reference");
        assert!(!file.contains('/'), "h5 reference {file} must be relative");
        let f = files
            .entry(file.to_string())
            .or_insert_with(|| ::hdf5::File::open(dir.join(file)).unwrap());
        let ds = f
            .dataset(path)
            .unwrap_or_else(|e| panic!("xdmf refers to missing {file}:{path}: {e}"));
        let dims: Vec<usize> = item.attrs["Dimensions"]
            .split_whitespace()
            .map(|d| d.parse().unwrap())
            .collect();
        assert_eq!(ds.shape(), dims, "{path}");
        let parent = &elems[item.parent.unwrap()];
        assert!(["Topology", "Geometry", "Attribute"].contains(&parent.name.as_str()));
    }
}

// ---------------------------------------------------------------- the test

#[test]
fn writer_round_trip_and_errors() {
    let world = test_world();
    assert_eq!(world.size(), 1, "run the unit tests on one rank");
    let tmp = tempfile::tempdir().unwrap();
    let dir = std::env::var_os("POROFRAC_OUTPUT_TEST_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| tmp.path().join("out"));

    // Round trip, tri6 and tet10.
    let (c, e) = tri6_mesh();
    write_series(&world, &dir, "tri6", CellType::Tri6, &c, &e);
    check_series(&dir, "tri6", CellType::Tri6, &c, &e);
    let (c, e) = tet10_mesh();
    write_series(&world, &dir, "tet10", CellType::Tet10, &c, &e);
    check_series(&dir, "tet10", CellType::Tet10, &c, &e);

    // A topology change: step 0 on a tri3 square, step 1 on a tet4.
    {
        let sq = [
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [1.0, 1.0, 0.0],
            [0.0, 1.0, 0.0],
        ];
        let tet = [
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.0, 0.0, 1.0],
        ];
        let mut w = Writer::create(
            &world,
            &dir,
            "remesh",
            CellType::Tri3,
            4,
            0,
            &sq,
            2,
            0,
            &[0, 1, 2, 0, 2, 3],
        )
        .unwrap();
        w.begin_step(1.0).unwrap();
        w.point_field("displacement", 3, &displacement(&sq, 0))
            .unwrap();
        w.end_step().unwrap();
        w.new_mesh(CellType::Tet4, 4, 0, &tet, 1, 0, &[0, 1, 2, 3])
            .unwrap();
        w.begin_step(2.0).unwrap();
        w.point_field("displacement", 3, &displacement(&tet, 1))
            .unwrap();
        w.cell_field("von_mises", 1, &[7.0]).unwrap();
        w.end_step().unwrap();
        let text = std::fs::read_to_string(w.xdmf_path()).unwrap();
        check_xdmf(&dir, &text, 2);
        assert!(text.contains("remesh.h5:/mesh/topology"));
        assert!(text.contains("remesh.h5:/mesh_1/topology"));
        assert!(text.contains(r#"TopologyType="Tetrahedron" NumberOfElements="1""#));
        w.close().unwrap();
        let f = ::hdf5::File::open(dir.join("remesh.h5")).unwrap();
        assert_eq!(f.dataset("/mesh_1/topology").unwrap().shape(), vec![1, 4]);
        assert_eq!(f.dataset("/mesh/topology").unwrap().shape(), vec![2, 3]);
    }

    // Errors: name the file, leave the writer usable, never break the previous index.
    let blocker = tmp.path().join("a_file");
    std::fs::write(&blocker, b"x").unwrap();
    let (c, e) = tri6_mesh();
    let err = Writer::create(
        &world,
        &blocker.join("sub"),
        "x",
        CellType::Tri6,
        9,
        0,
        &c,
        2,
        0,
        &e,
    )
    .unwrap_err();
    assert!(
        matches!(
            err,
            OutputError::Io {
                action: "create directory",
                ..
            }
        ),
        "{err}"
    );
    assert!(err.to_string().contains("a_file/sub"), "{err}");

    let err =
        Writer::create(&world, &dir, "bad/name", CellType::Tri6, 9, 0, &c, 2, 0, &e).unwrap_err();
    assert!(matches!(err, OutputError::Invalid { .. }), "{err}");
    let err = Writer::create(&world, &dir, "x", CellType::Tri6, 10, 0, &c, 2, 0, &e).unwrap_err();
    assert!(err.to_string().contains("add up to 9"), "{err}");
    let err =
        Writer::create(&world, &dir, "x", CellType::Tri6, 9, 0, &c, 2, 0, &e[..11]).unwrap_err();
    assert!(err.to_string().contains("multiple of 6"), "{err}");
    assert!(
        !dir.join("x.h5").exists(),
        "bad arguments must not create files"
    );

    let mut w = Writer::create(&world, &dir, "errors", CellType::Tri6, 9, 0, &c, 2, 0, &e).unwrap();
    assert!(matches!(
        w.point_field("p", 1, &[0.0; 9]),
        Err(OutputError::Invalid { .. })
    ));
    assert!(matches!(w.end_step(), Err(OutputError::Invalid { .. })));
    w.begin_step(0.0).unwrap();
    let err = w.point_field("p", 1, &[0.0; 8]).unwrap_err();
    assert!(
        err.to_string().contains("8 values given, expected 9"),
        "{err}"
    );
    assert!(err.to_string().contains("errors.h5"), "{err}");
    assert!(w.point_field("p", 2, &[0.0; 18]).is_err());
    w.point_field("p", 1, &[0.0; 9]).unwrap();
    assert!(w.point_field("p", 1, &[0.0; 9]).is_err(), "duplicate name");
    assert!(w.begin_step(1.0).is_err(), "nested step");
    w.end_step().unwrap();
    assert!(w.begin_step(0.0).is_err(), "time must increase");
    assert!(w.begin_step(f64::NAN).is_err());

    // The index cannot be replaced: error names the temporary, the old index stays.
    let squatter = dir.join("errors.xdmf.tmp");
    std::fs::create_dir(&squatter).unwrap();
    w.begin_step(1.0).unwrap();
    w.cell_field("von_mises", 1, &[1.0, 2.0]).unwrap();
    let err = w.end_step().unwrap_err();
    assert!(
        matches!(
            err,
            OutputError::Io {
                action: "create",
                ..
            }
        ),
        "{err}"
    );
    assert!(err.to_string().contains("errors.xdmf.tmp"), "{err}");
    let text = std::fs::read_to_string(dir.join("errors.xdmf")).unwrap();
    check_xdmf(&dir, &text, 1);
    // Once the obstacle is gone, the next step lists all three.
    std::fs::remove_dir(&squatter).unwrap();
    w.begin_step(2.0).unwrap();
    w.end_step().unwrap();
    let text = std::fs::read_to_string(dir.join("errors.xdmf")).unwrap();
    check_xdmf(&dir, &text, 3);
    assert!(!w.is_broken());
    w.close().unwrap();
}

#[test]
fn xml_checker_rejects_malformed() {
    assert!(parse_xml("<a><b></a></b>").is_err());
    assert!(parse_xml("<a x=\"1\" x=\"2\"/>").is_err());
    assert!(parse_xml("<a>&bogus;</a>").is_err());
    assert!(parse_xml("<a/><b/>").is_err());
    assert!(parse_xml("<?xml version=\"1.0\"?>\n<a x=\"&amp;\"><b/>t</a>\n").is_ok());
}
