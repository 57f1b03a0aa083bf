//! The DFA plots of docs/variability.md, "Persistence" (`docs/persistence_dfa.svg`): F(n)/SD
//! against the box size n for stride time, length and speed of version 3 of the adult preset
//! (average subject, seed 2016, simulation 0, 600 strides), without persistence and with
//! `fixtures/variability/persistence_candidate.toml`, and the two adult stride-interval series
//! of `fixtures/nonan-stride-intervals/` on the stride-time panel.
//!
//! ```text
//! cargo run --release -p biped-lab --example persistence_figure -- docs/persistence_dfa.svg
//! ```

use biped_lab::human_likeness::{HumanLikenessSpec, read_persistence, run};
use biped_measures::{Dfa, GaitMeasures, dfa, parse_stride_intervals};
use biped_model::Subject;
use biped_plot::{Axis, Figure, Key, Legend, Panel, Stroke, TickFormat};
use biped_variability::{Preset, Version};
use std::path::Path;

fn measures(persistence: bool) -> GaitMeasures {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let spec = HumanLikenessSpec {
        subject: Subject::Average,
        version: Version::V3,
        strides: 600,
        seed: 2016,
        sim: 0,
        contact_checks: true,
        preset: Preset::Adult,
        double_support: false,
        clock: None,
        persistence: persistence.then(|| {
            read_persistence(&root.join("fixtures/variability/persistence_candidate.toml")).unwrap()
        }),
    };
    run(&spec).unwrap().gait.unwrap()
}

/// The points (n, F(n)/SD) of a DFA.
fn curve(d: &Dfa, sd: f64) -> Vec<(f64, f64)> {
    d.box_sizes
        .iter()
        .zip(&d.fluctuations)
        .map(|(n, f)| (*n as f64, f / sd))
        .collect()
}

fn main() {
    let out = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "persistence_dfa.svg".into());
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let (plain, with) = (measures(false), measures(true));
    let adults: Vec<(String, Dfa, f64)> = ["s206_selfpaced.csv", "s208_selfpaced.csv"]
        .iter()
        .map(|f| {
            let text =
                std::fs::read_to_string(root.join("fixtures/nonan-stride-intervals").join(f))
                    .unwrap();
            let x = parse_stride_intervals(&text, None).unwrap();
            let s = biped_measures::summary("x", &x).unwrap();
            (f[..4].to_uppercase(), dfa(&x).unwrap(), s.sd)
        })
        .collect();
    let (w, h) = (300.0, 260.0);
    let mut fig = Figure::new(3.0 * w + 40.0, h + 70.0);
    let blue = Stroke::new("#1f77b4", 2.0);
    let red = Stroke::new("#d62728", 2.0);
    let grey = Stroke::new("#555555", 1.5).dashed("5,3");
    type Pick = fn(&GaitMeasures) -> (&Dfa, f64);
    let panels: [(&str, Pick); 3] = [
        ("stride time", |g| {
            (g.stride_time_dfa.as_ref().unwrap(), g.stride_time.sd)
        }),
        ("stride length", |g| {
            (g.stride_length_dfa.as_ref().unwrap(), g.stride_length.sd)
        }),
        ("stride speed", |g| {
            (g.stride_speed_dfa.as_ref().unwrap(), g.stride_speed.sd)
        }),
    ];
    for (i, (name, pick)) in panels.into_iter().enumerate() {
        let x = Axis::log10("box size n [strides]", 14.0, 80.0)
            .ticks_at([16.0, 20.0, 30.0, 40.0, 50.0, 66.0])
            .format(TickFormat::Decimals(0));
        let (p, pw) = pick(&plain);
        let (c, cw) = pick(&with);
        let adult_points: Vec<(f64, f64)> = if i == 0 {
            adults.iter().flat_map(|(_, d, sd)| curve(d, *sd)).collect()
        } else {
            Vec::new()
        };
        let ys = curve(p, pw)
            .into_iter()
            .chain(curve(c, cw))
            .chain(adult_points)
            .map(|(_, y)| y);
        let (lo, hi) = ys.fold((f64::INFINITY, 0.0_f64), |(a, b), y| (a.min(y), b.max(y)));
        let y = Axis::log10("F(n) / SD", 0.8 * lo.min(0.8), 1.25 * hi.max(3.0))
            .ticks_at([0.6, 0.8, 1.0, 1.5, 2.0, 3.0, 4.0, 5.0, 6.0, 8.0])
            .format(TickFormat::Shortest)
            .grid();
        let mut panel = Panel::new(60.0 + i as f64 * w, 40.0, w - 60.0, h - 60.0, x, y)
            .title(format!("{name}: α {:.2} → {:.2}", p.alpha, c.alpha));
        panel.line(curve(p, pw), blue.clone());
        panel.line(curve(c, cw), red.clone());
        if i == 0 {
            for (_, d, sd) in &adults {
                panel.line(curve(d, *sd), grey.clone());
            }
        }
        fig.panel(panel);
    }
    let mut legend = Legend::new(60.0, h + 20.0).columns(2, 420.0);
    legend.entry(Key::Line(blue), "version 3, adult preset (no persistence)");
    legend.entry(
        Key::Line(red),
        "with persistence_candidate.toml (H 0.95, stance knee 0.008 rad)",
    );
    legend.entry(
        Key::Line(grey),
        format!(
            "adults S206, S208 (α {:.2}, {:.2})",
            adults[0].1.alpha, adults[1].1.alpha
        ),
    );
    legend.entry(
        Key::None,
        "average subject, seed 2016, simulation 0, 600 strides; slope = α",
    );
    fig.legend(legend);
    std::fs::write(&out, fig.to_svg()).unwrap();
    println!("wrote {out}");
}
