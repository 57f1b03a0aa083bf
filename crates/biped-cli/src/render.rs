//! The text form of every command's report, one renderer per command (`--json` prints the
//! report itself). Each returns the whole text; `main.rs` prints it.

use biped_control::hzd::three_link::ThreeLinkResult;
use biped_lab::dfa::DfaReport;
use biped_lab::eom::EomReport;
use biped_lab::gait::{GaitReport, VariableWalkReport, WalkReport};
use biped_lab::human_likeness::{HumanLikeness, measures_markdown};
use biped_lab::impact::ImpactReport;
use biped_lab::passive::PassiveReport;
use biped_lab::study::{StudySpec, Table1Row, table1_markdown};
use biped_lab::sweep::calibrate::Calibration;
use biped_lab::sweep::objective::{ObjectiveName, PaperObjective};
use biped_lab::variability::{CalibrationReport, TuningReport};
use biped_variability::Version;
use serde::Serialize;
use std::fmt::Write as _;

/// `biped table1` and `biped merge` of a study: Table I.
pub(crate) fn table1(rows: &[Table1Row], spec: &StudySpec) -> String {
    table1_markdown(rows, spec)
}

/// `biped impact`: the post-impact state, the impulse and the energy lost.
pub(crate) fn impact(r: &ImpactReport) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "model {}", r.model);
    let _ = writeln!(s, "q+   {:?}\ndq+  {:?}", r.q_plus, r.dq_plus);
    let _ = writeln!(
        s,
        "impulse: tangential {:.6} N s, normal {:.6} N s",
        r.impulse.tangential, r.impulse.normal
    );
    let _ = writeln!(s, "energy lost {:.9} J", r.energy_loss);
    match &r.invalid_because {
        None => s.push_str("physical impact\n"),
        Some(why) => {
            let _ = writeln!(s, "not physical: {why}");
        }
    }
    s
}

/// `biped passive`: the fixed point, the gait and its eigenvalues.
pub(crate) fn passive(r: &PassiveReport) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "{} on slope {} rad", r.model, r.slope);
    let _ = writeln!(
        s,
        "fixed point q+ {:?} dq+ {:?}",
        r.fixed_point.q, r.fixed_point.dq
    );
    let _ = writeln!(
        s,
        "step period {:.6} s, step length {:.6} m, speed {:.6} m/s",
        r.step_period, r.step_length, r.speed
    );
    let _ = writeln!(s, "energy lost at impact {:.9} J", r.energy_lost_at_impact);
    for e in &r.eigenvalues {
        let _ = writeln!(
            s,
            "eigenvalue {:+.6} {:+.6}i  |{:.6}|",
            e.re,
            e.im,
            e.modulus()
        );
    }
    let _ = writeln!(s, "{}", if r.stable { "stable" } else { "unstable" });
    s
}

/// `biped gait show`: the gait against its targets, its robustness and eigenvalues.
/// `biped gait show --foot heel-toe`.
pub(crate) fn gait_show_heel_toe(r: &biped_lab::gait::HeelToeGaitReport) -> String {
    let t = &r.stats;
    let pct = |p: Option<f64>| p.map_or("never".to_string(), |p| format!("{p:.0} %"));
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{} subject on the heel-to-toe foot (single support, designed now): speed {:.4} m/s (target {:.2}), stride {:.4} s (target {:.2}), step length {:.4} m",
        r.subject.name(),
        t.speed,
        t.target_speed,
        t.stride_period,
        t.target_stride_period,
        r.step_length
    );
    let _ = writeln!(
        s,
        "fit RMS: hip/knee {:.2} deg, ankles {:.2} deg; restricted eigenvalue {:.3}, largest |eigenvalue| {:.3}",
        t.fit_rms_deg, t.ankle_fit_rms_deg, t.restricted_eigenvalue, t.spectral_radius
    );
    let _ = writeln!(
        s,
        "stance foot flat from {}, heel-off {}, toe-off {:.0} %; stance ankle {:.1} deg at {:.0} % to {:.1} deg at {:.0} %, positive work {:.3} J/kg",
        pct(t.flat_from_percent),
        pct(t.heel_off_percent),
        t.toe_off_percent,
        t.ankle_peak_plantarflexion_deg,
        t.ankle_peak_plantarflexion_percent,
        t.ankle_peak_dorsiflexion_deg,
        t.ankle_peak_dorsiflexion_percent,
        t.ankle_positive_work_j_per_kg
    );
    if let Some(ratio) = t.early_touchdown_energy_ratio {
        let _ = writeln!(
            s,
            "a touchdown at s = 0.95 starts the next step with {:.1} % of the periodic kinetic energy",
            100.0 * ratio
        );
    }
    s
}

pub(crate) fn gait_show(r: &GaitReport) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{} subject: speed {:.4} m/s (target {:.2}), stride {:.4} s (target {:.2}), step length {:.4} m",
        r.subject.name(),
        r.speed,
        r.target_speed,
        r.stride_period,
        r.target_stride_period,
        r.step_length
    );
    let _ = writeln!(
        s,
        "hip/knee fit RMS {:.2} deg; restricted eigenvalue {:.4}",
        r.fit_errors.hip_knee_rms_deg, r.restricted_eigenvalue
    );
    match r.late_touchdown_normal {
        Some(n) => {
            let _ = writeln!(
                s,
                "normal force after a touchdown {:.0} % late in phase: {n:.3} body weights",
                100.0 * r.late_touchdown_shift
            );
        }
        None => s.push_str("no valid step start after a late touchdown\n"),
    }
    if let Some(w) = r.push_off_work_j_per_kg {
        let _ = writeln!(
            s,
            "push-off: stance-ankle positive work over the last fifth of the step {w:.4} J/kg"
        );
    }
    if let Some(m) = r.energy_margin {
        let _ = writeln!(
            s,
            "energy margin {m:.3}: the periodic step keeps {:.1} % of its starting zero-dynamics kinetic energy over the barrier",
            100.0 * m
        );
    }
    for e in &r.eigenvalues {
        let _ = writeln!(
            s,
            "eigenvalue {:+.6} {:+.6}i  |{:.6}|",
            e.re,
            e.im,
            e.modulus()
        );
    }
    s
}

/// `biped example three-link`: the orbit after `steps` transient steps.
pub(crate) fn three_link(r: &ThreeLinkResult, steps: usize) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "three-link walker (Westervelt et al. 2007), periodic orbit after {steps} steps"
    );
    let _ = writeln!(
        s,
        "pre-impact q {:?}\n           dq {:?}",
        r.pre_impact.q, r.pre_impact.dq
    );
    let _ = writeln!(
        s,
        "step period {:.6} s, speed {:.6} m/s",
        r.step_period, r.speed
    );
    for e in &r.eigenvalues {
        let _ = writeln!(s, "eigenvalue {:+.6e} {:+.6e}i", e.re, e.im);
    }
    s
}

/// What `biped walk` walked: the periodic gait, or a version with variability (its JSON is
/// the report itself).
#[derive(Serialize)]
#[serde(untagged)]
pub(crate) enum Walked {
    /// `--version periodic`.
    Periodic(WalkReport),
    /// `--version 1|2|3`.
    Variable(VariableWalkReport),
}

/// `biped walk`: a line per step, and the outcome.
pub(crate) fn walk(w: &Walked) -> String {
    let mut s = String::new();
    match w {
        Walked::Periodic(r) => {
            for (i, st) in r.walk.steps.iter().enumerate() {
                let _ = writeln!(
                    s,
                    "step {i:>4}: duration {:.5} s, length {:.5} m, speed {:.5} m/s",
                    st.duration, st.length, st.speed
                );
            }
            let _ = writeln!(s, "outcome: {:?}", r.walk.outcome);
        }
        Walked::Variable(r) => {
            for (i, st) in r.steps.iter().enumerate() {
                let _ = writeln!(
                    s,
                    "step {i:>4}: duration {:.5} s, length {:.5} m, speed {:.5} m/s, s+ {:+.4}, s- {:.4}, max |coef| {:.4} rad",
                    st.duration, st.length, st.speed, st.s_plus, st.s_minus, st.max_magnitude
                );
            }
            let _ = writeln!(s, "outcome: {:?}", r.outcome);
        }
    }
    s
}

/// `biped eom`: D, C, G and the energies as a readable table.
pub(crate) fn eom(r: &EomReport) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "model {}  coordinates {}",
        r.model,
        r.coordinates.join(", ")
    );
    let fmt_row = |v: &[f64]| {
        v.iter()
            .map(|x| format!("{x:>12.6}"))
            .collect::<Vec<_>>()
            .join(" ")
    };
    let _ = writeln!(s, "q      {}", fmt_row(&r.q));
    let _ = writeln!(s, "dq     {}", fmt_row(&r.dq));
    let _ = writeln!(s, "\nmass matrix D(q)");
    for row in &r.mass_matrix {
        let _ = writeln!(s, "       {}", fmt_row(row));
    }
    let _ = writeln!(s, "\nCoriolis matrix C(q, dq)");
    for row in &r.coriolis {
        let _ = writeln!(s, "       {}", fmt_row(row));
    }
    let _ = writeln!(s, "\ngravity G(q)\n       {}", fmt_row(&r.gravity));
    if let Some(a) = &r.passive_acceleration {
        let _ = writeln!(s, "\npassive acceleration (u = 0)\n       {}", fmt_row(a));
    }
    let _ = writeln!(
        s,
        "\nkinetic energy {:.9} J   potential energy {:.9} J   hip ({:.6}, {:.6}) m",
        r.kinetic_energy, r.potential_energy, r.hip[0], r.hip[1]
    );
    s
}

/// `biped dfa`: the recording's stride statistics and DFA alpha.
pub(crate) fn dfa(r: &DfaReport) -> String {
    // A recording's strides are intervals in s; a walk's series is named with its unit.
    let (what, unit) = match r.series {
        None => (String::new(), "s"),
        Some(s) => (format!(" {}", s.name()), s.unit()),
    };
    format!(
        "{}{what}: N {} strides, mean {:.4} {unit}, SD {:.4} {unit}, CV {:.2} %, lag-1 autocorrelation {:.3}\nDFA alpha {:.3} (boxes {}..{}, {} sizes)\n",
        r.file,
        r.intervals.n,
        r.intervals.mean,
        r.intervals.sd,
        r.intervals.cv_percent,
        r.lag1,
        r.dfa.alpha,
        r.dfa.box_sizes.first().copied().unwrap_or(0),
        r.dfa.box_sizes.last().copied().unwrap_or(0),
        r.dfa.box_sizes.len()
    )
}

/// `biped human-likeness`: the walk and its measures beside the adult reference.
pub(crate) fn human_likeness(r: &HumanLikeness) -> String {
    let mut s = format!(
        "Human-likeness: {} subject, version {}, seed {}, simulation {}{}: {} of {} steps ({} warm-up), {} strides measured\n\n",
        r.spec.subject.name(),
        r.version,
        r.spec.seed,
        r.spec.sim,
        if r.spec.preset.is_default() {
            String::new()
        } else {
            format!(", preset {}", r.spec.preset)
        },
        r.steps_completed,
        r.steps_requested,
        r.warm_up_steps,
        r.strides_measured
    );
    s.push_str(&measures_markdown(&r.measures));
    for n in &r.notes {
        let _ = writeln!(s, "\nnote: {n}");
    }
    s
}

/// `biped variability calibrate`: the kinematic SDs as a Markdown table.
pub(crate) fn variability_calibration(r: &CalibrationReport) -> String {
    let mut out = format!(
        "Kinematic stride-to-stride SD (mean over the gait cycle), {:?} subject{}, {} strides, seed {}\n\n\
         | version | hip [deg] | knee [deg] | ankle [deg] |\n|---|---|---|---|\n",
        r.subject,
        if r.double_support {
            " (the two-domain gait's single support)"
        } else {
            ""
        },
        r.strides,
        r.seed
    );
    for (v, sds) in &r.versions {
        let cells: Vec<String> = sds
            .iter()
            .map(|j| format!("{:.2}", j.mean_sd_deg))
            .collect();
        out += &format!("| {v} | {} |\n", cells.join(" | "));
    }
    if let Some((_, sds)) = r.versions.first() {
        let ranges: Vec<String> = sds
            .iter()
            .map(|j| format!("{}–{}", j.human_range_deg.0, j.human_range_deg.1))
            .collect();
        out += &format!("| human | {} |\n", ranges.join(" | "));
    }
    let t = r.target_sd_deg;
    let e = biped_variability::calibrate::MAGNITUDE_EMPHASIS;
    out += &format!(
        "\nTargets {:.2} / {:.2} / {:.2} deg for version 1 with its magnitudes divided by the emphasis \
         (hip {:.2}, knees {:.2}, ankles {:.2}: the shipped magnitudes are the calibrated ones times it). \
         Multipliers of the magnitudes that reach them: hip {:.3}, knees {:.3}, ankles {:.3} \
         (1.000: the shipped calibration holds).\n",
        t[0], t[1], t[2], e[0], e[1], e[2], r.multipliers[0], r.multipliers[1], r.multipliers[2]
    );
    out
}

/// `biped variability tune`: the λ sweep as a Markdown table, and its choice.
pub(crate) fn variability_tuning(r: &TuningReport) -> String {
    let mut out = format!(
        "λ sweep (version 2, the same λ on every joint), {:?} subject{}, {} walks x {} steps, seed {}\n\
         Criterion: at most {:.0} % of magnitude coefficients at their range limit; among those, \
         the largest RMS coefficient.\n\n\
         | λ_P | λ_V | at range limit | RMS coefficient [deg] | completed | steps | admissible |\n\
         |---|---|---|---|---|---|---|\n",
        r.subject,
        if r.double_support {
            " (two-domain gait)"
        } else {
            ""
        },
        r.sims,
        r.steps,
        r.seed,
        100.0 * biped_variability::tuning::MAX_AT_LIMIT_FRACTION
    );
    for t in &r.trials {
        out += &format!(
            "| {} | {} | {:.2} % | {:.3} | {}/{} | {} | {} |\n",
            t.lambda_p,
            t.lambda_v,
            100.0 * t.at_limit_fraction,
            t.rms_coefficient_deg,
            t.completed,
            t.walks,
            t.steps,
            if t.admissible() { "yes" } else { "no" }
        );
    }
    match &r.chosen {
        Some(t) => out += &format!("\nChosen: λ_P = {}, λ_V = {}\n", t.lambda_p, t.lambda_v),
        None => out += "\nNo pair of the grid is admissible.\n",
    }
    out
}

/// `biped calibrate`: the ranking, then the choice with its settings and Table I.
pub(crate) fn calibrate(c: &Calibration) -> String {
    if c.objective == ObjectiveName::Paper {
        return calibrate_paper(c);
    }
    let mut s = String::from(
        "Calibration objective: fixtures/calibration_objective.toml (adult data only; Table I is not in it)\nrank | point | hard missed | criteria missed | shortfall\n",
    );
    for (k, sc) in c.ranking.iter().take(10).enumerate() {
        let _ = writeln!(
            s,
            "{:>4} | {:>5} | {:>11} | {:>15} | {:.3}",
            k + 1,
            sc.index,
            sc.hard_missed,
            sc.missed,
            sc.shortfall
        );
    }
    let r = &c.chosen;
    let _ = writeln!(s, "\nchosen: point {}", r.index);
    for (k, v) in &r.values {
        let _ = writeln!(s, "  {k} = {v}");
    }
    if let Some(best) = c.ranking.first() {
        let missed: Vec<String> = best
            .details
            .iter()
            .filter(|d| !d.3)
            .map(|d| {
                format!(
                    "{} {} = {}",
                    d.0,
                    d.1,
                    d.2.map_or("none".into(), |v| format!("{v:.4}"))
                )
            })
            .collect();
        let _ = writeln!(
            s,
            "  criteria missed: {}",
            if missed.is_empty() {
                "none".into()
            } else {
                missed.join("; ")
            }
        );
    }
    let _ = writeln!(
        s,
        "  Table I as it falls (completed, pooled over the subjects): version 1 {:.2}, version 2 {:.2}, version 3 {:.2}; separation {}",
        r.completion.get(&Version::V1).copied().unwrap_or(f64::NAN),
        r.completion.get(&Version::V2).copied().unwrap_or(f64::NAN),
        r.completion.get(&Version::V3).copied().unwrap_or(f64::NAN),
        r.separation.map_or("–".into(), |x| format!("{x:.2}"))
    );
    s
}

/// The paper ranking as text: the best points, then the choice with every statement's measure.
fn calibrate_paper(c: &Calibration) -> String {
    let mut s = String::from(
        "Paper objective: fixtures/paper_objective.toml (the paper's statements; ties by the adult objective)\nrank | point | paper missed | adult hard missed | adult missed | adult shortfall | paper shortfall\n",
    );
    for (k, sc) in c.paper_ranking.iter().take(10).enumerate() {
        let _ = writeln!(
            s,
            "{:>4} | {:>5} | {:>12} | {:>17} | {:>12} | {:>15.3} | {:.3}",
            k + 1,
            sc.index,
            sc.missed,
            sc.adult.hard_missed,
            sc.adult.missed,
            sc.adult.shortfall,
            sc.shortfall
        );
    }
    let r = &c.chosen;
    let _ = writeln!(s, "\nchosen: point {}", r.index);
    for (k, v) in &r.values {
        let _ = writeln!(s, "  {k} = {v}");
    }
    if let Some(best) = c.paper_ranking.first() {
        let o = PaperObjective::bundled();
        for ((measure, value, met), crit) in best.details.iter().zip(&o.criterion) {
            let _ = writeln!(
                s,
                "  {} {measure} = {} (wanted {} to {})",
                if *met { "met   " } else { "MISSED" },
                value.map_or("none".into(), |v| format!("{v:.4}")),
                crit.low,
                crit.high
            );
        }
    }
    s
}

/// `biped gait show --double-support`.
pub(crate) fn gait_show_double_support(
    f: &biped_control::human::fixture::two_domain::TwoDomainGaitFixture,
) -> String {
    let st = &f.stats;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{} subject, two-domain gait ({}): speed {:.4} m/s (target {:.2}), stride {:.4} s (target {:.2})",
        f.subject.name(),
        f.domains.join(" then "),
        f.speed,
        f.target_speed,
        f.stride_period,
        f.target_stride_period
    );
    let _ = writeln!(
        s,
        "double support {:.1} % of the stride each ({:.4} s), toe-off at {:.1} % of the cycle",
        100.0 * st.double_support_fraction,
        f.double_support_duration,
        st.toe_off_percent
    );
    let _ = writeln!(
        s,
        "vertical ground reaction: per leg peak {:.3} BW, valley {:.3} BW; both legs peak {:.3} BW",
        st.grf_peak_per_leg_bw, st.grf_valley_per_leg_bw, st.grf_peak_total_bw
    );
    let _ = writeln!(
        s,
        "fit RMS against the adult: hip/knee {:.2} deg, ankle {:.2} deg; largest eigenvalue modulus {:.4}",
        st.fit_rms_deg, st.ankle_fit_rms_deg, f.restricted_eigenvalue
    );
    s
}

/// `biped walk --double-support`.
pub(crate) fn walk_double_support(w: &biped_lab::two_domain::TwoDomainWalkReport) -> String {
    let mut s = String::new();
    let n = w.steps.len();
    let mean = |f: fn(&biped_lab::two_domain::TwoDomainWalkStep) -> f64| {
        w.steps.iter().map(f).sum::<f64>() / n.max(1) as f64
    };
    let _ = writeln!(
        s,
        "{} subject, two-domain periodic gait: {n} of {} steps; mean step {:.4} s (periodic {:.4} s), double support {:.4} s, speed {:.4} m/s",
        w.subject.name(),
        w.steps_requested,
        mean(|x| x.duration),
        w.periodic_step,
        mean(|x| x.double_support),
        mean(|x| x.speed)
    );
    match &w.outcome {
        biped_lab::two_domain::TwoDomainWalkOutcome::Completed => s.push_str("completed\n"),
        biped_lab::two_domain::TwoDomainWalkOutcome::Fell { step, reason, .. } => {
            let _ = writeln!(s, "fell at step {step}: {reason}");
        }
    }
    s
}

/// `biped walk --prosthesis`.
pub(crate) fn prosthesis_walk(w: &biped_lab::prosthesis::ProsthesisWalkReport) -> String {
    let mut s = String::new();
    let mode = match w.execution {
        biped_prosthesis::Execution::Sampled { rate_hz, latency } => {
            format!("sampled at {rate_hz} Hz, latency {latency}")
        }
        biped_prosthesis::Execution::Continuous => "continuous".to_string(),
    };
    let _ = writeln!(
        s,
        "{} subject, version {}, prosthesis `{}` ({mode}, limits {}): {} of {} steps",
        w.subject.name(),
        w.version,
        w.controller,
        w.limits,
        w.steps.len(),
        w.steps_requested
    );
    for (i, st) in w.steps.iter().enumerate() {
        let d = &st.device;
        if d.samples == 0 {
            // Continuous mode: the device is not sampled, so there is nothing to read.
            let _ = writeln!(
                s,
                "step {i:4}: {:6} duration {:.5} s, length {:.5} m",
                d.prosthesis_role, st.duration, st.length
            );
            continue;
        }
        let _ = writeln!(
            s,
            "step {i:4}: {:6} duration {:.5} s, length {:.5} m, peak torque knee {:.1} ankle {:.1} N·m, peak speed {:.2} / {:.2} rad/s, work {:+.2} J, saturated {:.3} s",
            d.prosthesis_role,
            st.duration,
            st.length,
            d.device_peak_torque_nm[0],
            d.device_peak_torque_nm[1],
            d.device_peak_speed_rad_s[0],
            d.device_peak_speed_rad_s[1],
            d.device_net_work_j,
            d.time_saturated_s
        );
    }
    if w.rms_torque_nm.iter().any(|&x| x > 0.0) {
        let _ = writeln!(
            s,
            "RMS torque over the steps: knee {:.1}, ankle {:.1} N·m (continuous rating {} / {} N·m)",
            w.rms_torque_nm[0],
            w.rms_torque_nm[1],
            w.continuous_rating_nm[0],
            w.continuous_rating_nm[1]
        );
    }
    if let Some(si) = &w.symmetry {
        let _ = writeln!(
            s,
            "symmetry index (intact − prosthetic stance): step time {:+.2} %, step length {:+.2} %, stance time {:+.2} %",
            si.step_time, si.step_length, si.stance_time
        );
    }
    if let Some(p) = &w.grf_first_peak_bw {
        let _ = writeln!(
            s,
            "ground reaction's first peak: intact leg {:.3} BW, prosthetic leg {:.3} BW (symmetry index {:+.2} %)",
            p.intact,
            p.prosthetic,
            biped_lab::prosthesis::symmetry_index(p.intact, p.prosthetic)
        );
    }
    match &w.outcome {
        biped_control::human::walk::WalkOutcome::Completed => s.push_str("outcome: Completed\n"),
        biped_control::human::walk::WalkOutcome::Fell { step, reason, .. } => {
            let _ = writeln!(s, "outcome: fell at step {step}: {reason}");
        }
    }
    s
}

/// `biped eom --double-support`.
pub(crate) fn eom_double_support(r: &biped_lab::two_domain::DoubleSupportEom) -> String {
    let v = |x: &[f64]| {
        x.iter()
            .map(|a| format!("{a:.6}"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    format!(
        "{} with both feet rolling, u = [{}]\nqdd = [{}]\nforce on the stance foot [tangential, normal] = [{}] N\nforce on the other foot [tangential, normal] = [{}] N\n",
        r.model,
        v(&r.u),
        v(&r.qdd),
        v(&r.force_stance),
        v(&r.force_other)
    )
}
