//! The double-support commands: `gait show --double-support` (the issue's fields), `walk
//! --double-support`, `eom --double-support` against the model's own dynamics, the figure, and
//! the refusals.

use super::*;
use biped_testkit::cli::{ok, refused, temp_dir};

#[test]
fn gait_show_double_support_json_has_the_issues_fields_in_their_ranges() {
    for subject in ["slow", "average", "fast"] {
        let v = json(&biped(&[
            "gait",
            "show",
            "--subject",
            subject,
            "--double-support",
            "--json",
        ]));
        let f = |k: &str| {
            v[k].as_f64()
                .unwrap_or_else(|| panic!("{subject}: no number `{k}`"))
        };
        assert_eq!(
            v["domains"],
            serde_json::json!(["double_support", "single_support"])
        );
        assert!(
            (0.09..=0.15).contains(&f("double_support_fraction")),
            "{subject}"
        );
        assert!((58.0..=66.0).contains(&f("toe_off_percent")), "{subject}");
        assert!(f("grf_peak_per_leg_bw") <= 1.25, "{subject}");
        assert!(f("grf_peak_total_bw") <= 1.5, "{subject}");
        assert!(f("restricted_eigenvalue") < 1.0, "{subject}");
        assert!(
            (f("speed") / f("target_speed") - 1.0).abs() < 0.01,
            "{subject}"
        );
        assert!(
            (f("stride_period") / f("target_stride_period") - 1.0).abs() < 0.01,
            "{subject}"
        );
        for k in ["grf_valley_per_leg_bw", "fit_rms_deg", "ankle_fit_rms_deg"] {
            assert!(f(k).is_finite() && f(k) > 0.0, "{subject}: {k}");
        }
    }
}

/// Issue 23's command as it stands: every subject's 100 steps repeat the periodic step (the
/// fixture's, computed at 1e-10) within the walks' accuracy bound at the default tolerance
/// (1e-5 s, docs/benchmarks.md "Accuracy and cost"; measured 8e-9 to 1.8e-6 s), and within
/// 1e-8 s at a tolerance of 1e-9 (measured 7e-11 to 7e-10 s).
#[test]
fn walk_double_support_repeats_the_periodic_step() {
    for (tolerance, bound) in [("1e-6", 1e-5), ("1e-9", 1e-8)] {
        for subject in ["slow", "average", "fast"] {
            let v = json(&biped(&[
                "walk",
                "--subject",
                subject,
                "--double-support",
                "--steps",
                "100",
                "--tolerance",
                tolerance,
                "--json",
            ]));
            assert_eq!(v["outcome"], "completed");
            let period = v["periodic_step"].as_f64().unwrap();
            let steps = v["steps"].as_array().unwrap();
            assert_eq!(steps.len(), 100);
            for s in steps {
                let d = s["duration"].as_f64().unwrap();
                assert!(
                    (d - period).abs() < bound,
                    "{subject} at {tolerance}: {d} against {period}"
                );
                assert!(s["double_support"].as_f64().unwrap() > 0.0);
            }
        }
    }
}

/// A variability version with double support: the study's walk of that simulation, step for
/// step (`walk --sim` replays `table1`'s walks), its draws of both domains, and `--gaits`
/// refused (the variability walks use the bundled two-domain gaits).
#[test]
fn walk_double_support_version_replays_the_studys_walk() {
    let dir = temp_dir("ds-table1");
    let out = dir.join("study");
    let status = biped(&[
        "table1",
        "--double-support",
        "--compare-double-support",
        "--versions",
        "3",
        "--subjects",
        "slow",
        "--sims",
        "2",
        "--steps",
        "12",
        "--seed",
        "5",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(
        status.status.success(),
        "{}",
        String::from_utf8_lossy(&status.stderr)
    );
    let study: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("study.json")).unwrap()).unwrap();
    assert_eq!(study["spec"]["double_support"], true);
    // Both models side by side at the end of report.md, and no Fig. 2 (single-support only).
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(report.contains("## Both models of double support"));
    assert!(report.contains("| | instantaneous | finite |"));
    assert!(!out.join("fig2.svg").exists());
    let lines = std::fs::read_to_string(out.join("walks.jsonl")).unwrap();
    let second: serde_json::Value =
        serde_json::from_str(lines.lines().find(|l| l.contains("\"sim\":1")).unwrap()).unwrap();
    let v = json(&biped(&[
        "walk",
        "--subject",
        "slow",
        "--double-support",
        "--version",
        "3",
        "--steps",
        "12",
        "--seed",
        "5",
        "--sim",
        "1",
        "--json",
    ]));
    assert_eq!(v["double_support"], true);
    let durations: Vec<f64> = v["steps"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["duration"].as_f64().unwrap())
        .collect();
    let recorded: Vec<f64> = second["durations"]
        .as_array()
        .unwrap()
        .iter()
        .map(|d| d.as_f64().unwrap())
        .collect();
    assert_eq!(durations, recorded);
    // One draw per double support and per single support entered.
    let ds = v["double_support_draws"].as_array().unwrap().len();
    let ss = v["draws"].as_array().unwrap().len();
    assert!(ds >= durations.len() && ss >= durations.len(), "{ds} {ss}");
    let out = biped(&[
        "walk",
        "--subject",
        "average",
        "--double-support",
        "--version",
        "2",
        "--gaits",
        "fixtures/gaits",
    ]);
    refused(&out, &["--gaits", "--double-support"]);
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn eom_double_support_other_foot_force_turns_the_body_about_the_stance_foot() {
    let v = json(&biped(&[
        "gait",
        "show",
        "--subject",
        "average",
        "--double-support",
        "--json",
    ]));
    let list = |k: &str| {
        v[k].as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap().to_string())
            .collect::<Vec<_>>()
            .join(",")
    };
    let (q, dq) = (list("q_plus"), list("dq_plus"));
    let e = json(&biped(&[
        "eom",
        "--model",
        "human6",
        "--double-support",
        "--q",
        &q,
        "--dq",
        &dq,
        "--u",
        "10,-5,20,0,-30",
        "--json",
    ]));
    for k in ["qdd", "force_stance", "force_other"] {
        assert!(e[k].is_array(), "missing {k}");
    }
    // Against an independent output, the plain equations of motion of `biped eom` at the same
    // state: their residual under the same torques is the contact's generalised force.
    let plain = json(&biped(&[
        "eom", "--model", "human6", "--q", &q, "--dq", &dq, "--json",
    ]));
    let d: Vec<Vec<f64>> = serde_json::from_value(plain["mass_matrix"].clone()).unwrap();
    let c: Vec<Vec<f64>> = serde_json::from_value(plain["coriolis"].clone()).unwrap();
    let g: Vec<f64> = serde_json::from_value(plain["gravity"].clone()).unwrap();
    let qdd: Vec<f64> = serde_json::from_value(e["qdd"].clone()).unwrap();
    let dqv: Vec<f64> = dq.split(',').map(|x| x.parse().unwrap()).collect();
    let u = [0.0, 10.0, -5.0, 20.0, 0.0, -30.0];
    // Row 0 of D q̈ + C q̇ + G − Γ is the generalised force of the other foot's contact force
    // on the unactuated coordinate: not zero in double support, zero in single support.
    let residual: Vec<f64> = (0..6)
        .map(|i| {
            (0..6)
                .map(|j| d[i][j] * qdd[j] + c[i][j] * dqv[j])
                .sum::<f64>()
                + g[i]
                - u[i]
        })
        .collect();
    // The whole body rolling on the stance foot (row 0) meets only the other foot's normal
    // force, with the distance between the feet as its lever: r₀ = λ_n · (that distance), the
    // step length at heel strike (about 0.6 m for these gaits).
    let other = e["force_other"][1].as_f64().unwrap();
    assert!(other > 1.0, "the other foot carries load: {other}");
    let lever = (residual[0] / other).abs();
    assert!((0.4..0.9).contains(&lever), "lever {lever} m");
    let stance = e["force_stance"][1].as_f64().unwrap();
    assert!(stance > 0.0 && stance.is_finite());
}

#[test]
fn eom_double_support_refuses_other_models_and_a_wrong_torque_count() {
    let out = biped(&[
        "eom",
        "--model",
        "compass",
        "--double-support",
        "--q",
        "0,0",
        "--dq",
        "0,0",
    ]);
    refused(&out, &["--double-support", "human6"]);
    assert_eq!(out.status.code(), Some(2));
    let out = biped(&[
        "eom",
        "--model",
        "human6",
        "--double-support",
        "--q",
        "0.3,-0.5,-0.1,-0.5,0.3,0.3",
        "--dq",
        "1,-2,1,0,-1,0",
        "--u",
        "1,2",
    ]);
    refused(&out, &["`u`", "5"]);
    let out = biped(&[
        "eom",
        "--model",
        "human6",
        "--q",
        "0,0,0,0,0,0",
        "--dq",
        "0,0,0,0,0,0",
        "--u",
        "1,2,3,4,5",
    ]);
    refused(&out, &["--double-support"]);
}

#[test]
fn gait_show_double_support_writes_the_ground_reaction_figure() {
    let dir = temp_dir("grf-figure");
    let out = biped(&[
        "gait",
        "show",
        "--subject",
        "slow",
        "--double-support",
        "--figure",
        dir.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let svg = std::fs::read_to_string(dir.join("grf_slow.svg")).unwrap();
    assert!(svg.contains("<svg") && svg.contains("Dorschky") && svg.contains("Winter"));
    assert!(dir.join("grf_slow.png").exists());
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `human-likeness --double-support`: the two-domain gait's long walk, with the leg's stance
/// running into the next double support, under the issue's ground-reaction bound.
#[test]
fn human_likeness_double_support_measures_the_two_domain_walk() {
    let v = json(&biped(&[
        "human-likeness",
        "--subject",
        "average",
        "--strides",
        "30",
        "--double-support",
        "--json",
    ]));
    assert_eq!(v["spec"]["double_support"], true);
    assert_eq!(v["steps_completed"], v["steps_requested"]);
    let m = |name: &str| {
        v["measures"]
            .as_array()
            .unwrap()
            .iter()
            .find(|m| m["name"] == name)
            .unwrap()["model"]
            .as_f64()
            .unwrap()
    };
    assert!(
        m("grf_peak_bw") > 1.0 && m("grf_peak_bw") <= 1.3,
        "{}",
        m("grf_peak_bw")
    );
    assert!(m("stride_time_cv_percent") > 0.0);
    // Without the flag it is the single-support gait's walk: its stance peak is far higher.
    let single = json(&biped(&[
        "human-likeness",
        "--subject",
        "average",
        "--strides",
        "30",
        "--json",
    ]));
    assert!(single["spec"].get("double_support").is_none());
    let single_peak = single["measures"]
        .as_array()
        .unwrap()
        .iter()
        .find(|m| m["name"] == "grf_peak_bw")
        .unwrap()["model"]
        .as_f64()
        .unwrap();
    assert!(single_peak > 1.5, "{single_peak}");
}

/// `variability calibrate|tune --double-support`: the kinematic calibration on the two-domain
/// gait's single support (its multipliers are not the shipped calibration's 1.0), and the λ
/// procedure walking the two-domain gait; both say so in their JSON and text.
#[test]
fn variability_calibrate_and_tune_take_the_two_domain_gait() {
    let ds = json(&biped(&[
        "variability",
        "calibrate",
        "--double-support",
        "--json",
    ]));
    assert_eq!(ds["double_support"], true);
    let knee = ds["multipliers"][1].as_f64().unwrap();
    assert!((knee - 0.487).abs() < 0.005, "{knee}");
    let ss = json(&biped(&["variability", "calibrate", "--json"]));
    assert!(ss.get("double_support").is_none());
    assert!((ss["multipliers"][1].as_f64().unwrap() - 1.0).abs() < 0.01);
    let out = biped(&[
        "variability",
        "calibrate",
        "--double-support",
        "--strides",
        "20",
    ]);
    ok(&out);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("two-domain gait's single support"), "{text}");
    let tune = json(&biped(&[
        "variability",
        "tune",
        "--double-support",
        "--sims",
        "1",
        "--steps",
        "5",
        "--json",
    ]));
    assert_eq!(tune["double_support"], true);
    assert_eq!(tune["trials"].as_array().unwrap().len(), 25);
}
