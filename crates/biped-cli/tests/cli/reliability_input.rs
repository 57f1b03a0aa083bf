//! Bad input gives a clear error naming the field and its allowed range, never a panic, and
//! nothing non-finite is printed as a result; the program needs no files of the checkout.

use super::biped;
use biped_testkit::cli;
use serde_json::{Value, json};
use std::path::{Path, PathBuf};
use std::process::Command;

/// `args` fail with a non-zero exit, without a panic, with every one of `needles` in stderr
/// and nothing on stdout.
fn refused(args: &[&str], needles: &[&str]) {
    let out = biped(args);
    cli::refused(&out, needles);
    assert!(
        out.stdout.is_empty(),
        "{args:?} printed a result: {}",
        String::from_utf8_lossy(&out.stdout)
    );
}

/// A fresh empty folder of this test.
fn temp_dir(name: &str) -> PathBuf {
    cli::temp_dir(&format!("reliability-input-{name}"))
}

fn committed_gait(subject: &str) -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../fixtures/gaits")
        .join(format!("{subject}.json"));
    std::fs::read_to_string(path).expect("committed gait fixture")
}

fn set(v: &mut Value, pointer: &str, new: Value) {
    *v.pointer_mut(pointer)
        .unwrap_or_else(|| panic!("{pointer}")) = new;
}

#[test]
fn malformed_gait_files_name_the_field_and_the_expected_shape() {
    let good: Value = serde_json::from_str(&committed_gait("average")).unwrap();
    type Corrupt = Box<dyn Fn(&mut Value)>;
    let cases: Vec<(&str, Corrupt, &[&str])> = vec![
        (
            "two-entry q_minus",
            Box::new(|v| set(v, "/q_minus", json!([0.1, 0.2]))),
            &["`q_minus`", "has 2 entries", "expected 6"],
        ),
        (
            "null in q_plus",
            Box::new(|v| set(v, "/q_plus/3", Value::Null)),
            &["`q_plus[3]`", "null", "finite number"],
        ),
        (
            "missing dq_minus",
            Box::new(|v| {
                v.as_object_mut().unwrap().remove("dq_minus");
            }),
            &["`dq_minus`", "missing"],
        ),
        (
            "negative step period",
            Box::new(|v| set(v, "/step_period", json!(-0.54))),
            &["`step_period`", "-0.54", "0 < step_period"],
        ),
        (
            "step period as a string",
            Box::new(|v| set(v, "/step_period", json!("0.54"))),
            &["`step_period`", "string", "finite number"],
        ),
        (
            "zero speed",
            Box::new(|v| set(v, "/speed", json!(0.0))),
            &["`speed`", "> 0"],
        ),
        (
            "short Bezier row",
            Box::new(|v| set(v, "/alpha/2", json!([0.1, 0.2, 0.3, 0.4, 0.5]))),
            &["`alpha[2]`", "has 5 entries", "expected 6"],
        ),
        (
            "huge Bezier coefficient",
            Box::new(|v| set(v, "/alpha/0/4", json!(1e300))),
            &["`alpha[0][4]`", "1e300", "2 pi rad"],
        ),
        (
            "four Bezier rows",
            Box::new(|v| {
                v["alpha"].as_array_mut().unwrap().pop();
            }),
            &["`alpha`", "4 rows", "expected 5"],
        ),
        (
            "Bezier row not an array",
            Box::new(|v| set(v, "/alpha/0", json!(1.0))),
            &["`alpha[0]`", "expected an array"],
        ),
        (
            "null eigenvalue",
            Box::new(|v| set(v, "/eigenvalues/1/re", Value::Null)),
            &["`eigenvalues[1].re`", "null"],
        ),
        (
            "too few eigenvalues",
            Box::new(|v| {
                v["eigenvalues"].as_array_mut().unwrap().truncate(3);
            }),
            &["`eigenvalues`", "has 3 entries", "expected 12"],
        ),
        (
            "negative mass",
            Box::new(|v| set(v, "/params/m_hat", json!(-47.0))),
            &["`params.m_hat`", "-47", "allowed >= 0"],
        ),
        (
            "unknown parameter",
            Box::new(|v| {
                v["params"]["m_torso"] = json!(1.0);
            }),
            &["`params.m_torso`", "not a field"],
        ),
        (
            "friction margin above one",
            Box::new(|v| set(v, "/settings/friction_margin", json!(2.0))),
            &["`settings.friction_margin`", "0 < friction_margin <= 1"],
        ),
        (
            "fractional sample count",
            Box::new(|v| set(v, "/settings/samples", json!(2.5))),
            &["`settings.samples`", "whole number"],
        ),
        (
            "theta minus before theta plus",
            Box::new(|v| set(v, "/theta_minus", json!(-0.5))),
            &["`theta_minus`", "< theta_minus"],
        ),
        (
            "stride not two steps",
            Box::new(|v| set(v, "/stride_period", json!(3.0))),
            &["`stride_period`", "2 x step_period"],
        ),
        (
            "angle out of range",
            Box::new(|v| set(v, "/q_plus/0", json!(1e300))),
            &["`q_plus[0]`", "1e300", "pi rad"],
        ),
        (
            "another subject's gait",
            Box::new(|v| set(v, "/subject", json!("slow"))),
            &["`subject`", "\"slow\"", "\"average\""],
        ),
        (
            "unknown subject",
            Box::new(|v| set(v, "/subject", json!("medium"))),
            &["`subject`", "medium", "allowed"],
        ),
        (
            "not an object",
            Box::new(|v| *v = json!([1, 2, 3])),
            &["average.json"],
        ),
    ];
    let dir = temp_dir("gaits");
    let file = dir.join("average.json");
    let d = dir.to_str().unwrap();
    for (what, corrupt, needles) in &cases {
        let mut v = good.clone();
        corrupt(&mut v);
        std::fs::write(&file, serde_json::to_string_pretty(&v).unwrap()).unwrap();
        let mut expected = vec!["average.json"];
        expected.extend_from_slice(needles);
        for args in [
            vec!["walk", "--subject", "average", "--gaits", d, "--steps", "2"],
            vec![
                "walk",
                "--subject",
                "average",
                "--gaits",
                d,
                "--version",
                "3",
                "--steps",
                "2",
            ],
            vec!["gait", "show", "--subject", "average", "--gaits", d],
        ] {
            let out = biped(&args);
            let err = String::from_utf8_lossy(&out.stderr);
            assert!(!out.status.success(), "{what}: {args:?} should fail");
            assert!(
                !err.contains("panicked"),
                "{what}: {args:?} panicked: {err}"
            );
            for needle in &expected {
                assert!(
                    err.contains(needle),
                    "{what}: stderr `{err}` lacks `{needle}`"
                );
            }
        }
    }
    // Text corruptions JSON cannot hold as values: a number out of f64 range (inf) and a
    // truncated file are reported with the line they are on.
    let text = committed_gait("average");
    for (what, bad, needles) in [
        (
            "infinite step period",
            text.replace("\"step_period\": 0.", "\"step_period\": 1e999"),
            &["out of range", "step_period"][..],
        ),
        (
            "truncated",
            text[..text.len() / 2].to_string(),
            &["EOF", "line"][..],
        ),
        (
            "NaN literal",
            text.replace("\"speed\": 1.", "\"speed\": NaN"),
            &["speed"][..],
        ),
    ] {
        assert_ne!(bad, text, "{what}: the corruption applies");
        std::fs::write(&file, bad).unwrap();
        let mut expected = vec!["average.json"];
        expected.extend_from_slice(needles);
        refused(
            &["gait", "show", "--subject", "average", "--gaits", d],
            &expected,
        );
    }
    // The committed file read from a folder is accepted and gives the bundled result.
    std::fs::write(&file, committed_gait("average")).unwrap();
    let from_dir = biped(&[
        "gait",
        "show",
        "--subject",
        "average",
        "--gaits",
        d,
        "--json",
    ]);
    let bundled = biped(&["gait", "show", "--subject", "average", "--json"]);
    assert!(from_dir.status.success() && bundled.status.success());
    assert_eq!(from_dir.stdout, bundled.stdout);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn huge_finite_input_is_an_error_naming_the_input_not_a_nan_result() {
    let huge6 = "1e308,1e308,1e308,1e308,1e308,1e308";
    for json in [false, true] {
        let mut args = vec![
            "eom",
            "--model",
            "human6",
            "--q",
            "0,0,0,0,0,0",
            "--dq",
            huge6,
        ];
        if json {
            args.push("--json");
        }
        refused(&args, &["`--dq`", "is too large", "is not finite"]);
        let mut args = vec![
            "impact", "--model", "compass", "--q", "0.3,-0.3", "--dq", "1e308,1",
        ];
        if json {
            args.push("--json");
        }
        refused(
            &args,
            &["`--dq` entry 0 (1e308)", "`dq_plus[0]`", "not finite (NaN)"],
        );
    }
    refused(
        &[
            "eom",
            "--model",
            "human6",
            "--q",
            "0,0,0,0,0,0",
            "--dq",
            "1e200,0,0,0,0,0",
        ],
        &[
            "`--dq` entry 0 (1e200)",
            "`kinetic_energy` computed from it is not finite",
        ],
    );
    // A finite but absurd parameter.
    let dir = temp_dir("params");
    let params = dir.join("compass.json");
    std::fs::write(
        &params,
        r#"{"m_hip": 1e308, "m_leg": 5.0, "a": 0.5, "b": 0.5, "g": 9.81, "slope": 0.0525}"#,
    )
    .unwrap();
    let p = params.to_str().unwrap();
    refused(
        &[
            "eom", "--model", "compass", "--q", "0.1,-0.1", "--dq", "1,1", "--params", p,
        ],
        &[
            "`--params` field `m_hip`",
            "`mass_matrix[0][0]`",
            "not finite (inf)",
        ],
    );
    refused(
        &[
            "impact", "--model", "compass", "--q", "0.1,-0.1", "--dq", "1,1", "--params", p,
        ],
        &["impact"],
    );
    // A parameter of the wrong type is named.
    std::fs::write(
        &params,
        r#"{"m_hip": null, "m_leg": 5.0, "a": 0.5, "b": 0.5, "g": 9.81, "slope": 0.0525}"#,
    )
    .unwrap();
    refused(
        &[
            "eom", "--model", "compass", "--q", "0.1,-0.1", "--dq", "1,1", "--params", p,
        ],
        &["`m_hip`", "null", "finite number"],
    );
    std::fs::remove_dir_all(&dir).ok();
    // Ordinary input still gives a finite physical impact.
    let out = biped(&[
        "impact", "--model", "compass", "--q", "0.3,-0.3", "--dq", "1,1",
    ]);
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(!text.contains("NaN") && !text.contains("inf"), "{text}");
}

#[test]
fn passive_slope_and_guess_are_checked_against_their_ranges_before_solving() {
    for (slope, echo) in [
        ("inf", "`slope` = inf"),
        ("1e308", "`slope` = 1e308"),
        ("0.9", "`slope` = 0.9"),
        ("-inf", "`slope` = -inf"),
    ] {
        let arg = format!("--slope={slope}");
        refused(
            &["passive", "--model", "compass", &arg],
            &[echo, "0 < slope < pi/4"],
        );
    }
    refused(
        &["passive", "--model", "roundfoot", "--slope=NaN"],
        &["`slope` = NaN", "downhill"],
    );
    for (guess, needles) in [
        ("1e308,0,0,0", &["`guess` entry 0", "1e308", "pi/2"][..]),
        ("0.2,-2,1,0", &["`guess` entry 1", "-2.0", "pi/2"][..]),
        ("0.2,-0.2,1e10,0", &["`guess` entry 2", "100 rad/s"][..]),
        (
            "0.2,-0.2,1,-1e308",
            &["`guess` entry 3", "-1e308", "100 rad/s"][..],
        ),
    ] {
        refused(
            &["passive", "--model", "compass", "--guess", guess],
            needles,
        );
    }
}

/// Copy the program away from the checkout and run it from another folder: every dataset it
/// needs is compiled in.
#[test]
fn a_copied_binary_needs_no_files_of_the_checkout() {
    let bin_dir = temp_dir("bin");
    let run_dir = temp_dir("run");
    let copy = bin_dir.join("biped");
    std::fs::copy(env!("CARGO_BIN_EXE_biped"), &copy).expect("copy the binary");
    // The binary holds no path into the source tree to read data from.
    let bytes = std::fs::read(&copy).unwrap();
    let needle = b"../../fixtures";
    assert!(
        !bytes.windows(needle.len()).any(|w| w == needle),
        "the binary refers to the checkout's fixtures"
    );
    for args in [
        &[
            "walk",
            "--subject",
            "average",
            "--version",
            "3",
            "--steps",
            "3",
            "--json",
        ][..],
        &["walk", "--subject", "slow", "--steps", "2", "--json"][..],
        &["gait", "show", "--subject", "fast", "--json"][..],
        &["variability", "calibrate", "--strides", "5", "--json"][..],
    ] {
        let out = Command::new(&copy)
            .args(args)
            .current_dir(&run_dir)
            .output()
            .expect("the copy runs");
        assert!(
            out.status.success(),
            "{args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        // The same bytes as the program in place.
        assert_eq!(out.stdout, biped(args).stdout, "{args:?}");
    }
    std::fs::remove_dir_all(&bin_dir).ok();
    std::fs::remove_dir_all(&run_dir).ok();
}
