//! Gaits, walks, the variability procedures, animations and the integration tolerance.

use super::*;

#[test]
fn gait_show_walk_and_three_link_example() {
    let v = json(&biped(&["gait", "show", "--subject", "average", "--json"]));
    for key in [
        "fixed_point",
        "speed",
        "stride_period",
        "step_length",
        "eigenvalues",
        "fit_errors",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    assert!((v["speed"].as_f64().unwrap() - 1.30).abs() < 0.026);
    let w = json(&biped(&[
        "walk",
        "--subject",
        "fast",
        "--version",
        "periodic",
        "--steps",
        "3",
        "--json",
    ]));
    let steps = w["steps"].as_array().unwrap();
    assert_eq!(steps.len(), 3);
    for key in ["duration", "length", "speed"] {
        assert!(steps[0][key].as_f64().unwrap() > 0.0, "{key}");
    }
    assert_eq!(w["outcome"]["kind"], "completed");
    // A walk with variability: per-step fields and the draws it made.
    let w = json(&biped(&[
        "walk",
        "--subject",
        "slow",
        "--version",
        "3",
        "--steps",
        "6",
        "--seed",
        "3",
        "--json",
    ]));
    let steps = w["steps"].as_array().unwrap();
    let draws = w["draws"].as_array().unwrap();
    let fell = w["outcome"]["kind"] == "fell";
    assert_eq!(draws.len(), steps.len() + usize::from(fell));
    for (s, d) in steps.iter().zip(draws) {
        for key in [
            "duration",
            "length",
            "speed",
            "s_plus",
            "s_minus",
            "max_magnitude",
        ] {
            assert!(s[key].as_f64().unwrap().is_finite(), "{key}");
        }
        // Each draw is made at its step's start, from the same s⁺.
        assert!((s["s_plus"].as_f64().unwrap() - d["s_plus"].as_f64().unwrap()).abs() < 1e-12);
        assert_eq!(d["fourier"].as_array().unwrap().len(), 5);
    }
    let out = biped(&[
        "walk",
        "--subject",
        "fast",
        "--version",
        "7",
        "--steps",
        "3",
    ]);
    assert!(!out.status.success() && String::from_utf8_lossy(&out.stderr).contains("periodic"));
    let out = biped(&["walk", "--subject", "tall", "--steps", "3"]);
    assert!(
        !out.status.success()
            && String::from_utf8_lossy(&out.stderr).contains("slow, average, fast")
    );
    let e = json(&biped(&["example", "three-link", "--json"]));
    for key in ["pre_impact", "step_period", "speed", "eigenvalues"] {
        assert!(e.get(key).is_some(), "missing {key}");
    }
    assert!(
        e["eigenvalues"]
            .as_array()
            .unwrap()
            .iter()
            .all(|x| x["re"].as_f64().unwrap().abs() < 1.0)
    );
}

#[test]
fn animate_writes_an_svg_stick_figure() {
    let path = std::env::temp_dir().join(format!("biped-walk-{}.svg", std::process::id()));
    let o = biped(&[
        "animate",
        "--subject",
        "slow",
        "--steps",
        "3",
        "--out",
        path.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let svg = std::fs::read_to_string(&path).unwrap();
    assert!(svg.starts_with("<svg"));
    // Six segments, each with four animated end-point coordinates; the camera follows.
    assert_eq!(svg.matches("stroke-width=\"5\"").count(), 6);
    assert_eq!(svg.matches("<animate attributeName=\"x1\"").count(), 6);
    assert!(
        svg.contains("animateTransform") && svg.contains("slow subject, periodic gait: 3 steps")
    );
    std::fs::remove_file(&path).ok();
    let o = biped(&["animate", "--version", "9"]);
    assert!(
        !o.status.success()
            && String::from_utf8_lossy(&o.stderr).contains("allowed periodic, 1, 2, 3")
    );
}

/// `animate` takes the walk flags of `walk`: the draws of simulation `--sim` and
/// `--no-contact-checks`.
#[test]
fn animate_replays_the_draws_of_a_simulation() {
    let dir = biped_testkit::cli::temp_dir("animate-sim");
    let run = |name: &str, extra: &[&str]| {
        let path = dir.join(name);
        let mut args = vec!["animate", "--version", "3", "--steps", "3", "--out"];
        args.push(path.to_str().unwrap());
        args.extend_from_slice(extra);
        let o = biped(&args);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        std::fs::read_to_string(&path).unwrap()
    };
    let sim0 = run("sim0.svg", &[]);
    let sim1 = run("sim1.svg", &["--sim", "1"]);
    assert!(sim0.contains("version 3, seed 2016: 3 steps"), "{sim0}");
    assert!(sim1.contains("version 3, seed 2016, simulation 1: 3 steps"));
    assert_ne!(
        sim0.replace(", simulation 1", ""),
        sim1.replace(", simulation 1", "")
    );
    // Without contact checks the walk is animated all the same.
    assert!(run("again.svg", &["--no-contact-checks"]).starts_with("<svg"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn variability_calibrate_and_tune_report_and_check_input() {
    let o = biped(&["variability", "calibrate", "--strides", "50", "--json"]);
    let v = json(&o);
    assert_eq!(v["versions"].as_array().unwrap().len(), 3);
    assert_eq!(v["multipliers"].as_array().unwrap().len(), 3);
    let bad = biped(&["variability", "calibrate", "--strides", "1"]);
    assert!(!bad.status.success());
    assert!(String::from_utf8_lossy(&bad.stderr).contains("--strides"));
    let bad = biped(&["variability", "tune", "--sims", "0"]);
    assert!(!bad.status.success());
    assert!(String::from_utf8_lossy(&bad.stderr).contains("--sims"));
    let o = biped(&[
        "variability",
        "tune",
        "--sims",
        "1",
        "--steps",
        "5",
        "--json",
    ]);
    let v = json(&o);
    assert_eq!(v["trials"].as_array().unwrap().len(), 25);
}

/// `--tolerance` of `biped walk` and `biped table1`: outside 1e-13 to 1e-2 (zero, negative,
/// NaN, too loose) a clear error naming the flag and the range, never a panic; inside, it runs.
#[test]
fn tolerance_is_checked_and_used() {
    for cmd in [
        vec!["walk", "--subject", "average", "--steps", "1"],
        vec![
            "walk",
            "--subject",
            "average",
            "--version",
            "3",
            "--steps",
            "1",
        ],
        vec![
            "table1",
            "--sims",
            "1",
            "--steps",
            "1",
            "--out",
            "/proc/forbidden",
        ],
    ] {
        for bad in ["0", "-1e-6", "NaN", "inf", "0.5", "1e-20"] {
            let flag = format!("--tolerance={bad}");
            let mut args = cmd.clone();
            args.push(&flag);
            let o = biped(&args);
            assert!(!o.status.success(), "{args:?}");
            let e = String::from_utf8_lossy(&o.stderr);
            assert!(
                e.contains("--tolerance") && e.contains("1e-13 to 1e-2") && !e.contains("panicked"),
                "{args:?}: {e}"
            );
        }
    }
    let fine = json(&biped(&[
        "walk",
        "--subject",
        "average",
        "--version",
        "3",
        "--steps",
        "2",
        "--tolerance",
        "1e-9",
        "--json",
    ]));
    let default = json(&biped(&[
        "walk",
        "--subject",
        "average",
        "--version",
        "3",
        "--steps",
        "2",
        "--json",
    ]));
    let d = |v: &serde_json::Value, i: usize| v["steps"][i]["duration"].as_f64().unwrap();
    for i in 0..2 {
        let e = (d(&fine, i) - d(&default, i)).abs();
        assert!(e > 0.0 && e < 1e-5, "step {i}: {e:e}");
    }
}

#[test]
fn gait_show_on_the_heel_toe_foot_reports_what_the_foot_does() {
    let v = json(&biped(&[
        "gait",
        "show",
        "--subject",
        "average",
        "--foot",
        "heel-toe",
        "--json",
    ]));
    assert_eq!(v["foot"], "heel-toe");
    for key in [
        "fit_rms_deg",
        "ankle_fit_rms_deg",
        "heel_off_percent",
        "toe_off_percent",
        "ankle_peak_plantarflexion_deg",
        "ankle_positive_work_j_per_kg",
        "restricted_eigenvalue",
        "spectral_radius",
        "speed",
        "stride_period",
        "early_touchdown_energy_ratio",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    // The measured gait (docs/foot.md): heel-off in the adults' 42-46 % (to a sample), the
    // ankle fitted within 5 deg, stable, an early touchdown costing the next step energy.
    let heel_off = v["heel_off_percent"].as_f64().unwrap();
    assert!((40.0..50.0).contains(&heel_off), "{heel_off}");
    assert!(v["ankle_fit_rms_deg"].as_f64().unwrap() < 5.0);
    assert!(v["spectral_radius"].as_f64().unwrap() < 1.0);
    assert!(v["early_touchdown_energy_ratio"].as_f64().unwrap() < 0.97);
    // What the foot cannot do yet is refused, naming the flag.
    cli::refused(
        &biped(&[
            "gait",
            "show",
            "--subject",
            "average",
            "--foot",
            "heel-toe",
            "--double-support",
        ]),
        &["--foot heel-toe", "--double-support"],
    );
    cli::refused(
        &biped(&["gait", "show", "--subject", "average", "--foot", "flat"]),
        &["flat", "round", "heel-toe"],
    );
    // Walks on the new foot: periodic at the designed period, with variability on the stream.
    let w = json(&biped(&[
        "walk",
        "--subject",
        "average",
        "--foot",
        "heel-toe",
        "--steps",
        "20",
        "--json",
    ]));
    let steps = w["steps"].as_array().expect("steps");
    assert_eq!(steps.len(), 20);
    let period = 0.5 * v["stride_period"].as_f64().unwrap();
    for s in steps {
        let d = s["duration"].as_f64().unwrap();
        // At the fixed point to the confirmation's tolerance (the orbit's eigenvalue 0.95 lets
        // its last digits settle slowly).
        assert!((d - period).abs() < 1e-4 * period, "{d} vs {period}");
    }
    let args = [
        "walk",
        "--subject",
        "average",
        "--foot",
        "heel-toe",
        "--version",
        "3",
        "--preset",
        "paper",
        "--steps",
        "20",
        "--json",
    ];
    let (a, b) = (json(&biped(&args)), json(&biped(&args)));
    assert_eq!(a, b, "the same stream gives the same walk");
    cli::refused(
        &biped(&[
            "walk",
            "--subject",
            "average",
            "--foot",
            "heel-toe",
            "--prosthesis",
            "passive",
        ]),
        &["--foot heel-toe", "--prosthesis"],
    );
}
