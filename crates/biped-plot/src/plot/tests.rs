use super::*;
use crate::svg::Document;

#[test]
fn nice_steps_are_one_two_or_five() {
    assert_eq!(nice_step(0.9), 1.0);
    assert_eq!(nice_step(2.4), 2.0);
    assert_eq!(nice_step(13.0), 10.0);
    assert_eq!(nice_step(40.0), 50.0);
    assert_eq!(nice_step(0.03), 0.02);
}

#[test]
fn fitted_axes_round_out_to_their_ticks() {
    let a = Axis::fitted("", [-12.0, 3.0, 47.0, f64::NAN], 1.0);
    assert_eq!((a.min, a.max), (-20.0, 50.0));
    assert_eq!(
        a.ticks,
        vec![-20.0, -10.0, 0.0, 10.0, 20.0, 30.0, 40.0, 50.0]
    );
}

#[test]
fn axes_map_values_to_fractions() {
    let a = Axis::linear("", 0.0, 4.0);
    assert_eq!(a.fraction(1.0), 0.25);
    assert_eq!(a.fraction(5.0), 1.25);
    assert_eq!(a.clone().clamped().fraction(5.0), 1.0);
    let l = Axis::log10("", 1e-4, 1.0);
    assert_eq!(l.ticks.len(), 5);
    assert!((l.fraction(1e-2) - 0.5).abs() < 1e-12);
    assert_eq!(l.fraction(0.0), 0.0);
    assert_eq!(TickFormat::PowerOfTen.write(1e-3), "1e-3");
    assert_eq!(TickFormat::Shortest.write(-0.75), "-0.75");
}

#[test]
fn a_line_breaks_where_a_point_is_not_finite() {
    let mut p = Panel::new(
        0.0,
        0.0,
        100.0,
        100.0,
        Axis::linear("", 0.0, 10.0),
        Axis::linear("", 0.0, 10.0),
    );
    p.line(
        [
            (0.0, 0.0),
            (1.0, 1.0),
            (2.0, f64::NAN),
            (3.0, 3.0),
            (4.0, 4.0),
        ],
        Stroke::new("red", 2.0),
    );
    let mut d = Document::new(100.0, 100.0, 12.0);
    p.draw(&mut d);
    let lines: Vec<_> = d
        .elements()
        .iter()
        .filter(|e| e.name() == "polyline")
        .collect();
    assert_eq!(lines.len(), 2);
    assert_eq!(lines[0].get("points"), Some("0,100 10,90"));
    assert_eq!(lines[1].get("stroke-width"), Some("2"));
}

/// The figure the ground-reaction comparison needs: a line per series against shaded
/// reference bands, with a legend.
#[test]
fn lines_against_reference_bands_with_a_legend() {
    let x: Vec<f64> = (0..=10).map(|i| 10.0 * i as f64).collect();
    let mut fig = Figure::new(500.0, 320.0);
    let mut p = Panel::new(
        60.0,
        30.0,
        400.0,
        220.0,
        Axis::linear("stance [%]", 0.0, 100.0).ticks_every(20.0),
        Axis::fitted("vertical force [BW]", [0.0, 1.3], 1.0).grid(),
    );
    p.band(x.iter().map(|&x| (x, 0.9, 1.2)), Fill::new("#d62728", 0.2));
    p.line(
        x.iter().map(|&x| (x, 1.0 + x / 1000.0)),
        Stroke::new("#1f77b4", 2.0),
    );
    p.line(
        x.iter().map(|&x| (x, 1.1)),
        Stroke::new("#555", 1.5).dashed("6 3"),
    );
    fig.panel(p);
    let mut l = Legend::new(60.0, 280.0).columns(3, 150.0);
    l.entry(Key::Patch(Fill::new("#d62728", 0.4)), "adults");
    l.entry(Key::Line(Stroke::new("#1f77b4", 2.0)), "model");
    l.entry(Key::Line(Stroke::new("#555", 1.5).dashed("6 3")), "slow");
    fig.legend(l);
    let svg = fig.to_svg();
    assert_eq!(svg.matches("<polygon").count(), 1);
    assert_eq!(svg.matches("<polyline").count(), 2);
    assert!(svg.contains(">stance [%]</text>"));
    assert!(svg.contains(r#"stroke-dasharray="6 3""#));
    // The legend's three entries on one row.
    assert_eq!(svg.matches(r#"y="293""#).count(), 3);
}
