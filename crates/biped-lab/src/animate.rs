//! `biped animate`: a walk as an animated SVG stick figure (SMIL; any browser plays it).
//!
//! Segments: stance foot (centre of curvature → ankle), shanks, thighs, swing foot, with the
//! feet's arcs drawn as circles of the foot radius around their centres, the ground with
//! metre ticks, and a camera that follows the hip.

use crate::LabError;
use biped_control::human::gait::Gait;
use biped_control::human::walk::StepTrajectory;
use biped_model::{Human6, Model, Subject};
use biped_variability::walk::{WalkSpec, walk};
use biped_variability::{Preset, Version};
use nalgebra::{SVector, Vector2};
use std::fmt::Write as _;

/// Frames per second of the animation.
pub const FPS: f64 = 30.0;
/// Pixels per metre.
const SCALE: f64 = 220.0;

/// Record a walk's steps (the gait, model and walk settings of `preset`).
fn record(
    subject: Subject,
    version: Version,
    steps: usize,
    seed: u64,
    preset: Preset,
) -> Result<(Gait, Vec<StepTrajectory>, Vec<f64>), LabError> {
    let f = preset.gait(subject)?;
    let settings = preset.walk_settings()?;
    let model = (!version.is_periodic())
        .then(|| preset.model(version))
        .transpose()?;
    let request = match &model {
        None => WalkSpec::new(&f, None, steps).settings(settings.for_periodic_gait()),
        Some(m) => WalkSpec::new(&f, Some(m), steps)
            .stream(seed, biped_variability::walk::study_stream(subject, 0))
            .settings(settings),
    };
    let w = walk(&request.recorded());
    let advances = w
        .record
        .steps
        .iter()
        .map(|s| s.speed * s.duration)
        .collect();
    Ok((f, w.trajectories, advances))
}

/// The points of the stick figure at configuration q, shifted by `x0` along the ground.
fn figure(model: &Human6, q: &SVector<f64, 6>, x0: f64) -> [Vector2<f64>; 7] {
    let o = Vector2::new(x0, 0.0);
    model.skeleton(q).map(|p| p + o)
}

/// Animate a walk of `subject` in `preset` into an SVG document.
pub fn animate(
    subject: Subject,
    version: Version,
    steps: usize,
    seed: u64,
    preset: Preset,
) -> Result<String, LabError> {
    let (f, traj, advances) = record(subject, version, steps, seed, preset)?;
    if traj.is_empty() {
        return Err(LabError::Usage(
            "the walk fell in its first step: nothing to animate".into(),
        ));
    }
    let model = f.model();
    // Frames: every 1/FPS s through each completed step, with the contact origin advanced.
    let mut frames: Vec<[Vector2<f64>; 7]> = Vec::new();
    let mut x0 = 0.0;
    for (tr, adv) in traj.iter().zip(&advances) {
        let duration = *tr.t.last().expect("non-empty step");
        // The model frame's contact origin: the stance centre's x at the start of the step.
        let start = model.stance_base(&tr.q[0]).x;
        let mut t = 0.0;
        while t < duration {
            frames.push(figure(model, &tr.at(t), x0 - start));
            t += 1.0 / FPS;
        }
        x0 += adv;
    }
    let n = frames.len();
    // Static attributes hold the first frame, for renderers that do not animate.
    let f0 = &frames[0];
    let dur = n as f64 / FPS;
    let (w, h) = (900.0, 560.0);
    let ground_y = h - 60.0;
    let sx = |x: f64| x * SCALE;
    let sy = |y: f64| ground_y - y * SCALE;
    let series = |f: &dyn Fn(&[Vector2<f64>; 7]) -> f64| -> String {
        frames
            .iter()
            .map(|fr| format!("{:.1}", f(fr)))
            .collect::<Vec<_>>()
            .join(";")
    };
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="sans-serif" font-size="13">"#
    );
    let _ = writeln!(s, r#"<rect width="100%" height="100%" fill="white"/>"#);
    let label = if version.is_periodic() {
        "periodic gait".to_string()
    } else {
        format!("version {version}, seed {seed}")
    };
    let _ = writeln!(
        s,
        r#"<text x="12" y="22">{} subject, {label}: {} steps, {:.1} s</text>"#,
        subject.name(),
        traj.len(),
        dur
    );
    // The camera keeps the hip at a third of the width.
    let camera = frames
        .iter()
        .map(|fr| format!("{:.1} 0", w / 3.0 - sx(fr[3].x)))
        .collect::<Vec<_>>()
        .join(";");
    let _ = writeln!(
        s,
        r#"<g transform="translate({:.1} 0)"><animateTransform attributeName="transform" type="translate" values="{camera}" dur="{dur:.3}s" repeatCount="indefinite" calcMode="discrete"/>"#,
        w / 3.0 - sx(f0[3].x)
    );
    let x_end = x0 + 2.0;
    let _ = writeln!(
        s,
        r#"<line x1="-500" y1="{ground_y}" x2="{:.1}" y2="{ground_y}" stroke="black" stroke-width="2"/>"#,
        sx(x_end)
    );
    let mut m = -2;
    while (m as f64) < x_end {
        let x = sx(m as f64);
        let _ = writeln!(
            s,
            r#"<line x1="{x:.1}" y1="{ground_y}" x2="{x:.1}" y2="{:.1}" stroke="black"/><text x="{x:.1}" y="{:.1}" text-anchor="middle">{m} m</text>"#,
            ground_y + 8.0,
            ground_y + 24.0
        );
        m += 1;
    }
    let r = model.params().radius * SCALE;
    for (c, colour) in [(0usize, "#1f77b4"), (6, "#d62728")] {
        let _ = writeln!(
            s,
            r#"<circle r="{r:.1}" cx="{:.1}" cy="{:.1}" fill="none" stroke="{colour}" stroke-opacity="0.35" stroke-dasharray="4 4"><animate attributeName="cx" values="{}" dur="{dur:.3}s" repeatCount="indefinite" calcMode="discrete"/><animate attributeName="cy" values="{}" dur="{dur:.3}s" repeatCount="indefinite" calcMode="discrete"/></circle>"#,
            sx(f0[c].x),
            sy(f0[c].y),
            series(&|fr| sx(fr[c].x)),
            series(&|fr| sy(fr[c].y))
        );
    }
    // Segments: (from, to, colour): stance leg blue, swing leg red.
    let segments = [
        (0, 1, "#1f77b4"),
        (1, 2, "#1f77b4"),
        (2, 3, "#1f77b4"),
        (3, 4, "#d62728"),
        (4, 5, "#d62728"),
        (5, 6, "#d62728"),
    ];
    for (a, b, colour) in segments {
        let _ = write!(
            s,
            r#"<line x1="{:.1}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="{colour}" stroke-width="5" stroke-linecap="round">"#,
            sx(f0[a].x),
            sy(f0[a].y),
            sx(f0[b].x),
            sy(f0[b].y)
        );
        for (attr, i, y) in [
            ("x1", a, false),
            ("y1", a, true),
            ("x2", b, false),
            ("y2", b, true),
        ] {
            let values = if y {
                series(&|fr| sy(fr[i].y))
            } else {
                series(&|fr| sx(fr[i].x))
            };
            let _ = write!(
                s,
                r#"<animate attributeName="{attr}" values="{values}" dur="{dur:.3}s" repeatCount="indefinite" calcMode="discrete"/>"#
            );
        }
        s.push_str("</line>\n");
    }
    let _ = writeln!(
        s,
        r#"<circle r="9" cx="{:.1}" cy="{:.1}" fill="black"><animate attributeName="cx" values="{}" dur="{dur:.3}s" repeatCount="indefinite" calcMode="discrete"/><animate attributeName="cy" values="{}" dur="{dur:.3}s" repeatCount="indefinite" calcMode="discrete"/></circle>"#,
        sx(f0[3].x),
        sy(f0[3].y),
        series(&|fr| sx(fr[3].x)),
        series(&|fr| sy(fr[3].y))
    );
    s.push_str("</g>\n</svg>\n");
    Ok(s)
}
