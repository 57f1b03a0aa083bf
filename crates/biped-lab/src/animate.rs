//! `biped animate`: a walk as an animated SVG stick figure (SMIL; any browser plays it).
//!
//! Segments: stance foot (centre of curvature → ankle), shanks, thighs, swing foot, with the
//! feet's arcs drawn as circles of the foot radius around their centres, the ground with
//! metre ticks, and a camera that follows the hip. Written with `biped-plot`'s SVG layer.
//! The stance leg is blue and the swing leg red; with a prosthesis on one leg the legs keep
//! their colours through the steps instead, the prosthetic leg orange and the intact leg grey.

use crate::LabError;
use crate::device::DeviceOptions;
use biped_control::human::gait::Gait;
use biped_control::human::walk::StepTrajectory;
use biped_model::{HumanModel, Model, Subject};
use biped_plot::svg::{self, Document, Element};
use biped_prosthesis::LegRole;
use biped_variability::walk::{WalkSettings, WalkSpec, walk};
use biped_variability::{Preset, Version};
use nalgebra::{SVector, Vector2};

/// Frames per second of the animation.
pub const FPS: f64 = 30.0;
/// Pixels per metre.
const SCALE: f64 = 220.0;

/// What to animate: a walk of `subject` in `preset` (its gait, its model of `version` and its
/// walk settings), the draws of simulation `sim` with `seed` (as `biped walk`: a study's walk
/// with this subject, version and simulation replays with the study's seed).
#[derive(Clone, Debug, PartialEq)]
pub struct AnimationSpec {
    /// Subject.
    pub subject: Subject,
    /// The periodic gait or a variability version.
    pub version: Version,
    /// Steps walked.
    pub steps: usize,
    /// Seed of the variability draws.
    pub seed: u64,
    /// Simulation number: with the subject, the walk's random stream.
    pub sim: u64,
    /// Whether stance-foot lift-off, slipping and invalid impacts end the walk (as the
    /// preset's settings allow).
    pub contact_checks: bool,
    /// The preset.
    pub preset: Preset,
    /// A device on one leg, drawn in its own colour.
    pub prosthesis: Option<DeviceOptions>,
}

/// The prosthetic leg's colour, and the intact leg's beside it.
const PROSTHETIC: &str = "#ff7f0e";
const INTACT: &str = "#7f7f7f";
/// The stance and swing legs' colours without a device.
const STANCE: &str = "#1f77b4";
const SWING: &str = "#d62728";

/// A recorded walk: its gait, each completed step's trajectory and advance, and, with a device,
/// the prosthetic leg's role in each step.
struct Recorded {
    gait: Gait,
    trajectories: Vec<StepTrajectory>,
    advances: Vec<f64>,
    roles: Option<Vec<LegRole>>,
}

/// Record a walk's steps.
fn record(a: &AnimationSpec) -> Result<Recorded, LabError> {
    let f = a.preset.gait(a.subject)?;
    let settings = WalkSettings {
        contact_checks: a.contact_checks,
        ..a.preset.walk_settings()?
    };
    let model = (!a.version.is_periodic())
        .then(|| a.preset.model(a.version))
        .transpose()?;
    let request = match &model {
        None => WalkSpec::new(&f, None, a.steps).settings(settings.for_periodic_gait()),
        Some(m) => WalkSpec::new(&f, Some(m), a.steps)
            .stream(
                a.seed,
                biped_variability::walk::study_stream(a.subject, a.sim),
            )
            .settings(settings),
    };
    let (w, roles) = match &a.prosthesis {
        None => (walk(&request.recorded()), None),
        Some(device) => {
            let d = device.walk(&request.recorded())?;
            let roles = d
                .device_steps
                .iter()
                .map(|s| match s.prosthesis_role {
                    "stance" => LegRole::Stance,
                    _ => LegRole::Swing,
                })
                .collect();
            (d.walk, Some(roles))
        }
    };
    let advances = w
        .record
        .steps
        .iter()
        .map(|s| s.speed * s.duration)
        .collect();
    Ok(Recorded {
        gait: f,
        trajectories: w.trajectories,
        advances,
        roles,
    })
}

/// The points of the stick figure at configuration q, shifted by `x0` along the ground.
fn figure(model: &HumanModel, q: &SVector<f64, 6>, x0: f64) -> [Vector2<f64>; 7] {
    let o = Vector2::new(x0, 0.0);
    model.skeleton(q).map(|p| p + o)
}

/// Animate the walk of `spec` into an SVG document.
pub fn animate(spec: &AnimationSpec) -> Result<String, LabError> {
    let AnimationSpec {
        subject,
        version,
        seed,
        sim,
        ..
    } = *spec;
    let Recorded {
        gait: f,
        trajectories: traj,
        advances,
        roles,
    } = record(spec)?;
    if traj.is_empty() {
        return Err(LabError::Failed(
            "the walk fell in its first step: nothing to animate".into(),
        ));
    }
    let model = f.model();
    // Frames: every 1/FPS s through each completed step, with the contact origin advanced.
    let mut frames: Vec<[Vector2<f64>; 7]> = Vec::new();
    // Per frame, the stance leg's and the swing leg's colours.
    let mut colours: Vec<(&str, &str)> = Vec::new();
    let mut x0 = 0.0;
    for (k, (tr, adv)) in traj.iter().zip(&advances).enumerate() {
        let step_colours = match roles.as_ref().and_then(|r| r.get(k)) {
            None => (STANCE, SWING),
            Some(LegRole::Stance) => (PROSTHETIC, INTACT),
            Some(LegRole::Swing) => (INTACT, PROSTHETIC),
        };
        let duration = *tr.t.last().expect("non-empty step");
        // The model frame's contact origin: the stance centre's x at the start of the step.
        let start = model.stance_base(&tr.q[0]).x;
        let mut t = 0.0;
        while t < duration {
            frames.push(figure(model, &tr.at(t), x0 - start));
            colours.push(step_colours);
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
            .map(|fr| svg::num(f(fr)))
            .collect::<Vec<_>>()
            .join(";")
    };
    // One attribute through the frames, a frame each 1/FPS s, looping.
    let animate = |attribute: &'static str, values: String| {
        Element::new("animate")
            .attr("attributeName", attribute)
            .attr("values", values)
            .attr("dur", format!("{dur:.3}s"))
            .attr("repeatCount", "indefinite")
            .attr("calcMode", "discrete")
    };
    let mut doc = Document::new(w, h, 13.0);
    let label = if version.is_periodic() {
        "periodic gait".to_string()
    } else {
        format!("version {version}, seed {seed}")
    } + &if sim == 0 {
        String::new()
    } else {
        format!(", simulation {sim}")
    } + &match &spec.prosthesis {
        None => String::new(),
        Some(d) => format!(", prosthesis `{}` (orange)", d.controller),
    };
    doc.push(svg::text(
        12.0,
        22.0,
        format!(
            "{} subject, {label}: {} steps, {:.1} s",
            subject.name(),
            traj.len(),
            dur
        ),
    ));
    // The camera keeps the hip at a third of the width.
    let camera = frames
        .iter()
        .map(|fr| format!("{} 0", svg::num(w / 3.0 - sx(fr[3].x))))
        .collect::<Vec<_>>()
        .join(";");
    let mut world = Element::new("g")
        .attr(
            "transform",
            format!("translate({} 0)", svg::num(w / 3.0 - sx(f0[3].x))),
        )
        .child(
            Element::new("animateTransform")
                .attr("attributeName", "transform")
                .attr("type", "translate")
                .attr("values", camera)
                .attr("dur", format!("{dur:.3}s"))
                .attr("repeatCount", "indefinite")
                .attr("calcMode", "discrete"),
        );
    let x_end = x0 + 2.0;
    world.push(
        svg::line(-500.0, ground_y, sx(x_end), ground_y)
            .attr("stroke", "black")
            .attr("stroke-width", 2),
    );
    let mut m = -2;
    while (m as f64) < x_end {
        let x = sx(m as f64);
        world.push(svg::line(x, ground_y, x, ground_y + 8.0).attr("stroke", "black"));
        world.push(svg::text(x, ground_y + 24.0, format!("{m} m")).attr("text-anchor", "middle"));
        m += 1;
    }
    // The feet's arcs: circles of the foot radius around their centres (the heel-to-toe foot:
    // its heel rocker's, around the stance arc's centre; its sole's outline is not drawn yet).
    let r = match model {
        HumanModel::Round(m) => m.params().radius,
        HumanModel::HeelToe(m) => m.sole().arc(biped_model::Arc::Heel).radius,
    } * SCALE;
    // A leg's colour through the frames: discrete values of its stroke (the stance leg's or
    // the swing leg's colour at each frame).
    let stroke = |stance: bool| -> String {
        colours
            .iter()
            .map(|(st, sw)| if stance { *st } else { *sw })
            .collect::<Vec<_>>()
            .join(";")
    };
    let (c0, c6) = colours[0];
    for (c, colour, stance) in [(0usize, c0, true), (6, c6, false)] {
        world.push(
            svg::circle(sx(f0[c].x), sy(f0[c].y), r)
                .attr("fill", "none")
                .attr("stroke", colour)
                .child(animate("stroke", stroke(stance)))
                .attr("stroke-opacity", 0.35)
                .attr("stroke-dasharray", "4 4")
                .child(animate("cx", series(&|fr| sx(fr[c].x))))
                .child(animate("cy", series(&|fr| sy(fr[c].y)))),
        );
    }
    // Segments: (from, to, in the stance leg).
    let segments = [
        (0, 1, true),
        (1, 2, true),
        (2, 3, true),
        (3, 4, false),
        (4, 5, false),
        (5, 6, false),
    ];
    for (a, b, stance) in segments {
        let colour = if stance { c0 } else { c6 };
        world.push(
            svg::line(sx(f0[a].x), sy(f0[a].y), sx(f0[b].x), sy(f0[b].y))
                .attr("stroke", colour)
                .child(animate("stroke", stroke(stance)))
                .attr("stroke-width", 5)
                .attr("stroke-linecap", "round")
                .child(animate("x1", series(&|fr| sx(fr[a].x))))
                .child(animate("y1", series(&|fr| sy(fr[a].y))))
                .child(animate("x2", series(&|fr| sx(fr[b].x))))
                .child(animate("y2", series(&|fr| sy(fr[b].y)))),
        );
    }
    // The hip.
    world.push(
        svg::circle(sx(f0[3].x), sy(f0[3].y), 9.0)
            .attr("fill", "black")
            .child(animate("cx", series(&|fr| sx(fr[3].x))))
            .child(animate("cy", series(&|fr| sy(fr[3].y)))),
    );
    doc.push(world);
    Ok(doc.to_svg())
}
