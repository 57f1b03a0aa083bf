//! The command line's grammar (clap): every command, flag and default of `biped`, with the help
//! text users see. The flags several commands share are groups defined once here and
//! flattened where they are used: [`WalkFlags`] (preset and contact checks), [`Draws`] (seed and
//! simulation), [`Tolerance`], [`OutFolder`] and [`RunFolder`] (the results folder: `--out`,
//! `--force`, `--resume`, `--shard`), [`Threads`] and [`Json`]. The clap value types of the
//! engine's enums are here too ([`ModelArg`], [`PassiveArg`]), converted at the call. What each
//! command does is in `main.rs`.

use biped_lab::LabError;
use biped_lab::passive::PassiveModel;
use biped_lab::study::Shard;
use biped_model::{ModelName, Subject};
use biped_variability::{Preset, Version, calibrate, tuning};
use clap::{Args, Parser, Subcommand, ValueEnum};
use std::path::PathBuf;

#[derive(Parser)]
#[command(
    name = "biped",
    version,
    about = "Human-like bipedal walking with stride-to-stride variability (Martin & Gregg 2016)",
    after_help = "Exit status: 0 on success; 2 when the command line or a value in it is refused; \
                  1 when a valid request fails while it runs; 128 + the signal (143, 130) for a \
                  study or sweep stopped by SIGTERM or SIGINT; 141 when the reader of the output \
                  went away."
)]
pub(crate) struct Cli {
    #[command(subcommand)]
    pub(crate) command: Command,
}

/// The models the program knows (`biped_model::ModelName`, as a command-line value).
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub(crate) enum ModelArg {
    /// Six-link human model with rolling feet (docs/model.md).
    Human6,
    /// Passive compass gait.
    Compass,
    /// Passive round-foot walker.
    Roundfoot,
    /// Three-link walker with torso.
    Threelink,
}

impl From<ModelArg> for ModelName {
    fn from(m: ModelArg) -> Self {
        match m {
            ModelArg::Human6 => ModelName::Human6,
            ModelArg::Compass => ModelName::Compass,
            ModelArg::Roundfoot => ModelName::Roundfoot,
            ModelArg::Threelink => ModelName::Threelink,
        }
    }
}

/// The passive walkers (`biped_lab::passive::PassiveModel`, as a command-line value).
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub(crate) enum PassiveArg {
    /// Compass gait (default slope 0.0525 rad).
    Compass,
    /// Round-foot walker (default slope 0.01 rad).
    Roundfoot,
}

impl From<PassiveArg> for PassiveModel {
    fn from(m: PassiveArg) -> Self {
        match m {
            PassiveArg::Compass => PassiveModel::Compass,
            PassiveArg::Roundfoot => PassiveModel::Roundfoot,
        }
    }
}

/// What a variability walk's Fourier terms run on (`biped_variability::model::Clock`, as a
/// command-line value).
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub(crate) enum ClockArg {
    /// The phase rescaled to seconds (the shipped models' clock).
    Phase,
    /// The time since the step began (single support only).
    Time,
}

impl From<ClockArg> for biped_variability::model::Clock {
    fn from(c: ClockArg) -> Self {
        match c {
            ClockArg::Phase => biped_variability::model::Clock::Phase,
            ClockArg::Time => biped_variability::model::Clock::Time,
        }
    }
}

/// `--json`.
#[derive(Args)]
pub(crate) struct Json {
    /// Print JSON instead of text.
    #[arg(long)]
    pub(crate) json: bool,
}

/// How walks are simulated: the preset, and whether contact forces end a walk.
#[derive(Args)]
pub(crate) struct WalkFlags {
    /// Preset of gaits, variability models and walk settings: paper, adult (docs/presets.md;
    /// `cargo xtask reproduce-table-1` runs paper).
    #[arg(long, default_value_t = Preset::DEFAULT)]
    pub(crate) preset: Preset,
    /// Do not count stance-foot lift-off, slipping or invalid impacts as falls (only the
    /// kinematic falls), as a simulation that does not look at contact forces.
    #[arg(long)]
    pub(crate) no_contact_checks: bool,
}

impl WalkFlags {
    /// Whether contact forces end a walk: not with `--no-contact-checks`, nor when the preset
    /// walks without them.
    pub(crate) fn contact_checks(&self) -> Result<bool, LabError> {
        Ok(!self.no_contact_checks && self.preset.walk()?.contact_checks)
    }
}

/// The random draws of a walk with variability: its seed and simulation number.
#[derive(Args)]
pub(crate) struct Draws {
    /// Seed of the variability draws (versions 1–3).
    #[arg(long, default_value_t = 2016)]
    pub(crate) seed: u64,
    /// Simulation number (versions 1–3): with the subject, the walk's random stream. The walk
    /// with this `sim`, subject and version in a study's `walks.jsonl` replays with the study's
    /// `--seed` and preset (versions share streams).
    #[arg(long = "sim", visible_alias = "walk", default_value_t = 0)]
    pub(crate) sim: u64,
}

/// A powered prosthesis on one leg (docs/prosthesis.md).
#[derive(Args)]
pub(crate) struct ProsthesisFlags {
    /// A device controller on one leg: a bundled one (oracle, zero, passive, osl-fsm,
    /// osl-fsm-tuned, thigh-phase;
    /// `fixtures/prosthesis/`) or a controller file (docs/prosthesis.md).
    #[arg(long, value_name = "NAME|FILE")]
    pub(crate) prosthesis: Option<String>,
    /// The controller's sample rate in Hz (1 to 100000), or `continuous` (stateless
    /// controllers: the torque at every evaluation of the dynamics).
    #[arg(long, default_value = "200", value_name = "HZ|continuous")]
    pub(crate) prosthesis_rate: String,
    /// Samples between the controller's call and its torque reaching the joints (0 to 1000).
    #[arg(long, default_value_t = 0, value_name = "N")]
    pub(crate) prosthesis_latency: usize,
    /// The device's ratings: `osl` (peak 145 N·m clipped; speed, continuous torque and range
    /// reported) or `none`.
    #[arg(long, default_value = "osl")]
    pub(crate) prosthesis_limits: String,
    /// The prosthetic leg's role in the first step: stance (it just landed) or swing.
    #[arg(long, default_value = "stance", value_name = "stance|swing")]
    pub(crate) prosthesis_leg: String,
}

impl ProsthesisFlags {
    /// The device options, checked; `None` without `--prosthesis`.
    pub(crate) fn options(&self) -> Result<Option<biped_lab::prosthesis::DeviceOptions>, LabError> {
        let Some(controller) = &self.prosthesis else {
            return Ok(None);
        };
        let rate_hz = match self.prosthesis_rate.as_str() {
            "continuous" => None,
            text => Some(text.parse::<f64>().map_err(|_| {
                LabError::Usage(format!(
                    "`--prosthesis-rate {text}`: a rate in Hz (1 to 100000) or `continuous`"
                ))
            })?),
        };
        let first_role = match self.prosthesis_leg.as_str() {
            "stance" => biped_prosthesis::LegRole::Stance,
            "swing" => biped_prosthesis::LegRole::Swing,
            other => {
                return Err(LabError::Usage(format!(
                    "`--prosthesis-leg {other}`: allowed stance or swing"
                )));
            }
        };
        Ok(Some(biped_lab::prosthesis::DeviceOptions {
            controller: controller.clone(),
            rate_hz,
            latency: self.prosthesis_latency,
            limits: self.prosthesis_limits.clone(),
            first_role,
            digest: String::new(),
        }))
    }
}

/// The integration tolerance of walks.
#[derive(Args)]
pub(crate) struct Tolerance {
    /// Integration tolerance of the walks, relative and absolute (1e-13 to 1e-2;
    /// docs/benchmarks.md).
    #[arg(long, default_value_t = biped_control::human::walk::WALK_TOLERANCE)]
    pub(crate) tolerance: f64,
}

/// Worker threads.
#[derive(Args)]
pub(crate) struct Threads {
    /// Worker threads (0: all cores; at most 1024; never more than the work to run). Results
    /// do not depend on it.
    #[arg(long, default_value_t = 0)]
    pub(crate) threads: usize,
}

/// The folder a command writes its results into.
#[derive(Args)]
pub(crate) struct OutFolder {
    /// Output folder (locked while biped writes it: `DIR/.lock`).
    #[arg(long)]
    pub(crate) out: PathBuf,
    /// Replace what biped wrote in a non-empty `--out`: biped's own files are removed first; a
    /// folder with other files is refused all the same.
    #[arg(long)]
    pub(crate) force: bool,
}

/// The results folder of a run (a study, a sweep): `--out` and `--force`, continuing the run,
/// and running one part of it.
#[derive(Args)]
pub(crate) struct RunFolder {
    #[command(flatten)]
    pub(crate) folder: OutFolder,
    /// Continue the run in `--out` (same options), keeping its checked records; a missing or
    /// empty `--out` starts it (one script for first runs and requeues).
    #[arg(long, conflicts_with = "force")]
    pub(crate) resume: bool,
    /// Run only part i of n (for job arrays; combine the parts with `biped merge`).
    #[arg(long)]
    pub(crate) shard: Option<Shard>,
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
    #[command(flatten)]
    pub(crate) json: Json,
}

/// `biped eom`: a model and one state, and the double support's options.
#[derive(Args)]
pub(crate) struct Eom {
    #[command(flatten)]
    pub(crate) state: ModelState,
    /// Both feet on the ground (human6 only): print q̈ and each foot's ground force,
    /// `force_stance` and `force_other` ([tangential, normal] in N, docs/double-support.md).
    #[arg(long)]
    pub(crate) double_support: bool,
    /// Joint torques u2…u6 with `--double-support`, comma-separated (N·m; default zero).
    #[arg(long, allow_hyphen_values = true, requires = "double_support")]
    pub(crate) u: Option<String>,
}

#[derive(Subcommand)]
pub(crate) enum Command {
    /// Equations of motion D, C, G and the energies of a model at one state; with
    /// `--double-support`, the human model's constrained dynamics with both feet down.
    Eom(Eom),
    /// The impact and relabelling map at a pre-impact state.
    Impact(ModelState),
    /// The passive period-one gait of a walker on a slope, with its stability.
    Passive(Passive),
    /// The subjects' periodic gaits.
    Gait {
        #[command(subcommand)]
        command: GaitCommand,
    },
    /// Run the Monte-Carlo study of Table I and write its results.
    #[command(mut_arg("out", |a| a.required(false).default_value("target/reproduction")))]
    Table1(Table1),
    /// Animate a walk as an SVG stick figure (open it in a browser).
    Animate(Animate),
    /// Combine shard folders of one study or sweep into its results (the output folder: new or
    /// empty, and none of the shards).
    Merge(Merge),
    /// A study over a space of settings: each point designs its gaits, runs the Table I study
    /// and the version-3 human-likeness walks (docs/calibration.md).
    Sweep(Sweep),
    /// Rank a sweep's points by the calibration objective (fixtures/calibration_objective.toml,
    /// adult data only; Table I is not in it) and print the choice.
    Calibrate(Calibrate),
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
    Walk(Walk),
    /// Stride-interval statistics and DFA alpha of a recording (CSV, no header, the interval
    /// in seconds in the last column), or of a stride series of a walk's JSON, exactly as the
    /// model's strides are measured.
    Dfa(Dfa),
    /// One long walk measured against adult human walking: stride-time CV and DFA alpha,
    /// joint-angle variability, ground reaction (docs/human-likeness.md).
    HumanLikeness(HumanLikeness),
}

#[derive(Args)]
pub(crate) struct Passive {
    /// Which walker.
    #[arg(long, value_enum)]
    pub(crate) model: PassiveArg,
    /// Ground slope \[rad\] (default: the model's; reached by continuation).
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) slope: Option<f64>,
    /// Post-impact guess θ_st,θ_sw,θ̇_st,θ̇_sw (absolute angles).
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) guess: Option<String>,
    #[command(flatten)]
    pub(crate) json: Json,
}

#[derive(Args)]
pub(crate) struct Table1 {
    /// Simulations per version × subject (1 to 1000000).
    #[arg(long, default_value_t = 10)]
    pub(crate) sims: usize,
    /// Steps per walk (1 to 100000).
    #[arg(long, default_value_t = 100)]
    pub(crate) steps: usize,
    /// Study seed.
    #[arg(long, default_value_t = 2016)]
    pub(crate) seed: u64,
    /// Versions (comma-separated: 1,2,3; each once).
    #[arg(long, value_delimiter = ',', default_value = "1,2,3",
          value_parser = Version::parse_variability)]
    pub(crate) versions: Vec<Version>,
    /// Subjects (comma-separated; each once).
    #[arg(long, value_delimiter = ',', default_value = "slow,average,fast")]
    pub(crate) subjects: Vec<Subject>,
    #[command(flatten)]
    pub(crate) threads: Threads,
    #[command(flatten)]
    pub(crate) folder: RunFolder,
    /// Also run the same study with the other preset and set both presets' Table I, Table III
    /// and human-likeness side by side at the end of report.md (what `cargo xtask
    /// reproduce-table-1` does; docs/presets.md). Not with --shard.
    #[arg(long)]
    pub(crate) compare_presets: bool,
    /// Also run the same study with the other model of double support (instantaneous or
    /// finite) and set both models' Table I, Table III and human-likeness side by side at the
    /// end of report.md (what `cargo xtask reproduce-table-1` does; docs/double-support.md). Not
    /// with --shard.
    #[arg(long)]
    pub(crate) compare_double_support: bool,
    /// Walk the two-domain gaits, with a finite double support (`fixtures/gaits/double_support/`,
    /// the preset's variability models with the two-domain multipliers of
    /// `fixtures/variability/double_support.toml`, and its walk settings; docs/double-support.md). Fig. 2 is
    /// then not drawn (it is of the single-support model).
    #[arg(long)]
    pub(crate) double_support: bool,
    /// What the variability's Fourier terms run on, for every version's model: phase or time
    /// (docs/variability.md, "Clock"; default: the preset's models' own, phase). A finite double
    /// support runs on the phase only.
    #[arg(long, value_enum)]
    pub(crate) clock: Option<ClockArg>,
    #[command(flatten)]
    pub(crate) walk: WalkFlags,
    #[command(flatten)]
    pub(crate) tolerance: Tolerance,
    #[command(flatten)]
    pub(crate) prosthesis: ProsthesisFlags,
}

#[derive(Args)]
pub(crate) struct Animate {
    /// Subject (slow, average, fast).
    #[arg(long, default_value = "average")]
    pub(crate) subject: Subject,
    /// `periodic`, or 1, 2, 3.
    #[arg(long, default_value = "periodic")]
    pub(crate) version: Version,
    /// Steps (1 to 1000).
    #[arg(long, default_value_t = 10)]
    pub(crate) steps: usize,
    #[command(flatten)]
    pub(crate) draws: Draws,
    #[command(flatten)]
    pub(crate) walk: WalkFlags,
    #[command(flatten)]
    pub(crate) prosthesis: ProsthesisFlags,
    /// Output SVG file.
    #[arg(long, default_value = "walk.svg")]
    pub(crate) out: PathBuf,
}

#[derive(Args)]
pub(crate) struct Merge {
    /// Shard folders.
    #[arg(required = true)]
    pub(crate) dirs: Vec<PathBuf>,
    #[command(flatten)]
    pub(crate) folder: OutFolder,
}

#[derive(Args)]
pub(crate) struct Sweep {
    /// The sweep's configuration (TOML: seed, sims, steps, an `[axes]` table).
    #[arg(long)]
    pub(crate) config: PathBuf,
    #[command(flatten)]
    pub(crate) threads: Threads,
    #[command(flatten)]
    pub(crate) folder: RunFolder,
    /// The preset every point starts from (paper, adult; default: the config's `preset`,
    /// else adult): its sweep settings where the axes do not set them (docs/presets.md).
    #[arg(long)]
    pub(crate) preset: Option<Preset>,
}

#[derive(Args)]
pub(crate) struct Calibrate {
    /// A finished sweep folder.
    #[arg(long)]
    pub(crate) sweep: PathBuf,
    /// The written objective that ranks the points: `adult` (fixtures/calibration_objective.toml,
    /// adult data only) or `paper` (fixtures/paper_objective.toml, the paper's statements
    /// about its results; ties by the adult terms).
    #[arg(long, default_value = "adult")]
    pub(crate) objective: biped_lab::sweep::objective::ObjectiveName,
    /// Write the chosen point as a preset's files into this folder: gaits/*.json and
    /// variability/version*.toml (docs/presets.md).
    #[arg(long)]
    pub(crate) export: Option<PathBuf>,
    #[command(flatten)]
    pub(crate) json: Json,
}

#[derive(Args)]
pub(crate) struct Walk {
    /// Subject (slow, average, fast).
    #[arg(long)]
    pub(crate) subject: Subject,
    /// Commanded-motion version: `periodic` (the designed mean gait), or 1, 2, 3 (Table I).
    #[arg(long, default_value = "periodic")]
    pub(crate) version: Version,
    /// Number of steps (1 to 1000000).
    #[arg(long, default_value_t = 100)]
    pub(crate) steps: usize,
    /// Folder of the gait fixtures (default: the preset's, `fixtures/gaits` for adult).
    #[arg(long)]
    pub(crate) gaits: Option<PathBuf>,
    /// Walk the two-domain gait with a finite double support (`fixtures/gaits/double_support/`;
    /// the periodic gait, or a variability version; docs/double-support.md).
    #[arg(long)]
    pub(crate) double_support: bool,
    /// The human model's foot: `round` (the paper's, default) or `heel-toe` (docs/foot.md; its
    /// single-support gait is designed and confirmed on the spot, about 5 s, and walked with
    /// the preset's variability models and walk settings).
    #[arg(long, default_value = "round")]
    pub(crate) foot: biped_model::Foot,
    /// What the variability's Fourier terms run on, for every version's model: phase or time
    /// (docs/variability.md, "Clock"; default: the preset's models' own, phase). A finite double
    /// support runs on the phase only.
    #[arg(long, value_enum)]
    pub(crate) clock: Option<ClockArg>,
    #[command(flatten)]
    pub(crate) draws: Draws,
    #[command(flatten)]
    pub(crate) walk: WalkFlags,
    #[command(flatten)]
    pub(crate) tolerance: Tolerance,
    #[command(flatten)]
    pub(crate) prosthesis: ProsthesisFlags,
    #[command(flatten)]
    pub(crate) json: Json,
}

#[derive(Args)]
pub(crate) struct Dfa {
    /// The CSV file (one or two columns, like the stride-interval files of gait labs).
    pub(crate) file: PathBuf,
    /// 1-based column of the interval (default: the last).
    #[arg(long)]
    pub(crate) column: Option<usize>,
    /// For a walk's JSON (`biped walk --json`): which stride series, after the 10 warm-up
    /// steps: stride-time (default), stride-length, stride-speed.
    #[arg(long, value_parser = str::parse::<biped_lab::dfa::StrideSeries>)]
    pub(crate) series: Option<biped_lab::dfa::StrideSeries>,
    #[command(flatten)]
    pub(crate) json: Json,
}

#[derive(Args)]
pub(crate) struct HumanLikeness {
    /// Subject (slow, average, fast).
    #[arg(long, default_value = "average")]
    pub(crate) subject: Subject,
    /// `periodic`, or 1, 2, 3.
    #[arg(long, default_value = "3")]
    pub(crate) version: Version,
    /// Strides measured after a warm-up of 10 steps (1 to 5000).
    #[arg(long, default_value_t = biped_lab::human_likeness::DEFAULT_STRIDES)]
    pub(crate) strides: usize,
    /// Walk the two-domain gait, with a finite double support (`fixtures/gaits/double_support/`;
    /// docs/double-support.md).
    #[arg(long)]
    pub(crate) double_support: bool,
    /// What the variability's Fourier terms run on, for every version's model: phase or time
    /// (docs/variability.md, "Clock"; default: the preset's models' own, phase). A finite double
    /// support runs on the phase only.
    #[arg(long, value_enum)]
    pub(crate) clock: Option<ClockArg>,
    /// Persistent offsets for the variability model, from a TOML file with `hurst`, `offset`
    /// and optionally `speed_correction` (off by default; e.g.
    /// fixtures/variability/persistence_candidate.toml; docs/variability.md, "Persistence").
    #[arg(long)]
    pub(crate) persistence: Option<PathBuf>,
    #[command(flatten)]
    pub(crate) draws: Draws,
    #[command(flatten)]
    pub(crate) walk: WalkFlags,
    #[command(flatten)]
    pub(crate) json: Json,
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
        /// The two-domain gait's single support (`fixtures/gaits/double_support/`; docs/double-support.md)
        #[arg(long)]
        double_support: bool,
        #[command(flatten)]
        json: Json,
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
        /// Walk the two-domain gait (`fixtures/gaits/double_support/`; docs/double-support.md)
        #[arg(long)]
        double_support: bool,
        #[command(flatten)]
        threads: Threads,
        #[command(flatten)]
        json: Json,
    },
}

#[derive(Subcommand)]
pub(crate) enum ExampleCommand {
    /// The three-link walker with torso of Westervelt et al. (2007): finite-time HZD control.
    ThreeLink {
        /// Transient steps before the orbit is refined (1 to 10000).
        #[arg(long, default_value_t = biped_control::hzd::three_link::DEFAULT_STEPS)]
        steps: usize,
        #[command(flatten)]
        json: Json,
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
        /// Design the two-domain gaits with a finite double support into `OUT/double_support/`
        /// (docs/double-support.md).
        #[arg(long)]
        double_support: bool,
    },
    /// Show a designed gait.
    Show {
        /// Subject (slow, average, fast).
        #[arg(long)]
        subject: Subject,
        /// Folder of the gait fixtures (default: the committed `fixtures/gaits`).
        #[arg(long)]
        gaits: Option<PathBuf>,
        /// Show the two-domain gait with a finite double support (docs/double-support.md).
        #[arg(long)]
        double_support: bool,
        /// The human model's foot: `round` (the paper's, default) or `heel-toe` (docs/foot.md;
        /// its single-support gait is designed and confirmed on the spot, about 5 s).
        #[arg(long, default_value = "round")]
        foot: biped_model::Foot,
        /// With `--double-support`: write the figure of the vertical ground reaction over the
        /// stride against the adults as `DIR/grf_<subject>.svg` and `.png`.
        #[arg(long, requires = "double_support")]
        figure: Option<PathBuf>,
        #[command(flatten)]
        json: Json,
    },
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_grammar_is_consistent() {
        use clap::CommandFactory;
        Cli::command().debug_assert();
    }
}
