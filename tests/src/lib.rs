//! Helpers for porofrac's end-to-end tests (tests/tests/*.rs): they run the release `porofrac`
//! binary on real cases, on one or several MPI ranks, and read what it wrote.
//!
//! Run through `ci/test`, which builds the binary first with the test fault hooks
//! (`cargo build --release -p porofrac --features fault-injection`); a test that sets a
//! `POROFRAC_TEST_*` variable fails at once, saying so, on a binary built without them.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::OnceLock;
use std::time::{Duration, Instant};

/// The workspace root.
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .to_path_buf()
}

/// The porofrac binary of the same profile as this test (target/release or target/debug).
pub fn porofrac() -> PathBuf {
    let exe = std::env::current_exe().unwrap();
    // target/<profile>/deps/<test>-<hash>
    let profile_dir = exe.parent().unwrap().parent().unwrap();
    let bin = profile_dir.join("porofrac");
    assert!(
        bin.exists(),
        "{} is missing: build it first (cargo build -p porofrac)",
        bin.display()
    );
    bin
}

/// A case file under cases/: `cases/<name>/case.toml`, or `cases/<name>` when `name` is a .toml
/// file beside a case (a variant, e.g. "thermoelastic-bar/clamped.toml").
pub fn case(name: &str) -> PathBuf {
    let path = root().join("cases").join(name);
    match name.ends_with(".toml") {
        true => path,
        false => path.join("case.toml"),
    }
}

/// Result of one run.
pub struct Run {
    /// Exit code (None when killed by the timeout).
    pub code: Option<i32>,
    /// Captured standard output.
    pub stdout: String,
    /// Captured standard error.
    pub stderr: String,
}

impl Run {
    /// Panics with the run's output unless it exited 0.
    pub fn ok(self) -> Run {
        assert_eq!(
            self.code,
            Some(0),
            "porofrac failed:\nstdout:\n{}\nstderr:\n{}",
            self.stdout,
            self.stderr
        );
        self
    }
}

fn run_with_timeout(mut cmd: Command, timeout: Duration) -> Run {
    cmd.stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    cmd.env("OMPI_ALLOW_RUN_AS_ROOT", "1")
        .env("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1");
    cmd.env("OMPI_MCA_btl", "self,vader,tcp")
        .env("OMPI_MCA_btl_base_warn_component_unused", "0");
    let mut child = cmd.spawn().expect("cannot start the command");
    // Read the pipes on threads so a chatty child cannot block on a full pipe.
    let mut out = child.stdout.take().unwrap();
    let mut err = child.stderr.take().unwrap();
    let t_out = std::thread::spawn(move || {
        let mut s = String::new();
        std::io::Read::read_to_string(&mut out, &mut s).ok();
        s
    });
    let t_err = std::thread::spawn(move || {
        let mut s = String::new();
        std::io::Read::read_to_string(&mut err, &mut s).ok();
        s
    });
    let start = Instant::now();
    let code = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break status.code();
        }
        if start.elapsed() > timeout {
            child.kill().ok();
            child.wait().ok();
            break None;
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    Run {
        code,
        stdout: t_out.join().unwrap(),
        stderr: t_err.join().unwrap(),
    }
}

/// Runs `porofrac <args>` on `ranks` MPI ranks (`mpirun -n ranks --oversubscribe`), killing it
/// after `timeout_s` seconds (a hang shows up as `code == None`).
pub fn mpirun(ranks: usize, args: &[&str], timeout_s: u64) -> Run {
    mpirun_env(ranks, args, &[], timeout_s)
}

/// Panics with a clear message unless the porofrac binary has the test fault hooks of
/// app/src/faults.rs compiled in (`porofrac info` says `fault injection: yes`): without the
/// `fault-injection` feature the `POROFRAC_TEST_*` variables do nothing, and a test relying on
/// them would fail far from the cause. Asks the binary once per test process.
pub fn require_fault_injection() {
    static INFO: OnceLock<String> = OnceLock::new();
    let info = INFO.get_or_init(|| porofrac_run(&["info"], 60).ok().stdout);
    assert!(
        info.contains("fault injection: yes"),
        "{} has no fault injection: this test sets POROFRAC_TEST_* variables, which only a \
         binary built with --features fault-injection honours (cargo build --release -p porofrac \
         --features fault-injection; ci/test does)\n{info}",
        porofrac().display()
    );
}

/// [`mpirun`] with the environment variables `env` set for porofrac. A `POROFRAC_TEST_*`
/// variable (a fault hook) first checks that the binary has the hooks
/// ([`require_fault_injection`]).
pub fn mpirun_env(ranks: usize, args: &[&str], env: &[(&str, &str)], timeout_s: u64) -> Run {
    if env.iter().any(|(k, _)| k.starts_with("POROFRAC_TEST_")) {
        require_fault_injection();
    }
    let mut cmd = Command::new("mpirun");
    cmd.args(["-n", &ranks.to_string(), "--oversubscribe"]);
    for (k, v) in env {
        cmd.args(["-x", &format!("{k}={v}")]);
    }
    cmd.arg(porofrac()).args(args);
    run_with_timeout(cmd, Duration::from_secs(timeout_s))
}

/// Runs porofrac without mpirun (MPI singleton).
pub fn porofrac_run(args: &[&str], timeout_s: u64) -> Run {
    let mut cmd = Command::new(porofrac());
    cmd.args(args);
    run_with_timeout(cmd, Duration::from_secs(timeout_s))
}

/// Writes a variant of a case into `dir`: its mesh file made absolute and `edits` applied as
/// (old text, new text) replacements on case.toml. Returns the new case file.
pub fn case_variant(name: &str, dir: &Path, edits: &[(&str, &str)]) -> PathBuf {
    let src = case(name);
    let mut text = std::fs::read_to_string(&src).unwrap();
    for (old, new) in edits {
        assert!(text.contains(old), "{} has no {old:?}", src.display());
        text = text.replacen(old, new, 1);
    }
    // Mesh files stay where the case is.
    let folder = src.parent().unwrap();
    for ext in ["geo", "msh"] {
        if let Some(start) = text.find(&format!(".{ext}\"")) {
            let open = text[..start].rfind('"').unwrap();
            let file = text[open + 1..start + ext.len() + 1].to_string();
            text = text.replacen(
                &format!("\"{file}\""),
                &format!("\"{}\"", folder.join(&file).display()),
                1,
            );
        }
    }
    let path = dir.join("case.toml");
    std::fs::write(&path, text).unwrap();
    path
}

/// Reads `<out>/summary.json`.
pub fn summary(out: &Path) -> serde_json::Value {
    let text = std::fs::read_to_string(out.join("summary.json")).expect("summary.json missing");
    serde_json::from_str(&text).expect("summary.json is not JSON")
}

/// `<out>/history.csv`: its column names, and one row of numbers per line (time, dt, Newton and
/// Krylov iterations, then the probes).
pub struct History {
    pub columns: Vec<String>,
    pub rows: Vec<Vec<String>>,
}

impl History {
    /// Reads `<out>/history.csv`.
    pub fn read(out: &Path) -> History {
        let text = std::fs::read_to_string(out.join("history.csv")).expect("history.csv missing");
        let mut lines = text.lines();
        let columns = lines.next().expect("history.csv is empty").split(',');
        History {
            columns: columns.map(str::to_string).collect(),
            rows: lines
                .map(|l| l.split(',').map(str::to_string).collect())
                .collect(),
        }
    }

    /// The words of column `name`, one per row.
    pub fn text(&self, name: &str) -> Vec<String> {
        let col = self
            .columns
            .iter()
            .position(|c| c == name)
            .unwrap_or_else(|| panic!("no column {name} in {:?}", self.columns));
        self.rows.iter().map(|r| r[col].clone()).collect()
    }

    /// The values of column `name`, one per row.
    pub fn column(&self, name: &str) -> Vec<f64> {
        self.text(name)
            .iter()
            .map(|x| {
                x.parse()
                    .unwrap_or_else(|_| panic!("column {name}: {x:?} is not a number"))
            })
            .collect()
    }
}

/// Debian's python3, which sees python3-h5py, python3-meshio and python3-paraview.
pub const PYTHON: &str = "/usr/bin/python3";

/// A script under tests/python/.
pub fn script(name: &str) -> PathBuf {
    root().join("tests").join("python").join(name)
}

/// The grids of an `.xdmf` with their data, read through h5py (tests/python/dump_xdmf.py): per
/// top-level collection (`name`, `type`, `grids`), per grid its `name`, `time`, `topology_type`,
/// `n_cells`, `topology`, `geometry` and `attributes` (name: `center`, `values`).
pub fn dump_xdmf(xdmf: &Path) -> serde_json::Value {
    let dump = script("dump_xdmf.py");
    let r = command(
        PYTHON,
        &[dump.to_str().unwrap(), xdmf.to_str().unwrap()],
        120,
    )
    .ok();
    serde_json::from_str(&r.stdout)
        .unwrap_or_else(|e| panic!("dump_xdmf.py on {}: {e}", xdmf.display()))
}

/// Runs tests/python/check_paraview.py on `xdmf` with `args` in ParaView's pvbatch
/// ([`pvbatch`]).
pub fn check_paraview(xdmf: &Path, args: &[&str]) -> Run {
    let mut all = vec![xdmf.to_str().unwrap()];
    all.extend_from_slice(args);
    pvbatch(&script("check_paraview.py"), &all)
}

/// Runs the ParaView Python script `script` with `args` in pvbatch under a virtual X display
/// (`xvfb-run`, 300 s timeout), as `xvfb-run -a pvbatch` would. The display number is this
/// process's own (its pid and a counter) rather than xvfb-run's `-a` pick, the first free one,
/// which concurrent tests race for ("bad X server connection"). A run that exits non-zero
/// without a failed check (no `FAIL` in what it printed) lost its display all the same and is
/// run again on another, three times at most.
pub fn pvbatch(script: &Path, args: &[&str]) -> Run {
    static CALLS: std::sync::atomic::AtomicU32 = std::sync::atomic::AtomicU32::new(0);
    for attempt in 0.. {
        let call = CALLS.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        // displays 200 ..= 29_999: clear of the 99 upwards that `xvfb-run -a` takes
        let display = 200 + (std::process::id().wrapping_mul(64).wrapping_add(call)) % 29_800;
        let server = format!("--server-num={display}");
        let mut all = vec![server.as_str(), "pvbatch", script.to_str().unwrap()];
        all.extend_from_slice(args);
        let run = command("xvfb-run", &all, 300);
        let failed_check = run.stdout.contains("FAIL") || run.stderr.contains("FAIL");
        if run.code == Some(0) || failed_check || attempt == 3 {
            return run;
        }
        println!(
            "pvbatch {} exited {:?} on display :{display} without a failed check; retrying\n{}",
            script.display(),
            run.code,
            run.stderr
        );
    }
    unreachable!("the last attempt returns")
}

/// Runs a command (no MPI) with a timeout.
pub fn command(program: &str, args: &[&str], timeout_s: u64) -> Run {
    let mut cmd = Command::new(program);
    cmd.args(args);
    run_with_timeout(cmd, Duration::from_secs(timeout_s))
}

/// For `harness = false` MPI test binaries: true when this process was started by mpirun.
pub fn under_mpirun() -> bool {
    std::env::var_os("OMPI_COMM_WORLD_SIZE").is_some()
}

/// Runs the current test binary again under `mpirun -n ranks --oversubscribe` with `args`
/// (the multi-rank half of a `harness = false` MPI test).
pub fn relaunch_under_mpirun(ranks: usize, args: &[&str], timeout_s: u64) -> Run {
    let mut cmd = Command::new("mpirun");
    cmd.args(["-n", &ranks.to_string(), "--oversubscribe"])
        .arg(std::env::current_exe().unwrap())
        .args(args);
    run_with_timeout(cmd, Duration::from_secs(timeout_s))
}

/// A successful run of a case variant.
pub struct CaseRun {
    /// Temporary folder holding the case variant and its output (removed on drop).
    pub dir: tempfile::TempDir,
    /// The output folder.
    pub out: PathBuf,
    /// What porofrac printed.
    pub run: Run,
    /// `<out>/summary.json`.
    pub summary: serde_json::Value,
}

/// Runs case `name` with `edits` to its case.toml (see [`case_variant`]) on `ranks` MPI ranks with
/// extra command-line `args`; panics unless porofrac exits 0.
pub fn run_case(name: &str, edits: &[(&str, &str)], ranks: usize, args: &[&str]) -> CaseRun {
    let (dir, out, run) = run_variant(name, edits, ranks, args);
    let run = run.ok();
    let summary = summary(&out);
    CaseRun {
        dir,
        out,
        run,
        summary,
    }
}

/// Runs case `name` with `edits` (see [`case_variant`]) on `ranks` MPI ranks with extra
/// command-line `args` into `<dir>/out`, whatever its exit code: (the temporary folder, the
/// output folder, the run).
pub fn run_variant(
    name: &str,
    edits: &[(&str, &str)],
    ranks: usize,
    args: &[&str],
) -> (tempfile::TempDir, PathBuf, Run) {
    let dir = tempfile::tempdir().unwrap();
    let file = case_variant(name, dir.path(), edits);
    let out = dir.path().join("out");
    let mut all = vec![
        "run",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ];
    all.extend_from_slice(args);
    let run = mpirun(ranks, &all, 900);
    (dir, out, run)
}

/// [`assert_input_error`] on the variant of case `name` made by `edits` (see [`case_variant`]).
pub fn assert_variant_input_error(name: &str, edits: &[(&str, &str)], expect: &[&str]) {
    let d = tempfile::tempdir().unwrap();
    assert_input_error(&case_variant(name, d.path(), edits), expect);
}

/// Runs `porofrac run CASE` on 2 ranks and checks the failure is a clean input error
/// ([`assert_clean_input_error`]).
pub fn assert_input_error(case_file: &Path, expect: &[&str]) {
    assert_clean_input_error(&input_error_run(case_file, "run", 2), expect);
}

/// [`assert_input_error`] from both `porofrac check` and `porofrac run`, each on 1 and 2 ranks:
/// for an error found once the mesh is read, which both commands must report alike.
pub fn assert_input_error_from_check_and_run(case_file: &Path, expect: &[&str]) {
    for command in ["check", "run"] {
        for ranks in [1, 2] {
            eprintln!("porofrac {command} on {ranks} rank(s)");
            assert_clean_input_error(&input_error_run(case_file, command, ranks), expect);
        }
    }
}

/// `porofrac COMMAND CASE` (`run` into `<case folder>/out`) on `ranks` ranks, 120 s at most.
fn input_error_run(case_file: &Path, command: &str, ranks: usize) -> Run {
    let out = case_file.parent().unwrap().join("out");
    let mut args = vec![command, case_file.to_str().unwrap()];
    if command == "run" {
        args.extend(["--out", out.to_str().unwrap()]);
    }
    mpirun(ranks, &args, 120)
}

/// Checks that run `r` failed with a clean input error: exit code 2 (not a hang: the timeout
/// would show), exactly one `porofrac: error:` line (from one rank) containing every string of
/// `expect`, and no panic, backtrace or MPI_ABORT.
pub fn assert_clean_input_error(r: &Run, expect: &[&str]) {
    assert!(
        r.code.is_some(),
        "porofrac hung (killed after the timeout)\nstderr:\n{}",
        r.stderr
    );
    assert_eq!(
        r.code,
        Some(2),
        "exit code\nstdout:\n{}\nstderr:\n{}",
        r.stdout,
        r.stderr
    );
    for bad in ["panicked", "RUST_BACKTRACE", "stack backtrace", "MPI_ABORT"] {
        assert!(
            !r.stderr.contains(bad),
            "stderr shows {bad:?}:\n{}",
            r.stderr
        );
    }
    let errors: Vec<&str> = r
        .stderr
        .lines()
        .filter(|l| l.starts_with("porofrac: error:"))
        .collect();
    assert_eq!(
        errors.len(),
        1,
        "expected exactly one error message (from one rank):\n{}",
        r.stderr
    );
    for e in expect {
        assert!(errors[0].contains(e), "message lacks {e:?}:\n{}", errors[0]);
    }
}

/// A point or cell field of a run's time series, read back from `<out>/<case>.h5` with h5py
/// (tests/python/dump_field.py).
pub struct FieldSeries {
    /// Node coordinates (a point field) or cell centroids (a cell field), m.
    pub coords: Vec<[f64; 3]>,
    /// (time in s, one value per node: a number, or a list for vectors) per output step.
    pub steps: Vec<(f64, Vec<serde_json::Value>)>,
}

/// Reads point or cell field `field` of the run of case `case`.
pub fn read_field(run: &CaseRun, case: &str, field: &str) -> FieldSeries {
    read_field_in(&run.out, case, field)
}

/// Reads point or cell field `field` of case `case` from the output folder `out`.
pub fn read_field_in(out: &Path, case: &str, field: &str) -> FieldSeries {
    let h5 = out.join(format!("{case}.h5"));
    let r = command(
        PYTHON,
        &[
            script("dump_field.py").to_str().unwrap(),
            h5.to_str().unwrap(),
            field,
        ],
        120,
    )
    .ok();
    let v: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
    let coords = v["coords"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| [0, 1, 2].map(|i| c[i].as_f64().unwrap()))
        .collect();
    let steps = v["steps"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| {
            (
                s["time"].as_f64().unwrap(),
                s["values"].as_array().unwrap().clone(),
            )
        })
        .collect();
    FieldSeries { coords, steps }
}

/// The multi-rank half of a `harness = false` MPI test binary (`name` for messages): when not
/// started by mpirun, runs this binary on 2 and then 3 ranks and exits 1 if either fails; under
/// mpirun it returns at once (the caller then runs its checks on this launch's ranks).
pub fn run_also_on_2_and_3_ranks(name: &str) {
    if under_mpirun() {
        return;
    }
    for ranks in [2, 3] {
        let run = relaunch_under_mpirun(ranks, &[], 300);
        print!("{}", run.stdout);
        eprint!("{}", run.stderr);
        if run.code != Some(0) {
            eprintln!(
                "{name}: the checks failed on {ranks} ranks (exit {:?})",
                run.code
            );
            std::process::exit(1);
        }
    }
}

/// One check of a `harness = false` MPI test: its name and the function run on every rank.
pub type Check<C> = (&'static str, fn(&C) -> Result<(), String>);

/// Runs the named checks of a `harness = false` MPI test on this rank, printing one libtest-style
/// line per check on rank 0 and `name (N ranks): P passed, F failed`; `any_rank` tells whether a
/// flag is set on any rank (an all-reduce), so a check fails when it fails anywhere. Returns the
/// number of failed checks.
pub fn run_checks<C>(
    name: &str,
    ctx: &C,
    rank: usize,
    size: usize,
    checks: &[Check<C>],
    any_rank: impl Fn(bool) -> bool,
) -> usize {
    let mut failed = 0;
    for (check_name, check) in checks {
        let result = check(ctx);
        if let Err(msg) = &result {
            eprintln!("[rank {rank}] {check_name}: FAILED: {msg}");
        }
        let any_failed = any_rank(result.is_err());
        failed += usize::from(any_failed);
        if rank == 0 {
            println!(
                "test {check_name} ... {}",
                if any_failed { "FAILED" } else { "ok" }
            );
        }
    }
    if rank == 0 {
        println!(
            "{name} ({size} ranks): {} passed, {failed} failed",
            checks.len() - failed
        );
    }
    failed
}

/// Asserts that the crack of a KGD-type run `free` (case `name`, cracks grown from a wellbore at
/// the origin with the tips' `crack_length_0` and `crack_length_1` columns) is two straight wings
/// on y = 0 at least `min_wing` m long, and that it split exactly as the run `held` (the same
/// case with the crack held to its path); panics naming what differs.
pub fn assert_straight_wings_on_y0(free: &CaseRun, held: &History, name: &str, min_wing: f64) {
    let h = History::read(&free.out);
    let (total, left, right) = (
        h.column("crack_length"),
        h.column("crack_length_0"),
        h.column("crack_length_1"),
    );
    assert!(
        *left.last().unwrap() > min_wing,
        "the crack hardly grew: {left:?}"
    );
    // Each wing a straight segment from the wellbore: the faces' lengths add up to the distances
    // from the wellbore to the tips (the triangle inequality is strict for any kink).
    for ((t, l), r) in total.iter().zip(&left).zip(&right) {
        assert!(
            (t - (l + r)).abs() <= 1e-9 * t,
            "length {t} m, wings {l} + {r} m"
        );
    }
    // ... on y = 0: every vertex of the crack grid at the last output
    let h5 = free.out.join(format!("{name}.h5"));
    let code = "import h5py, sys; f = h5py.File(sys.argv[1], 'r'); \
        last = max(f['crack'], key=lambda s: int(s.split('_')[1])); \
        print(abs(f['crack'][last]['geometry'][:, 1]).max())";
    let run = command(PYTHON, &["-c", code, h5.to_str().unwrap()], 60).ok();
    let y: f64 = run.stdout.trim().parse().unwrap();
    assert!(y < 1e-9, "a crack vertex at |y| = {y} m");
    // and the same crack as when it is held to the path
    assert_eq!(held.column("splits"), h.column("splits"));
    assert_eq!(held.column("crack_length_0"), left);
}

/// Writes `case_text` as `dir`/case.toml and `geo_text` beside it as `dir`/`geo_name` (the name
/// the case's `[mesh] file` gives), runs it on `ranks` MPI ranks into `dir`/`out_name` with
/// `--quiet` and returns that output folder; panics unless porofrac exits 0 within `timeout_s`.
pub fn run_written_case(
    dir: &Path,
    (geo_name, geo_text): (&str, &str),
    case_text: &str,
    ranks: usize,
    out_name: &str,
    timeout_s: u64,
) -> PathBuf {
    std::fs::write(dir.join(geo_name), geo_text).unwrap();
    let case_file = dir.join("case.toml");
    std::fs::write(&case_file, case_text).unwrap();
    let out = dir.join(out_name);
    mpirun(
        ranks,
        &[
            "run",
            case_file.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--quiet",
        ],
        timeout_s,
    )
    .ok();
    out
}

/// A box 0 <= x <= 1, 0 <= y <= 2 (and 0 <= z <= 0.5 in 3D) m with the faces left (x = 0),
/// right (x = 1), bottom, top (and front, back in 3D), the cell group "solid" and the corner
/// point "pin" at the origin.
pub fn box_geo(dim: usize) -> String {
    let mut geo = String::from(
        "SetFactory(\"OpenCASCADE\");\nDefineConstant[ h = 0.5 ];\nMesh.CharacteristicLengthMax = h;\n",
    );
    if dim == 2 {
        geo += "Rectangle(1) = {0, 0, 0, 1, 2};\n\
            Physical Curve(\"bottom\") = {1};\nPhysical Curve(\"right\") = {2};\n\
            Physical Curve(\"top\") = {3};\nPhysical Curve(\"left\") = {4};\n\
            Physical Surface(\"solid\") = {1};\nPhysical Point(\"pin\") = {1};\n";
    } else {
        geo += "Box(1) = {0, 0, 0, 1, 2, 0.5};\n\
            Physical Surface(\"left\") = {1};\nPhysical Surface(\"right\") = {2};\n\
            Physical Surface(\"bottom\") = {3};\nPhysical Surface(\"top\") = {4};\n\
            Physical Surface(\"front\") = {5};\nPhysical Surface(\"back\") = {6};\n\
            Physical Volume(\"solid\") = {1};\nPhysical Point(\"pin\") = {1};\n";
    }
    geo
}
