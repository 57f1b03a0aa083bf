//! Fig. 2: hip, knee and ankle angles over the gait cycle (biomechanics convention), mean ± SD,
//! version-3 simulation against the human reference (paper Fig. 2, method.md §5–6).
//!
//! The SVG is written directly (a few dozen elements) so that no font or rendering library is
//! needed; the data beside it (`fig2.json`) is what it shows.

use crate::LabError;
use crate::study::StudySpec;
use biped_control::fixture::GaitFixture;
use biped_control::reference::{Joint, ReferenceSet, SpeedClass};
use biped_control::walk::StepTrajectory;
use biped_model::Subject;
use biped_variability::VariabilityModel;
use biped_variability::walk::walk_version_with;
use serde::Serialize;
use std::fmt::Write as _;

/// Points over the gait cycle (0, 2, …, 100 %), as the reference data.
pub const CYCLE_POINTS: usize = 51;

/// One joint's curves.
#[derive(Clone, Debug, Serialize)]
pub struct JointCurves {
    /// Joint name.
    pub joint: &'static str,
    /// Simulation mean \[deg\] at 0, 2, …, 100 %.
    pub sim_mean: Vec<f64>,
    /// Simulation SD \[deg\].
    pub sim_sd: Vec<f64>,
    /// Human reference mean \[deg\].
    pub human_mean: Vec<f64>,
    /// Human reference SD \[deg\].
    pub human_sd: Vec<f64>,
}

/// The data of Fig. 2.
#[derive(Clone, Debug, Serialize)]
pub struct Fig2 {
    /// Subject simulated.
    pub subject: Subject,
    /// Strides averaged.
    pub strides: usize,
    /// Hip, knee, ankle.
    pub joints: Vec<JointCurves>,
}

/// Joint angles (hip, knee, ankle) \[deg\] of the leg in stance (`stance`) or swing.
fn angles(q: &nalgebra::SVector<f64, 6>, stance: bool) -> [f64; 3] {
    let [hip, knee, ankle] = if stance {
        [q[0], -q[2], q[4]]
    } else {
        [q[0] + q[1], -q[3], q[5]]
    };
    [hip.to_degrees(), knee.to_degrees(), ankle.to_degrees()]
}

/// Compute Fig. 2 from the version-3 walks of `subject` in `spec` (same seeds and walk indices
/// as the study, so the same walks), with the reference class of matching speed.
pub fn fig2(spec: &StudySpec, subject: Subject, class: SpeedClass) -> Result<Fig2, LabError> {
    let f = GaitFixture::bundled(subject)?;
    let model = VariabilityModel::bundled(3)?;
    let walks: Vec<u64> = spec
        .walks()
        .into_iter()
        .filter(|w| w.1 == 3 && w.2 == subject)
        .map(|w| w.0)
        .collect();
    // strides[k][joint][point]
    let mut strides: Vec<[[f64; CYCLE_POINTS]; 3]> = Vec::new();
    let half = CYCLE_POINTS / 2; // 25 intervals per step
    for index in walks {
        let mut traj: Vec<StepTrajectory> = Vec::new();
        let w = walk_version_with(
            &f,
            &model,
            &spec.walk_settings(),
            spec.steps,
            spec.seed,
            index,
            Some(&mut traj),
        );
        for pair in traj.chunks_exact(2).zip(w.record.steps.chunks_exact(2)) {
            let ([stance, swing], [s0, s1]) = (pair.0, pair.1) else {
                continue;
            };
            let mut c = [[0.0; CYCLE_POINTS]; 3];
            for i in 0..CYCLE_POINTS {
                let (tr, dur, is_stance, p) = if i <= half {
                    (stance, s0.duration, true, i as f64 / half as f64)
                } else {
                    (swing, s1.duration, false, (i - half) as f64 / half as f64)
                };
                let a = angles(&tr.at(p * dur), is_stance);
                for j in 0..3 {
                    c[j][i] = a[j];
                }
            }
            strides.push(c);
        }
    }
    let reference = ReferenceSet::bundled();
    let mut joints = Vec::new();
    for (j, (name, joint)) in [
        ("hip", Joint::Hip),
        ("knee", Joint::Knee),
        ("ankle", Joint::Ankle),
    ]
    .into_iter()
    .enumerate()
    {
        let n = strides.len() as f64;
        let mean: Vec<f64> = (0..CYCLE_POINTS)
            .map(|i| strides.iter().map(|s| s[j][i]).sum::<f64>() / n.max(1.0))
            .collect();
        let sd: Vec<f64> = (0..CYCLE_POINTS)
            .map(|i| {
                let v = strides
                    .iter()
                    .map(|s| (s[j][i] - mean[i]).powi(2))
                    .sum::<f64>()
                    / (n - 1.0).max(1.0);
                v.sqrt()
            })
            .collect();
        let curve = reference.curve(class, joint);
        let (hm, hs): (Vec<f64>, Vec<f64>) =
            (0..CYCLE_POINTS).map(|i| curve.at(2.0 * i as f64)).unzip();
        joints.push(JointCurves {
            joint: name,
            sim_mean: mean,
            sim_sd: sd,
            human_mean: hm,
            human_sd: hs,
        });
    }
    Ok(Fig2 {
        subject,
        strides: strides.len(),
        joints,
    })
}

/// Fig. 2 as an SVG document: three panels, mean lines with ± SD bands.
pub fn fig2_svg(fig: &Fig2) -> String {
    let (pw, ph) = (360.0, 260.0); // panel size
    let (ml, mr, mt, mb) = (55.0, 15.0, 35.0, 45.0); // margins
    let width = 3.0 * (pw + ml + mr);
    let height = ph + mt + mb + 40.0;
    let sim_colour = "#1f77b4";
    let human_colour = "#d62728";
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" viewBox="0 0 {width} {height}" font-family="sans-serif" font-size="12">"#
    );
    let _ = writeln!(s, r#"<rect width="100%" height="100%" fill="white"/>"#);
    let titles = ["Hip flexion", "Knee flexion", "Ankle dorsiflexion"];
    for (k, jc) in fig.joints.iter().enumerate() {
        let x0 = k as f64 * (pw + ml + mr) + ml;
        let y0 = mt;
        let all = jc
            .sim_mean
            .iter()
            .zip(&jc.sim_sd)
            .chain(jc.human_mean.iter().zip(&jc.human_sd))
            .flat_map(|(m, d)| [m - d, m + d])
            .filter(|v| v.is_finite());
        let (lo, hi) = all.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
        let step = nice_step((hi - lo).max(1.0) / 5.0);
        let (lo, hi) = ((lo / step).floor() * step, (hi / step).ceil() * step);
        let px = |pct: f64| x0 + pct / 100.0 * pw;
        let py = |v: f64| y0 + ph - (v - lo) / (hi - lo) * ph;
        // Grid and ticks; the frame comes after the grid so the grid cannot hide it.
        let mut v = lo;
        while v <= hi + 1e-9 {
            let y = py(v);
            let _ = writeln!(
                s,
                r##"<line x1="{x0}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}" stroke="#ddd"/><text x="{:.1}" y="{:.1}" text-anchor="end">{v:.0}</text>"##,
                x0 + pw,
                x0 - 5.0,
                y + 4.0
            );
            v += step;
        }
        let _ = writeln!(
            s,
            r#"<rect x="{x0}" y="{y0}" width="{pw}" height="{ph}" fill="none" stroke="black"/>"#
        );
        for pct in (0..=100).step_by(20) {
            let x = px(pct as f64);
            let _ = writeln!(
                s,
                r#"<line x1="{x:.1}" y1="{:.1}" x2="{x:.1}" y2="{:.1}" stroke="black"/><text x="{x:.1}" y="{:.1}" text-anchor="middle">{pct}</text>"#,
                y0 + ph,
                y0 + ph + 5.0,
                y0 + ph + 18.0
            );
        }
        let _ = writeln!(
            s,
            r#"<text x="{:.1}" y="{:.1}" text-anchor="middle" font-size="14">{}</text>"#,
            x0 + pw / 2.0,
            y0 - 12.0,
            titles[k]
        );
        let _ = writeln!(
            s,
            r#"<text x="{:.1}" y="{:.1}" text-anchor="middle">gait cycle [%]</text>"#,
            x0 + pw / 2.0,
            y0 + ph + 35.0
        );
        let _ = writeln!(
            s,
            r#"<text x="{:.1}" y="{:.1}" text-anchor="middle" transform="rotate(-90 {:.1} {:.1})">angle [deg]</text>"#,
            x0 - 38.0,
            y0 + ph / 2.0,
            x0 - 38.0,
            y0 + ph / 2.0
        );
        for (mean, sd, colour) in [
            (&jc.human_mean, &jc.human_sd, human_colour),
            (&jc.sim_mean, &jc.sim_sd, sim_colour),
        ] {
            let pts = |sign: f64| -> Vec<String> {
                (0..CYCLE_POINTS)
                    .map(|i| {
                        format!(
                            "{:.1},{:.1}",
                            px(2.0 * i as f64),
                            py(mean[i] + sign * sd[i])
                        )
                    })
                    .collect()
            };
            let mut band = pts(1.0);
            band.extend(pts(-1.0).into_iter().rev());
            let _ = writeln!(
                s,
                r#"<polygon points="{}" fill="{colour}" fill-opacity="0.2" stroke="none"/>"#,
                band.join(" ")
            );
            let _ = writeln!(
                s,
                r#"<polyline points="{}" fill="none" stroke="{colour}" stroke-width="2"/>"#,
                pts(0.0).join(" ")
            );
        }
    }
    // Legend.
    let ly = height - 14.0;
    let _ = writeln!(
        s,
        r#"<rect x="{ml}" y="{:.1}" width="24" height="10" fill="{sim_colour}" fill-opacity="0.4"/><text x="{:.1}" y="{ly:.1}">simulation, version 3, {} subject ({} strides): mean ± SD</text>"#,
        ly - 9.0,
        ml + 30.0,
        fig.subject.name(),
        fig.strides
    );
    let _ = writeln!(
        s,
        r#"<rect x="{:.1}" y="{:.1}" width="24" height="10" fill="{human_colour}" fill-opacity="0.4"/><text x="{:.1}" y="{ly:.1}">human reference (Schwartz et al. 2008, Free): mean ± between-subject SD</text>"#,
        ml + 520.0,
        ly - 9.0,
        ml + 550.0
    );
    s.push_str("</svg>\n");
    s
}

/// A round tick spacing near `raw` (1, 2 or 5 × 10ᵏ).
fn nice_step(raw: f64) -> f64 {
    let e = 10f64.powf(raw.log10().floor());
    let m = raw / e;
    let nice = if m < 1.5 {
        1.0
    } else if m < 3.5 {
        2.0
    } else if m < 7.5 {
        5.0
    } else {
        10.0
    };
    nice * e
}

/// Rasterise an SVG document to PNG bytes at `scale` (text with the system's fonts; where none
/// are installed, the labels are simply missing from the PNG — the SVG stays complete).
pub fn svg_to_png(svg: &str, scale: f32) -> Result<Vec<u8>, LabError> {
    let mut options = resvg::usvg::Options::default();
    let db = options.fontdb_mut();
    db.load_system_fonts();
    // fontdb's generic `sans-serif` is Arial; use a sans-serif face that is installed.
    for family in ["DejaVu Sans", "Liberation Sans", "Noto Sans", "FreeSans"] {
        let query = resvg::usvg::fontdb::Query {
            families: &[resvg::usvg::fontdb::Family::Name(family)],
            ..Default::default()
        };
        if db.query(&query).is_some() {
            db.set_sans_serif_family(family);
            break;
        }
    }
    let tree = resvg::usvg::Tree::from_str(svg, &options)
        .map_err(|e| LabError::Usage(format!("figure SVG does not parse: {e}")))?;
    let size = tree
        .size()
        .to_int_size()
        .scale_by(scale)
        .ok_or_else(|| LabError::Usage("figure too large".into()))?;
    let mut pixmap = resvg::tiny_skia::Pixmap::new(size.width(), size.height())
        .ok_or_else(|| LabError::Usage("figure has no area".into()))?;
    resvg::render(
        &tree,
        resvg::tiny_skia::Transform::from_scale(scale, scale),
        &mut pixmap.as_mut(),
    );
    pixmap
        .encode_png()
        .map_err(|e| LabError::Usage(format!("PNG encoding: {e}")))
}
