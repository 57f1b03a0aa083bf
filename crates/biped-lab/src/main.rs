//! `biped`: the command-line program of the biped walking simulator.

use biped_lab::LabError;
use biped_lab::eom;
use biped_lab::input::parse_list;
use biped_lab::limits;
use biped_lab::passive;
use biped_model::Subject;
use biped_variability::Version;
use clap::Parser;
use std::process::ExitCode;

mod cli;
use cli::*;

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

/// Write to stdout. A closed pipe (`biped dfa FILE --json | head -c1`) is
/// [`LabError::ClosedOutput`], which ends the program quietly with status 141 (see `main`).
fn emit(args: std::fmt::Arguments<'_>) -> Result<(), LabError> {
    use std::io::Write as _;
    std::io::stdout()
        .lock()
        .write_fmt(args)
        .map_err(stdout_error)
}

fn stdout_error(e: std::io::Error) -> LabError {
    if e.kind() == std::io::ErrorKind::BrokenPipe {
        LabError::ClosedOutput
    } else {
        LabError::Write {
            path: "standard output".into(),
            reason: e.to_string(),
        }
    }
}

/// `print!` that returns a closed pipe as an error instead of panicking.
macro_rules! out {
    ($($arg:tt)*) => {
        emit(format_args!($($arg)*))?
    };
}

/// `println!` that returns a closed pipe as an error instead of panicking.
macro_rules! outln {
    () => {
        emit(format_args!("\n"))?
    };
    ($($arg:tt)*) => {{
        emit(format_args!($($arg)*))?;
        emit(format_args!("\n"))?;
    }};
}

fn print_json<T: serde::Serialize>(value: &T) -> Result<(), LabError> {
    outln!(
        "{}",
        serde_json::to_string_pretty(value).expect("report serialises")
    );
    Ok(())
}

fn run(cli: Cli) -> Result<(), LabError> {
    match cli.command {
        Command::Eom(ModelState {
            model,
            q,
            dq,
            params,
            subject,
            json,
        }) => {
            let q = parse_list("q", &q)?;
            let dq = parse_list("dq", &dq)?;
            let report = eom::run(model.into(), &q, &dq, params.as_deref(), subject)?;
            if json {
                print_json(&report)?;
            } else {
                out!("{}", eom::render(&report));
            }
        }
        Command::Impact(ModelState {
            model,
            q,
            dq,
            params,
            subject,
            json,
        }) => {
            let q = parse_list("q", &q)?;
            let dq = parse_list("dq", &dq)?;
            let r = biped_lab::impact::run(model.into(), &q, &dq, params.as_deref(), subject)?;
            if json {
                print_json(&r)?;
            } else {
                outln!("model {}", r.model);
                outln!("q+   {:?}\ndq+  {:?}", r.q_plus, r.dq_plus);
                outln!(
                    "impulse: tangential {:.6} N s, normal {:.6} N s",
                    r.impulse.tangential,
                    r.impulse.normal
                );
                outln!("energy lost {:.9} J", r.energy_loss);
                match &r.invalid_because {
                    None => outln!("physical impact"),
                    Some(why) => outln!("not physical: {why}"),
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
                print_json(&r)?;
            } else {
                outln!("{} on slope {} rad", r.model, r.slope);
                outln!(
                    "fixed point q+ {:?} dq+ {:?}",
                    r.fixed_point.q,
                    r.fixed_point.dq
                );
                outln!(
                    "step period {:.6} s, step length {:.6} m, speed {:.6} m/s",
                    r.step_period,
                    r.step_length,
                    r.speed
                );
                outln!("energy lost at impact {:.9} J", r.energy_lost_at_impact);
                for e in &r.eigenvalues {
                    outln!(
                        "eigenvalue {:+.6} {:+.6}i  |{:.6}|",
                        e.re,
                        e.im,
                        e.modulus()
                    );
                }
                outln!("{}", if r.stable { "stable" } else { "unstable" });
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
                print_json(&r)?;
            } else {
                outln!(
                    "{} subject: speed {:.4} m/s (target {:.2}), stride {:.4} s (target {:.2}), step length {:.4} m",
                    subject.name(),
                    r.speed,
                    r.target_speed,
                    r.stride_period,
                    r.target_stride_period,
                    r.step_length
                );
                outln!(
                    "hip/knee fit RMS {:.2} deg; restricted eigenvalue {:.4}",
                    r.fit_errors.hip_knee_rms_deg,
                    r.restricted_eigenvalue
                );
                match r.late_touchdown_normal {
                    Some(n) => outln!(
                        "normal force after a touchdown {:.0} % late in phase: {n:.3} body weights",
                        100.0 * r.late_touchdown_shift
                    ),
                    None => outln!("no valid step start after a late touchdown"),
                }
                if let Some(w) = r.push_off_work_j_per_kg {
                    outln!(
                        "push-off: stance-ankle positive work over the last fifth of the step {w:.4} J/kg"
                    );
                }
                if let Some(m) = r.energy_margin {
                    outln!(
                        "energy margin {m:.3}: the periodic step keeps {:.1} % of its starting zero-dynamics kinetic energy over the barrier",
                        100.0 * m
                    );
                }
                for e in &r.eigenvalues {
                    outln!(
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
            preset,
            out,
        } => {
            let steps = limits::count("steps", steps, 1, limits::MAX_ANIMATION_STEPS)?;
            let svg = biped_lab::animate::animate(subject, version, steps, seed, preset)?;
            biped_lab::study::write_atomic(&out, &svg)?;
            eprintln!("wrote {}", out.display());
        }
        Command::Sweep {
            config,
            out,
            threads,
            shard,
            resume,
            force,
            preset,
        } => {
            let text = std::fs::read_to_string(&config).map_err(|e| LabError::Read {
                path: config.display().to_string(),
                reason: e.to_string(),
            })?;
            let mut cfg = biped_lab::sweep::config::SweepConfig::from_toml(
                &text,
                &config.display().to_string(),
            )?;
            if let Some(p) = preset {
                if !cfg.preset.is_default() && cfg.preset != p {
                    return Err(LabError::Usage(format!(
                        "`--preset {p}`: the config `{}` names preset `{}`",
                        config.display(),
                        cfg.preset
                    )));
                }
                cfg.preset = p;
                cfg.validate()?;
            }
            limits::count("threads", threads, 0, limits::MAX_THREADS)?;
            let points = cfg.point_count() as u64;
            let mine = shard.map_or(points, |s| s.len_of(points));
            eprintln!(
                "sweep: {mine} of {points} points, each {} walks x {} steps per version and subject and a {}-stride version-3 walk per subject",
                cfg.sims, cfg.steps, cfg.strides
            );
            let bar = progress_bar(mine, "points");
            let start = std::time::Instant::now();
            // SIGTERM / SIGINT stop the sweep before its next point (docs/scaling.md).
            biped_lab::store::signals::install()?;
            let opts = biped_lab::sweep::run::SweepOptions {
                threads,
                shard,
                resume,
                force,
            };
            let records = biped_lab::sweep::run::run_sweep(
                &cfg,
                &out,
                &opts,
                &|n| bar.suspend(|| eprintln!("note: {n}")),
                &|_| bar.inc(1),
            )?;
            bar.finish_and_clear();
            eprintln!(
                "{} points in {:.1} s; results in {}",
                records.len(),
                start.elapsed().as_secs_f64(),
                out.display()
            );
        }
        Command::Calibrate {
            sweep,
            objective,
            export,
            json,
        } => {
            let r = biped_lab::sweep::calibrate::calibrate(&sweep, objective)?;
            if let Some(out) = &export {
                for path in biped_lab::sweep::calibrate::export_chosen(&sweep, &r, out)? {
                    eprintln!("wrote {}", path.display());
                }
            }
            if json {
                print_json(&r)?;
            } else {
                out!("{}", biped_lab::sweep::calibrate::render(&r));
            }
        }
        Command::Merge { dirs, out, force } => {
            // The kind of run from the first folder's manifest (or, written before it, its
            // files); the store refuses inputs of another kind.
            let kind = match dirs.first() {
                Some(d) if d.is_dir() => biped_lab::store::kind_of_folder(d)?,
                _ => None,
            };
            if kind == Some("sweep") {
                let records = biped_lab::sweep::run::merge_sweeps(&dirs, &out, force, &|n| {
                    eprintln!("note: {n}")
                })?;
                eprintln!(
                    "merged {} sweep folders ({} points) into {}",
                    dirs.len(),
                    records.len(),
                    out.display()
                );
                return Ok(());
            }
            let merged =
                biped_lab::study::merge_into(&dirs, &out, force, &|n| eprintln!("note: {n}"))?;
            out!(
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
            preset,
            compare_presets,
            no_contact_checks,
            tolerance,
        } => {
            if compare_presets && shard.is_some() {
                return Err(LabError::Usage(
                    "`--compare-presets` compares whole studies: not with `--shard`".into(),
                ));
            }
            let spec = biped_lab::study::StudySpec {
                versions,
                subjects,
                sims,
                steps,
                seed,
                contact_checks: !no_contact_checks && preset.walk()?.contact_checks,
                tolerance,
                preset,
                step_duration_multiple: None,
            };
            spec.validate()?;
            let threads =
                biped_lab::limits::count("threads", threads, 0, biped_lab::limits::MAX_THREADS)?;
            let part = spec.walks().in_shard(shard).len();
            let bar = progress_bar(part, "walks");
            eprintln!(
                "Table I study: versions {:?} x subjects {:?} x {} simulations x {} steps, seed {}{}{}{}",
                spec.versions.iter().map(|v| v.number()).collect::<Vec<_>>(),
                spec.subjects.iter().map(|s| s.name()).collect::<Vec<_>>(),
                spec.sims,
                spec.steps,
                spec.seed,
                spec.contact_note(),
                spec.preset_note(),
                match shard {
                    Some(s) => format!("; shard {s}: {part} of its {} walks", spec.walk_count()),
                    None => String::new(),
                }
            );
            let start = std::time::Instant::now();
            // SIGTERM / SIGINT stop the study before its next walk (docs/scaling.md).
            biped_lab::store::signals::install()?;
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
                None => out!("{}", biped_lab::study::table1_markdown(&done.rows, &spec)),
            }
            if compare_presets {
                eprintln!("comparing the presets: the same study with paper and adult");
                let both = biped_lab::study::compare_presets(&spec, threads)?;
                let report = out.join("report.md");
                let text = std::fs::read_to_string(&report).map_err(|e| LabError::Read {
                    path: report.display().to_string(),
                    reason: e.to_string(),
                })?;
                biped_lab::study::write_atomic(&report, text + &both)?;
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
            let r = biped_control::hzd::three_link::run(steps)
                .map_err(|e| LabError::Usage(format!("three-link example: {e}")))?;
            if json {
                print_json(&r)?;
            } else {
                outln!(
                    "three-link walker (Westervelt et al. 2007), periodic orbit after {steps} steps"
                );
                outln!(
                    "pre-impact q {:?}\n           dq {:?}",
                    r.pre_impact.q,
                    r.pre_impact.dq
                );
                outln!(
                    "step period {:.6} s, speed {:.6} m/s",
                    r.step_period,
                    r.speed
                );
                for e in &r.eigenvalues {
                    outln!("eigenvalue {:+.6e} {:+.6e}i", e.re, e.im);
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
                    print_json(&r)?;
                } else {
                    out!("{}", biped_lab::variability::render_calibration(&r));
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
                    print_json(&r)?;
                } else {
                    out!("{}", biped_lab::variability::render_tuning(&r));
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
            preset,
            no_contact_checks,
            tolerance,
            json,
        } => {
            let steps = limits::count("steps", steps, 1, limits::MAX_WALK_STEPS)?;
            let tolerance = limits::tolerance("tolerance", tolerance)?;
            match version {
                Version::Periodic => {
                    let r = biped_lab::gait::walk_periodic(
                        subject,
                        steps,
                        tolerance,
                        gaits.as_deref(),
                        preset,
                        None,
                    )?;
                    if json {
                        print_json(&r)?;
                    } else {
                        for (i, s) in r.walk.steps.iter().enumerate() {
                            outln!(
                                "step {i:>4}: duration {:.5} s, length {:.5} m, speed {:.5} m/s",
                                s.duration,
                                s.length,
                                s.speed
                            );
                        }
                        outln!("outcome: {:?}", r.walk.outcome);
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
                        preset,
                        None,
                    )?;
                    if json {
                        print_json(&r)?;
                    } else {
                        for (i, s) in r.steps.iter().enumerate() {
                            outln!(
                                "step {i:>4}: duration {:.5} s, length {:.5} m, speed {:.5} m/s, s+ {:+.4}, s- {:.4}, max |coef| {:.4} rad",
                                s.duration,
                                s.length,
                                s.speed,
                                s.s_plus,
                                s.s_minus,
                                s.max_magnitude
                            );
                        }
                        outln!("outcome: {:?}", r.outcome);
                    }
                }
            }
        }
        Command::Dfa { file, column, json } => {
            let r = biped_lab::dfa::run(&file, column)?;
            if json {
                print_json(&r)?;
            } else {
                out!("{}", biped_lab::dfa::render(&r));
            }
        }
        Command::HumanLikeness {
            subject,
            version,
            strides,
            seed,
            sim,
            preset,
            no_contact_checks,
            json,
        } => {
            let spec = biped_lab::human_likeness::HumanLikenessSpec {
                subject,
                version,
                strides,
                seed,
                sim,
                contact_checks: !no_contact_checks && preset.walk()?.contact_checks,
                preset,
            };
            let r = biped_lab::human_likeness::run(&spec)?;
            if json {
                print_json(&r)?;
            } else {
                out!("{}", biped_lab::human_likeness::render(&r));
            }
        }
    }
    Ok(())
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let done = run(cli).and_then(|()| {
        use std::io::Write as _;
        std::io::stdout().flush().map_err(stdout_error)
    });
    match done {
        Ok(()) => ExitCode::SUCCESS,
        // The reader of our output went away (`| head`): stop quietly with the status of a
        // program ended by SIGPIPE (128 + 13), as `yes | head -1` reports for `yes`.
        Err(LabError::ClosedOutput) => ExitCode::from(141),
        Err(e @ LabError::Interrupted { signal, .. }) => {
            eprintln!("error: {e}");
            ExitCode::from(u8::try_from(128 + signal).unwrap_or(1))
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}
