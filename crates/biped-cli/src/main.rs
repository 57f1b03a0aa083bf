//! `biped`: the command-line program of the biped walking simulator.
//!
//! A thin layer over the engine (`biped-lab`): `cli.rs` is the grammar (clap), `render.rs` the
//! text form of each command's report, `progress.rs` the progress bars (indicatif); this file
//! runs each command on the engine, prints its report (`--json`: the report itself) and sets
//! the exit status:
//!
//! - 0: success;
//! - 2: a usage error — the command line refused by clap (an unknown command or flag, a
//!   missing or malformed value, flags that conflict; clap exits by itself) or a request the
//!   engine refuses for what it says ([`LabError::is_usage`]: a value out of its range, a list
//!   of the wrong length, a number too large for f64 arithmetic, options that do not go
//!   together);
//! - 1: a run-time failure of a valid request (a file that cannot be read, parsed or written,
//!   a results folder that cannot be used, records that do not check, a gait that cannot be
//!   designed);
//! - 128 + the signal's number (143, 130): a study or sweep stopped by SIGTERM or SIGINT;
//! - 141 (128 + SIGPIPE): the reader of the output went away, quietly.

use biped_lab::figures::RenderError;
use biped_lab::{Figures, LabError, limits};
use biped_model::Subject;
use biped_variability::Version;
use clap::Parser;
use std::process::ExitCode;

mod cli;
mod progress;
mod render;

use cli::*;
use render::Walked;

/// Write to stdout. A closed pipe (`biped dfa FILE --json | head -c1`) is
/// [`LabError::ClosedOutput`], which ends the program quietly with status 141 (see `main`).
fn emit(text: &str) -> Result<(), LabError> {
    use std::io::Write as _;
    std::io::stdout()
        .lock()
        .write_all(text.as_bytes())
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

/// Print `report`: as pretty JSON with `--json`, otherwise as its command's text.
fn show<T: serde::Serialize>(
    json: &Json,
    report: &T,
    text: impl Fn(&T) -> String,
) -> Result<(), LabError> {
    if json.json {
        emit(&(serde_json::to_string_pretty(report).expect("report serialises") + "\n"))
    } else {
        emit(&text(report))
    }
}

/// The figures the program writes: SVG, and PNG at twice the SVG's pixels.
fn figures() -> Figures {
    Figures::with_png(|svg| biped_plot::png::render(svg, 2.0).map_err(RenderError::new))
}

fn eom(e: Eom) -> Result<(), LabError> {
    let a = e.state;
    let q = biped_lab::input::parse_list("q", &a.q)?;
    let dq = biped_lab::input::parse_list("dq", &a.dq)?;
    if e.double_support {
        if !matches!(a.model, ModelArg::Human6) {
            return Err(LabError::Usage(
                "`--double-support` is for `--model human6`".to_string(),
            ));
        }
        let u =
            e.u.map(|u| biped_lab::input::parse_list("u", &u))
                .transpose()?;
        let r = biped_lab::two_domain::eom(&q, &dq, u.as_deref(), a.params.as_deref(), a.subject)?;
        return show(&a.json, &r, render::eom_double_support);
    }
    let r = biped_lab::eom::run(a.model.into(), &q, &dq, a.params.as_deref(), a.subject)?;
    show(&a.json, &r, render::eom)
}

fn impact(a: ModelState) -> Result<(), LabError> {
    let q = biped_lab::input::parse_list("q", &a.q)?;
    let dq = biped_lab::input::parse_list("dq", &a.dq)?;
    let r = biped_lab::impact::run(a.model.into(), &q, &dq, a.params.as_deref(), a.subject)?;
    show(&a.json, &r, render::impact)
}

fn passive(a: Passive) -> Result<(), LabError> {
    let guess = a
        .guess
        .map(|g| biped_lab::input::parse_list("guess", &g))
        .transpose()?;
    let r = biped_lab::passive::run(a.model.into(), a.slope, guess.as_deref())?;
    show(&a.json, &r, render::passive)
}

fn gait(command: GaitCommand) -> Result<(), LabError> {
    match command {
        GaitCommand::Design {
            subjects,
            out,
            double_support,
        } => {
            let subjects = subjects.unwrap_or_else(|| Subject::ALL.to_vec());
            if double_support {
                biped_lab::two_domain::design(&subjects, &out, &progress::Lines)?;
            } else {
                biped_lab::gait::design(&subjects, &out, &progress::Lines)?;
            }
            Ok(())
        }
        GaitCommand::Show {
            foot: biped_model::Foot::HeelToe,
            subject,
            gaits,
            double_support,
            json,
            ..
        } => {
            if double_support {
                return Err(LabError::Usage(
                    "--foot heel-toe takes no --double-support: the heel-to-toe foot's two-domain gait is not designed yet (docs/foot.md)".into(),
                ));
            }
            if gaits.is_some() {
                return Err(LabError::Usage(
                    "--foot heel-toe takes no --gaits: the heel-to-toe foot has no gait files yet; its gait is designed on the spot (docs/foot.md)".into(),
                ));
            }
            let r = biped_lab::gait::show_heel_toe(subject)?;
            show(&json, &r, render::gait_show_heel_toe)
        }
        GaitCommand::Show {
            subject,
            gaits,
            double_support: true,
            figure,
            json,
            ..
        } => {
            let r = biped_lab::two_domain::show(subject, gaits.as_deref())?;
            if let Some(dir) = figure {
                let stem = format!("grf_{}", subject.name());
                biped_lab::two_domain::grf_figure(
                    subject,
                    gaits.as_deref(),
                    &dir,
                    &stem,
                    figures(),
                )?;
                eprintln!("wrote {}", dir.join(format!("{stem}.svg")).display());
            }
            show(&json, &r, render::gait_show_double_support)
        }
        GaitCommand::Show {
            subject,
            gaits,
            json,
            ..
        } => {
            let r = biped_lab::gait::show(subject, gaits.as_deref())?;
            show(&json, &r, render::gait_show)
        }
    }
}

fn animate(a: Animate) -> Result<(), LabError> {
    let steps = limits::count("steps", a.steps, 1, limits::MAX_ANIMATION_STEPS)?;
    let svg = biped_lab::animate::animate(&biped_lab::animate::AnimationSpec {
        subject: a.subject,
        version: a.version,
        steps,
        seed: a.draws.seed,
        sim: a.draws.sim,
        contact_checks: a.walk.contact_checks()?,
        preset: a.walk.preset,
        prosthesis: a.prosthesis.options()?,
    })?;
    biped_lab::study::write_atomic(&a.out, &svg)?;
    eprintln!("wrote {}", a.out.display());
    Ok(())
}

fn sweep(a: Sweep) -> Result<(), LabError> {
    let config = &a.config;
    let text = std::fs::read_to_string(config).map_err(|e| LabError::Read {
        path: config.display().to_string(),
        reason: e.to_string(),
    })?;
    let mut cfg =
        biped_lab::sweep::config::SweepConfig::from_toml(&text, &config.display().to_string())?;
    if let Some(p) = a.preset {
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
    let threads = limits::count("threads", a.threads.threads, 0, limits::MAX_THREADS)?;
    let (folder, shard) = (&a.folder, a.folder.shard);
    let points = cfg.point_count() as u64;
    let mine = shard.map_or(points, |s| s.len_of(points));
    eprintln!(
        "sweep: {mine} of {points} points, each {} walks x {} steps per version and subject and a {}-stride version-3 walk per subject",
        cfg.sims, cfg.steps, cfg.strides
    );
    let bar = progress::Bar::new(mine, "points");
    let start = std::time::Instant::now();
    // SIGTERM / SIGINT stop the sweep before its next point (docs/scaling.md).
    biped_lab::store::signals::install()?;
    let opts = biped_lab::sweep::run::SweepOptions {
        threads,
        shard,
        resume: folder.resume,
        force: folder.folder.force,
        figures: figures(),
    };
    let out = &folder.folder.out;
    let records = biped_lab::sweep::run::run_sweep(&cfg, out, &opts, &bar)?;
    bar.finish();
    eprintln!(
        "{} points in {:.1} s; results in {}",
        records.len(),
        start.elapsed().as_secs_f64(),
        out.display()
    );
    Ok(())
}

fn calibrate(a: Calibrate) -> Result<(), LabError> {
    let r = biped_lab::sweep::calibrate::calibrate(&a.sweep, a.objective)?;
    if let Some(out) = &a.export {
        for path in biped_lab::sweep::calibrate::export_chosen(&a.sweep, &r, out)? {
            eprintln!("wrote {}", path.display());
        }
    }
    show(&a.json, &r, render::calibrate)
}

fn merge(a: Merge) -> Result<(), LabError> {
    let (dirs, out, force) = (&a.dirs, &a.folder.out, a.folder.force);
    // The kind of run from the first folder's manifest (or, written before it, its files); the
    // store refuses inputs of another kind.
    let kind = match dirs.first() {
        Some(d) if d.is_dir() => biped_lab::store::kind_of_folder(d)?,
        _ => None,
    };
    if kind == Some("sweep") {
        let records =
            biped_lab::sweep::run::merge_sweeps(dirs, out, force, figures(), &progress::Notes)?;
        eprintln!(
            "merged {} sweep folders ({} points) into {}",
            dirs.len(),
            records.len(),
            out.display()
        );
        return Ok(());
    }
    let merged = biped_lab::study::merge_into(dirs, out, force, figures(), &progress::Notes)?;
    emit(&render::table1(&merged.rows, &merged.spec))?;
    if let Some(paired) = biped_lab::prosthesis::read_paired(out)? {
        emit(&biped_lab::prosthesis::report_section(&paired))?;
    }
    eprintln!("merged {} folders into {}", dirs.len(), out.display());
    Ok(())
}

fn table1(a: Table1) -> Result<(), LabError> {
    let shard = a.folder.shard;
    let out = &a.folder.folder.out;
    if a.compare_presets && shard.is_some() {
        return Err(LabError::Usage(
            "`--compare-presets` compares whole studies: not with `--shard`".into(),
        ));
    }
    if a.compare_double_support && shard.is_some() {
        return Err(LabError::Usage(
            "`--compare-double-support` compares whole studies: not with `--shard`".into(),
        ));
    }
    let clock = biped_lab::variability::clock_override(
        a.walk.preset,
        &a.versions,
        a.clock.map(Into::into),
    )?;
    let spec = biped_lab::study::StudySpec {
        versions: a.versions,
        subjects: a.subjects,
        sims: a.sims,
        steps: a.steps,
        seed: a.seed,
        contact_checks: a.walk.contact_checks()?,
        tolerance: a.tolerance.tolerance,
        preset: a.walk.preset,
        step_duration_multiple: None,
        double_support: a.double_support,
        clock,
        prosthesis: a
            .prosthesis
            .options()?
            .map(biped_lab::prosthesis::DeviceOptions::fingerprinted)
            .transpose()?,
    };
    spec.validate()?;
    // The double-support comparison walks the finite double support too, on the phase only.
    biped_lab::variability::check_clock_flag(
        a.clock.map(Into::into),
        a.double_support || a.compare_double_support,
    )
    .map_err(|e| match e {
        LabError::Usage(m) if !a.double_support => LabError::Usage(format!(
            "{m}; `--compare-double-support` walks the study with a finite double support too"
        )),
        e => e,
    })?;
    let threads = limits::count("threads", a.threads.threads, 0, limits::MAX_THREADS)?;
    let part = spec.walks().in_shard(shard).len();
    let bar = progress::Bar::new(part, "walks");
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
        resume: a.folder.resume,
        force: a.folder.folder.force,
        figures: figures(),
    };
    let done = biped_lab::study::run_study(&spec, out, &options, &bar)?;
    bar.finish();
    match shard {
        Some(s) => eprintln!("shard {s} done: combine the shards with `biped merge`"),
        None => emit(&render::table1(&done.rows, &spec))?,
    }
    // Each comparison is appended to report.md.
    let append = |section: String| -> Result<(), LabError> {
        let report = out.join("report.md");
        let text = std::fs::read_to_string(&report).map_err(|e| LabError::Read {
            path: report.display().to_string(),
            reason: e.to_string(),
        })?;
        biped_lab::study::write_atomic(&report, text + &section)
    };
    if a.compare_presets {
        eprintln!("comparing the presets: the same study with paper and adult");
        append(biped_lab::study::compare_presets(&spec, threads)?)?;
    }
    if a.compare_double_support {
        eprintln!(
            "comparing the models: the same study with an instantaneous and a finite double support"
        );
        append(biped_lab::study::compare_double_support(&spec, threads)?)?;
    }
    // With a device the study's records hold both walks of every stream, and the results the
    // paired study (written with the tables, by a run or a merge).
    if shard.is_none()
        && let Some(paired) = biped_lab::prosthesis::read_paired(out)?
    {
        emit(&biped_lab::prosthesis::report_section(&paired))?;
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
    Ok(())
}

fn example(command: ExampleCommand) -> Result<(), LabError> {
    let ExampleCommand::ThreeLink { steps, json } = command;
    let steps = limits::count("steps", steps, 1, limits::MAX_EXAMPLE_STEPS)?;
    let r = biped_control::hzd::three_link::run(steps)
        .map_err(|e| LabError::Failed(format!("three-link example: {e}")))?;
    show(&json, &r, |r| render::three_link(r, steps))
}

fn variability(command: VariabilityCommand) -> Result<(), LabError> {
    match command {
        VariabilityCommand::Calibrate {
            subject,
            strides,
            seed,
            double_support,
            json,
        } => {
            let strides = limits::count("strides", strides, 2, limits::MAX_CALIBRATION_STRIDES)?;
            let r = biped_lab::variability::calibration(subject, strides, seed, double_support)?;
            show(&json, &r, render::variability_calibration)
        }
        VariabilityCommand::Tune {
            subject,
            sims,
            steps,
            seed,
            double_support,
            threads,
            json,
        } => {
            let sims = limits::count("sims", sims, 1, limits::MAX_TUNING_WALKS)?;
            let steps = limits::count("steps", steps, 1, limits::MAX_TUNING_STEPS)?;
            let threads = limits::count("threads", threads.threads, 0, limits::MAX_THREADS)?;
            let r = biped_lab::variability::tuning(
                subject,
                sims,
                steps,
                seed,
                threads,
                double_support,
            )?;
            show(&json, &r, render::variability_tuning)
        }
    }
}

fn walk(a: Walk) -> Result<(), LabError> {
    let steps = limits::count("steps", a.steps, 1, limits::MAX_WALK_STEPS)?;
    let tolerance = limits::tolerance("tolerance", a.tolerance.tolerance)?;
    let preset = a.walk.preset;
    let clock = a.clock.map(Into::into);
    biped_lab::variability::check_clock_flag(clock, a.double_support)?;
    if a.foot == biped_model::Foot::HeelToe {
        return walk_heel_toe(&a, steps, tolerance, clock);
    }
    if let Some(device) = a.prosthesis.options()? {
        let settings = biped_variability::walk::WalkSettings {
            contact_checks: !a.walk.no_contact_checks,
            tolerance,
            ..Default::default()
        };
        let r = biped_lab::prosthesis::walk(
            a.subject,
            a.version,
            steps,
            a.draws.seed,
            a.draws.sim,
            &settings,
            a.gaits.as_deref(),
            preset,
            &device,
            a.double_support,
        )?;
        return show(&a.json, &r, render::prosthesis_walk);
    }
    if a.double_support && a.version != Version::Periodic {
        if a.gaits.is_some() {
            return Err(LabError::Usage(
                "`--gaits` with `--double-support --version`: the variability walks use the bundled two-domain gaits".into(),
            ));
        }
        let settings = biped_variability::walk::WalkSettings {
            contact_checks: !a.walk.no_contact_checks,
            tolerance,
            ..Default::default()
        };
        let r = biped_lab::gait::walk_variable_double_support(
            a.subject,
            a.version,
            steps,
            a.draws.seed,
            a.draws.sim,
            &settings,
            preset,
            clock,
        )?;
        return show(&a.json, &Walked::Variable(r), render::walk);
    }
    if a.double_support {
        let r = biped_lab::two_domain::walk(a.subject, steps, tolerance, a.gaits.as_deref(), None)?;
        return show(&a.json, &r, render::walk_double_support);
    }
    let walked = match a.version {
        Version::Periodic => Walked::Periodic(biped_lab::gait::walk_periodic(
            a.subject,
            steps,
            tolerance,
            a.gaits.as_deref(),
            preset,
            None,
        )?),
        v => {
            let settings = biped_variability::walk::WalkSettings {
                contact_checks: !a.walk.no_contact_checks,
                tolerance,
                ..Default::default()
            };
            // The preset's walk settings go over these (`walk_variable`).
            Walked::Variable(biped_lab::gait::walk_variable(
                a.subject,
                v,
                steps,
                a.draws.seed,
                a.draws.sim,
                &settings,
                a.gaits.as_deref(),
                preset,
                clock,
                None,
            )?)
        }
    };
    show(&a.json, &walked, render::walk)
}

/// `biped walk --foot heel-toe`: the gait designed on the spot, walked periodic or with a
/// variability version; what the new foot cannot do yet is refused, naming the flag.
fn walk_heel_toe(
    a: &Walk,
    steps: usize,
    tolerance: f64,
    clock: Option<biped_variability::model::Clock>,
) -> Result<(), LabError> {
    let refuse = |flag: &str, why: &str| {
        Err(LabError::Usage(format!(
            "--foot heel-toe takes no {flag}: {why} (docs/foot.md)"
        )))
    };
    if a.double_support {
        return refuse(
            "--double-support",
            "the heel-to-toe foot's two-domain gait is not designed yet",
        );
    }
    if a.gaits.is_some() {
        return refuse(
            "--gaits",
            "the heel-to-toe foot has no gait files yet; its gait is designed on the spot",
        );
    }
    if a.prosthesis.options()?.is_some() {
        return refuse(
            "--prosthesis",
            "a device on the heel-to-toe foot is not built yet",
        );
    }
    let gait = biped_lab::gait::heel_toe_gait(a.subject)?;
    let preset = a.walk.preset;
    let walked = match a.version {
        Version::Periodic => Walked::Periodic(biped_lab::gait::walk_periodic_on(
            &gait, steps, tolerance, preset, None,
        )?),
        v => {
            let settings = biped_variability::walk::WalkSettings {
                contact_checks: !a.walk.no_contact_checks,
                tolerance,
                ..Default::default()
            };
            Walked::Variable(biped_lab::gait::walk_variable_on(
                &gait,
                v,
                steps,
                a.draws.seed,
                a.draws.sim,
                &settings,
                preset,
                clock,
                None,
            )?)
        }
    };
    show(&a.json, &walked, render::walk)
}

fn dfa(a: Dfa) -> Result<(), LabError> {
    let r = biped_lab::dfa::run(&a.file, a.column, a.series)?;
    show(&a.json, &r, render::dfa)
}

fn human_likeness(a: HumanLikeness) -> Result<(), LabError> {
    let spec = biped_lab::human_likeness::HumanLikenessSpec {
        subject: a.subject,
        version: a.version,
        strides: a.strides,
        seed: a.draws.seed,
        sim: a.draws.sim,
        contact_checks: a.walk.contact_checks()?,
        preset: a.walk.preset,
        double_support: a.double_support,
        clock: a.clock.map(Into::into),
        persistence: a
            .persistence
            .as_deref()
            .map(biped_lab::human_likeness::read_persistence)
            .transpose()?,
    };
    let r = biped_lab::human_likeness::run(&spec)?;
    show(&a.json, &r, render::human_likeness)
}

fn run(cli: Cli) -> Result<(), LabError> {
    match cli.command {
        Command::Eom(a) => eom(a),
        Command::Impact(a) => impact(a),
        Command::Passive(a) => passive(a),
        Command::Gait { command } => gait(command),
        Command::Table1(a) => table1(a),
        Command::Animate(a) => animate(a),
        Command::Merge(a) => merge(a),
        Command::Sweep(a) => sweep(a),
        Command::Calibrate(a) => calibrate(a),
        Command::Example { command } => example(command),
        Command::Variability { command } => variability(command),
        Command::Walk(a) => walk(a),
        Command::Dfa(a) => dfa(a),
        Command::HumanLikeness(a) => human_likeness(a),
    }
}

/// The exit status of a run that failed with `e` (the module's documentation lists them).
fn exit_status(e: &LabError) -> u8 {
    match e {
        // The reader of our output went away (`| head`): the status of a program ended by
        // SIGPIPE (128 + 13), as `yes | head -1` reports for `yes`.
        LabError::ClosedOutput => 141,
        LabError::Interrupted { signal, .. } => u8::try_from(128 + signal).unwrap_or(1),
        e if e.is_usage() => 2,
        _ => 1,
    }
}

fn main() -> ExitCode {
    // Usage errors of the command line itself: clap prints them and exits with 2.
    let cli = Cli::parse();
    let done = run(cli).and_then(|()| {
        use std::io::Write as _;
        std::io::stdout().flush().map_err(stdout_error)
    });
    match done {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            if !matches!(e, LabError::ClosedOutput) {
                eprintln!("error: {e}");
            }
            ExitCode::from(exit_status(&e))
        }
    }
}
