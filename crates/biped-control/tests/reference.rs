//! Tests of the Schwartz et al. (2008) reference curves and of the model ↔ biomechanics
//! conventions (docs/model.md, §6).

use biped_control::human::reference::{
    AnkleConvention, BUNDLED_CSV, Curve, HipMeasure, Joint, JointAngles, LegRole, ReferenceError,
    ReferenceSet, SAMPLES, SpeedClass, TargetOptions, biomechanics_to_model,
    biomechanics_to_model_with, cycle_pct, model_to_biomechanics, model_to_biomechanics_with,
};
use nalgebra::{SVector, Vector2};
use proptest::prelude::*;
use proptest::test_runner::RngSeed;

const FIXTURE: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../fixtures/schwartz2008/schwartz2008_sagittal_angles.csv"
);

fn config() -> ProptestConfig {
    ProptestConfig {
        cases: 256,
        rng_seed: RngSeed::Fixed(0x5C4_2008),
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

/// The fixture read naively, independently of the crate's parser:
/// (class, variable, pct, mean, sd) per data line.
fn raw_rows() -> Vec<(String, String, f64, f64, f64)> {
    let text = std::fs::read_to_string(FIXTURE).unwrap();
    text.lines()
        .skip(1)
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            (
                f[0].to_owned(),
                f[1].to_owned(),
                f[2].parse().unwrap(),
                f[3].parse().unwrap(),
                f[4].parse().unwrap(),
            )
        })
        .collect()
}

fn raw_value(class: &str, variable: &str, pct: f64) -> (f64, f64) {
    raw_rows()
        .into_iter()
        .find(|r| r.0 == class && r.1 == variable && r.2 == pct)
        .map(|r| (r.3, r.4))
        .unwrap()
}

fn set() -> &'static ReferenceSet {
    ReferenceSet::bundled()
}

// ---------------------------------------------------------------------------------------------
// Loading and parsing

#[test]
fn bundled_equals_loaded_file() {
    let loaded = ReferenceSet::load(FIXTURE).unwrap();
    assert_eq!(&loaded, set());
    assert_eq!(BUNDLED_CSV, std::fs::read_to_string(FIXTURE).unwrap());
}

#[test]
fn every_tabulated_value_is_stored_and_hit_by_at() {
    let rows = raw_rows();
    assert_eq!(rows.len(), 5 * 4 * SAMPLES);
    for (class, variable, pct, mean, sd) in rows {
        let class: SpeedClass = class.parse().unwrap();
        let joint: Joint = variable.parse().unwrap();
        let curve = set().curve(class, joint);
        let i = (pct / 2.0) as usize;
        assert_eq!(Curve::pct(i), pct);
        assert_eq!(curve.mean_deg()[i], mean, "{class} {joint} {pct}");
        assert_eq!(curve.sd_deg()[i], sd, "{class} {joint} {pct}");
        if pct < 100.0 {
            let (m, s) = curve.at(pct);
            assert!(
                (m - mean).abs() < 1e-12 && (s - sd).abs() < 1e-12,
                "{class} {joint} {pct}"
            );
        }
    }
}

#[test]
fn at_is_periodic_and_closes_with_the_zero_sample() {
    for class in SpeedClass::ALL {
        for joint in Joint::ALL {
            let c = set().curve(class, joint);
            // 100 % ≡ 0 %; just below 100 % the interpolant approaches the 0 % sample.
            assert_eq!(c.at(100.0), c.at(0.0));
            assert!((c.at(100.0 - 1e-9).0 - c.mean_deg()[0]).abs() < 1e-8);
            assert!((c.at(-1e-9).0 - c.mean_deg()[0]).abs() < 1e-8);
            assert_eq!(c.at(-1e-17), c.at(0.0));
            // Midway in [98, 100): the mean of the 98 % and 0 % samples.
            let mid = 0.5 * (c.mean_deg()[49] + c.mean_deg()[0]);
            assert!((c.at(99.0).0 - mid).abs() < 1e-12);
            // The data's own closure error is small (< 1°) but not zero.
            let (dm, ds) = c.closure_error_deg();
            assert!(
                dm.abs() < 1.0 && ds.abs() < 1.0,
                "{class} {joint}: {dm} {ds}"
            );
            assert_eq!(dm, c.mean_deg()[50] - c.mean_deg()[0]);
        }
    }
    assert!(
        set()
            .curve(SpeedClass::Free, Joint::Hip)
            .closure_error_deg()
            .0
            .abs()
            > 0.1
    );
}

#[test]
fn at_interpolates_linearly_between_samples() {
    let c = set().curve(SpeedClass::Free, Joint::Knee);
    for i in 0..SAMPLES - 2 {
        let (m, s) = c.at(Curve::pct(i) + 0.5);
        let m_exact = 0.75 * c.mean_deg()[i] + 0.25 * c.mean_deg()[i + 1];
        let s_exact = 0.75 * c.sd_deg()[i] + 0.25 * c.sd_deg()[i + 1];
        assert!(
            (m - m_exact).abs() < 1e-12 && (s - s_exact).abs() < 1e-12,
            "at {}",
            i
        );
    }
    assert!(c.at(f64::NAN).0.is_nan());
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn at_wraps_modulo_100(pct in 0.0f64..100.0, k in -5i32..5, class in 0usize..5, joint in 0usize..4) {
        let c = set().curve(SpeedClass::ALL[class], Joint::ALL[joint]);
        let (m, s) = c.at(pct);
        let (mw, sw) = c.at(pct + 100.0 * k as f64);
        prop_assert!((m - mw).abs() < 1e-9 && (s - sw).abs() < 1e-9);
        // Linear interpolation stays between its neighbouring samples.
        let i = (pct / 2.0).floor() as usize;
        let j = if i + 1 == SAMPLES - 1 { 0 } else { i + 1 };
        let (lo, hi) = (c.mean_deg()[i].min(c.mean_deg()[j]), c.mean_deg()[i].max(c.mean_deg()[j]));
        prop_assert!(m >= lo - 1e-12 && m <= hi + 1e-12);
    }
}

/// Maximum and minimum of a curve's mean over a fine grid: (value, pct).
fn extrema(c: &Curve) -> ((f64, f64), (f64, f64)) {
    let grid = (0..400).map(|i| i as f64 * 0.25);
    let pts: Vec<(f64, f64)> = grid.map(|p| (c.mean_at(p), p)).collect();
    let max = pts
        .iter()
        .copied()
        .fold((f64::MIN, 0.0), |a, b| if b.0 > a.0 { b } else { a });
    let min = pts
        .iter()
        .copied()
        .fold((f64::MAX, 0.0), |a, b| if b.0 < a.0 { b } else { a });
    (max, min)
}

#[test]
fn free_class_landmarks_of_the_readme() {
    let free = |j| set().curve(SpeedClass::Free, j);
    let close = |got: (f64, f64), value: f64, pct: f64| {
        assert!(
            (got.0 - value).abs() < 0.05 && (got.1 - pct).abs() < 1.0,
            "{got:?} vs {value} at {pct}"
        );
    };
    let (max, min) = extrema(free(Joint::Hip));
    close(max, 36.7, 90.0);
    close(min, -5.8, 52.0);
    let (max, min) = extrema(free(Joint::Knee));
    close(max, 59.1, 72.0);
    close(min, 4.0, 98.0);
    let (max, min) = extrema(free(Joint::Ankle));
    close(max, 11.8, 46.0);
    close(min, -19.8, 64.0);
}

fn with_line(text: &str, line: usize, f: impl Fn(&str) -> String) -> String {
    text.lines()
        .enumerate()
        .map(|(i, l)| if i + 1 == line { f(l) } else { l.to_owned() })
        .collect::<Vec<_>>()
        .join("\n")
}

#[test]
fn malformed_number_names_line_and_field() {
    let text = with_line(BUNDLED_CSV, 10, |l| {
        let mut f: Vec<&str> = l.split(',').collect();
        f[3] = "1.2.3";
        f.join(",")
    });
    let e = ReferenceSet::parse(&text).unwrap_err();
    assert!(
        matches!(&e, ReferenceError::MalformedNumber { line: 10, field: "mean_deg", text } if text == "1.2.3"),
        "{e:?}"
    );
    let msg = e.to_string();
    assert!(msg.contains("line 10") && msg.contains("mean_deg"), "{msg}");

    for (k, field) in [(2, "gait_cycle_pct"), (4, "sd_deg")] {
        let text = with_line(BUNDLED_CSV, 7, |l| {
            let mut f: Vec<&str> = l.split(',').collect();
            f[k] = "NaN";
            f.join(",")
        });
        let e = ReferenceSet::parse(&text).unwrap_err();
        assert!(
            matches!(e, ReferenceError::MalformedNumber { line: 7, field: f, .. } if f == field),
            "{e:?}"
        );
    }
}

#[test]
fn unknown_class_and_variable() {
    let text = with_line(BUNDLED_CSV, 3, |l| l.replacen("VerySlow", "Crawl", 1));
    let e = ReferenceSet::parse(&text).unwrap_err();
    assert!(
        matches!(&e, ReferenceError::UnknownClass { line: 3, name } if name == "Crawl"),
        "{e:?}"
    );
    let text = with_line(BUNDLED_CSV, 4, |l| {
        l.replacen("PelvisAngles", "ThoraxAngles", 1)
    });
    let e = ReferenceSet::parse(&text).unwrap_err();
    assert!(
        matches!(&e, ReferenceError::UnknownVariable { line: 4, name } if name == "ThoraxAngles"),
        "{e:?}"
    );
}

#[test]
fn missing_curve_and_missing_sample() {
    let without = |pred: &dyn Fn(&str) -> bool| {
        BUNDLED_CSV
            .lines()
            .filter(|l| !pred(l))
            .collect::<Vec<_>>()
            .join("\n")
    };
    let e = ReferenceSet::parse(&without(&|l| l.starts_with("Free,KneeAngles,"))).unwrap_err();
    assert!(
        matches!(
            e,
            ReferenceError::MissingCurve { class: SpeedClass::Free, joint: Joint::Knee, missing: 51, first_missing_pct } if first_missing_pct == 0.0
        ),
        "{e:?}"
    );
    assert!(e.to_string().contains("Free Knee"), "{e}");
    let e = ReferenceSet::parse(&without(&|l| l.starts_with("Fast,AnkleAngles,36,"))).unwrap_err();
    assert!(
        matches!(
            e,
            ReferenceError::MissingCurve { class: SpeedClass::Fast, joint: Joint::Ankle, missing: 1, first_missing_pct } if first_missing_pct == 36.0
        ),
        "{e:?}"
    );
}

#[test]
fn other_format_errors() {
    // Header.
    let e = ReferenceSet::parse("class,var,pct,mean,sd\n").unwrap_err();
    assert!(
        matches!(e, ReferenceError::BadHeader { line: 1, .. }),
        "{e:?}"
    );
    assert!(matches!(
        ReferenceSet::parse("").unwrap_err(),
        ReferenceError::BadHeader { .. }
    ));
    // Field count.
    let text = with_line(BUNDLED_CSV, 5, |l| format!("{l},extra"));
    let e = ReferenceSet::parse(&text).unwrap_err();
    assert!(
        matches!(e, ReferenceError::FieldCount { line: 5, found: 6 }),
        "{e:?}"
    );
    // Off-grid and out-of-range percentages.
    for bad in ["3", "102", "-2"] {
        let text = with_line(BUNDLED_CSV, 6, |l| {
            let mut f: Vec<&str> = l.split(',').collect();
            f[2] = bad;
            f.join(",")
        });
        let e = ReferenceSet::parse(&text).unwrap_err();
        assert!(
            matches!(e, ReferenceError::BadPercent { line: 6, .. }),
            "{bad}: {e:?}"
        );
    }
    // Negative SD.
    let text = with_line(BUNDLED_CSV, 8, |l| {
        let mut f: Vec<&str> = l.split(',').collect();
        f[4] = "-0.5";
        f.join(",")
    });
    let e = ReferenceSet::parse(&text).unwrap_err();
    assert!(
        matches!(e, ReferenceError::NegativeSd { line: 8, .. }),
        "{e:?}"
    );
    // Duplicate (line 2 repeated at the end, as line 1022).
    let first_data = BUNDLED_CSV.lines().nth(1).unwrap();
    let text = format!("{}\n{first_data}\n", BUNDLED_CSV.trim_end());
    let e = ReferenceSet::parse(&text).unwrap_err();
    assert!(
        matches!(
            e,
            ReferenceError::Duplicate {
                line: 1022,
                first: 2,
                ..
            }
        ),
        "{e:?}"
    );
    // Unreadable file names the path.
    let e = ReferenceSet::load("/nonexistent/reference.csv").unwrap_err();
    assert!(
        matches!(e, ReferenceError::Io { .. })
            && e.to_string().contains("/nonexistent/reference.csv")
    );
}

#[test]
fn parse_tolerates_order_crlf_and_blank_lines() {
    let mut lines: Vec<&str> = BUNDLED_CSV.lines().collect();
    lines[1..].reverse();
    let text = lines.join("\r\n") + "\r\n\r\n";
    assert_eq!(&ReferenceSet::parse(&text).unwrap(), set());
}

#[test]
fn names_round_trip() {
    for c in SpeedClass::ALL {
        assert_eq!(c.to_string().parse::<SpeedClass>().unwrap(), c);
        assert_eq!(c.name().to_lowercase().parse::<SpeedClass>().unwrap(), c);
    }
    for j in Joint::ALL {
        assert_eq!(j.to_string().parse::<Joint>().unwrap(), j);
        assert_eq!(j.variable().parse::<Joint>().unwrap(), j);
    }
    assert_eq!(SpeedClass::VeryFast.to_string(), "VeryFast");
    assert_eq!(Joint::Ankle.variable(), "AnkleAngles");
    let e = "Jog".parse::<SpeedClass>().unwrap_err();
    assert!(e.to_string().contains("Jog"));
    assert!("Elbow".parse::<Joint>().is_err());
}

// ---------------------------------------------------------------------------------------------
// Conventions

#[test]
fn known_configuration() {
    let q = SVector::<f64, 6>::from([0.3, -0.6, -0.1, -0.4, 0.05, 0.0]);
    let st = model_to_biomechanics(&q, LegRole::Stance);
    let sw = model_to_biomechanics(&q, LegRole::Swing);
    let close = |a: f64, b: f64| assert!((a - b).abs() < 0.005, "{a} vs {b}");
    close(st.hip_deg, 17.19);
    close(sw.hip_deg, -17.19);
    close(st.knee_deg, 5.73);
    close(sw.knee_deg, 22.92);
    close(st.ankle_deg, 2.86);
    close(sw.ankle_deg, 0.0);
    let back = biomechanics_to_model(&st, &sw);
    assert!((back - q).amax() < 1e-15, "{back}");
}

/// Points of docs/model.md's chain with e(a) = (−sin a, cos a), from the hip (lengths 1).
struct Chain {
    hip: Vector2<f64>,
    knee: [Vector2<f64>; 2],
    ankle: [Vector2<f64>; 2],
    /// Absolute foot angle φ and shank angle, per leg.
    foot: [f64; 2],
    shank: [f64; 2],
}

fn e(a: f64) -> Vector2<f64> {
    Vector2::new(-a.sin(), a.cos())
}

fn chain(q: &SVector<f64, 6>) -> Chain {
    let hip = Vector2::zeros();
    // H = K_st + L_t e(q1)  ⇒  K_st = H − e(q1); K_st = A_st + e(q1 + q3) ⇒ A_st = K_st − e(…).
    let k_st = hip - e(q[0]);
    let a_st = k_st - e(q[0] + q[2]);
    let k_sw = hip - e(q[0] + q[1]);
    let a_sw = k_sw - e(q[0] + q[1] + q[3]);
    Chain {
        hip,
        knee: [k_st, k_sw],
        ankle: [a_st, a_sw],
        foot: [q[0] + q[2] + q[4], q[0] + q[1] + q[3] + q[5]],
        shank: [q[0] + q[2], q[0] + q[1] + q[3]],
    }
}

fn cross(a: Vector2<f64>, b: Vector2<f64>) -> f64 {
    a.x * b.y - a.y * b.x
}

proptest! {
    #![proptest_config(config())]

    /// The signs of §6 against the geometry of §1's chain, walking toward +x:
    /// hip flexion ⇔ knee ahead of the hip; knee flexion ⇔ the shank turned clockwise
    /// (backwards) from the thigh; dorsiflexion ⇔ the toe direction turned counter-clockwise
    /// (up) from the shank's forward normal.
    #[test]
    fn signs_match_the_chain(q in prop::array::uniform6(-1.2f64..1.2)) {
        let q = SVector::from(q);
        let c = chain(&q);
        for (leg, role) in [LegRole::Stance, LegRole::Swing].into_iter().enumerate() {
            let a = model_to_biomechanics(&q, role);
            let ahead = c.knee[leg].x - c.hip.x;
            prop_assert!((a.hip_deg.to_radians().sin() - ahead).abs() < 1e-12);
            let thigh = c.knee[leg] - c.hip;
            let shank = c.ankle[leg] - c.knee[leg];
            // sin(angle from thigh to shank) = cross / (|thigh||shank|), lengths 1.
            prop_assert!((a.knee_deg.to_radians().sin() + cross(thigh, shank)).abs() < 1e-12);
            // Forward (toe) directions: e(·) turned clockwise by 90°, (x, y) → (y, −x).
            let fwd = |ang: f64| { let u = e(ang); Vector2::new(u.y, -u.x) };
            let toe = fwd(c.foot[leg]);
            let shank_fwd = fwd(c.shank[leg]);
            prop_assert!(toe.x > 0.0 || c.foot[leg].abs() > std::f64::consts::FRAC_PI_2);
            prop_assert!((a.ankle_deg.to_radians().sin() - cross(shank_fwd, toe)).abs() < 1e-12);
        }
    }

    #[test]
    fn round_trips(q in prop::array::uniform6(-1.5f64..1.5)) {
        let q = SVector::from(q);
        let st = model_to_biomechanics(&q, LegRole::Stance);
        let sw = model_to_biomechanics(&q, LegRole::Swing);
        prop_assert!((biomechanics_to_model(&st, &sw) - q).amax() < 1e-14);
        let conv = AnkleConvention { sign: -1.0, neutral_rad: 0.2 };
        let st = model_to_biomechanics_with(&q, LegRole::Stance, &conv);
        let sw = model_to_biomechanics_with(&q, LegRole::Swing, &conv);
        prop_assert!((st.ankle_deg - (-(q[4] - 0.2)).to_degrees()).abs() < 1e-12);
        prop_assert!((biomechanics_to_model_with(&st, &sw, &conv) - q).amax() < 1e-14);
    }

    #[test]
    fn inverse_round_trip(a in prop::array::uniform6(-80.0f64..80.0)) {
        let st = JointAngles { hip_deg: a[0], knee_deg: a[1], ankle_deg: a[2] };
        let sw = JointAngles { hip_deg: a[3], knee_deg: a[4], ankle_deg: a[5] };
        let q = biomechanics_to_model(&st, &sw);
        let st2 = model_to_biomechanics(&q, LegRole::Stance);
        let sw2 = model_to_biomechanics(&q, LegRole::Swing);
        for (x, y) in [(st, st2), (sw, sw2)] {
            prop_assert!((x.hip_deg - y.hip_deg).abs() < 1e-12);
            prop_assert!((x.knee_deg - y.knee_deg).abs() < 1e-12);
            prop_assert!((x.ankle_deg - y.ankle_deg).abs() < 1e-12);
        }
    }

    /// p = 1 is p = 0 with the legs exchanged: the targets respect the relabelling at impact.
    #[test]
    fn targets_are_consistent_across_impact(class in 0usize..5, p in 0.0f64..1.0) {
        let class = SpeedClass::ALL[class];
        let t0 = set().step_targets(class, p);
        let t1 = set().step_targets(class, p + 1.0);
        let tol = 1e-12;
        prop_assert!((t1.stance_hip - t0.swing_hip).abs() < tol);
        prop_assert!((t1.swing_hip - t0.stance_hip).abs() < tol);
        prop_assert!((t1.stance_knee - t0.swing_knee).abs() < tol);
        prop_assert!((t1.swing_knee - t0.stance_knee).abs() < tol);
        prop_assert!((t1.stance_ankle - t0.swing_ankle).abs() < tol);
        prop_assert!((t1.swing_ankle - t0.stance_ankle).abs() < tol);
    }
}

#[test]
fn cycle_percentages() {
    assert_eq!(cycle_pct(LegRole::Stance, 0.0), 0.0);
    assert_eq!(cycle_pct(LegRole::Stance, 1.0), 50.0);
    assert_eq!(cycle_pct(LegRole::Swing, 0.0), 50.0);
    assert_eq!(cycle_pct(LegRole::Swing, 0.44), 72.0);
}

#[test]
fn step_targets_use_the_tabulated_curves() {
    let rad = f64::to_radians;
    for class in SpeedClass::ALL {
        let name = class.name();
        // p = 0.44: stance leg at 22 %, swing leg at 72 %; p = 0.8: 40 % and 90 %.
        for (p, st, sw) in [(0.0, 0.0, 50.0), (0.44, 22.0, 72.0), (0.8, 40.0, 90.0)] {
            let t = set().step_targets(class, p);
            let v = |var: &str, pct: f64| raw_value(name, var, pct).0;
            let tol = 1e-12;
            assert!((t.stance_hip - rad(v("HipAngles", st))).abs() < tol);
            assert!((t.swing_hip - rad(v("HipAngles", sw))).abs() < tol);
            assert!((t.stance_knee + rad(v("KneeAngles", st))).abs() < tol);
            assert!((t.swing_knee + rad(v("KneeAngles", sw))).abs() < tol);
            assert!((t.stance_ankle - rad(v("AnkleAngles", st))).abs() < tol);
            assert!((t.swing_ankle - rad(v("AnkleAngles", sw))).abs() < tol);
            let q = t.to_q();
            assert!((q[0] + q[1] - t.swing_hip).abs() < tol);
            assert_eq!(t.outputs(), q.fixed_rows::<5>(1).into_owned());

            let sd = set().step_target_sds(class, p);
            let s = |var: &str, pct: f64| raw_value(name, var, pct).1;
            assert!((sd.swing_knee - rad(s("KneeAngles", sw))).abs() < tol);
            assert!((sd.stance_hip - rad(s("HipAngles", st))).abs() < tol);
            assert!((sd.stance_ankle - rad(s("AnkleAngles", st))).abs() < tol);
        }
    }
    // The landmark in model terms: swing knee q4 ≈ −59.1° at 72 % (Free, p = 0.44).
    let t = set().step_targets(SpeedClass::Free, 0.44);
    assert!(
        (t.swing_knee.to_degrees() + 59.1).abs() < 0.05,
        "{}",
        t.swing_knee.to_degrees()
    );
    // Thigh-from-vertical option subtracts the pelvic tilt.
    let opt = TargetOptions {
        hip: HipMeasure::ThighFromVertical,
        ..TargetOptions::default()
    };
    let tv = set().step_targets_with(SpeedClass::Free, 0.44, &opt);
    let pelvis = raw_value("Free", "PelvisAngles", 22.0).0;
    assert!((t.stance_hip - tv.stance_hip - rad(pelvis)).abs() < 1e-12);
    assert_eq!(t.stance_knee, tv.stance_knee);
}

/// The adult design reference holds Winter's samples for hip, knee and ankle in every class,
/// closes the cycle on 0 %, and keeps the bundled pelvis.
#[test]
fn winter_reference_is_the_adult_file_in_every_class() {
    let text = include_str!("../../../fixtures/winter-normal-gait/winter_normal_mean_sd.csv");
    let rows: Vec<Vec<f64>> = text
        .lines()
        .skip(1)
        .filter(|l| !l.trim().is_empty())
        .map(|l| l.split(',').map(|v| v.trim().parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 50);
    let w = ReferenceSet::winter();
    // Columns: pct, hip mean, hip sd, knee mean, knee sd, ankle mean, ankle sd, …
    for class in SpeedClass::ALL {
        for (joint, col) in [(Joint::Hip, 1), (Joint::Knee, 3), (Joint::Ankle, 5)] {
            let c = w.curve(class, joint);
            for (i, r) in rows.iter().enumerate() {
                assert_eq!(c.mean_deg()[i], r[col], "{class:?} {joint:?} {i}");
                assert_eq!(c.sd_deg()[i], r[col + 1]);
            }
            assert_eq!(c.mean_deg()[50], rows[0][col], "100 % closes on 0 %");
        }
        assert_eq!(
            w.curve(class, Joint::Pelvis),
            set().curve(class, Joint::Pelvis)
        );
    }
}

/// The one-adult design reference holds Dorschky P01's even-percent samples for hip, knee and
/// ankle in every class (its columns: pct, then mean and SD of each variable), closes the cycle
/// on 0 %, and keeps the bundled pelvis.
#[test]
fn dorschky_reference_is_the_even_samples_of_p01_in_every_class() {
    let text =
        include_str!("../../../fixtures/dorschky2019-p01-walking/p01_normwalking_mean_sd.csv");
    let rows: Vec<Vec<f64>> = text
        .lines()
        .skip(1)
        .filter(|l| !l.trim().is_empty())
        .map(|l| l.split(',').map(|v| v.trim().parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 100);
    let d = ReferenceSet::dorschky_p01();
    for class in SpeedClass::ALL {
        for (joint, col) in [(Joint::Hip, 1), (Joint::Knee, 3), (Joint::Ankle, 5)] {
            let c = d.curve(class, joint);
            for i in 0..50 {
                assert_eq!(rows[2 * i][0], 2.0 * i as f64);
                assert_eq!(c.mean_deg()[i], rows[2 * i][col], "{class:?} {joint:?} {i}");
                assert_eq!(c.sd_deg()[i], rows[2 * i][col + 1]);
            }
            assert_eq!(c.mean_deg()[50], rows[0][col], "100 % closes on 0 %");
        }
        assert_eq!(
            d.curve(class, Joint::Pelvis),
            set().curve(class, Joint::Pelvis)
        );
    }
    assert_ne!(
        d.curve(SpeedClass::Free, Joint::Knee),
        ReferenceSet::winter().curve(SpeedClass::Free, Joint::Knee)
    );
}
