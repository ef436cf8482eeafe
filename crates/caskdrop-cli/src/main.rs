//! The `caskdrop` command line.

use clap::{Parser, Subcommand};

mod accel;

/// caskdrop: impact-limiter crush and 9 m drop prediction for transport packages.
#[derive(Debug, Parser)]
#[command(name = "caskdrop", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Analyse a drop-test accelerogram: filter, pulse metrics, scale-up to full size
    Accel(accel::AccelArgs),
}

fn main() -> anyhow::Result<()> {
    match Cli::parse().command {
        Command::Accel(a) => accel::run(&a),
    }
}
