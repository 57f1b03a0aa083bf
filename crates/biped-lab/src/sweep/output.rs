//! A sweep's table (`sweep.csv`) and its trade-off figure (`tradeoff.svg`): Table I's separation
//! of the versions against version 3's stride-time CV, one mark per point, coloured by an axis.

use super::config::SweepConfig;
use super::record::PointRecord;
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
    let (w, h) = (640.0, 440.0);
    let (w, ml, mr, mt, mb) = (w + 80.0, 70.0, 230.0, 40.0, 60.0);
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
        let t = if cmax > cmin {
            (v - cmin) / (cmax - cmin)
        } else {
            0.5
        };
        // Blue (low) to red (high).
        let (r, g, b) = (
            30.0 + 200.0 * t,
            80.0 + 40.0 * (1.0 - (2.0 * t - 1.0).abs()),
            220.0 - 190.0 * t,
        );
        format!("rgb({:.0},{:.0},{:.0})", r, g, b)
    };
    let px = |x: f64| ml + x / xmax * pw;
    let py = |y: f64| mt + (ymax - y) / (ymax - ymin) * ph;
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="sans-serif" font-size="12">"#
    );
    let _ = writeln!(s, r#"<rect width="100%" height="100%" fill="white"/>"#);
    // The adult stride-time CV range (fixtures/adult_reference.toml) and the paper's pattern
    // (separation > 0).
    let adult = crate::adult::AdultReference::bundled()
        .measure("stride_time_cv_percent")
        .expect("the adult reference has the stride-time CV");
    let (adult_low, adult_high) = (adult.low.unwrap_or(0.0), adult.high.unwrap_or(0.0));
    let _ = writeln!(
        s,
        r##"<rect x="{:.1}" y="{mt}" width="{:.1}" height="{ph}" fill="#2ca02c" fill-opacity="0.12"/>"##,
        px(adult_low),
        px(adult_high) - px(adult_low)
    );
    let _ = writeln!(
        s,
        r##"<line x1="{ml}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="#999" stroke-dasharray="4 3"/>"##,
        py(0.0),
        ml + pw,
        py(0.0)
    );
    let _ = writeln!(
        s,
        r#"<rect x="{ml}" y="{mt}" width="{pw}" height="{ph}" fill="none" stroke="black"/>"#
    );
    let mut x = 0.0;
    let step = if xmax > 20.0 {
        5.0
    } else if xmax > 8.0 {
        2.0
    } else {
        1.0
    };
    while x <= xmax {
        let _ = writeln!(
            s,
            r#"<text x="{:.1}" y="{:.1}" text-anchor="middle">{x:.0}</text>"#,
            px(x),
            mt + ph + 16.0
        );
        x += step;
    }
    for y in [-1.0, -0.75, -0.5, -0.25, 0.0, 0.25, 0.5]
        .into_iter()
        .filter(|y| *y >= ymin)
    {
        let _ = writeln!(
            s,
            r#"<text x="{:.1}" y="{:.1}" text-anchor="end">{y}</text>"#,
            ml - 6.0,
            py(y) + 4.0
        );
    }
    let _ = writeln!(
        s,
        r#"<text x="{:.1}" y="{:.1}" text-anchor="middle">version 3 stride-time CV [%] (mean of the subjects; green: adults)</text>"#,
        ml + pw / 2.0,
        h - 20.0
    );
    let _ = writeln!(
        s,
        r#"<text x="16" y="{:.1}" text-anchor="middle" transform="rotate(-90 16 {:.1})">Table I separation min(c2-c1, c3-c2)</text>"#,
        mt + ph / 2.0,
        mt + ph / 2.0
    );
    let _ = writeln!(
        s,
        r#"<text x="{ml}" y="24" font-size="14">Sweep: human-likeness against the paper's pattern ({} points)</text>"#,
        records.len()
    );
    for (x, y, c, all) in &pts {
        let (fill, stroke) = if *all {
            (colour(*c), "#333".to_string())
        } else {
            ("white".to_string(), colour(*c))
        };
        let _ = writeln!(
            s,
            r#"<circle cx="{:.1}" cy="{:.1}" r="5" fill="{fill}" stroke="{stroke}" stroke-width="1.5"/>"#,
            px(x.min(xmax)),
            py(y.clamp(ymin, ymax)),
        );
    }
    // Legend of the colour axis.
    let lx = ml + pw + 20.0;
    let _ = writeln!(s, r#"<text x="{lx}" y="{:.1}">colour:</text>"#, mt + 10.0);
    let _ = writeln!(
        s,
        r#"<text x="{lx}" y="{:.1}" font-size="10">{colour_axis}</text>"#,
        mt + 26.0
    );
    let _ = writeln!(
        s,
        r##"<circle cx="{:.1}" cy="{:.1}" r="5" fill="white" stroke="#333" stroke-width="1.5"/><text x="{:.1}" y="{:.1}" font-size="10">a subject fell in a</text><text x="{:.1}" y="{:.1}" font-size="10">long walk (CV of the rest)</text>"##,
        lx + 6.0,
        mt + 130.0,
        lx + 16.0,
        mt + 134.0,
        lx + 16.0,
        mt + 147.0
    );
    if cmin.is_finite() {
        for (k, v) in [cmin, 0.5 * (cmin + cmax), cmax].iter().enumerate() {
            let y = mt + 50.0 + 20.0 * k as f64;
            let _ = writeln!(
                s,
                r#"<circle cx="{:.1}" cy="{y:.1}" r="5" fill="{}"/><text x="{:.1}" y="{:.1}">{v:.3}</text>"#,
                lx + 6.0,
                colour(Some(*v)),
                lx + 16.0,
                y + 4.0
            );
        }
    }
    s.push_str("</svg>\n");
    s
}

/// The dose–response axis: a sweep whose only axis is the common magnitude multiplier gets a
/// table and figure of the per-step fall probability against it.
pub const DOSE_AXIS: &str = "variability.magnitude_scale";

/// Whether `config` is a dose–response sweep.
pub fn is_dose_response(config: &SweepConfig) -> bool {
    config.axes.len() == 1 && config.axes.contains_key(DOSE_AXIS)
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
    // log10 of the probability from 1e-4 to 1; zero falls are drawn at the floor.
    let (lmin, lmax) = (-4.0, 0.0);
    let px = |x: f64| ml + (x - xmin) / (xmax - xmin) * pw;
    let py = |p: f64| {
        let l = p.max(1e-4).log10().clamp(lmin, lmax);
        mt + (lmax - l) / (lmax - lmin) * ph
    };
    let colours = ["#d62728", "#ff7f0e", "#1f77b4"];
    let dashes = ["", "6 3", "2 2"];
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="sans-serif" font-size="12">"#
    );
    let _ = writeln!(s, r#"<rect width="100%" height="100%" fill="white"/>"#);
    let _ = writeln!(
        s,
        r#"<rect x="{ml}" y="{mt}" width="{pw}" height="{ph}" fill="none" stroke="black"/>"#
    );
    for l in [-4, -3, -2, -1, 0] {
        let y = mt + (lmax - l as f64) / (lmax - lmin) * ph;
        let _ = writeln!(
            s,
            r##"<line x1="{ml}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}" stroke="#ddd"/><text x="{:.1}" y="{:.1}" text-anchor="end">1e{l}</text>"##,
            ml + pw,
            ml - 6.0,
            y + 4.0
        );
    }
    for x in &xs {
        let _ = writeln!(
            s,
            r#"<text x="{:.1}" y="{:.1}" text-anchor="middle">{x}</text>"#,
            px(*x),
            mt + ph + 16.0
        );
    }
    let _ = writeln!(
        s,
        r#"<text x="{:.1}" y="{:.1}" text-anchor="middle">common multiplier of the variability magnitudes</text>"#,
        ml + pw / 2.0,
        h - 18.0
    );
    let _ = writeln!(
        s,
        r#"<text x="16" y="{:.1}" text-anchor="middle" transform="rotate(-90 16 {:.1})">per-step fall probability</text>"#,
        mt + ph / 2.0,
        mt + ph / 2.0
    );
    let _ = writeln!(
        s,
        r#"<text x="{ml}" y="24" font-size="14">Fall risk against joint variability (95 % intervals)</text>"#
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
            let line: Vec<String> = pts
                .iter()
                .map(|(x, p, _)| format!("{:.1},{:.1}", px(*x), py(*p)))
                .collect();
            let _ = writeln!(
                s,
                r#"<polyline points="{}" fill="none" stroke="{}" stroke-width="1.5" stroke-dasharray="{}"/>"#,
                line.join(" "),
                colours[vi],
                dashes[si]
            );
            for (x, _, (lo, hi)) in &pts {
                let _ = writeln!(
                    s,
                    r#"<line x1="{:.1}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="{}" stroke-opacity="0.5"/>"#,
                    px(*x),
                    py(*lo),
                    px(*x),
                    py(*hi),
                    colours[vi]
                );
            }
        }
    }
    let lx = ml + pw + 16.0;
    for (vi, v) in Version::VARIABILITY.into_iter().enumerate() {
        let y = mt + 14.0 + 18.0 * vi as f64;
        let _ = writeln!(
            s,
            r#"<line x1="{lx}" y1="{y}" x2="{:.1}" y2="{y}" stroke="{}" stroke-width="2"/><text x="{:.1}" y="{:.1}">version {v}</text>"#,
            lx + 24.0,
            colours[vi],
            lx + 30.0,
            y + 4.0
        );
    }
    for (si, sub) in SUBJECTS.iter().enumerate() {
        let y = mt + 80.0 + 18.0 * si as f64;
        let _ = writeln!(
            s,
            r#"<line x1="{lx}" y1="{y}" x2="{:.1}" y2="{y}" stroke="black" stroke-dasharray="{}"/><text x="{:.1}" y="{:.1}">{sub}</text>"#,
            lx + 24.0,
            dashes[si],
            lx + 30.0,
            y + 4.0
        );
    }
    s.push_str("</svg>\n");
    s
}
