//! A sweep's table (`sweep.csv`) and its figures, drawn by `biped-plot`: the trade-off
//! (`tradeoff.svg`: Table I's separation of the versions against version 3's stride-time CV,
//! one mark per point, coloured by an axis) and, for a dose–response sweep, the fall risk
//! against the magnitudes (`dose_response.md`, `dose_response.svg`).

use super::config::SweepConfig;
use super::record::PointRecord;
use biped_plot::plot::ramp;
use biped_plot::{Axis, Figure, Fill, Key, Legend, Mark, Panel, Stroke, TickFormat};
use biped_variability::Version;
use std::fmt::Write as _;

const SUBJECTS: [&str; 3] = ["slow", "average", "fast"];
const MEASURES: [&str; 9] = [
    "stride_time_cv_percent",
    "stride_time_dfa_alpha",
    "step_length_cv_percent",
    "speed_cv_percent",
    "hip_sd_deg",
    "knee_sd_deg",
    "ankle_sd_deg",
    "grf_peak_bw",
    "completed_fraction",
];

fn cell(v: Option<f64>) -> String {
    v.filter(|x| x.is_finite())
        .map_or(String::new(), |x| format!("{x}"))
}

/// One row per point: settings, design outcomes, Table I, version 3's measures.
pub fn csv(config: &SweepConfig, records: &[PointRecord]) -> String {
    let axes: Vec<&String> = config.axes.keys().collect();
    let mut s = String::from("index");
    for a in &axes {
        let _ = write!(s, ",{a}");
    }
    s.push_str(",design,design_failures");
    for sub in SUBJECTS {
        let _ = write!(
            s,
            ",{sub}_fit_rms_deg,{sub}_restricted_eigenvalue,{sub}_periodic_grf_peak_bw"
        );
    }
    s.push_str(",completion_v1,completion_v2,completion_v3,separation");
    for v in 1..=3 {
        for sub in SUBJECTS {
            let _ = write!(
                s,
                ",v{v}_{sub}_completed,v{v}_{sub}_fall_probability_per_step"
            );
        }
    }
    for sub in SUBJECTS {
        for m in MEASURES {
            let _ = write!(s, ",v3_{sub}_{m}");
        }
    }
    // The paper objective's measures (sweep/paper.rs), the same names at every point.
    let paper: Vec<&String> = records
        .iter()
        .find(|r| !r.paper.is_empty())
        .map(|r| r.paper.keys().collect())
        .unwrap_or_default();
    for m in &paper {
        let _ = write!(s, ",paper_{m}");
    }
    s.push('\n');
    for r in records {
        let _ = write!(s, "{}", r.index);
        for a in &axes {
            let _ = write!(s, ",{}", cell(r.values.get(*a).copied()));
        }
        let failures = r.designs.iter().filter(|d| d.failure.is_some()).count();
        let _ = write!(s, ",{},{failures}", r.design);
        for sub in SUBJECTS {
            let d = r.designs.iter().find(|d| d.subject.name() == sub);
            let _ = write!(
                s,
                ",{},{},{}",
                cell(d.and_then(|d| d.fit_rms_deg)),
                cell(d.and_then(|d| d.restricted_eigenvalue)),
                cell(d.and_then(|d| d.grf_peak_bw))
            );
        }
        for v in Version::VARIABILITY {
            let _ = write!(s, ",{}", cell(r.completion.get(&v).copied()));
        }
        let _ = write!(s, ",{}", cell(r.separation));
        for v in Version::VARIABILITY {
            for sub in SUBJECTS {
                let c = r
                    .cells
                    .iter()
                    .find(|c| c.version == v && c.subject.name() == sub);
                let _ = write!(
                    s,
                    ",{},{}",
                    c.map_or(String::new(), |c| c.completed.to_string()),
                    cell(c.map(|c| c.fall_probability_per_step))
                );
            }
        }
        for sub in SUBJECTS {
            let h = r.human.iter().find(|h| h.subject.name() == sub);
            for m in MEASURES {
                let _ = write!(
                    s,
                    ",{}",
                    cell(h.and_then(|h| h.measures.get(m).copied().flatten()))
                );
            }
        }
        for m in &paper {
            let _ = write!(s, ",{}", cell(r.paper.get(*m).copied().flatten()));
        }
        s.push('\n');
    }
    s
}

/// Version 3's stride-time CV of a point, the mean over the subjects measured.
pub fn mean_stride_cv(r: &PointRecord) -> Option<f64> {
    let v: Vec<f64> = r
        .human
        .iter()
        .filter_map(|h| h.measures.get("stride_time_cv_percent").copied().flatten())
        .collect();
    (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64)
}

/// The trade-off figure.
pub fn tradeoff_svg(config: &SweepConfig, records: &[PointRecord]) -> String {
    tradeoff_figure(config, records).to_svg()
}

/// The trade-off figure: Table I's separation against version 3's stride-time CV, a mark per
/// point coloured by the colour axis (hollow when a subject fell in a long walk), the adults'
/// CV range shaded and the paper's pattern (separation > 0) above the dashed line.
pub fn tradeoff_figure(config: &SweepConfig, records: &[PointRecord]) -> Figure {
    let (w, h) = (720.0, 440.0);
    let (ml, mr, mt, mb) = (70.0, 230.0, 40.0, 60.0);
    let (pw, ph) = (w - ml - mr, h - mt - mb);
    let colour_axis = config
        .colour_by
        .clone()
        .or_else(|| config.axes.keys().next().cloned())
        .unwrap_or_default();
    // (CV, separation, colour value, every subject walked all its strides)
    let pts: Vec<(f64, f64, Option<f64>, bool)> = records
        .iter()
        .filter_map(|r| {
            // Every long walk of every subject (the smallest completed fraction, `long_walks`).
            let all = r.human.len() == 3
                && r.human.iter().all(|h| {
                    h.falls.is_none()
                        && h.measures.get("completed_fraction").copied().flatten() == Some(1.0)
                });
            Some((
                mean_stride_cv(r)?,
                r.separation?,
                r.values.get(&colour_axis).copied(),
                all,
            ))
        })
        .collect();
    let xmax = pts.iter().map(|p| p.0).fold(4.0_f64, f64::max) * 1.1;
    let ymin = pts.iter().map(|p| p.1).fold(-0.1_f64, f64::min).max(-1.0);
    let ymax = 0.5;
    let cvals: Vec<f64> = pts.iter().filter_map(|p| p.2).collect();
    let (cmin, cmax) = cvals
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(*v), b.max(*v))
        });
    let colour = |v: Option<f64>| -> String {
        let Some(v) = v else { return "#888".into() };
        // Blue (low) to red (high).
        ramp(if cmax > cmin {
            (v - cmin) / (cmax - cmin)
        } else {
            0.5
        })
    };
    let step = if xmax > 20.0 {
        5.0
    } else if xmax > 8.0 {
        2.0
    } else {
        1.0
    };
    let mut panel = Panel::new(
        ml,
        mt,
        pw,
        ph,
        Axis::linear(
            "version 3 stride-time CV [%] (mean of the subjects; green: adults)",
            0.0,
            xmax,
        )
        .ticks_every(step)
        .format(TickFormat::Decimals(0))
        .clamped()
        .label_offset(40.0),
        Axis::linear("Table I separation min(c2-c1, c3-c2)", ymin, ymax)
            .ticks_at([-1.0, -0.75, -0.5, -0.25, 0.0, 0.25, 0.5])
            .clamped()
            .label_offset(54.0),
    );
    // The adult stride-time CV range (fixtures/adult_reference.toml) and the paper's pattern
    // (separation > 0).
    let adult = crate::adult::AdultReference::bundled()
        .measure("stride_time_cv_percent")
        .expect("the adult reference has the stride-time CV");
    let (adult_low, adult_high) = (adult.low.unwrap_or(0.0), adult.high.unwrap_or(0.0));
    panel.x_span(adult_low, adult_high, Fill::new("#2ca02c", 0.12));
    panel.hline(0.0, Stroke::new("#999", 1.0).dashed("4 3"));
    panel.marks(pts.iter().map(|&(x, y, c, all)| {
        let (fill, outline) = if all {
            (colour(c), "#333".to_string())
        } else {
            ("white".to_string(), colour(c))
        };
        Mark {
            x,
            y,
            radius: 5.0,
            fill,
            outline: Some(Stroke::new(outline, 1.5)),
        }
    }));
    let mut figure = Figure::new(w, h);
    figure.panel(panel);
    figure.title(
        ml,
        24.0,
        format!(
            "Sweep: human-likeness against the paper's pattern ({} points)",
            records.len()
        ),
    );
    // Legend of the colour axis.
    let mut legend = Legend::new(ml + pw + 20.0, mt);
    legend.entry(Key::None, "colour:");
    legend.entry_sized(Key::None, colour_axis.clone(), 10.0);
    if cmin.is_finite() {
        for v in [cmin, 0.5 * (cmin + cmax), cmax] {
            legend.entry(
                Key::Mark {
                    fill: colour(Some(v)),
                    outline: None,
                },
                format!("{v:.3}"),
            );
        }
    }
    legend.entry_sized(
        Key::Mark {
            fill: "white".into(),
            outline: Some(Stroke::new("#333", 1.5)),
        },
        "a subject fell in a\nlong walk (CV of the rest)",
        10.0,
    );
    figure.legend(legend);
    figure
}

/// The dose–response axis: a sweep whose only axis is the common magnitude multiplier gets a
/// table and figure of the per-step fall probability against it.
pub const DOSE_AXIS: &str = "variability.magnitude_scale";

/// Whether `config` is a dose–response sweep.
pub fn is_dose_response(config: &SweepConfig) -> bool {
    // The magnitude is the only axis that varies (others may fix a setting, such as
    // `model.double_support = [1]`).
    let fixed = |axis: &super::config::Axis| matches!(axis, super::config::Axis::List(values) if values.len() == 1);
    config.axes.get(DOSE_AXIS).is_some_and(|a| !fixed(a))
        && config
            .axes
            .iter()
            .all(|(name, axis)| name == DOSE_AXIS || fixed(axis))
}

/// The dose–response table (Markdown): per multiplier, version and subject, the per-step fall
/// probability with its 95 % interval and the walks completed.
pub fn dose_response_markdown(config: &SweepConfig, records: &[PointRecord]) -> String {
    let mut s = format!(
        "# Fall risk against variability: per-step fall probability (95 % interval), {} walks of {} steps per cell, seed {}\n\n| magnitude × | version | slow | average | fast |\n|---|---|---|---|---|\n",
        config.sims, config.steps, config.seed
    );
    for r in records {
        let x = r.values.get(DOSE_AXIS).copied().unwrap_or(f64::NAN);
        for v in Version::VARIABILITY {
            let _ = write!(s, "| {x} | {v} |");
            for sub in SUBJECTS {
                match r
                    .cells
                    .iter()
                    .find(|c| c.version == v && c.subject.name() == sub)
                {
                    Some(c) => {
                        let _ = write!(
                            s,
                            " {:.4} ({:.4}–{:.4}), {}/{} |",
                            c.fall_probability_per_step,
                            c.fall_probability_per_step_95.0,
                            c.fall_probability_per_step_95.1,
                            c.completed,
                            c.sims
                        );
                    }
                    None => s.push_str(" design failed |"),
                }
            }
            s.push('\n');
        }
    }
    s
}

/// The dose–response figure: per-step fall probability (log scale) against the multiplier, one
/// line per version and subject, with the 95 % intervals as bars.
pub fn dose_response_svg(records: &[PointRecord]) -> String {
    dose_response_figure(records).to_svg()
}

/// The dose–response figure ([`dose_response_svg`]).
pub fn dose_response_figure(records: &[PointRecord]) -> Figure {
    let (w, h) = (640.0, 420.0);
    let (ml, mr, mt, mb) = (70.0, 160.0, 40.0, 55.0);
    let (pw, ph) = (w - ml - mr, h - mt - mb);
    let xs: Vec<f64> = records
        .iter()
        .filter_map(|r| r.values.get(DOSE_AXIS).copied())
        .collect();
    let (xmin, xmax) = xs
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(*v), b.max(*v))
        });
    let (xmin, xmax) = if xmax > xmin {
        (0.0_f64.min(xmin), xmax)
    } else {
        (0.0, 2.0)
    };
    let colours = ["#d62728", "#ff7f0e", "#1f77b4"];
    let dashes = ["", "6 3", "2 2"];
    // The probability from 1e-4 to 1; zero falls are drawn at the floor.
    let mut panel = Panel::new(
        ml,
        mt,
        pw,
        ph,
        Axis::linear(
            "common multiplier of the variability magnitudes",
            xmin,
            xmax,
        )
        .ticks_at(xs.iter().copied())
        .label_offset(37.0),
        Axis::log10("per-step fall probability", 1e-4, 1.0)
            .grid()
            .label_offset(54.0),
    );
    for (vi, v) in Version::VARIABILITY.into_iter().enumerate() {
        for (si, sub) in SUBJECTS.iter().enumerate() {
            let pts: Vec<(f64, f64, (f64, f64))> = records
                .iter()
                .filter_map(|r| {
                    let c = r
                        .cells
                        .iter()
                        .find(|c| c.version == v && c.subject.name() == *sub)?;
                    Some((
                        *r.values.get(DOSE_AXIS)?,
                        c.fall_probability_per_step,
                        c.fall_probability_per_step_95,
                    ))
                })
                .collect();
            panel.line(
                pts.iter().map(|&(x, p, _)| (x, p)),
                Stroke::new(colours[vi], 1.5).dashed(dashes[si]),
            );
            panel.error_bars(
                pts.iter().map(|&(x, _, (lo, hi))| (x, lo, hi)),
                Stroke::new(colours[vi], 1.0).opacity(0.5),
            );
        }
    }
    let mut figure = Figure::new(w, h);
    figure.panel(panel);
    figure.title(
        ml,
        24.0,
        "Fall risk against joint variability (95 % intervals)",
    );
    let mut legend = Legend::new(ml + pw + 16.0, mt + 5.0);
    for (vi, v) in Version::VARIABILITY.into_iter().enumerate() {
        legend.entry(
            Key::Line(Stroke::new(colours[vi], 2.0)),
            format!("version {v}"),
        );
    }
    figure.legend(legend);
    let mut legend = Legend::new(ml + pw + 16.0, mt + 71.0);
    for (si, sub) in SUBJECTS.iter().enumerate() {
        legend.entry(
            Key::Line(Stroke::new("black", 1.0).dashed(dashes[si])),
            *sub,
        );
    }
    figure.legend(legend);
    figure
}
