//! The model commands: `eom`, `impact`, `passive`.

use super::*;

#[test]
fn eom_json_has_the_documented_fields_and_the_compass_closed_form() {
    let out = biped(&[
        "eom", "--model", "compass", "--q", "0.3,-0.2", "--dq", "1.0,-2.0", "--json",
    ]);
    let v = json(&out);
    for key in [
        "mass_matrix",
        "coriolis",
        "gravity",
        "kinetic_energy",
        "potential_energy",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    // M12 = −m l b cos(θ_st − θ_sw) with m = 5, l = 1, b = 0.5.
    let m12 = v["mass_matrix"][0][1].as_f64().unwrap();
    assert!((m12 + 2.5 * (0.5f64).cos()).abs() < 1e-12, "{m12}");
    let ke = v["kinetic_energy"].as_f64().unwrap();
    let m11 = v["mass_matrix"][0][0].as_f64().unwrap();
    let m22 = v["mass_matrix"][1][1].as_f64().unwrap();
    let expect = 0.5 * (m11 * 1.0 + 2.0 * m12 * 1.0 * -2.0 + m22 * 4.0);
    assert!((ke - expect).abs() < 1e-12);
}

#[test]
fn eom_human6_table_and_subject() {
    let out = biped(&[
        "eom",
        "--model",
        "human6",
        "--subject",
        "fast",
        "--q",
        "0.1,-0.2,-0.1,-0.3,0.05,0",
        "--dq",
        "-1,2,0,1,0,0",
    ]);
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("mass matrix D(q)") && text.contains("kinetic energy"),
        "{text}"
    );
}

#[test]
fn eom_params_file_round_trip_and_validation() {
    let dir = std::env::temp_dir().join(format!("biped-cli-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let good = dir.join("roundfoot.json");
    std::fs::write(&good, r#"{"m_hip":2.0,"m_leg":0.5,"c":0.5,"inertia":0.02,"l":1.0,"radius":0.1,"g":1.0,"slope":0.0}"#).unwrap();
    let v = json(&biped(&[
        "eom",
        "--model",
        "roundfoot",
        "--q",
        "0,0",
        "--dq",
        "0,0",
        "--params",
        good.to_str().unwrap(),
        "--json",
    ]));
    // Standing: V = g (M (l + r) + 2 m (l + r − c)) = 1·(2·1.1 + 1.0·0.6).
    assert!((v["potential_energy"].as_f64().unwrap() - 2.8).abs() < 1e-12);

    let bad = dir.join("bad.json");
    std::fs::write(&bad, r#"{"m_hip":2.0,"m_leg":-0.5,"c":0.5,"inertia":0.02,"l":1.0,"radius":0.1,"g":1.0,"slope":0.0}"#).unwrap();
    let out = biped(&[
        "eom",
        "--model",
        "roundfoot",
        "--q",
        "0,0",
        "--dq",
        "0,0",
        "--params",
        bad.to_str().unwrap(),
    ]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("m_leg") && err.contains("> 0"), "{err}");

    let foreign = dir.join("foreign.json");
    std::fs::write(&foreign, r#"{"m_hip":2.0}"#).unwrap();
    let out = biped(&[
        "eom",
        "--model",
        "compass",
        "--q",
        "0,0",
        "--dq",
        "0,0",
        "--params",
        foreign.to_str().unwrap(),
    ]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("missing field"));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn eom_bad_input_gives_clear_errors() {
    let cases: &[(&[&str], &str)] = &[
        (
            &["eom", "--model", "nope", "--q", "0", "--dq", "0"],
            "possible values",
        ),
        (
            &[
                "eom",
                "--model",
                "human6",
                "--q",
                "0,0",
                "--dq",
                "0,0,0,0,0,0",
            ],
            "needs 6",
        ),
        (
            &["eom", "--model", "compass", "--q", "inf,0", "--dq", "0,0"],
            "finite",
        ),
        (
            &["eom", "--model", "compass", "--q", "0,x", "--dq", "0,0"],
            "entry 1",
        ),
        (
            &[
                "eom",
                "--model",
                "compass",
                "--q",
                "0,0",
                "--dq",
                "0,0",
                "--subject",
                "slow",
            ],
            "--subject",
        ),
        (
            &[
                "eom",
                "--model",
                "compass",
                "--q",
                "0,0",
                "--dq",
                "0,0",
                "--params",
                "/nonexistent.json",
            ],
            "parameter file",
        ),
    ];
    for (args, needle) in cases {
        let out = biped(args);
        assert!(!out.status.success(), "{args:?} succeeded");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(needle), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{args:?} panicked: {err}");
    }
}

#[test]
fn impact_json_conserves_what_it_should() {
    let v = json(&biped(&[
        "impact",
        "--model",
        "compass",
        "--q",
        "0.2525,-0.1475",
        "--dq",
        "2,-1",
        "--json",
    ]));
    for key in ["q_plus", "dq_plus", "impulse"] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    // The legs swap.
    assert_eq!(v["q_plus"][0].as_f64().unwrap(), -0.1475);
    assert!(v["impulse"]["normal"].as_f64().unwrap() > 0.0);
    assert!(v["impulse"]["tangential"].is_f64());
    let out = biped(&[
        "impact", "--model", "human6", "--q", "0.1,0.2", "--dq", "0,0",
    ]);
    assert!(!out.status.success());
}

#[test]
fn passive_compass_gait_and_its_errors() {
    let v = json(&biped(&["passive", "--model", "compass", "--json"]));
    for key in [
        "fixed_point",
        "step_period",
        "step_length",
        "speed",
        "eigenvalues",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    assert!((v["step_period"].as_f64().unwrap() - 0.73446).abs() < 1e-4);
    let eig = v["eigenvalues"].as_array().unwrap();
    assert_eq!(eig.len(), 4);
    assert!(eig.iter().all(|e| e["re"].is_f64() && e["im"].is_f64()));
    assert_eq!(v["stable"], serde_json::Value::Bool(true));
    // A user guess reaches the same gait.
    let g = json(&biped(&[
        "passive",
        "--model",
        "compass",
        "--guess",
        "-0.2,0.3,1.0,0.3",
        "--json",
    ]));
    let a = v["fixed_point"]["dq"][0].as_f64().unwrap();
    let b = g["fixed_point"]["dq"][0].as_f64().unwrap();
    assert!((a - b).abs() < 1e-8, "{a} vs {b}");
    for (args, needle) in [
        (
            vec!["passive", "--model", "compass", "--slope", "-0.1"],
            "downhill",
        ),
        (
            vec!["passive", "--model", "compass", "--guess", "1,2,3"],
            "needs 4",
        ),
        (vec!["passive", "--model", "human6"], "possible values"),
    ] {
        let out = biped(&args);
        assert!(!out.status.success(), "{args:?}");
        assert!(
            String::from_utf8_lossy(&out.stderr).contains(needle),
            "{args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
}
