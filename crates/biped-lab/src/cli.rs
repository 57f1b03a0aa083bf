//! The command line's grammar (clap): every command, flag and default of `biped`, with the help
//! text users see. What each command does is in `main.rs`.

use biped_lab::eom::ModelArg;
use biped_lab::passive::PassiveModel;
use biped_model::Subject;
use biped_variability::{Preset, Version, calibrate, tuning};
use clap::{Args, Parser, Subcommand};
use std::path::PathBuf;

#[derive(Parser)]
#[command(
    name = "biped",
    version,
    about = "Human-like bipedal walking with stride-to-stride variability (Martin & Gregg 2016)"
)]
pub(crate) struct Cli {
    #[command(subcommand)]
    pub(crate) command: Command,
}

/// A model and one state of it: what `eom` evaluates, and what `impact` maps (the state just
/// before touchdown).
#[derive(Args)]
pub(crate) struct ModelState {
    /// Which model.
    #[arg(long, value_enum)]
    pub(crate) model: ModelArg,
    /// Coordinates, comma-separated (radians; for `impact`, just before touchdown).
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) q: String,
    /// Velocities, comma-separated (rad/s; for `impact`, just before touchdown).
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) dq: String,
    /// JSON file with the model's parameter struct (all fields).
    #[arg(long)]
    pub(crate) params: Option<PathBuf>,
    /// Subject of the human model (slow, average, fast); default average.
    #[arg(long)]
    pub(crate) subject: Option<Subject>,
    /// Print JSON instead of a table.
    #[arg(long)]
    pub(crate) json: bool,
}

#[derive(Subcommand)]
pub(crate) enum Command {
    /// Equations of motion D, C, G and the energies of a model at one state.
    Eom(#[command(flatten)] ModelState),
    /// The impact and relabelling map at a pre-impact state.
    Impact(#[command(flatten)] ModelState),
    /// The passive period-one gait of a walker on a slope, with its stability.
    Passive {
        /// Which walker.
        #[arg(long, value_enum)]
        model: PassiveModel,
        /// Ground slope \[rad\] (default: the model's; reached by continuation).
        #[arg(long, allow_hyphen_values = true)]
        slope: Option<f64>,
        /// Post-impact guess θ_st,θ_sw,θ̇_st,θ̇_sw (absolute angles).
        #[arg(long, allow_hyphen_values = true)]
        guess: Option<String>,
        /// Print JSON.
        #[arg(long)]
        json: bool,
    },
    /// The subjects' periodic gaits.
    Gait {
        #[command(subcommand)]
        command: GaitCommand,
    },
    /// Run the Monte-Carlo study of Table I and write its results.
    Table1 {
        /// Simulations per version × subject (1 to 1000000).
        #[arg(long, default_value_t = 10)]
        sims: usize,
        /// Steps per walk (1 to 100000).
        #[arg(long, default_value_t = 100)]
        steps: usize,
        /// Study seed.
        #[arg(long, default_value_t = 2016)]
        seed: u64,
        /// Versions (comma-separated: 1,2,3; each once).
        #[arg(long, value_delimiter = ',', default_value = "1,2,3",
              value_parser = Version::parse_variability)]
        versions: Vec<Version>,
        /// Subjects (comma-separated; each once).
        #[arg(long, value_delimiter = ',', default_value = "slow,average,fast")]
        subjects: Vec<Subject>,
        /// Worker threads (0: all cores; at most 1024; never more than the walks to run).
        /// Results do not depend on it.
        #[arg(long, default_value_t = 0)]
        threads: usize,
        /// Output folder (locked while the study runs: `DIR/.lock`).
        #[arg(long, default_value = "target/reproduction")]
        out: PathBuf,
        /// Run only part i of n of the walks (for job arrays; combine with `biped merge`).
        #[arg(long)]
        shard: Option<biped_lab::study::Shard>,
        /// Continue the study in `--out` (same options), keeping its checked walk records; a
        /// missing or empty `--out` starts the study (one script for first runs and requeues).
        #[arg(long)]
        resume: bool,
        /// Replace the study (or other files biped wrote) in a non-empty `--out`: biped's own
        /// files are removed first; a folder with other files is refused all the same.
        #[arg(long, conflicts_with = "resume")]
        force: bool,
        /// Also run the same study with the other preset and set both presets' Table I, Table III
        /// and human-likeness side by side at the end of report.md (what `cargo xtask
        /// reproduce-table-1` does; docs/presets.md). Not with --shard.
        #[arg(long)]
        compare_presets: bool,
        /// Preset of gaits, variability models and walk settings of the study: paper, adult (docs/presets.md; `cargo xtask reproduce-table-1` runs paper).
        #[arg(long, default_value_t = Preset::DEFAULT)]
        preset: Preset,
        /// Do not count stance-foot lift-off, slipping or invalid impacts as falls (only the
        /// kinematic falls), as a simulation that does not look at contact forces.
        #[arg(long)]
        no_contact_checks: bool,
        /// Integration tolerance of the walks, relative and absolute (1e-13 to 1e-2;
        /// docs/benchmarks.md)
        #[arg(long, default_value_t = biped_control::human::walk::WALK_TOLERANCE)]
        tolerance: f64,
    },
    /// Animate a walk as an SVG stick figure (open it in a browser).
    Animate {
        /// Subject (slow, average, fast).
        #[arg(long, default_value = "average")]
        subject: Subject,
        /// `periodic`, or 1, 2, 3.
        #[arg(long, default_value = "periodic")]
        version: Version,
        /// Steps (1 to 1000).
        #[arg(long, default_value_t = 10)]
        steps: usize,
        /// Seed of the variability draws.
        #[arg(long, default_value_t = 2016)]
        seed: u64,
        /// Preset of gaits, variability models and walk settings: paper, adult (docs/presets.md).
        #[arg(long, default_value_t = Preset::DEFAULT)]
        preset: Preset,
        /// Output SVG file.
        #[arg(long, default_value = "walk.svg")]
        out: PathBuf,
    },
    /// Combine shard folders of one study into its tables and figure.
    Merge {
        /// Shard folders.
        #[arg(required = true)]
        dirs: Vec<PathBuf>,
        /// Output folder: new or empty, and none of the shard folders.
        #[arg(long)]
        out: PathBuf,
        /// Replace the merged study (or other files biped wrote) in a non-empty `--out`; a
        /// folder with other files is refused all the same.
        #[arg(long)]
        force: bool,
    },
    /// A study over a space of settings: each point designs its gaits, runs the Table I study
    /// and the version-3 human-likeness walks (docs/calibration.md).
    Sweep {
        /// The sweep's configuration (TOML: seed, sims, steps, an `[axes]` table).
        #[arg(long)]
        config: PathBuf,
        /// Output folder.
        #[arg(long)]
        out: PathBuf,
        /// Worker threads (0: all cores; at most 1024). Results do not depend on it.
        #[arg(long, default_value_t = 0)]
        threads: usize,
        /// Run only part i of n of the points (combine with `biped merge`).
        #[arg(long)]
        shard: Option<biped_lab::study::Shard>,
        /// Continue an interrupted sweep in `--out` (same config and options).
        #[arg(long, conflicts_with = "force")]
        resume: bool,
        /// Replace the sweep in a non-empty `--out`.
        #[arg(long)]
        force: bool,
        /// The preset every point starts from (paper, adult; default: the config's `preset`,
        /// else adult): its sweep settings where the axes do not set them (docs/presets.md).
        #[arg(long)]
        preset: Option<Preset>,
    },
    /// Rank a sweep's points by the calibration objective (fixtures/calibration_objective.toml,
    /// adult data only; Table I is not in it) and print the choice.
    Calibrate {
        /// A finished sweep folder.
        #[arg(long)]
        sweep: PathBuf,
        /// The written objective that ranks the points: `adult` (fixtures/calibration_objective.toml,
        /// adult data only) or `paper` (fixtures/paper_objective.toml, the paper's statements
        /// about its results; ties by the adult terms).
        #[arg(long, default_value = "adult")]
        objective: biped_lab::sweep::objective::ObjectiveName,
        /// Write the chosen point as a preset's files into this folder: gaits/*.json and
        /// variability/version*.toml (docs/presets.md).
        #[arg(long)]
        export: Option<PathBuf>,
        /// Print JSON.
        #[arg(long)]
        json: bool,
    },
    /// Worked examples of the library on other walkers.
    Example {
        #[command(subcommand)]
        command: ExampleCommand,
    },
    /// The variability model: kinematic calibration and the λ procedure of Table II.
    Variability {
        #[command(subcommand)]
        command: VariabilityCommand,
    },
    /// Walk a subject's gait for a number of steps.
    Walk {
        /// Subject (slow, average, fast).
        #[arg(long)]
        subject: Subject,
        /// Commanded-motion version: `periodic` (the designed mean gait), or 1, 2, 3 (Table I).
        #[arg(long, default_value = "periodic")]
        version: Version,
        /// Seed of the variability draws (versions 1–3).
        #[arg(long, default_value_t = 2016)]
        seed: u64,
        /// Number of steps (1 to 1000000).
        #[arg(long, default_value_t = 100)]
        steps: usize,
        /// Folder of the gait fixtures (default: the committed `fixtures/gaits`).
        #[arg(long)]
        gaits: Option<PathBuf>,
        /// Simulation number (versions 1–3): with the subject, the walk's random stream. The
        /// walk with this `sim`, subject and version in a study's `walks.jsonl` replays with the
        /// study's `--seed` (versions share streams).
        #[arg(long = "sim", visible_alias = "walk", default_value_t = 0)]
        sim: u64,
        /// Preset of gaits, variability models and walk settings: paper, adult (docs/presets.md).
        #[arg(long, default_value_t = Preset::DEFAULT)]
        preset: Preset,
        /// Do not count stance-foot lift-off, slipping or invalid impacts as falls.
        #[arg(long)]
        no_contact_checks: bool,
        /// Integration tolerance, relative and absolute (1e-13 to 1e-2; docs/benchmarks.md)
        #[arg(long, default_value_t = biped_control::human::walk::WALK_TOLERANCE)]
        tolerance: f64,
        /// Print JSON.
        #[arg(long)]
        json: bool,
    },
    /// Stride-interval statistics and DFA alpha of a recording (CSV, no header, the interval
    /// in seconds in the last column), exactly as the model's strides are measured.
    Dfa {
        /// The CSV file (one or two columns, like the stride-interval files of gait labs).
        file: PathBuf,
        /// 1-based column of the interval (default: the last).
        #[arg(long)]
        column: Option<usize>,
        /// Print JSON.
        #[arg(long)]
        json: bool,
    },
    /// One long walk measured against adult human walking: stride-time CV and DFA alpha,
    /// joint-angle variability, ground reaction (docs/human-likeness.md).
    HumanLikeness {
        /// Subject (slow, average, fast).
        #[arg(long, default_value = "average")]
        subject: Subject,
        /// `periodic`, or 1, 2, 3.
        #[arg(long, default_value = "3")]
        version: Version,
        /// Strides measured after a warm-up of 10 steps (1 to 5000).
        #[arg(long, default_value_t = biped_lab::human_likeness::DEFAULT_STRIDES)]
        strides: usize,
        /// Seed of the variability draws.
        #[arg(long, default_value_t = 2016)]
        seed: u64,
        /// Simulation number: with the subject, the walk's random stream (as `biped walk --sim`).
        #[arg(long = "sim", visible_alias = "walk", default_value_t = 0)]
        sim: u64,
        /// Preset of gaits, variability models and walk settings: paper, adult (docs/presets.md).
        #[arg(long, default_value_t = Preset::DEFAULT)]
        preset: Preset,
        /// Do not count stance-foot lift-off, slipping or invalid impacts as falls.
        #[arg(long)]
        no_contact_checks: bool,
        /// Print JSON.
        #[arg(long)]
        json: bool,
    },
}

#[derive(Subcommand)]
pub(crate) enum VariabilityCommand {
    /// Stride-to-stride SDs of kinematic curves (no dynamics) for the shipped versions.
    Calibrate {
        /// Subject whose mean motion carries the curves.
        #[arg(long, default_value_t = calibrate::CALIBRATION_SUBJECT)]
        subject: Subject,
        /// Strides measured (2 to 1000000).
        #[arg(long, default_value_t = calibrate::CALIBRATION_STRIDES)]
        strides: usize,
        /// Seed of the draws.
        #[arg(long, default_value_t = calibrate::CALIBRATION_SEED)]
        seed: u64,
        /// Print JSON.
        #[arg(long)]
        json: bool,
    },
    /// Sweep λ_P, λ_V on version 2 and choose them by the written criterion (Table II).
    Tune {
        /// Subject (the paper tuned on gaits near the self-selected speed).
        #[arg(long, default_value_t = tuning::TUNING_SUBJECT)]
        subject: Subject,
        /// Walks per λ pair (1 to 100000).
        #[arg(long, default_value_t = tuning::TUNING_WALKS)]
        sims: usize,
        /// Steps per walk (1 to 100000).
        #[arg(long, default_value_t = tuning::TUNING_STEPS)]
        steps: usize,
        /// Seed.
        #[arg(long, default_value_t = tuning::TUNING_SEED)]
        seed: u64,
        /// Worker threads (0: all cores; at most 1024). Results do not depend on it.
        #[arg(long, default_value_t = 0)]
        threads: usize,
        /// Print JSON.
        #[arg(long)]
        json: bool,
    },
}

#[derive(Subcommand)]
pub(crate) enum ExampleCommand {
    /// The three-link walker with torso of Westervelt et al. (2007): finite-time HZD control.
    ThreeLink {
        /// Transient steps before the orbit is refined (1 to 10000).
        #[arg(long, default_value_t = biped_control::hzd::three_link::DEFAULT_STEPS)]
        steps: usize,
        /// Print JSON.
        #[arg(long)]
        json: bool,
    },
}

#[derive(Subcommand)]
pub(crate) enum GaitCommand {
    /// Design the periodic gaits (what `cargo xtask design-gaits` runs).
    Design {
        /// Subjects to design (default: all three).
        #[arg(long, value_delimiter = ',')]
        subjects: Option<Vec<Subject>>,
        /// Output folder.
        #[arg(long)]
        out: PathBuf,
    },
    /// Show a designed gait.
    Show {
        /// Subject (slow, average, fast).
        #[arg(long)]
        subject: Subject,
        /// Folder of the gait fixtures (default: the committed `fixtures/gaits`).
        #[arg(long)]
        gaits: Option<PathBuf>,
        /// Print JSON.
        #[arg(long)]
        json: bool,
    },
}
