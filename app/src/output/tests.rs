//! Single-rank tests of the writer. MPI and PETSc can be initialised once per process, so
//! everything that needs them runs inside one test function; the MPI universe lives in a
//! `OnceLock` and is shared with any other test of this binary that calls [`test_world`], and
//! PETSc lives on one thread of its own that runs every [`with_petsc`] job.
//!
//! The `.h5` files are read back with Debian's `/usr/bin/python3` and h5py ([`H5Dump`]), which
//! sees the file exactly as ParaView and meshio do, independently of PETSc.
//!
//! Set `POROFRAC_OUTPUT_TEST_DIR=/some/dir` to keep the files (e.g. to open them in ParaView:
//! `xvfb-run -a pvbatch tests/python/check_paraview.py /some/dir/tet10.xdmf ...`).

use super::*;
use std::collections::BTreeMap;
use std::sync::mpsc;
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

/// A job for the PETSc thread.
type PetscJob = Box<dyn FnOnce(&SimpleCommunicator, &Petsc) + Send>;

static PETSC_THREAD: OnceLock<mpsc::Sender<PetscJob>> = OnceLock::new();

/// Runs `f` with the world communicator and the process's one PETSc guard, and returns its
/// result (a panic in `f` fails the calling test).
///
/// PETSc is initialised once per process, on first use, and never finalised during the run
/// (like MPI, see [`test_world`]). A [`Petsc`] guard and PETSc objects are `!Send`, so the guard
/// cannot sit in a shared static: it lives on one thread of its own that runs the jobs of all
/// tests one after the other, so PETSc is only ever used from that thread.
pub(crate) fn with_petsc<R: Send + 'static>(
    f: impl FnOnce(&SimpleCommunicator, &Petsc) -> R + Send + 'static,
) -> R {
    let jobs = PETSC_THREAD.get_or_init(|| {
        let (tx, rx) = mpsc::channel::<PetscJob>();
        std::thread::Builder::new()
            .name("petsc".into())
            .spawn(move || {
                let world = test_world();
                let petsc = Petsc::init(&world, &[]).expect("PetscInitialize failed");
                for job in rx {
                    job(&world, &petsc);
                }
            })
            .expect("cannot start the PETSc thread");
        tx
    });
    let (done, result) = mpsc::sync_channel(1);
    let job: PetscJob = Box::new(move |world, petsc| {
        let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| f(world, petsc)));
        let _ = done.send(r);
    });
    jobs.send(job).expect("the PETSc thread has stopped");
    match result.recv().expect("the PETSc thread dropped a job") {
        Ok(r) => r,
        Err(panic) => std::panic::resume_unwind(panic),
    }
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
    petsc: &Petsc,
    dir: &Path,
    name: &str,
    ct: CellType,
    coords: &[[f64; 3]],
    cells: &[usize],
) {
    let n = coords.len();
    let m = cells.len() / ct.nodes_per_cell();
    let mut w = Writer::create(world, petsc, dir, name, ct, n, 0, coords, m, 0, cells).unwrap();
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

/// Debian's python with h5py (DESIGN.md s.2; the `python3` first on PATH does not see it).
const PYTHON: &str = "/usr/bin/python3";

/// Dumps an HDF5 file as JSON: every dataset's shape, dtype and values (floats as their IEEE bit
/// patterns, so nothing is lost to decimal printing), every group, every attribute.
const H5_DUMP: &str = r#"
import json, sys, h5py, numpy as np
out = {"datasets": {}, "groups": ["/"], "attrs": {}}
with h5py.File(sys.argv[1], "r") as f:
    def visit(name, obj):
        path = "/" + name
        for k, v in obj.attrs.items():
            v = np.asarray(v)
            out["attrs"].setdefault(path, {})[k] = {
                "dtype": v.dtype.str, "shape": list(v.shape),
                "bits": v.astype("<f8").view("<u8").ravel().tolist()}
        if isinstance(obj, h5py.Dataset):
            a = obj[()]
            d = {"shape": list(a.shape), "dtype": a.dtype.str}
            if a.dtype.kind == "f":
                d["bits"] = a.astype("<f8").view("<u8").ravel().tolist()
            else:
                d["ints"] = a.ravel().tolist()
            out["datasets"][path] = d
        else:
            out["groups"].append(path)
    f.visititems(visit)
json.dump(out, sys.stdout)
"#;

/// One dataset as h5py reads it.
#[derive(Debug)]
struct Ds {
    shape: Vec<usize>,
    /// numpy dtype string, e.g. `<f8`, `<i4`.
    dtype: String,
    /// Float values (empty for integer datasets).
    f64s: Vec<f64>,
    /// Integer values (empty for float datasets).
    ints: Vec<i64>,
}

/// One attribute as h5py reads it: dtype, shape, values.
type Attr = (String, Vec<usize>, Vec<f64>);

/// An HDF5 file as h5py reads it.
struct H5Dump {
    datasets: BTreeMap<String, Ds>,
    groups: Vec<String>,
    /// `(object path, attribute name)` -> the attribute.
    attrs: BTreeMap<(String, String), Attr>,
}

impl H5Dump {
    fn read(path: &Path) -> H5Dump {
        let out = std::process::Command::new(PYTHON)
            .args(["-c", H5_DUMP])
            .arg(path)
            .output()
            .unwrap_or_else(|e| panic!("cannot run {PYTHON}: {e}"));
        assert!(
            out.status.success(),
            "h5py cannot read {}: {}",
            path.display(),
            String::from_utf8_lossy(&out.stderr)
        );
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        let bits = |v: &serde_json::Value| -> Vec<f64> {
            v.as_array()
                .map(|a| {
                    a.iter()
                        .map(|b| f64::from_bits(b.as_u64().unwrap()))
                        .collect()
                })
                .unwrap_or_default()
        };
        let shape = |v: &serde_json::Value| -> Vec<usize> {
            v.as_array()
                .unwrap()
                .iter()
                .map(|d| d.as_u64().unwrap() as usize)
                .collect()
        };
        let datasets = v["datasets"]
            .as_object()
            .unwrap()
            .iter()
            .map(|(k, d)| {
                let ints = d["ints"]
                    .as_array()
                    .map(|a| a.iter().map(|i| i.as_i64().unwrap()).collect())
                    .unwrap_or_default();
                let ds = Ds {
                    shape: shape(&d["shape"]),
                    dtype: d["dtype"].as_str().unwrap().to_string(),
                    f64s: bits(&d["bits"]),
                    ints,
                };
                (k.clone(), ds)
            })
            .collect();
        let groups = v["groups"]
            .as_array()
            .unwrap()
            .iter()
            .map(|g| g.as_str().unwrap().to_string())
            .collect();
        let mut attrs = BTreeMap::new();
        for (obj, list) in v["attrs"].as_object().unwrap() {
            for (name, a) in list.as_object().unwrap() {
                let value = (
                    a["dtype"].as_str().unwrap().to_string(),
                    shape(&a["shape"]),
                    bits(&a["bits"]),
                );
                attrs.insert((obj.clone(), name.clone()), value);
            }
        }
        H5Dump {
            datasets,
            groups,
            attrs,
        }
    }

    fn ds(&self, path: &str) -> &Ds {
        self.datasets
            .get(path)
            .unwrap_or_else(|| panic!("no dataset {path}; the file has {:?}", self.datasets.keys()))
    }

    /// Shape and values of a float dataset (checked to be 64-bit little-endian).
    fn f64(&self, path: &str) -> (Vec<usize>, Vec<f64>) {
        let ds = self.ds(path);
        assert_eq!(ds.dtype, "<f8", "{path}");
        (ds.shape.clone(), ds.f64s.clone())
    }

    /// A scalar `f64` attribute.
    fn attr_f64(&self, obj: &str, name: &str) -> f64 {
        let (dtype, shape, v) = self
            .attrs
            .get(&(obj.to_string(), name.to_string()))
            .unwrap_or_else(|| panic!("no attribute {name} on {obj}"));
        assert_eq!((dtype.as_str(), shape.len(), v.len()), ("<f8", 0, 1));
        v[0]
    }
}

fn check_series(dir: &Path, name: &str, ct: CellType, coords: &[[f64; 3]], cells: &[usize]) {
    let npc = ct.nodes_per_cell();
    let (n, m) = (coords.len(), cells.len() / npc);
    let f = H5Dump::read(&dir.join(format!("{name}.h5")));
    let (shape, geo) = f.f64("/mesh/geometry");
    assert_eq!(shape, vec![n, 3]);
    assert_eq!(geo, coords.iter().flatten().copied().collect::<Vec<_>>());
    let topo = f.ds("/mesh/topology");
    assert_eq!(topo.shape, vec![m, npc]);
    // PETSc's 32-bit PetscInt, as the XDMF says (Precision="4").
    assert_eq!(topo.dtype, "<i4");
    let topo = &topo.ints;
    let expected: Vec<i64> = cells
        .chunks(npc)
        .flat_map(|c| ct.gmsh_of_xdmf().iter().map(|&g| c[g] as i64))
        .collect();
    assert_eq!(topo, &expected);
    if ct == CellType::Tet10 {
        // XDMF/VTK order: node 8 on edge 1-3, node 9 on edge 2-3.
        assert_eq!(&topo[..], &[0, 1, 2, 3, 4, 5, 6, 7, 9, 8]);
        assert_eq!(coords[topo[8] as usize], [0.5, 0.0, 0.5]);
        assert_eq!(coords[topo[9] as usize], [0.0, 0.5, 0.5]);
    }
    for (step, time) in [(0usize, 0.0), (1, 0.5)] {
        assert_eq!(f.attr_f64(&format!("/step_{step}"), "time"), time);
        let (shape, u) = f.f64(&format!("/step_{step}/displacement"));
        assert_eq!(shape, vec![n, 3]);
        assert_eq!(u, displacement(coords, step));
        let (shape, p) = f.f64(&format!("/step_{step}/pressure"));
        assert_eq!(shape, vec![n]);
        assert_eq!(p, vec![1e5 * (step + 1) as f64; n]);
        let (shape, s) = f.f64(&format!("/step_{step}/stress"));
        assert_eq!(shape, vec![m, 9]);
        assert_eq!(s, stress(m, step));
        let (shape, vm) = f.f64(&format!("/step_{step}/von_mises"));
        assert_eq!(shape, vec![m]);
        assert_eq!(vm, von_mises(m, step));
    }
    // Exactly the mesh and the two steps: nothing else in the file.
    let mut groups = f.groups.clone();
    groups.sort();
    assert_eq!(groups, ["/", "/mesh", "/step_0", "/step_1"]);
    assert_eq!(f.datasets.len(), 2 + 2 * 4, "{:?}", f.datasets.keys());
    assert_eq!(f.attrs.len(), 2, "{:?}", f.attrs.keys());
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
/// at an existing dataset of the stated dimensions in the HDF5 file next to it. With a crack
/// collection (the first of two temporal collections) it must list a grid at every step's time
/// too. Returns the number of crack grids with cells.
fn check_xdmf(dir: &Path, text: &str, n_steps: usize) -> usize {
    let elems = parse_xml(text).unwrap_or_else(|e| panic!("malformed xdmf: {e}\n{text}"));
    assert_eq!(elems[0].name, "Xdmf");
    assert_eq!(elems[0].attrs["Version"], "3.0");
    let attr = |e: &Elem, k: &str| e.attrs.get(k).cloned().unwrap_or_default();
    let domain = elems.iter().position(|e| e.name == "Domain").unwrap();
    let collections: Vec<usize> = (0..elems.len())
        .filter(|&i| elems[i].parent == Some(domain))
        .collect();
    assert!(
        collections.iter().all(|&i| elems[i].name == "Grid"
            && attr(&elems[i], "GridType") == "Collection"
            && attr(&elems[i], "CollectionType") == "Temporal"),
        "the domain holds temporal collections only"
    );
    let children = |c: usize| -> Vec<usize> {
        (0..elems.len())
            .filter(|&i| elems[i].parent == Some(c) && elems[i].name == "Grid")
            .collect()
    };
    let time = |g: usize| -> String {
        let t = (0..elems.len())
            .find(|&i| elems[i].parent == Some(g) && elems[i].name == "Time")
            .expect("every grid has a time");
        attr(&elems[t], "Value")
    };
    // The bulk is the last collection (meshio reads the last one).
    let bulk = children(*collections.last().expect("temporal collection"));
    assert_eq!(bulk.len(), n_steps);
    assert!(bulk
        .iter()
        .all(|&g| attr(&elems[g], "GridType") == "Uniform"));
    let mut n_crack = 0;
    match collections.len() {
        1 => {}
        2 => {
            let c = collections[0];
            assert_eq!(attr(&elems[c], "Name"), "crack");
            let crack = children(c);
            assert_eq!(crack.len(), n_steps, "a crack grid at every step");
            for (&g, &b) in crack.iter().zip(&bulk) {
                assert_eq!(attr(&elems[g], "GridType"), "Uniform");
                assert_eq!(time(g), time(b), "crack and bulk grids at the same times");
                let bulk_name = attr(&elems[b], "Name");
                let step = bulk_name.strip_prefix("step_").unwrap();
                assert_eq!(attr(&elems[g], "Name"), format!("crack_{step}"));
                let topology = (0..elems.len())
                    .find(|&i| elems[i].parent == Some(g) && elems[i].name == "Topology")
                    .unwrap();
                if attr(&elems[topology], "NumberOfElements") == "0" {
                    // An empty placeholder: no data at all.
                    assert!(
                        !(0..elems.len()).any(|i| elems[i].parent == Some(topology)),
                        "an empty crack grid has no DataItem"
                    );
                } else {
                    n_crack += 1;
                }
            }
        }
        n => panic!("{n} collections in the domain"),
    }
    assert_eq!(
        elems.iter().filter(|e| e.name == "Time").count(),
        n_steps * collections.len()
    );
    let mut files: BTreeMap<String, H5Dump> = BTreeMap::new();
    for item in elems.iter().filter(|e| e.name == "DataItem") {
        let (file, path) = item
            .text
            .trim()
            .split_once(':')
            .expect("file:path reference");
        assert!(!file.contains('/'), "h5 reference {file} must be relative");
        let f = files
            .entry(file.to_string())
            .or_insert_with(|| H5Dump::read(&dir.join(file)));
        let ds = f
            .datasets
            .get(path)
            .unwrap_or_else(|| panic!("xdmf refers to missing {file}:{path}"));
        let dims: Vec<usize> = item.attrs["Dimensions"]
            .split_whitespace()
            .map(|d| d.parse().unwrap())
            .collect();
        assert_eq!(ds.shape, dims, "{path}");
        // NumberType and Precision say how to read the data: they must match the dataset.
        let dtype = match (
            item.attrs["NumberType"].as_str(),
            item.attrs["Precision"].as_str(),
        ) {
            ("Float", "8") => "<f8",
            ("Int", "4") => "<i4",
            ("Int", "8") => "<i8",
            other => panic!("unexpected number type {other:?} for {path}"),
        };
        assert_eq!(ds.dtype, dtype, "{path}");
        let parent = &elems[item.parent.unwrap()];
        assert!(["Topology", "Geometry", "Attribute"].contains(&parent.name.as_str()));
    }
    n_crack
}

// ---------------------------------------------------------------- the test

#[test]
fn writer_round_trip_and_errors() {
    with_petsc(round_trip_and_errors);
}

fn round_trip_and_errors(world: &SimpleCommunicator, petsc: &Petsc) {
    assert_eq!(world.size(), 1, "run the unit tests on one rank");
    let tmp = tempfile::tempdir().unwrap();
    let dir = std::env::var_os("POROFRAC_OUTPUT_TEST_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| tmp.path().join("out"));

    // Round trip, tri6 and tet10.
    let (c, e) = tri6_mesh();
    write_series(world, petsc, &dir, "tri6", CellType::Tri6, &c, &e);
    check_series(&dir, "tri6", CellType::Tri6, &c, &e);
    let (c, e) = tet10_mesh();
    write_series(world, petsc, &dir, "tet10", CellType::Tet10, &c, &e);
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
            world,
            petsc,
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
        let f = H5Dump::read(&dir.join("remesh.h5"));
        assert_eq!(f.ds("/mesh_1/topology").shape, vec![1, 4]);
        assert_eq!(f.ds("/mesh_1/topology").ints, vec![0, 1, 2, 3]);
        assert_eq!(f.ds("/mesh/topology").shape, vec![2, 3]);
        assert_eq!(f.f64("/mesh_1/geometry"), (vec![4, 3], tet.concat()));
        assert_eq!(f.f64("/step_1/von_mises"), (vec![1], vec![7.0]));
    }

    crack_series(world, petsc, &dir);

    // Errors: name the file, leave the writer usable, never break the previous index.
    let blocker = tmp.path().join("a_file");
    std::fs::write(&blocker, b"x").unwrap();
    let (c, e) = tri6_mesh();
    let err = Writer::create(
        world,
        petsc,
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

    let err = Writer::create(
        world,
        petsc,
        &dir,
        "bad/name",
        CellType::Tri6,
        9,
        0,
        &c,
        2,
        0,
        &e,
    )
    .unwrap_err();
    assert!(matches!(err, OutputError::Invalid { .. }), "{err}");
    let err =
        Writer::create(world, petsc, &dir, "x", CellType::Tri6, 10, 0, &c, 2, 0, &e).unwrap_err();
    assert!(err.to_string().contains("add up to 9"), "{err}");
    let err = Writer::create(
        world,
        petsc,
        &dir,
        "x",
        CellType::Tri6,
        9,
        0,
        &c,
        2,
        0,
        &e[..11],
    )
    .unwrap_err();
    assert!(err.to_string().contains("multiple of 6"), "{err}");
    let err = Writer::create(
        world,
        petsc,
        &dir,
        "x",
        CellType::Tri6,
        1 << 28,
        0,
        &c,
        2,
        0,
        &e,
    )
    .unwrap_err();
    assert!(err.to_string().contains("32-bit"), "{err}");
    assert!(
        !dir.join("x.h5").exists(),
        "bad arguments must not create files"
    );
    // HDF5 cannot create the file (a directory is in the way): PETSc's error, naming the file.
    std::fs::create_dir_all(dir.join("squat.h5")).unwrap();
    let err = Writer::create(
        world,
        petsc,
        &dir,
        "squat",
        CellType::Tri6,
        9,
        0,
        &c,
        2,
        0,
        &e,
    )
    .unwrap_err();
    assert!(matches!(err, OutputError::Hdf5 { .. }), "{err}");
    assert!(err.to_string().contains("squat.h5"), "{err}");
    assert!(err.to_string().contains("creating the file"), "{err}");

    let mut w = Writer::create(
        world,
        petsc,
        &dir,
        "errors",
        CellType::Tri6,
        9,
        0,
        &c,
        2,
        0,
        &e,
    )
    .unwrap();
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

/// Crack lips of `n` line3 elements along y = 0.5 starting at x = x0, each 0.25 m long.
fn crack_lips(x0: f64, n: usize) -> Vec<[f64; 3]> {
    (0..n)
        .flat_map(|e| {
            let a = x0 + 0.25 * e as f64;
            [[a, 0.5, 0.0], [a + 0.25, 0.5, 0.0], [a + 0.125, 0.5, 0.0]]
        })
        .collect()
}

/// A series with a crack grid: none at step 0, an empty one at step 1, two line3 cells at
/// step 2, then a new (tet4) mesh with one tri3 crack cell at step 3; plus the errors.
fn crack_series(world: &SimpleCommunicator, petsc: &Petsc, dir: &Path) {
    let (c, e) = tri6_mesh();
    let mut w = Writer::create(
        world,
        petsc,
        dir,
        "crack",
        CellType::Tri6,
        9,
        0,
        &c,
        2,
        0,
        &e,
    )
    .unwrap();
    // Step 0: no crack grid at all.
    w.begin_step(0.0).unwrap();
    w.point_field("pressure", 1, &[1.0; 9]).unwrap();
    w.crack_grid(None).unwrap();
    w.end_step().unwrap();
    let text = std::fs::read_to_string(w.xdmf_path()).unwrap();
    assert_eq!(check_xdmf(dir, &text, 1), 0);
    assert!(!text.contains("crack_0"), "no crack collection yet");
    // Step 1: a crack grid without cells (on every rank).
    let no_rows: &[f64] = &[];
    let empty_fields = [("opening", 1, no_rows), ("traction", 3, no_rows)];
    let empty = CrackGrid {
        coords: &[],
        nodes_per_cell: 3,
        cell_fields: &empty_fields,
    };
    w.begin_step(1.0).unwrap();
    w.crack_grid(Some(&empty)).unwrap();
    assert!(
        w.crack_grid(Some(&empty)).is_err(),
        "one crack grid per step"
    );
    w.end_step().unwrap();
    // Step 2: two line3 cells.
    let lips = crack_lips(0.25, 2);
    let opening = [1e-3, 2e-3];
    let traction = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0];
    let fields = [("opening", 1, &opening[..]), ("traction", 3, &traction[..])];
    let grid = CrackGrid {
        coords: &lips,
        nodes_per_cell: 3,
        cell_fields: &fields,
    };
    assert!(
        matches!(w.crack_grid(Some(&grid)), Err(OutputError::Invalid { .. })),
        "outside a step"
    );
    w.begin_step(2.0).unwrap();
    let bad = |w: &mut Writer, g: CrackGrid<'_>, msg: &str| {
        let err = w.crack_grid(Some(&g)).unwrap_err();
        assert!(err.to_string().contains(msg), "{err}");
    };
    bad(
        &mut w,
        CrackGrid {
            nodes_per_cell: 6,
            ..grid
        },
        "do not fit",
    );
    bad(
        &mut w,
        CrackGrid {
            coords: &lips[..5],
            ..grid
        },
        "not cells of 3",
    );
    let short = [("opening", 1, &opening[..1])];
    bad(
        &mut w,
        CrackGrid {
            cell_fields: &short,
            ..grid
        },
        "1 values given, expected 2",
    );
    let reserved = [("geometry", 1, &opening[..])];
    bad(
        &mut w,
        CrackGrid {
            cell_fields: &reserved,
            ..grid
        },
        "reserved",
    );
    let twice = [("opening", 1, &opening[..]), ("opening", 1, &opening[..])];
    bad(
        &mut w,
        CrackGrid {
            cell_fields: &twice,
            ..grid
        },
        "twice",
    );
    let two = [("opening", 2, &traction[..4])];
    bad(
        &mut w,
        CrackGrid {
            cell_fields: &two,
            ..grid
        },
        "2 components",
    );
    w.point_field("pressure", 1, &[2.0; 9]).unwrap();
    w.crack_grid(Some(&grid)).unwrap();
    w.end_step().unwrap();
    let text = std::fs::read_to_string(w.xdmf_path()).unwrap();
    assert_eq!(check_xdmf(dir, &text, 3), 1);
    assert!(text
        .contains(r#"<Topology TopologyType="Edge_3" NumberOfElements="2" NodesPerElement="3">"#));
    // Step 3: a new mesh (tet4) whose lips are tri3.
    let (tc, te) = (
        [
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.0, 0.0, 1.0],
        ],
        [0, 1, 2, 3],
    );
    w.new_mesh(CellType::Tet4, 4, 0, &tc, 1, 0, &te).unwrap();
    w.begin_step(3.0).unwrap();
    let tri = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]];
    let damage = [0.5];
    let fields3 = [("damage", 1, &damage[..])];
    bad(
        &mut w,
        CrackGrid {
            coords: &lips[..2],
            nodes_per_cell: 2,
            cell_fields: &[],
        },
        "do not fit",
    );
    w.crack_grid(Some(&CrackGrid {
        coords: &tri,
        nodes_per_cell: 3,
        cell_fields: &fields3,
    }))
    .unwrap();
    w.end_step().unwrap();
    let text = std::fs::read_to_string(w.xdmf_path()).unwrap();
    assert_eq!(check_xdmf(dir, &text, 4), 2);
    assert!(text.contains(
        r#"<Topology TopologyType="Triangle" NumberOfElements="1" NodesPerElement="3">"#
    ));
    assert!(text.contains("crack.h5:/mesh_1/topology"));
    // Steps 0 and 1 are empty placeholders, with the type of the first crack cells.
    for s in [0, 1] {
        assert!(text.contains(&format!(
            "<Grid Name=\"crack_{s}\" GridType=\"Uniform\">\n        <Time Value=\"{s}.0\"/>\n        \
             <Topology TopologyType=\"Edge_3\" NumberOfElements=\"0\" NodesPerElement=\"3\"/>\n        \
             <Geometry GeometryType=\"None\"/>\n      </Grid>"
        )));
    }
    assert!(!w.is_broken());
    w.close().unwrap();

    let f = H5Dump::read(&dir.join("crack.h5"));
    let (shape, geo) = f.f64("/crack/step_2/geometry");
    assert_eq!(shape, vec![6, 3]);
    assert_eq!(geo, lips.concat());
    let topo = f.ds("/crack/step_2/topology");
    assert_eq!(
        (topo.shape.clone(), topo.dtype.as_str()),
        (vec![2, 3], "<i4")
    );
    assert_eq!(topo.ints, vec![0, 1, 2, 3, 4, 5]);
    assert_eq!(f.f64("/crack/step_2/opening"), (vec![2], opening.to_vec()));
    assert_eq!(
        f.f64("/crack/step_2/traction"),
        (vec![2, 3], traction.to_vec())
    );
    assert_eq!(f.attr_f64("/crack/step_2", "time"), 2.0);
    assert_eq!(f.f64("/crack/step_3/geometry"), (vec![3, 3], tri.concat()));
    assert_eq!(f.ds("/crack/step_3/topology").ints, vec![0, 1, 2]);
    assert_eq!(f.f64("/crack/step_3/damage"), (vec![1], vec![0.5]));
    assert_eq!(f.attr_f64("/crack/step_3", "time"), 3.0);
    // Nothing for the steps without crack cells.
    let mut groups = f.groups.clone();
    groups.sort();
    assert_eq!(
        groups,
        [
            "/",
            "/crack",
            "/crack/step_2",
            "/crack/step_3",
            "/mesh",
            "/mesh_1",
            "/step_0",
            "/step_1",
            "/step_2",
            "/step_3"
        ]
    );
}

#[test]
fn xml_checker_rejects_malformed() {
    assert!(parse_xml("<a><b></a></b>").is_err());
    assert!(parse_xml("<a x=\"1\" x=\"2\"/>").is_err());
    assert!(parse_xml("<a>&bogus;</a>").is_err());
    assert!(parse_xml("<a/><b/>").is_err());
    assert!(parse_xml("<?xml version=\"1.0\"?>\n<a x=\"&amp;\"><b/>t</a>\n").is_ok());
}
