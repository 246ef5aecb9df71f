//! Fuzz target `case_toml`: the case.toml parser and validator, `porofrac::config::Case::parse`,
//! then the mesh-dependent checks a run does next (`check_groups`, `check_dimension`,
//! `check_sources`, `check_probes`) against fixed 2D and 3D group lists.
//!
//! Any text must give a case or an [`porofrac::config::InputError`] with a message naming the
//! case file, never a panic, abort, hang or huge allocation. Input that is not UTF-8 is skipped
//! (`Case::load` reads the file as a `String` and fails before parsing).
//!
//! The parser checks that the mesh file a case names exists, relative to the case file: the
//! case is parsed as `<tmp>/porofrac-fuzz-case_toml/case/case.toml`, a folder holding a small
//! valid `mesh.msh` and `mesh.geo`, and every `.geo` of the repository's cases/ under the same
//! name, also in `<tmp>/porofrac-fuzz-case_toml/<case>/` for the seeds that name
//! `../<case>/<file>.geo`.
#![no_main]

use libfuzzer_sys::fuzz_target;
use porofrac::config::Case;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// A valid 2D mesh (unit square, tri3, groups domain/bottom/top/origin).
const SQUARE_MSH: &str = include_str!("square.msh");

/// The case file path; its folder is laid out once per process.
fn case_path() -> &'static Path {
    static PATH: OnceLock<PathBuf> = OnceLock::new();
    PATH.get_or_init(|| {
        let root = std::env::temp_dir().join("porofrac-fuzz-case_toml");
        let case_dir = root.join("case");
        let write = |p: &Path, text: &str| {
            std::fs::create_dir_all(p.parent().expect("a file in a folder"))
                .and_then(|()| std::fs::write(p, text))
                .unwrap_or_else(|e| panic!("cannot write {}: {e}", p.display()))
        };
        write(&case_dir.join("mesh.msh"), SQUARE_MSH);
        write(&case_dir.join("mesh.geo"), "// placeholder\n");
        let cases = Path::new(env!("CARGO_MANIFEST_DIR")).join("../cases");
        for entry in std::fs::read_dir(&cases).into_iter().flatten().flatten() {
            let dir = entry.path();
            for file in std::fs::read_dir(&dir).into_iter().flatten().flatten() {
                let f = file.path();
                if f.extension().is_some_and(|e| e == "geo" || e == "msh") {
                    let name = f.file_name().expect("a file name");
                    let text = std::fs::read_to_string(&f).unwrap_or_default();
                    write(&case_dir.join(name), &text);
                    write(&root.join(entry.file_name()).join(name), &text);
                }
            }
        }
        case_dir.join("case.toml")
    })
}

/// Group lists as a mesh reports them: (name, dimension).
fn groups(names: &[(&str, usize)]) -> Vec<(String, usize)> {
    names.iter().map(|&(n, d)| (n.to_string(), d)).collect()
}

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let path = case_path();
    let case = match Case::parse(text, path) {
        Ok(case) => case,
        Err(e) => {
            assert_eq!(e.file, path, "the error names the case file");
            assert!(!e.message.trim().is_empty(), "empty error message: {e:?}");
            return;
        }
    };
    let two_d = groups(&[
        ("domain", 2),
        ("rock", 2),
        ("left", 1),
        ("right", 1),
        ("bottom", 1),
        ("top", 1),
        ("crack", 1),
        ("wellbore", 1),
        ("origin", 0),
    ]);
    let three_d = groups(&[
        ("domain", 3),
        ("solid", 3),
        ("bottom", 2),
        ("top", 2),
        ("inner", 2),
        ("outer", 2),
        ("axis", 1),
        ("origin", 0),
    ]);
    for available in [&[][..], &two_d[..], &three_d[..]] {
        let _ = case.check_groups(available);
    }
    for dim in 0..=4 {
        let _ = case.check_dimension(dim);
    }
    let _ = case.check_sources(|x| x.iter().all(|v| v.abs() <= 1.0));
    let _ = case.check_probes(|x| x.iter().all(|v| v.abs() <= 1.0));
    let _ = case.petsc_options();
    let _ = case.output_dir(None);
});
