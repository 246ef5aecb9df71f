//! Running the gmsh CLI (Debian's gmsh 4.8) on `.geo` files.
//!
//! gmsh is run without a terminal and without a GUI: stdin is closed, `-nopopup` is
//! passed, and its output is captured. gmsh writes `Info` lines to stdout and `Error`
//! lines to stderr; on a broken geometry it exits with status 1 *and may still write a
//! (useless) mesh file*, and it can repeat an error line thousands of times. A failed
//! run therefore removes the output file and reports the distinct `Error` lines.
//!
//! `-setnumber name value` only reaches a `.geo` variable that is declared with
//! `DefineConstant[ name = default ];` (or guarded by `If (!Exists(name))`): a plain
//! `name = value;` in the file overrides the command line.

use std::path::Path;
use std::process::{Command, Stdio};

use crate::error::{MeshError, Result};

/// The gmsh executable name, looked up on `PATH`.
pub const GMSH: &str = "gmsh";

/// At most this many distinct gmsh `Error` lines are kept in an error message.
const MAX_ERROR_LINES: usize = 12;

/// The gmsh version (`gmsh --version`, which prints to stderr), e.g. `"4.8.4"`.
pub fn version() -> Result<String> {
    let out = Command::new(GMSH)
        .arg("--version")
        .stdin(Stdio::null())
        .output()
        .map_err(|io| MeshError::GmshSpawn {
            command: format!("{GMSH} --version"),
            io,
        })?;
    let text = if out.stderr.iter().any(|b| !b.is_ascii_whitespace()) {
        String::from_utf8_lossy(&out.stderr).into_owned()
    } else {
        String::from_utf8_lossy(&out.stdout).into_owned()
    };
    let v = text.trim().to_string();
    if !out.status.success() || v.is_empty() {
        return Err(MeshError::GmshSpawn {
            command: format!("{GMSH} --version"),
            io: std::io::Error::other(format!("exit status {}, output '{v}'", out.status)),
        });
    }
    Ok(v)
}

/// Meshes `geo` with gmsh into `out_msh` (msh 4.1, ascii):
/// `gmsh <geo> -3 -order <order> -format msh41 -clscale <size_factor>
/// [-setnumber name value]... -o <out_msh> -nopopup`.
///
/// `-3` on a 2D geometry gives the 2D mesh. `size_factor` scales every mesh size
/// (dimensionless, < 1 refines). `numbers` set `.geo` constants (see the module docs:
/// they must be declared with `DefineConstant`). An existing `out_msh` is replaced.
///
/// Errors name the `.geo` file and contain gmsh's own distinct `Error` lines; they are
/// raised when gmsh exits non-zero, prints any `Error` line, or writes no (or an empty)
/// output file.
pub fn mesh_geo(
    geo: &Path,
    out_msh: &Path,
    order: usize,
    size_factor: f64,
    numbers: &[(String, f64)],
) -> Result<()> {
    let fail = |what: String| MeshError::Gmsh {
        geo: geo.to_path_buf(),
        what,
    };
    if !(1..=2).contains(&order) {
        return Err(fail(format!(
            "element order {order} asked for; porofrac uses 1 or 2"
        )));
    }
    if !(size_factor.is_finite() && size_factor > 0.0) {
        return Err(fail(format!("size factor {size_factor} must be positive")));
    }
    if !geo.is_file() {
        return Err(fail("the .geo file does not exist or is not a file".into()));
    }
    match std::fs::remove_file(out_msh) {
        Ok(()) => {}
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
        Err(e) => return Err(fail(format!("cannot replace {}: {e}", out_msh.display()))),
    }
    let mut cmd = Command::new(GMSH);
    cmd.arg(geo)
        .arg("-3")
        .arg("-order")
        .arg(order.to_string())
        .arg("-format")
        .arg("msh41")
        .arg("-clscale")
        .arg(format!("{size_factor:?}"));
    for (name, value) in numbers {
        cmd.arg("-setnumber").arg(name).arg(format!("{value:?}"));
    }
    cmd.arg("-o")
        .arg(out_msh)
        .arg("-nopopup")
        .stdin(Stdio::null());
    let command = format!("{cmd:?}");
    let out = cmd
        .output()
        .map_err(|io| MeshError::GmshSpawn { command, io })?;
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    let errors = error_lines(&stderr, &stdout);
    let produced = std::fs::metadata(out_msh).map(|m| m.len()).unwrap_or(0);
    let what = if !out.status.success() || !errors.is_empty() {
        Some(format!(
            "gmsh exited with {}{}",
            out.status,
            if errors.is_empty() {
                String::new()
            } else {
                format!("; {}", errors.join("; "))
            }
        ))
    } else if produced == 0 {
        Some(format!("gmsh wrote no mesh to {}", out_msh.display()))
    } else {
        None
    };
    match what {
        Some(what) => {
            let _ = std::fs::remove_file(out_msh);
            Err(fail(what))
        }
        None => Ok(()),
    }
}

/// The distinct `Error` lines of gmsh's output (the error summary banner dropped),
/// lines naming a file and line first, at most [`MAX_ERROR_LINES`].
fn error_lines(stderr: &str, stdout: &str) -> Vec<String> {
    let mut lines: Vec<String> = Vec::new();
    for l in stderr.lines().chain(stdout.lines()) {
        let l = l.trim_end();
        if !l.starts_with("Error") {
            continue;
        }
        let body = l.split_once(':').map_or("", |(_, b)| b.trim());
        let banner = body.is_empty()
            || body.starts_with("---")
            || body == "Mesh generation error summary"
            || body == "Check the full log for details"
            || is_count_line(body);
        if banner || lines.iter().any(|x| x == l) {
            continue;
        }
        lines.push(l.to_string());
    }
    // file:line errors are the ones a user can act on
    lines.sort_by_key(|l| !l.contains("', line "));
    let n = lines.len();
    lines.truncate(MAX_ERROR_LINES);
    if n > MAX_ERROR_LINES {
        lines.push(format!(
            "... ({} more distinct error lines)",
            n - MAX_ERROR_LINES
        ));
    }
    lines
}

/// `"27700 errors"`, `"1 warning"`: the counts of gmsh's error summary banner.
fn is_count_line(body: &str) -> bool {
    let mut it = body.split_whitespace();
    let (Some(n), Some(w), None) = (it.next(), it.next(), it.next()) else {
        return false;
    };
    n.chars().all(|c| c.is_ascii_digit())
        && matches!(w, "error" | "errors" | "warning" | "warnings")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn error_lines_are_deduplicated_and_file_lines_first() {
        let err = "Error   : Unknown control point 3 in GEO curve 2\n\
                   Error   : 'x.geo', line 4: Could not add line\n\
                   Error   : Line with less than 2 control points\n\
                   Error   : Line with less than 2 control points\n\
                   Error   : ------------------------------\n\
                   Error   : Mesh generation error summary\n\
                   Error   :     1 warning\n\
                   Error   : 27700 errors\n\
                   Error   : 'x.geo', line 9: syntax error\n";
        let l = error_lines(err, "Info    : fine\n");
        assert_eq!(
            l,
            vec![
                "Error   : 'x.geo', line 4: Could not add line",
                "Error   : 'x.geo', line 9: syntax error",
                "Error   : Unknown control point 3 in GEO curve 2",
                "Error   : Line with less than 2 control points",
            ]
        );
    }
}
