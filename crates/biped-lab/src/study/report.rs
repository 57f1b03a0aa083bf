//! The study's results folder content beyond Table I–III: report, falls, human-likeness, and
//! [`write_results`], which writes them all.

use super::{
    StepBeforeFall, StudySpec, Table1Row, Table3Row, WalkLine, is_fig2_walk, table1, table1_csv,
    table1_markdown, table2_markdown, table3, table3_csv, table3_markdown, write_atomic,
};
use crate::LabError;
use crate::figure::WalkCycles;
use crate::figures::Figures;
use biped_model::Subject;
use biped_variability::Version;
use rayon::prelude::*;
use std::collections::BTreeMap;
use std::fmt::Write as _;

/// each (simulation 0's stream with the study's seed, the default strides), as
/// `biped human-likeness`.
pub fn human_likeness_of_study(
    spec: &StudySpec,
) -> Result<Vec<crate::human_likeness::HumanLikeness>, LabError> {
    if !spec.versions.contains(&Version::V3) {
        return Ok(Vec::new());
    }
    spec.subjects
        .par_iter()
        .map(|&subject| {
            crate::human_likeness::run(&crate::human_likeness::HumanLikenessSpec {
                subject,
                version: Version::V3,
                strides: crate::human_likeness::DEFAULT_STRIDES,
                seed: spec.seed,
                sim: 0,
                contact_checks: spec.contact_checks,
                preset: spec.preset,
                double_support: spec.double_support,
                clock: spec.clock,
                persistence: None,
            })
        })
        .collect()
}

/// Tables I–III and Fig. 2 of a complete set of walk lines. Fig. 2 reads the stride cycles
/// of the walks in `cycles` (by walk index, from [`super::run_recorded`]) and walks the others;
/// it is written in the formats of `figures`.
pub fn write_results(
    spec: &StudySpec,
    lines: &[WalkLine],
    cycles: &BTreeMap<u64, WalkCycles>,
    out: &std::path::Path,
    figures: Figures,
) -> Result<Vec<Table1Row>, LabError> {
    let rows = table1(spec, lines);
    write_atomic(&out.join("table1.md"), table1_markdown(&rows, spec))?;
    write_atomic(&out.join("table1.csv"), table1_csv(&rows))?;
    let json = serde_json::json!({ "spec": spec, "rows": rows });
    write_atomic(
        &out.join("table1.json"),
        &(serde_json::to_string_pretty(&json).expect("serialises") + "\n"),
    )?;
    write_atomic(&out.join("table2.md"), &table2_markdown(spec.preset)?)?;
    let t3 = table3(spec, lines)?;
    write_atomic(&out.join("table3.md"), table3_markdown(&t3))?;
    write_atomic(&out.join("table3.csv"), table3_csv(&t3))?;
    write_atomic(
        &out.join("table3.json"),
        &(serde_json::to_string_pretty(&t3).expect("serialises") + "\n"),
    )?;
    let human = human_likeness_of_study(spec)?;
    write_atomic(
        &out.join("human_likeness.json"),
        &(serde_json::to_string_pretty(&human).expect("serialises") + "\n"),
    )?;
    let mut report = report_markdown(spec, &rows, &t3, &human, lines);
    // With a device: the paired study from the same records (docs/prosthesis.md).
    if let Some(paired) = super::paired::paired_from_lines(spec, lines) {
        write_atomic(
            &out.join("prosthesis.json"),
            &(serde_json::to_string_pretty(&paired).expect("serialises") + "\n"),
        )?;
        report.push_str(&super::paired::report_section(&paired));
    }
    write_atomic(&out.join("report.md"), report)?;
    // Fig. 2 is at the average subject's speed (paper: 1.30 m/s), when it is in the study; it
    // is of the single-support model (a double-support study has no Fig. 2).
    if spec.versions.contains(&Version::V3)
        && spec.subjects.contains(&Subject::Average)
        && !spec.double_support
    {
        let fig2_walks: Vec<_> = spec.walks().into_iter().filter(is_fig2_walk).collect();
        let walked: BTreeMap<u64, &WalkCycles> = fig2_walks
            .iter()
            .filter_map(|w| Some((w.3 as u64, cycles.get(&w.0)?)))
            .collect();
        let walks = crate::figure::Fig2Walks {
            subject: Subject::Average,
            sims: fig2_walks.iter().map(|w| w.3 as u64).collect(),
            steps: spec.steps,
            seed: spec.seed,
            settings: spec.walk_settings()?,
            preset: spec.preset,
        };
        let fig = crate::figure::fig2_with(&walks, &walked)?;
        figures.write(out, "fig2", &crate::figure::fig2_svg(&fig))?;
        write_atomic(
            &out.join("fig2.json"),
            &(serde_json::to_string_pretty(&fig).expect("serialises") + "\n"),
        )?;
    }
    Ok(rows)
}

/// How the walks fell: the step before each fall against the periodic gait (Markdown).
pub fn falls_markdown(lines: &[WalkLine]) -> String {
    let fell: Vec<&WalkLine> = lines.iter().filter(|l| !l.completed).collect();
    let mut s = String::from("\n## How the walks fell\n\n");
    if fell.is_empty() {
        s.push_str("No walk fell.\n");
        return s;
    }
    s.push_str("The step completed just before each fall, against the subject's periodic gait (T*, its speed, and s⁻ = 1 at its touchdown).\n\n| version | falls | after ≥ 1 step | step before shorter than T* | faster than periodic | landed late (s⁻ > 1) | fast and late | slow and early (s⁻ < 1) |\n|---|---|---|---|---|---|---|---|\n");
    let mut versions: Vec<Version> = fell.iter().map(|l| l.version).collect();
    versions.dedup();
    for v in versions {
        let ctx: Vec<StepBeforeFall> = fell
            .iter()
            .filter(|l| l.version == v)
            .filter_map(|l| l.before_fall)
            .collect();
        let count = |f: &dyn Fn(&StepBeforeFall) -> bool| ctx.iter().filter(|c| f(c)).count();
        let _ = writeln!(
            s,
            "| {v} | {} | {} | {} | {} | {} | {} | {} |",
            fell.iter().filter(|l| l.version == v).count(),
            ctx.len(),
            count(&|c| c.duration_ratio < 1.0),
            count(&|c| c.speed_ratio > 1.0),
            count(&|c| c.s_minus > 1.0),
            count(&|c| c.speed_ratio > 1.0 && c.s_minus > 1.0),
            count(&|c| c.speed_ratio < 1.0 && c.s_minus < 1.0),
        );
    }
    s.push('\n');
    s.push_str("| version | subject | walk | fell in step | direction | why | step before: duration / T* | speed / periodic | s⁻ |\n|---|---|---|---|---|---|---|---|---|\n");
    for l in &fell {
        let (d, v, sm) = match l.before_fall {
            Some(c) => (
                format!("{:.3}", c.duration_ratio),
                format!("{:.3}", c.speed_ratio),
                format!("{:.4}", c.s_minus),
            ),
            None => ("–".into(), "–".into(), "–".into()),
        };
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} | {d} | {v} | {sm} |",
            l.version,
            l.subject.name(),
            l.index,
            l.steps_completed,
            l.fall.as_deref().unwrap_or("–"),
            l.reason.as_deref().map_or("–".into(), round_numbers),
        );
    }
    s
}

/// `report.md`: each result beside the paper's statement, and whether they agree.
pub fn report_markdown(
    spec: &StudySpec,
    rows: &[Table1Row],
    t3: &[Table3Row],
    human: &[crate::human_likeness::HumanLikeness],
    lines: &[WalkLine],
) -> String {
    let mut s = String::from("# Reproduction report: Martin & Gregg (2016)\n\n");
    let _ = writeln!(
        s,
        "Study: versions {:?} × subjects {:?} × {} simulations × {} steps, seed {}{}{}.\n",
        spec.versions.iter().map(|v| v.number()).collect::<Vec<_>>(),
        spec.subjects.iter().map(|x| x.name()).collect::<Vec<_>>(),
        spec.sims,
        spec.steps,
        spec.seed,
        spec.contact_note(),
        spec.preset_note()
    );
    if !spec.preset.is_default()
        && let Ok(f) = spec.preset.file()
    {
        let p = &f.provenance;
        let _ = writeln!(
            s,
            "Preset `{}`: {}. Chosen by the {} objective ({}), point {} of the sweep `{}`.\n",
            f.name,
            f.summary,
            p.objective,
            p.objective_file().unwrap_or("?"),
            p.point,
            p.sweep
        );
    }
    s.push_str("| paper | here | agree |\n|---|---|---|\n");
    let of = |v: Version| rows.iter().filter(move |r| r.version == v);
    let verdict = |ok: bool| if ok { "yes" } else { "no" };
    // Of `n` cases `k` agree: all, some or none.
    let share = |k: usize, n: usize| {
        if k == n {
            "yes"
        } else if k > 0 {
            "partly"
        } else {
            "no"
        }
    };
    if of(Version::V1).next().is_some() {
        let all_fell = of(Version::V1).all(|r| r.completed == 0);
        let max_steps = of(Version::V1)
            .flat_map(|r| r.steps_before_fall.iter().copied())
            .max()
            .unwrap_or(0);
        let _ = writeln!(
            s,
            "| Version 1 always falls within ten steps | {} of {} walks fell; latest fall after {} steps | {} |",
            of(Version::V1).map(|r| r.sims - r.completed).sum::<usize>(),
            of(Version::V1).map(|r| r.sims).sum::<usize>(),
            max_steps,
            verdict(all_fell && max_steps < 10)
        );
    }
    let mean_steps = |v: Version| {
        let (n, total): (usize, usize) = of(v).fold((0, 0), |(n, t), r| {
            (n + r.sims, t + r.statistics.steps_at_risk)
        });
        total as f64 / n.max(1) as f64
    };
    if of(Version::V1).next().is_some() && of(Version::V2).next().is_some() {
        let (m1, m2) = (mean_steps(Version::V1), mean_steps(Version::V2));
        let back = of(Version::V2).map(|r| r.falls.backward).sum::<usize>();
        let forward = of(Version::V2).map(|r| r.falls.forward).sum::<usize>();
        let other = of(Version::V2).map(|r| r.falls.other).sum::<usize>();
        let falls = of(Version::V2).map(|r| r.sims - r.completed).sum::<usize>();
        let _ = writeln!(
            s,
            "| Version 2 walks far longer than version 1 | mean steps per walk {m2:.1} against {m1:.1} | {} |",
            verdict(m2 > 2.0 * m1)
        );
        let _ = writeln!(
            s,
            "| Version 2 still falls, mostly backwards | {falls} falls: {back} backward, {forward} forward, {other} other | {} |",
            if falls == 0 {
                "no"
            } else if 2 * back > falls {
                "yes"
            } else {
                "partly (falls, not mostly backwards)"
            }
        );
    }
    if of(Version::V3).next().is_some() {
        let done = of(Version::V3).map(|r| r.completed).sum::<usize>();
        let n = of(Version::V3).map(|r| r.sims).sum::<usize>();
        let _ = writeln!(
            s,
            "| Version 3 consistently walks {} steps | {done} of {n} walks completed | {} |",
            spec.steps,
            if done == n {
                "yes"
            } else if 10 * done >= 9 * n {
                "mostly (at least 90 %)"
            } else {
                "no"
            }
        );
    }
    let v3: Vec<&Table3Row> = t3.iter().filter(|r| r.source == "version 3").collect();
    if !v3.is_empty() {
        let find = |r: &Table3Row, source: &str| {
            t3.iter()
                .find(|p| p.source == source && p.subject == r.subject)
                .cloned()
        };
        let name = |r: &Table3Row| r.subject.map_or("–", |x| x.name());
        let mut slower_periodic = 0;
        let mut slower_target = 0;
        let mut longer = 0;
        let mut directions = Vec::new();
        for r in &v3 {
            let (Some(p), Some(t)) = (find(r, "periodic"), find(r, "design target")) else {
                continue;
            };
            let (v, vp, vt) = (
                r.speed_mean.unwrap_or(f64::NAN),
                p.speed_mean.unwrap_or(f64::NAN),
                t.speed_mean.unwrap_or(f64::NAN),
            );
            slower_periodic += usize::from(v < vp);
            slower_target += usize::from(v < vt);
            longer += usize::from(
                r.stride_period_mean > p.stride_period_mean
                    && r.stride_period_sd > p.stride_period_sd,
            );
            directions.push(format!(
                "{}: speed {:+.1} % against periodic, stride period {:+.1} %",
                name(r),
                100.0 * (v / vp - 1.0),
                100.0 * (r.stride_period_mean / p.stride_period_mean - 1.0)
            ));
        }
        let _ = writeln!(
            s,
            "| Simulated speed slower than the periodic gait | slower for {slower_periodic} of {} subjects ({}) | {} |",
            v3.len(),
            directions.join("; "),
            share(slower_periodic, v3.len())
        );
        let _ = writeln!(
            s,
            "| Simulated speed slower than experiment | slower than the design target (the stand-in for the paper's subject) for {slower_target} of {} subjects | {} |",
            v3.len(),
            share(slower_target, v3.len())
        );
        let _ = writeln!(
            s,
            "| Stride period somewhat longer, with a higher SD | longer and more variable for {longer} of {} subjects (table3.md) | {} |",
            v3.len(),
            share(longer, v3.len())
        );
        if let Some(range) = crate::adult::AdultReference::bundled().measure("speed_cv_percent")
            && let (Some(lo), Some(hi)) = (range.low, range.high)
        {
            let cvs: Vec<(String, f64)> = v3
                .iter()
                .filter_map(|r| Some((name(r).to_string(), 100.0 * r.speed_sd? / r.speed_mean?)))
                .collect();
            let ok = cvs.iter().filter(|(_, c)| (lo..=hi).contains(c)).count();
            let list: Vec<String> = cvs.iter().map(|(n, c)| format!("{n} {c:.1} %")).collect();
            let _ = writeln!(
                s,
                "| Speed variability similar to experiment | per-step speed CV {} against the adult {lo:.2}–{hi:.2} % ({}) | {} |",
                list.join(", "),
                range.source,
                share(ok, cvs.len())
            );
        }
    }
    if !human.is_empty() {
        s.push_str("\n## Human-likeness of version 3 against adults\n\n");
        s.push_str("One long walk per subject (`biped human-likeness --subject S --version 3 --seed <study seed>`: simulation 0's stream, 10 warm-up steps, then the strides); ranges and sources in `fixtures/adult_reference.toml`, measures defined in docs/human-likeness.md.\n");
        for h in human {
            let _ = writeln!(
                s,
                "\n### {} subject: {} strides{}\n",
                h.spec.subject.name(),
                h.strides_measured,
                match h.falls {
                    None => String::new(),
                    Some(k) => format!(" (fell at step {k}: measures of the completed part)"),
                }
            );
            s.push_str(&crate::human_likeness::measures_markdown(&h.measures));
            let judged = h.measures.iter().filter(|m| m.within.is_some()).count();
            let within = h.measures.iter().filter(|m| m.within == Some(true)).count();
            let _ = writeln!(
                s,
                "\n{within} of {judged} judged measures within the adult range."
            );
        }
    }
    s.push_str(&falls_markdown(lines));
    if spec.double_support {
        s.push_str("\nWalked with a finite double support: the two-domain gaits of fixtures/gaits/double_support/ (docs/double-support.md). Fig. 2 is of the single-support model and is not drawn.\n");
    }
    s.push_str("\nDetails: table1.md (with 95 % intervals), table2.md, table3.md, fig2.svg; how the model was built and why results differ: docs/variability.md and docs/reproduction.md in the repository.\n");
    s
}

/// Significant digits of the numbers [`round_numbers`] rewrites.
const REPORT_DIGITS: usize = 4;

/// A decimal number in `text` at byte `start`: its end, its significant digits and whether it
/// has a fraction or an exponent (`None` unless a number starts there: a digit not preceded by
/// a letter, digit, `_` or `.`).
fn number_at(text: &str, start: usize) -> Option<(usize, usize, bool)> {
    let b = text.as_bytes();
    if !b[start].is_ascii_digit()
        || (start > 0
            && (b[start - 1].is_ascii_alphanumeric() || matches!(b[start - 1], b'_' | b'.')))
    {
        return None;
    }
    let digits = |mut i: usize| {
        while i < b.len() && b[i].is_ascii_digit() {
            i += 1;
        }
        i
    };
    let mut end = digits(start);
    let mut real = false;
    if end + 1 < b.len() && b[end] == b'.' && b[end + 1].is_ascii_digit() {
        end = digits(end + 1);
        real = true;
    }
    let mantissa = &text[start..end];
    if end < b.len() && matches!(b[end], b'e' | b'E') {
        let mut i = end + 1;
        if i < b.len() && matches!(b[i], b'+' | b'-') {
            i += 1;
        }
        if i < b.len() && b[i].is_ascii_digit() {
            end = digits(i);
            real = true;
        }
    }
    // A version number (`0.24.4`) or a word (`1st`) is not a number.
    if end < b.len() && (b[end].is_ascii_alphanumeric() || b[end] == b'_')
        || (end + 1 < b.len() && b[end] == b'.' && b[end + 1].is_ascii_digit())
    {
        return None;
    }
    let significant = mantissa
        .trim_start_matches(['0', '.'])
        .chars()
        .filter(char::is_ascii_digit)
        .count();
    Some((end, significant, real))
}

/// `text` (a walk's failure, written by the walker at full precision; `walks.jsonl` keeps it
/// so) with each decimal number of more than [`REPORT_DIGITS`] significant digits rounded to
/// that many: `t = 0.35123456789` becomes `t = 0.3512`, `1.234567e-5` `1.235e-5`. Integers are
/// kept.
fn round_numbers(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut i = 0;
    while i < text.len() {
        let found = text
            .is_char_boundary(i)
            .then(|| number_at(text, i))
            .flatten();
        match found {
            Some((end, n, real)) => {
                let token = &text[i..end];
                match token.parse::<f64>() {
                    Ok(x) if real && n > REPORT_DIGITS && x.is_finite() && x != 0.0 => {
                        out.push_str(&round_to(x, token.contains(['e', 'E'])));
                    }
                    _ => out.push_str(token),
                }
                i = end;
            }
            None => {
                let c = text[i..].chars().next().expect("on a char boundary");
                out.push(c);
                i += c.len_utf8();
            }
        }
    }
    out
}

/// `x` (finite, non-zero, non-negative: the sign stays in the text) to [`REPORT_DIGITS`]
/// significant digits: in exponent form when it was written so or is below 1e-3 or from 1e6.
fn round_to(x: f64, exponent: bool) -> String {
    let magnitude = x.abs().log10().floor() as i32;
    if exponent || !(-3..6).contains(&magnitude) {
        format!("{x:.prec$e}", prec = REPORT_DIGITS - 1)
    } else {
        let decimals = (REPORT_DIGITS as i32 - 1 - magnitude).max(0) as usize;
        format!("{x:.decimals$}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rounds_long_numbers_only() {
        assert_eq!(
            round_numbers("stance foot slips at t = 0.35123456789012345"),
            "stance foot slips at t = 0.3512"
        );
        assert_eq!(
            round_numbers("residual 1.234567e-5, x -12.3456789"),
            "residual 1.235e-5, x -12.35"
        );
        assert_eq!(round_numbers("12345.678 m"), "12346 m");
        assert_eq!(round_numbers("0.000012345678 s"), "1.235e-5 s");
        for kept in [
            "step 12345678 of P01",
            "0.25 s, mu = 0.8",
            "v0.24.4",
            "2026-12-20",
            "–",
        ] {
            assert_eq!(round_numbers(kept), kept);
        }
    }
}
