//! Fig. 2: hip, knee and ankle angles over the gait cycle (biomechanics convention), mean ± SD,
//! version-3 simulation against adults (paper Fig. 2; docs/human-likeness.md): one adult's mean
//! ± stride-to-stride SD (Dorschky et al. 2019, P01), so that the widths of the bands compare,
//! and Winter's normal-cadence mean as a second line.
//!
//! The figure is drawn by `biped-plot` (SVG; the program adds the PNG); the data beside it
//! (`fig2.json`) is what it shows.

use crate::LabError;
use crate::strides::stride_cycles;
use biped_control::human::gait::Gait;
use biped_control::human::walk::{StepRecord, StepTrajectory};
use biped_measures::{CYCLE_SAMPLES, WARM_UP_STEPS, cycle_variability};
use biped_model::{Model, Subject};
use biped_plot::{Axis, Figure, Fill, Key, Legend, Panel, Stroke, TickFormat};
use biped_variability::walk::{WalkSettings, WalkSpec, study_stream, walk};
use biped_variability::{Preset, Version};
use serde::Serialize;
use std::collections::BTreeMap;

/// Points over the gait cycle (0, 1, …, 100 %), as the measures.
pub const CYCLE_POINTS: usize = CYCLE_SAMPLES;

/// One joint's curves.
#[derive(Clone, Debug, Serialize)]
pub struct JointCurves {
    /// Joint name.
    pub joint: &'static str,
    /// Simulation mean \[deg\] at 0, 1, …, 100 %.
    pub sim_mean: Vec<f64>,
    /// Simulation stride-to-stride SD \[deg\].
    pub sim_sd: Vec<f64>,
    /// Adult mean (Dorschky P01) \[deg\].
    pub adult_mean: Vec<f64>,
    /// Adult stride-to-stride SD (Dorschky P01) \[deg\].
    pub adult_sd: Vec<f64>,
    /// Winter's normal-cadence mean \[deg\].
    pub winter_mean: Vec<f64>,
}

/// The data of Fig. 2.
#[derive(Clone, Debug, Serialize)]
pub struct Fig2 {
    /// Subject simulated.
    pub subject: Subject,
    /// Strides averaged (each walk's strides after its warm-up).
    pub strides: usize,
    /// Hip, knee, ankle.
    pub joints: Vec<JointCurves>,
}

/// The walks Fig. 2 is computed from: a study's version-3 walks of one subject.
#[derive(Clone, Debug)]
pub struct Fig2Walks {
    /// The subject.
    pub subject: Subject,
    /// The simulations (each walk's stream is `study_stream(subject, sim)`, as in the study).
    pub sims: Vec<u64>,
    /// Steps per walk.
    pub steps: usize,
    /// The study's seed.
    pub seed: u64,
    /// How the walks are simulated (contact checks, …), as in the study.
    pub settings: WalkSettings,
    /// The preset whose average gait and version-3 model the walks use, as in the study.
    pub preset: Preset,
}

/// What Fig. 2 reads of one walk: its hip, knee and ankle angles over each stride after the
/// 10-step warm-up of the human-likeness measures \[deg\]. A study's walk keeps this when it
/// records (the study writes Fig. 2), instead of its trajectories, so nothing is walked twice.
pub type WalkCycles = [Vec<[f64; CYCLE_POINTS]>; 3];

/// The stride cycles of a walk of `gait` from its completed `steps` and their `trajectories`.
pub fn walk_cycles(
    gait: &Gait,
    steps: &[StepRecord],
    trajectories: &[StepTrajectory],
) -> WalkCycles {
    let human = gait.model();
    let body_weight = human.total_mass() * human.gravity_field().norm();
    stride_cycles(steps, trajectories, WARM_UP_STEPS, body_weight).angles
}

/// Compute Fig. 2 from `walks` (the same seed and streams as the study, so the same walks):
/// every walk's strides after the 10-step warm-up of the human-likeness measures. Every walk
/// is simulated; [`fig2_with`] takes those a study has already walked.
pub fn fig2(walks: &Fig2Walks) -> Result<Fig2, LabError> {
    fig2_with(walks, &BTreeMap::new())
}

/// [`fig2`], with the cycles of the simulations in `walked` (keyed by simulation number) taken
/// from the study's own walks and only the others simulated (a resumed study's earlier walks).
pub fn fig2_with(walks: &Fig2Walks, walked: &BTreeMap<u64, &WalkCycles>) -> Result<Fig2, LabError> {
    let subject = walks.subject;
    let f = walks.preset.gait(subject)?;
    let model = walks.preset.model(Version::V3)?;
    let mut angles: WalkCycles = Default::default();
    for &sim in &walks.sims {
        let simulated;
        let cycles = match walked.get(&sim) {
            Some(c) => *c,
            None => {
                let w = walk(
                    &WalkSpec::new(&f, Some(&model), walks.steps)
                        .stream(walks.seed, study_stream(subject, sim))
                        .settings(walks.settings)
                        .recorded(),
                );
                simulated = walk_cycles(&f, &w.record.steps, &w.trajectories);
                &simulated
            }
        };
        for j in 0..3 {
            angles[j].extend_from_slice(&cycles[j]);
        }
    }
    let (dorschky, winter) = (crate::adult::dorschky_p01(), crate::adult::winter());
    let mut joints = Vec::new();
    for (j, name) in ["hip", "knee", "ankle"].into_iter().enumerate() {
        let (sim_mean, sim_sd) = match cycle_variability(&angles[j]) {
            Ok(v) => (v.mean, v.sd),
            // Fewer than two strides: no band to draw.
            Err(_) => (vec![f64::NAN; CYCLE_POINTS], vec![f64::NAN; CYCLE_POINTS]),
        };
        let (d, w) = match j {
            0 => (&dorschky.hip, &winter.hip),
            1 => (&dorschky.knee, &winter.knee),
            _ => (&dorschky.ankle, &winter.ankle),
        };
        joints.push(JointCurves {
            joint: name,
            sim_mean,
            sim_sd,
            adult_mean: d.on_cycle(false).to_vec(),
            adult_sd: d.on_cycle(true).to_vec(),
            winter_mean: w.on_cycle(false).to_vec(),
        });
    }
    Ok(Fig2 {
        subject,
        strides: angles[0].len(),
        joints,
    })
}

/// Fig. 2 as an SVG document: three panels, mean lines with ± SD bands.
pub fn fig2_svg(fig: &Fig2) -> String {
    fig2_figure(fig).to_svg()
}

/// Fig. 2 as a figure: a panel per joint, each with the adults' band and mean, Winter's mean
/// and the simulation's band and mean, and the legend below.
pub fn fig2_figure(fig: &Fig2) -> Figure {
    let (pw, ph) = (360.0, 260.0); // panel size
    let (ml, mr, mt, mb) = (55.0, 15.0, 35.0, 45.0); // margins
    let width = 3.0 * (pw + ml + mr);
    let height = ph + mt + mb + 58.0; // two legend rows
    let sim_colour = "#1f77b4";
    let human_colour = "#d62728";
    let winter_colour = "#555555";
    let mut figure = Figure::new(width, height);
    let titles = ["Hip flexion", "Knee flexion", "Ankle dorsiflexion"];
    let pct = |i: usize| 100.0 * i as f64 / (CYCLE_POINTS - 1) as f64;
    for (k, jc) in fig.joints.iter().enumerate() {
        let values = jc
            .sim_mean
            .iter()
            .zip(&jc.sim_sd)
            .chain(jc.adult_mean.iter().zip(&jc.adult_sd))
            .chain(jc.winter_mean.iter().map(|m| (m, &0.0)))
            .flat_map(|(m, d)| [m - d, m + d]);
        let mut panel = Panel::new(
            k as f64 * (pw + ml + mr) + ml,
            mt,
            pw,
            ph,
            Axis::linear("gait cycle [%]", 0.0, 100.0)
                .ticks_every(20.0)
                .format(TickFormat::Decimals(0)),
            Axis::fitted("angle [deg]", values, 1.0)
                .grid()
                .format(TickFormat::Decimals(0))
                .label_offset(38.0),
        )
        .title(titles[k]);
        for (mean, sd, colour) in [
            (&jc.adult_mean, Some(&jc.adult_sd), human_colour),
            (&jc.winter_mean, None, winter_colour),
            (&jc.sim_mean, Some(&jc.sim_sd), sim_colour),
        ] {
            if let Some(sd) = sd {
                panel.band(
                    (0..CYCLE_POINTS).map(|i| (pct(i), mean[i] - sd[i], mean[i] + sd[i])),
                    Fill::new(colour, 0.2),
                );
            }
            panel.line(
                (0..CYCLE_POINTS).map(|i| (pct(i), mean[i])),
                Stroke::new(colour, 2.0),
            );
        }
        figure.panel(panel);
    }
    let mut legend = Legend::new(ml, height - 45.0)
        .columns(2, 440.0)
        .row_height(22.0);
    legend.entry(
        Key::Patch(Fill::new(sim_colour, 0.4)),
        format!(
            "simulation, version 3, {} subject ({} strides): mean ± SD",
            fig.subject.name(),
            fig.strides
        ),
    );
    legend.entry(
        Key::Patch(Fill::new(human_colour, 0.4)),
        "adult (Dorschky et al. 2019, P01, 1.29 m/s): mean ± stride-to-stride SD",
    );
    legend.entry(
        Key::Line(Stroke::new(winter_colour, 2.0)),
        "adults (Winter 1991, normal cadence): mean",
    );
    figure.legend(legend);
    figure
}
