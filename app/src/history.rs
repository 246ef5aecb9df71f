//! `<out>/history.csv`: one row per time step (DESIGN.md s.7): `time,dt,newton_its,krylov_its`,
//! then the case's own columns (probes, ...). Written by rank 0 and flushed every row, so a run
//! that dies leaves every completed step on disk.

use crate::parallel::{agree, Fatal};
use mpi::topology::SimpleCommunicator;
use mpi::traits::*;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

/// The columns every history starts with.
pub const LEADING: [&str; 4] = ["time", "dt", "newton_its", "krylov_its"];

/// The history file (open on rank 0 only).
pub struct History {
    file: Option<BufWriter<File>>,
    path: PathBuf,
    columns: usize,
}

impl History {
    /// Creates `<out_dir>/history.csv` with the leading columns and `extra` ones. Collective.
    pub fn create(
        world: &SimpleCommunicator,
        out_dir: &Path,
        extra: &[String],
    ) -> Result<Self, Fatal> {
        let path = out_dir.join("history.csv");
        let mut names: Vec<&str> = LEADING.to_vec();
        names.extend(extra.iter().map(String::as_str));
        let file = if world.rank() == 0 {
            let opened = File::create(&path).and_then(|f| {
                let mut w = BufWriter::new(f);
                writeln!(w, "{}", names.join(","))?;
                w.flush()?;
                Ok(w)
            });
            Some(
                opened.map_err(|e| Fatal::runtime(format!("cannot write {}: {e}", path.display()))),
            )
            .transpose()
        } else {
            Ok(None)
        };
        let file = agree(world, file)?;
        Ok(History {
            file,
            path,
            columns: names.len(),
        })
    }

    /// Appends one row (all columns, in order: the numbers `values`, then the words `text`) and
    /// flushes it. Collective.
    pub fn row(
        &mut self,
        world: &SimpleCommunicator,
        values: &[f64],
        text: &[&str],
    ) -> Result<(), Fatal> {
        assert_eq!(values.len() + text.len(), self.columns, "history row width");
        let written = match &mut self.file {
            Some(w) => {
                let mut line: Vec<String> = values.iter().map(|v| format!("{v:.10e}")).collect();
                line.extend(text.iter().map(|t| t.to_string()));
                writeln!(w, "{}", line.join(","))
                    .and_then(|_| w.flush())
                    .map_err(|e| {
                        Fatal::runtime(format!("cannot write {}: {e}", self.path.display()))
                    })
            }
            None => Ok(()),
        };
        agree(world, written)
    }
}
