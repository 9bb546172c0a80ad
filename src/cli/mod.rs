//! The `pfaff` command line (clap).

/// `println!` that returns [`crate::Error::Io`] instead of panicking when stdout is closed
/// (e.g. `pfaff paper | head`); `main` treats a broken pipe as a normal end.
#[macro_export]
macro_rules! outln {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        writeln!(std::io::stdout(), $($arg)*)
            .map_err(|e| $crate::Error::Io { path: "<stdout>".into(), message: e.to_string() })?;
    }};
}

/// `print!` counterpart of [`outln!`].
#[macro_export]
macro_rules! out {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        write!(std::io::stdout(), $($arg)*)
            .map_err(|e| $crate::Error::Io { path: "<stdout>".into(), message: e.to_string() })?;
    }};
}

pub mod dynamics_cmd;
pub mod eval_cmd;
pub mod export_cmd;
pub mod mm_cmd;
pub mod paper_cmd;
pub mod parse;
pub mod robot;
pub mod sim_cmd;
pub mod sweep_cmd;
pub mod urdf_cmd;

use clap::{Parser, Subcommand};

/// pfaff: nonholonomic mechanical systems — AD Lie derivatives and robust adaptive
/// feedback-linearizing tracking control (Shojaei et al., ISME2010).
#[derive(Debug, Parser)]
#[command(name = "pfaff", version, about)]
pub struct Cli {
    /// The command.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// The joint-space dynamics of a URDF tree on a fixed root at (q, q̇): M, G, C q̇, frame
    /// origins, total mass and centre of mass.
    Dynamics(dynamics_cmd::DynamicsArgs),
    /// Print the model, Lie-derivative and control quantities at one state as JSON
    /// (keys and conventions of the spec's reference file, tests/data/wmr_reference.json).
    Eval(eval_cmd::EvalArgs),
    /// A robot's model and Lie-derivative quantities as expressions (SymPy, LaTeX or Rust),
    /// traced from its own trait impls.
    Export(export_cmd::ExportArgs),
    /// The paper's experiment: both set-ups × both controllers, CSV/JSON per run, Fig. 2, Fig. 3
    /// and θ̂(t) as PNG and SVG, and a comparison table.
    Paper(paper_cmd::PaperArgs),
    /// One closed-loop run.
    Simulate(sim_cmd::SimulateArgs),
    /// Monte Carlo over noise seeds, in parallel.
    Sweep(sweep_cmd::SweepArgs),
    /// Merge sweep shards (seed ranges run separately, e.g. a batch array) into one sweep.
    SweepMerge(sweep_cmd::SweepMergeArgs),
    /// The WMR parameters extracted from a URDF file.
    Urdf(urdf_cmd::UrdfArgs),
}

/// Runs a parsed command line.
pub fn run(cli: Cli) -> Result<(), crate::Error> {
    match cli.command {
        Command::Dynamics(args) => dynamics_cmd::run(&args),
        Command::Eval(args) => eval_cmd::run(&args),
        Command::Export(args) => export_cmd::run(&args),
        Command::Paper(args) => paper_cmd::run(&args),
        Command::Simulate(args) => sim_cmd::run(&args),
        Command::Sweep(args) => sweep_cmd::run(&args),
        Command::SweepMerge(args) => sweep_cmd::run_merge(&args),
        Command::Urdf(args) => urdf_cmd::run(&args),
    }
}
