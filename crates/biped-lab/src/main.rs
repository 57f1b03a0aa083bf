//! `biped`: the command-line program of the biped walking simulator.

use biped_lab::LabError;
use biped_lab::eom::{self, ModelArg};
use biped_lab::input::parse_list;
use biped_lab::limits;
use biped_lab::passive::{self, PassiveModel};
use biped_model::Subject;
use biped_variability::{calibrate, tuning};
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
        model: ModelArg,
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
    /// The impact and relabelling map at a pre-impact state.
    Impact {
        /// Which model.
        #[arg(long, value_enum)]
        model: ModelArg,
        /// Pre-impact coordinates, comma-separated (radians).
        #[arg(long, allow_hyphen_values = true)]
        q: String,
        /// Pre-impact velocities, comma-separated (rad/s).
        #[arg(long, allow_hyphen_values = true)]
        dq: String,
        /// JSON file with the model's parameter struct (all fields).
        #[arg(long)]
        params: Option<PathBuf>,
        /// Subject of the human model (slow, average, fast); default average.
        #[arg(long)]
        subject: Option<Subject>,
        /// Print JSON.
        #[arg(long)]
        json: bool,
    },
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
        #[arg(long, value_delimiter = ',', default_value = "1,2,3")]
        versions: Vec<u8>,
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
        /// Do not count stance-foot lift-off, slipping or invalid impacts as falls (only the
        /// kinematic falls), as a simulation that does not look at contact forces.
        #[arg(long)]
        no_contact_checks: bool,
        /// Integration tolerance of the walks, relative and absolute (1e-13 to 1e-2;
        /// docs/benchmarks.md)
        #[arg(long, default_value_t = biped_control::walk::WALK_TOLERANCE)]
        tolerance: f64,
    },
    /// Animate a walk as an SVG stick figure (open it in a browser).
    Animate {
        /// Subject (slow, average, fast).
        #[arg(long, default_value = "average")]
        subject: Subject,
        /// `periodic`, or 1, 2, 3.
        #[arg(long, default_value = "periodic")]
        version: String,
        /// Steps (1 to 1000).
        #[arg(long, default_value_t = 10)]
        steps: usize,
        /// Seed of the variability draws.
        #[arg(long, default_value_t = 2016)]
        seed: u64,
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
    },
    /// Rank a sweep's points by the calibration objective (fixtures/calibration_objective.toml,
    /// adult data only; Table I is not in it) and print the choice.
    Calibrate {
        /// A finished sweep folder.
        #[arg(long)]
        sweep: PathBuf,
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
        version: String,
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
        /// Do not count stance-foot lift-off, slipping or invalid impacts as falls.
        #[arg(long)]
        no_contact_checks: bool,
        /// Integration tolerance, relative and absolute (1e-13 to 1e-2; docs/benchmarks.md)
        #[arg(long, default_value_t = biped_control::walk::WALK_TOLERANCE)]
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
        version: String,
        /// Strides measured after a warm-up of 10 steps (1 to 5000).
        #[arg(long, default_value_t = biped_lab::human_likeness::DEFAULT_STRIDES)]
        strides: usize,
        /// Seed of the variability draws.
        #[arg(long, default_value_t = 2016)]
        seed: u64,
        /// Simulation number: with the subject, the walk's random stream (as `biped walk --sim`).
        #[arg(long = "sim", visible_alias = "walk", default_value_t = 0)]
        sim: u64,
        /// Do not count stance-foot lift-off, slipping or invalid impacts as falls.
        #[arg(long)]
        no_contact_checks: bool,
        /// Print JSON.
        #[arg(long)]
        json: bool,
    },
}

#[derive(Subcommand)]
enum VariabilityCommand {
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
enum ExampleCommand {
    /// The three-link walker with torso of Westervelt et al. (2007): finite-time HZD control.
    ThreeLink {
        /// Transient steps before the orbit is refined (1 to 10000).
        #[arg(long, default_value_t = biped_control::three_link::DEFAULT_STEPS)]
        steps: usize,
        /// Print JSON.
        #[arg(long)]
        json: bool,
    },
}

#[derive(Subcommand)]
enum GaitCommand {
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

/// A progress bar of `len` `unit`s on stderr, hidden when stderr is not a terminal.
fn progress_bar(len: u64, unit: &str) -> indicatif::ProgressBar {
    let bar = indicatif::ProgressBar::new(len);
    if !std::io::IsTerminal::is_terminal(&std::io::stderr()) {
        bar.set_draw_target(indicatif::ProgressDrawTarget::hidden());
    }
    bar.set_style(
        indicatif::ProgressStyle::with_template(&format!(
            "{{bar:40}} {{pos}}/{{len}} {unit}, {{elapsed}} elapsed, ~{{eta}} left"
        ))
        .expect("valid template"),
    );
    bar
}

fn print_json<T: serde::Serialize>(value: &T) {
    println!(
        "{}",
        serde_json::to_string_pretty(value).expect("report serialises")
    );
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
            let report = eom::run(model.into(), &q, &dq, params.as_deref(), subject)?;
            if json {
                print_json(&report);
            } else {
                print!("{}", eom::render(&report));
            }
        }
        Command::Impact {
            model,
            q,
            dq,
            params,
            subject,
            json,
        } => {
            let q = parse_list("q", &q)?;
            let dq = parse_list("dq", &dq)?;
            let r = biped_lab::impact::run(model.into(), &q, &dq, params.as_deref(), subject)?;
            if json {
                print_json(&r);
            } else {
                println!("model {}", r.model);
                println!("q+   {:?}\ndq+  {:?}", r.q_plus, r.dq_plus);
                println!(
                    "impulse: tangential {:.6} N s, normal {:.6} N s",
                    r.impulse.tangential, r.impulse.normal
                );
                println!("energy lost {:.9} J", r.energy_loss);
                match &r.invalid_because {
                    None => println!("physical impact"),
                    Some(why) => println!("not physical: {why}"),
                }
            }
        }
        Command::Passive {
            model,
            slope,
            guess,
            json,
        } => {
            let guess = guess.map(|g| parse_list("guess", &g)).transpose()?;
            let r = passive::run(model, slope, guess.as_deref())?;
            if json {
                print_json(&r);
            } else {
                println!("{} on slope {} rad", r.model, r.slope);
                println!(
                    "fixed point q+ {:?} dq+ {:?}",
                    r.fixed_point.q, r.fixed_point.dq
                );
                println!(
                    "step period {:.6} s, step length {:.6} m, speed {:.6} m/s",
                    r.step_period, r.step_length, r.speed
                );
                println!("energy lost at impact {:.9} J", r.energy_lost_at_impact);
                for e in &r.eigenvalues {
                    println!(
                        "eigenvalue {:+.6} {:+.6}i  |{:.6}|",
                        e.re,
                        e.im,
                        e.modulus()
                    );
                }
                println!("{}", if r.stable { "stable" } else { "unstable" });
            }
        }
        Command::Gait {
            command: GaitCommand::Design { subjects, out },
        } => {
            let subjects = subjects.unwrap_or_else(|| Subject::ALL.to_vec());
            biped_lab::gait::design(&subjects, &out, &mut |line| eprintln!("{line}"))?;
        }
        Command::Gait {
            command:
                GaitCommand::Show {
                    subject,
                    gaits,
                    json,
                },
        } => {
            let r = biped_lab::gait::show(subject, gaits.as_deref())?;
            if json {
                print_json(&r);
            } else {
                println!(
                    "{} subject: speed {:.4} m/s (target {:.2}), stride {:.4} s (target {:.2}), step length {:.4} m",
                    subject.name(),
                    r.speed,
                    r.target_speed,
                    r.stride_period,
                    r.target_stride_period,
                    r.step_length
                );
                println!(
                    "hip/knee fit RMS {:.2} deg; restricted eigenvalue {:.4}",
                    r.fit_errors.hip_knee_rms_deg, r.restricted_eigenvalue
                );
                match r.late_touchdown_normal {
                    Some(n) => println!(
                        "normal force after a touchdown {:.0} % late in phase: {n:.3} body weights",
                        100.0 * r.late_touchdown_shift
                    ),
                    None => println!("no valid step start after a late touchdown"),
                }
                for e in &r.eigenvalues {
                    println!(
                        "eigenvalue {:+.6} {:+.6}i  |{:.6}|",
                        e.re,
                        e.im,
                        e.modulus()
                    );
                }
            }
        }
        Command::Animate {
            subject,
            version,
            steps,
            seed,
            out,
        } => {
            let v = parse_version(&version)?;
            let steps = limits::count("steps", steps, 1, limits::MAX_ANIMATION_STEPS)?;
            let svg = biped_lab::animate::animate(subject, v, steps, seed)?;
            biped_lab::study::write_atomic(&out, &svg)?;
            eprintln!("wrote {}", out.display());
        }
        Command::Merge { dirs, out, .. }
            if dirs
                .first()
                .is_some_and(|d| d.join("sweep_config.json").is_file()) =>
        {
            let records = biped_lab::sweep::run::merge_sweeps(&dirs, &out)?;
            eprintln!(
                "merged {} sweep folders ({} points) into {}",
                dirs.len(),
                records.len(),
                out.display()
            );
        }
        Command::Sweep {
            config,
            out,
            threads,
            shard,
            resume,
            force,
        } => {
            let text = std::fs::read_to_string(&config).map_err(|e| LabError::Read {
                path: config.display().to_string(),
                reason: e.to_string(),
            })?;
            let cfg = biped_lab::sweep::config::SweepConfig::from_toml(
                &text,
                &config.display().to_string(),
            )?;
            limits::count("threads", threads, 0, limits::MAX_THREADS)?;
            let points = cfg.point_count() as u64;
            let mine = shard.map_or(points, |s| s.len_of(points));
            eprintln!(
                "sweep: {mine} of {points} points, each {} walks x {} steps per version and subject and a {}-stride version-3 walk per subject",
                cfg.sims, cfg.steps, cfg.strides
            );
            let bar = progress_bar(mine, "points");
            let start = std::time::Instant::now();
            let opts = biped_lab::sweep::run::SweepOptions {
                threads,
                shard,
                resume,
                force,
            };
            let records = biped_lab::sweep::run::run_sweep(&cfg, &out, &opts, &|_| bar.inc(1))?;
            bar.finish_and_clear();
            eprintln!(
                "{} points in {:.1} s; results in {}",
                records.len(),
                start.elapsed().as_secs_f64(),
                out.display()
            );
        }
        Command::Calibrate { sweep, json } => {
            let r = biped_lab::sweep::calibrate::calibrate(&sweep)?;
            if json {
                print_json(&r);
            } else {
                print!("{}", biped_lab::sweep::calibrate::render(&r));
            }
        }
        Command::Merge { dirs, out, force } => {
            let merged =
                biped_lab::study::merge_into(&dirs, &out, force, &|n| eprintln!("note: {n}"))?;
            print!(
                "{}",
                biped_lab::study::table1_markdown(&merged.rows, &merged.spec)
            );
            eprintln!("merged {} folders into {}", dirs.len(), out.display());
        }
        Command::Table1 {
            sims,
            steps,
            seed,
            versions,
            subjects,
            threads,
            out,
            shard,
            resume,
            force,
            no_contact_checks,
            tolerance,
        } => {
            let spec = biped_lab::study::StudySpec {
                versions,
                subjects,
                sims,
                steps,
                seed,
                contact_checks: !no_contact_checks,
                tolerance,
            };
            spec.validate()?;
            let threads =
                biped_lab::limits::count("threads", threads, 0, biped_lab::limits::MAX_THREADS)?;
            let part = spec.walks().in_shard(shard).len();
            let bar = progress_bar(part, "walks");
            eprintln!(
                "Table I study: versions {:?} x subjects {:?} x {} simulations x {} steps, seed {}{}{}",
                spec.versions,
                spec.subjects.iter().map(|s| s.name()).collect::<Vec<_>>(),
                spec.sims,
                spec.steps,
                spec.seed,
                spec.contact_note(),
                match shard {
                    Some(s) => format!("; shard {s}: {part} of its {} walks", spec.walk_count()),
                    None => String::new(),
                }
            );
            let start = std::time::Instant::now();
            let options = biped_lab::study::StudyOptions {
                threads,
                shard,
                resume,
                force,
            };
            let done = biped_lab::study::run_study(
                &spec,
                &out,
                &options,
                &|n| bar.suspend(|| eprintln!("note: {n}")),
                &|| bar.inc(1),
            )?;
            bar.finish_and_clear();
            match shard {
                Some(s) => eprintln!("shard {s} done: combine the shards with `biped merge`"),
                None => print!("{}", biped_lab::study::table1_markdown(&done.rows, &spec)),
            }
            let kept = if done.kept > 0 {
                format!(" ({} kept from before)", done.kept)
            } else {
                String::new()
            };
            eprintln!(
                "ran {} walks in {:.1} s{kept}, {} in all; results in {}",
                done.ran,
                start.elapsed().as_secs_f64(),
                done.walks,
                out.display()
            );
        }
        Command::Example {
            command: ExampleCommand::ThreeLink { steps, json },
        } => {
            let steps = limits::count("steps", steps, 1, limits::MAX_EXAMPLE_STEPS)?;
            let r = biped_control::three_link::run(steps)
                .map_err(|e| LabError::Usage(format!("three-link example: {e}")))?;
            if json {
                print_json(&r);
            } else {
                println!(
                    "three-link walker (Westervelt et al. 2007), periodic orbit after {steps} steps"
                );
                println!(
                    "pre-impact q {:?}\n           dq {:?}",
                    r.pre_impact.q, r.pre_impact.dq
                );
                println!(
                    "step period {:.6} s, speed {:.6} m/s",
                    r.step_period, r.speed
                );
                for e in &r.eigenvalues {
                    println!("eigenvalue {:+.6e} {:+.6e}i", e.re, e.im);
                }
            }
        }
        Command::Variability { command } => match command {
            VariabilityCommand::Calibrate {
                subject,
                strides,
                seed,
                json,
            } => {
                let strides =
                    limits::count("strides", strides, 2, limits::MAX_CALIBRATION_STRIDES)?;
                let r = biped_lab::variability::calibration(subject, strides, seed)?;
                if json {
                    print_json(&r);
                } else {
                    print!("{}", biped_lab::variability::render_calibration(&r));
                }
            }
            VariabilityCommand::Tune {
                subject,
                sims,
                steps,
                seed,
                threads,
                json,
            } => {
                let sims = limits::count("sims", sims, 1, limits::MAX_TUNING_WALKS)?;
                let steps = limits::count("steps", steps, 1, limits::MAX_TUNING_STEPS)?;
                let threads = limits::count("threads", threads, 0, limits::MAX_THREADS)?;
                let r = biped_lab::variability::tuning(subject, sims, steps, seed, threads)?;
                if json {
                    print_json(&r);
                } else {
                    print!("{}", biped_lab::variability::render_tuning(&r));
                }
            }
        },
        Command::Walk {
            subject,
            version,
            seed,
            steps,
            gaits,
            sim,
            no_contact_checks,
            tolerance,
            json,
        } => {
            let steps = limits::count("steps", steps, 1, limits::MAX_WALK_STEPS)?;
            let tolerance = limits::tolerance("tolerance", tolerance)?;
            match parse_version(&version)? {
                0 => {
                    let r = biped_lab::gait::walk_at(subject, steps, tolerance, gaits.as_deref())?;
                    if json {
                        print_json(&r);
                    } else {
                        for (i, s) in r.walk.steps.iter().enumerate() {
                            println!(
                                "step {i:>4}: duration {:.5} s, length {:.5} m, speed {:.5} m/s",
                                s.duration, s.length, s.speed
                            );
                        }
                        println!("outcome: {:?}", r.walk.outcome);
                    }
                }
                v => {
                    let settings = biped_variability::walk::WalkSettings {
                        contact_checks: !no_contact_checks,
                        tolerance,
                        ..Default::default()
                    };
                    let r = biped_lab::gait::walk_variable(
                        subject,
                        v,
                        steps,
                        seed,
                        sim,
                        &settings,
                        gaits.as_deref(),
                    )?;
                    if json {
                        print_json(&r);
                    } else {
                        for (i, s) in r.steps.iter().enumerate() {
                            println!(
                                "step {i:>4}: duration {:.5} s, length {:.5} m, speed {:.5} m/s, s+ {:+.4}, s- {:.4}, max |coef| {:.4} rad",
                                s.duration, s.length, s.speed, s.s_plus, s.s_minus, s.max_magnitude
                            );
                        }
                        println!("outcome: {:?}", r.outcome);
                    }
                }
            }
        }
        Command::Dfa { file, column, json } => {
            let r = biped_lab::dfa::run(&file, column)?;
            if json {
                print_json(&r);
            } else {
                print!("{}", biped_lab::dfa::render(&r));
            }
        }
        Command::HumanLikeness {
            subject,
            version,
            strides,
            seed,
            sim,
            no_contact_checks,
            json,
        } => {
            let spec = biped_lab::human_likeness::HumanLikenessSpec {
                subject,
                version: parse_version(&version)?,
                strides,
                seed,
                sim,
                contact_checks: !no_contact_checks,
            };
            let r = biped_lab::human_likeness::run(&spec)?;
            if json {
                print_json(&r);
            } else {
                print!("{}", biped_lab::human_likeness::render(&r));
            }
        }
    }
    Ok(())
}

/// `--version`: `periodic` is 0, then the variability versions 1, 2, 3.
fn parse_version(text: &str) -> Result<u8, LabError> {
    match text {
        "periodic" => Ok(0),
        "1" => Ok(1),
        "2" => Ok(2),
        "3" => Ok(3),
        other => Err(LabError::Usage(format!(
            "`--version {other}`: allowed periodic, 1, 2, 3"
        ))),
    }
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
