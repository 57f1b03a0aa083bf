//! `biped`: the command-line program of the biped walking simulator.

use biped_lab::LabError;
use biped_lab::eom::{self, ModelName};
use biped_lab::input::parse_list;
use biped_model::Subject;
use clap::{Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "biped",
    version,
    about = "Human-like bipedal walking with stride-to-stride variability (Martin & Gregg 2016)"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Equations of motion D, C, G and the energies of a model at one state.
    Eom {
        /// Which model.
        #[arg(long, value_enum)]
        model: ModelName,
        /// Coordinates, comma-separated (radians).
        #[arg(long, allow_hyphen_values = true)]
        q: String,
        /// Velocities, comma-separated (rad/s).
        #[arg(long, allow_hyphen_values = true)]
        dq: String,
        /// JSON file with the model's parameter struct (all fields).
        #[arg(long)]
        params: Option<PathBuf>,
        /// Subject of the human model (slow, average, fast); default average.
        #[arg(long)]
        subject: Option<Subject>,
        /// Print JSON instead of a table.
        #[arg(long)]
        json: bool,
    },
}

fn run(cli: Cli) -> Result<(), LabError> {
    match cli.command {
        Command::Eom {
            model,
            q,
            dq,
            params,
            subject,
            json,
        } => {
            let q = parse_list("q", &q)?;
            let dq = parse_list("dq", &dq)?;
            let report = eom::run(model, &q, &dq, params.as_deref(), subject)?;
            if json {
                println!(
                    "{}",
                    serde_json::to_string_pretty(&report).expect("report serialises")
                );
            } else {
                print!("{}", eom::render(&report));
            }
        }
    }
    Ok(())
}

fn main() -> ExitCode {
    match run(Cli::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}
