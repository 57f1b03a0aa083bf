//! A sweep's table (`sweep.csv`) and its trade-off figure (`tradeoff.svg`): Table I's separation
//! of the versions against version 3's stride-time CV, one mark per point, coloured by an axis.

use super::config::SweepConfig;
use super::run::PointRecord;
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
    v.filter(|x| x.is_finite()).map_or(String::new(), |x| format!("{x}"))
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
        let _ = write!(s, ",{sub}_fit_rms_deg,{sub}_restricted_eigenvalue,{sub}_periodic_grf_peak_bw");
    }
    s.push_str(",completion_v1,completion_v2,completion_v3,separation");
    for v in 1..=3 {
        for sub in SUBJECTS {
            let _ = write!(s, ",v{v}_{sub}_completed,v{v}_{sub}_fall_probability_per_step");
        }
    }
    for sub in SUBJECTS {
        for m in MEASURES {
            let _ = write!(s, ",v3_{sub}_{m}");
        }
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
        for v in 1..=3u8 {
            let _ = write!(s, ",{}", cell(r.completion.get(&v).copied()));
        }
        let _ = write!(s, ",{}", cell(r.separation));
        for v in 1..=3u8 {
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
                let _ = write!(s, ",{}", cell(h.and_then(|h| h.measures.get(m).copied().flatten())));
            }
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
    let (ml, mr, mt, mb) = (70.0, 150.0, 40.0, 60.0);
    let (pw, ph) = (w - ml - mr, h - mt - mb);
    let colour_axis = config
        .colour_by
        .clone()
        .or_else(|| config.axes.keys().next().cloned())
        .unwrap_or_default();
    let pts: Vec<(f64, f64, Option<f64>)> = records
        .iter()
        .filter_map(|r| Some((mean_stride_cv(r)?, r.separation?, r.values.get(&colour_axis).copied())))
        .collect();
    let xmax = pts.iter().map(|p| p.0).fold(4.0_f64, f64::max) * 1.1;
    let (ymin, ymax) = (-1.0, 0.5);
    let cvals: Vec<f64> = pts.iter().filter_map(|p| p.2).collect();
    let (cmin, cmax) = cvals
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(*v), b.max(*v)));
    let colour = |v: Option<f64>| -> String {
        let Some(v) = v else { return "#888".into() };
        let t = if cmax > cmin { (v - cmin) / (cmax - cmin) } else { 0.5 };
        // Blue (low) to red (high).
        let (r, g, b) = (30.0 + 200.0 * t, 80.0 + 40.0 * (1.0 - (2.0 * t - 1.0).abs()), 220.0 - 190.0 * t);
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
    // The adult stride-time CV range and the paper's pattern (separation > 0).
    let _ = writeln!(
        s,
        r##"<rect x="{:.1}" y="{mt}" width="{:.1}" height="{ph}" fill="#2ca02c" fill-opacity="0.12"/>"##,
        px(0.99),
        px(2.61) - px(0.99)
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
    let step = if xmax > 20.0 { 5.0 } else if xmax > 8.0 { 2.0 } else { 1.0 };
    while x <= xmax {
        let _ = writeln!(
            s,
            r#"<text x="{:.1}" y="{:.1}" text-anchor="middle">{x:.0}</text>"#,
            px(x),
            mt + ph + 16.0
        );
        x += step;
    }
    for y in [-1.0, -0.5, 0.0, 0.25, 0.5] {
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
    for (x, y, c) in &pts {
        let _ = writeln!(
            s,
            r##"<circle cx="{:.1}" cy="{:.1}" r="5" fill="{}" stroke="#333" stroke-width="0.5"/>"##,
            px(x.min(xmax)),
            py(y.clamp(ymin, ymax)),
            colour(*c)
        );
    }
    // Legend of the colour axis.
    let lx = ml + pw + 20.0;
    let _ = writeln!(s, r#"<text x="{lx}" y="{:.1}">colour:</text>"#, mt + 10.0);
    let _ = writeln!(s, r#"<text x="{lx}" y="{:.1}" font-size="10">{colour_axis}</text>"#, mt + 26.0);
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
