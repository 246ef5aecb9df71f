//! The `porofrac` command: `run`, `check` and `info`.

use clap::{Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;

/// Hydraulic fracture in saturated porous media (PETSc + MPI).
#[derive(Parser)]
#[command(name = "porofrac", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run a case: `mpirun -n N porofrac run case.toml [--out DIR] [--restart CKPT] [--quiet] [PETSc options...]`.
    Run {
        /// The case file (case.toml).
        case: PathBuf,
        /// Output folder (default: [output] dir of the case, or out/<case name>).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Continue the run from this checkpoint (written by `[output] checkpoint_every` or on
        /// SIGINT/SIGTERM as <out>/checkpoint.h5), on as many ranks as wrote it.
        #[arg(long, value_name = "CKPT")]
        restart: Option<PathBuf>,
        /// Print nothing on stdout: no progress bar or log lines, no messages (errors still go
        /// to stderr).
        #[arg(long)]
        quiet: bool,
        /// PETSc options, passed to PetscInitialize (e.g. -ksp_monitor -log_view).
        #[arg(
            trailing_var_arg = true,
            allow_hyphen_values = true,
            value_name = "PETSC_OPTIONS"
        )]
        petsc: Vec<String>,
    },
    /// Validate the case and its mesh, print mesh statistics and partition balance; solves nothing.
    Check {
        /// The case file (case.toml).
        case: PathBuf,
        /// Number of parts to show the partition balance for (default: the number of MPI ranks).
        #[arg(long)]
        ranks: Option<usize>,
    },
    /// Print the versions of PETSc, MPI, HDF5 and gmsh and which solver packages are available.
    Info,
}

fn main() -> ExitCode {
    // Parse before MPI starts: a usage error exits 2 on every rank without touching MPI.
    let cli = Cli::parse();
    let Some(universe) = mpi::initialize() else {
        eprintln!("porofrac: error: MPI could not be initialised");
        return ExitCode::from(1);
    };
    porofrac::parallel::abort_all_ranks_on_panic();
    let world = universe.world();
    let result = match cli.command {
        Command::Run {
            case,
            out,
            restart,
            quiet,
            petsc,
        } => porofrac::commands::run(
            &world,
            &case,
            (out.as_deref(), restart.as_deref()),
            &petsc,
            quiet,
        ),
        Command::Check { case, ranks } => porofrac::commands::check(&world, &case, ranks),
        Command::Info => porofrac::commands::info(&world),
    };
    let code = match result {
        Ok(()) => 0,
        Err(fatal) => {
            if let Some(msg) = fatal.message {
                eprintln!("porofrac: error: {msg}");
            }
            fatal.code
        }
    };
    drop(world);
    drop(universe); // MPI_Finalize on every rank before exiting
    ExitCode::from(code as u8)
}
