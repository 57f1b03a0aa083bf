//! Two runs of a study design side by side, appended to the study's `report.md`, both of which
//! `cargo xtask reproduce-table-1` passes:
//!
//! * both presets (`biped table1 --compare-presets`, docs/presets.md): the `paper` and the
//!   `adult` preset, and what fixed each preset's settings;
//! * both models of double support (`biped table1 --compare-double-support`,
//!   docs/double-support.md): the instantaneous and the finite double support, in the study's
//!   preset.
//!
//! Each with its Table I, version 3's Table III rows and human-likeness beside each other.

use super::{
    StudyInputs, StudySpec, Table1Row, Table3Row, human_likeness_of_study, run_all, table1, table3,
};
use crate::LabError;
use crate::human_likeness::HumanLikeness;
use biped_model::Subject;
use biped_variability::{Preset, Version};
use std::fmt::Write as _;

/// One run's results of a study design.
struct RunResults {
    preset: Preset,
    spec: StudySpec,
    rows: Vec<Table1Row>,
    table3: Vec<Table3Row>,
    human: Vec<HumanLikeness>,
}

/// The human-likeness measures set side by side (`biped human-likeness`'s names).
const MEASURES: [(&str, &str); 5] = [
    ("stride_time_cv_percent", "stride-time CV [%]"),
    ("speed_cv_percent", "per-step speed CV [%]"),
    ("hip_sd_deg", "hip stride-to-stride SD [deg]"),
    ("knee_sd_deg", "knee stride-to-stride SD [deg]"),
    ("grf_peak_bw", "stance ground-reaction peak [BW]"),
];

fn run_preset(spec: &StudySpec, preset: Preset, threads: usize) -> Result<RunResults, LabError> {
    run_spec(
        StudySpec {
            preset,
            contact_checks: preset.walk()?.contact_checks,
            ..spec.clone()
        },
        threads,
    )
}

fn run_spec(spec: StudySpec, threads: usize) -> Result<RunResults, LabError> {
    let preset = spec.preset;
    let inputs = StudyInputs::bundled(&spec)?;
    let lines = run_all(&spec, &inputs, threads)?;
    Ok(RunResults {
        preset,
        rows: table1(&spec, &lines),
        table3: table3(&spec, &lines)?,
        human: human_likeness_of_study(&spec)?,
        spec,
    })
}

/// Run `spec`'s design with both presets (each with its own walk settings) and set the results
/// side by side, as Markdown.
pub fn compare_presets(spec: &StudySpec, threads: usize) -> Result<String, LabError> {
    let results = [
        run_preset(spec, Preset::Paper, threads)?,
        run_preset(spec, Preset::Adult, threads)?,
    ];
    let mut s = String::from("\n## Both presets\n\n");
    let _ = writeln!(
        s,
        "The same study ({} simulations × {} steps, seed {}) with each preset (docs/presets.md), each with its own walk settings.\n",
        spec.sims, spec.steps, spec.seed
    );
    s.push_str("| | paper | adult |\n|---|---|---|\n");
    let cell = |r: &RunResults| -> Result<String, LabError> {
        let f = r.preset.file()?;
        let p = &f.provenance;
        Ok(format!(
            "{} objective ({}), point {} of `{}`; contact checks {}",
            p.objective,
            p.objective_file().unwrap_or("?"),
            p.point,
            p.sweep,
            if r.spec.contact_checks { "on" } else { "off" }
        ))
    };
    let _ = writeln!(
        s,
        "| chosen by | {} | {} |",
        cell(&results[0])?,
        cell(&results[1])?
    );
    side_by_side(&mut s, spec, &results);
    s.push_str("\nWhat fixed each preset's settings:\n\n");
    for r in &results {
        let f = r.preset.file()?;
        let _ = writeln!(s, "* `{}`: {}", f.name, f.provenance.notes);
    }
    if !spec.versions.contains(&Version::V3) {
        s.push_str("\n(No version 3 in this study: Table III and human-likeness are empty.)\n");
    }
    Ok(s)
}

/// Table I, version 3's Table III rows and the human-likeness measures of two runs, as rows of a
/// two-column Markdown table.
fn side_by_side(s: &mut String, spec: &StudySpec, results: &[RunResults; 2]) {
    for v in &spec.versions {
        for subject in &spec.subjects {
            let of = |r: &RunResults| {
                r.rows
                    .iter()
                    .find(|x| x.version == *v && x.subject == *subject)
                    .map_or("–".to_string(), |x| {
                        format!(
                            "{}/{} ({} forward, {} backward, {} other)",
                            x.completed, x.sims, x.falls.forward, x.falls.backward, x.falls.other
                        )
                    })
            };
            let _ = writeln!(
                s,
                "| Table I, version {v}, {} | {} | {} |",
                subject.name(),
                of(&results[0]),
                of(&results[1])
            );
        }
    }
    for subject in &spec.subjects {
        let row = |r: &RunResults, source: &str| {
            r.table3
                .iter()
                .find(|x| x.subject == Some(*subject) && x.source == source)
                .map(|x| {
                    format!(
                        "{:.3} m/s, {:.3} ± {:.3} s",
                        x.speed_mean.unwrap_or(f64::NAN),
                        x.stride_period_mean,
                        x.stride_period_sd.unwrap_or(f64::NAN)
                    )
                })
        };
        let both = |r: &RunResults| match (row(r, "periodic"), row(r, "version 3")) {
            (Some(p), Some(v)) => format!("periodic {p}; version 3 {v}"),
            (Some(p), None) => format!("periodic {p}"),
            _ => "–".into(),
        };
        let _ = writeln!(
            s,
            "| Table III, {} (speed, stride period) | {} | {} |",
            subject.name(),
            both(&results[0]),
            both(&results[1])
        );
    }
    for (name, label) in MEASURES {
        let of = |r: &RunResults| {
            let values: Vec<String> = Subject::ALL
                .iter()
                .map(|sub| {
                    r.human
                        .iter()
                        .find(|h| h.spec.subject == *sub)
                        .and_then(|h| h.measures.iter().find(|m| m.name == name))
                        .and_then(|m| m.model)
                        .map_or("–".into(), |x| format!("{x:.2}"))
                })
                .collect();
            values.join(" / ")
        };
        let _ = writeln!(
            s,
            "| version 3 {label}, slow / average / fast, 600 strides | {} | {} |",
            of(&results[0]),
            of(&results[1])
        );
    }
}

/// Run `spec`'s design with an instantaneous and with a finite double support (its preset and
/// walk settings; docs/double-support.md) and set the results side by side, as Markdown.
pub fn compare_double_support(spec: &StudySpec, threads: usize) -> Result<String, LabError> {
    let results = [
        run_spec(
            StudySpec {
                double_support: false,
                ..spec.clone()
            },
            threads,
        )?,
        run_spec(
            StudySpec {
                double_support: true,
                ..spec.clone()
            },
            threads,
        )?,
    ];
    let mut s = String::from("\n## Both models of double support\n\n");
    let _ = writeln!(
        s,
        "The same study ({} simulations × {} steps, seed {}, preset {}) with the instantaneous double support of the single-support gaits and with the finite, over-actuated double support of the two-domain gaits (`fixtures/gaits/double_support/`; docs/double-support.md, where the hypothesis test is written up).\n",
        spec.sims,
        spec.steps,
        spec.seed,
        spec.preset.name()
    );
    s.push_str("| | instantaneous | finite |\n|---|---|---|\n");
    side_by_side(&mut s, spec, &results);
    if !spec.versions.contains(&Version::V3) {
        s.push_str("\n(No version 3 in this study: Table III and human-likeness are empty.)\n");
    }
    Ok(s)
}
