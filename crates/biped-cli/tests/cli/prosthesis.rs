//! `--prosthesis` on `biped walk` and `biped table1` (docs/prosthesis.md): the records, the
//! paired study's contract, and bad input refused naming the flag.

use super::*;
use biped_testkit::cli::{ok, refused, temp_dir};

/// The continuous oracle without limits walks the intact walk step for step (with the OSL's
/// 145 N·m the intact torques are clipped near some touchdowns, and the walk differs); the sampled one reports the
/// device's per-step figures, alternating roles.
#[test]
fn walk_with_a_device_reports_per_step_and_the_oracle_is_the_intact_walk() {
    let intact = json(&biped(&[
        "walk",
        "--subject",
        "fast",
        "--version",
        "3",
        "--steps",
        "20",
        "--json",
    ]));
    let oracle = json(&biped(&[
        "walk",
        "--subject",
        "fast",
        "--version",
        "3",
        "--steps",
        "20",
        "--prosthesis",
        "oracle",
        "--prosthesis-rate",
        "continuous",
        "--prosthesis-limits",
        "none",
        "--json",
    ]));
    let d = |v: &serde_json::Value| -> Vec<f64> {
        v["steps"]
            .as_array()
            .unwrap()
            .iter()
            .map(|s| s["duration"].as_f64().unwrap())
            .collect()
    };
    let (a, b) = (d(&intact), d(&oracle));
    assert_eq!(a.len(), 20);
    assert_eq!(a.len(), b.len());
    for (x, y) in a.iter().zip(&b) {
        assert!((x - y).abs() < 1e-9, "{x} {y}");
    }
    let sampled = json(&biped(&[
        "walk",
        "--subject",
        "average",
        "--steps",
        "6",
        "--prosthesis",
        "oracle",
        "--json",
    ]));
    assert_eq!(sampled["controller"], "oracle");
    assert_eq!(sampled["execution"]["mode"], "sampled");
    assert_eq!(sampled["execution"]["rate_hz"], 200.0);
    assert_eq!(sampled["limits"], "osl");
    let steps = sampled["steps"].as_array().unwrap();
    assert_eq!(steps.len(), 6, "{}", sampled["outcome"]);
    for (i, s) in steps.iter().enumerate() {
        let role = if i % 2 == 0 { "stance" } else { "swing" };
        assert_eq!(s["prosthesis_role"], role);
        for k in ["device_peak_torque_nm", "device_peak_speed_rad_s"] {
            let v = s[k].as_array().unwrap();
            assert_eq!(v.len(), 2);
            assert!(v.iter().all(|x| x.as_f64().unwrap() >= 0.0));
        }
        assert!(s["device_peak_torque_nm"][0].as_f64().unwrap() <= 145.0);
        assert!(s["device_net_work_j"].as_f64().unwrap().is_finite());
        assert!(s["samples"].as_u64().unwrap() > 50);
    }
    assert!(sampled["symmetry"]["step_time"].as_f64().unwrap().abs() < 5.0);
    // The stance foot's first peak of vertical force, per step and by leg: above body weight
    // (the heel strike's), and within a few per cent between the legs of the (symmetric)
    // oracle, as far as 5 ms samples read the spike after the strike.
    for leg in ["intact", "prosthetic"] {
        let p = sampled["grf_first_peak_bw"][leg].as_f64().unwrap();
        assert!(p > 1.0 && p < 3.0, "{leg}: {p}");
    }
    assert!(
        sampled["symmetry"]["grf_first_peak"]
            .as_f64()
            .unwrap()
            .abs()
            < 5.0
    );
    assert_eq!(
        sampled["symmetry"]["stance_time"],
        sampled["symmetry"]["step_time"]
    );
    for step in sampled["steps"].as_array().unwrap() {
        assert!(step["stance_grf_first_peak_bw"].as_f64().unwrap() > 1.0);
    }
    // The stride-RMS torque against the OSL's continuous rating.
    assert_eq!(sampled["continuous_rating_nm"][0], 29.0);
    let rms = sampled["rms_torque_nm"][0].as_f64().unwrap();
    let peak = steps
        .iter()
        .map(|s| s["device_peak_torque_nm"][0].as_f64().unwrap())
        .fold(0.0, f64::max);
    assert!(rms > 0.0 && rms <= peak, "{rms} {peak}");
}

/// `table1 --prosthesis` writes `prosthesis.json` with its contract, pairs the study's own
/// walks (the intact counts are Table I's) and adds a section to report.md.
#[test]
fn table1_with_a_device_writes_the_paired_study() {
    let dir = temp_dir("prosthesis-table1");
    let out = dir.join("study");
    let status = biped(&[
        "table1",
        "--sims",
        "4",
        "--steps",
        "20",
        "--seed",
        "3",
        "--versions",
        "3",
        "--prosthesis",
        "zero",
        "--out",
        out.to_str().unwrap(),
    ]);
    ok(&status);
    let p: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("prosthesis.json")).unwrap())
            .unwrap();
    assert_eq!(p["controller"], "zero");
    assert_eq!(p["rate_hz"], 200.0);
    let t: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("table1.json")).unwrap()).unwrap();
    let cells = p["cells"].as_array().unwrap();
    assert_eq!(cells.len(), 3);
    for c in cells {
        for k in [
            "intact_completed",
            "device_completed",
            "both",
            "only_intact",
            "only_device",
            "neither",
        ] {
            assert!(c[k].is_u64(), "{k}");
        }
        let sum: u64 = ["both", "only_intact", "only_device", "neither"]
            .iter()
            .map(|k| c[k].as_u64().unwrap())
            .sum();
        assert_eq!(sum, 4);
        let p = c["mcnemar_p"].as_f64().unwrap();
        assert!(p > 0.0 && p <= 1.0);
        let row = t["rows"]
            .as_array()
            .unwrap()
            .iter()
            .find(|r| r["subject"] == c["subject"] && r["version"] == c["version"])
            .unwrap();
        assert_eq!(row["completed"], c["intact_completed"]);
        // Free joints on one leg: no walk completes 20 steps.
        assert_eq!(c["device_completed"], 0);
    }
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(report.contains("With the prosthesis `zero`"));
    std::fs::remove_dir_all(&dir).ok();
}

/// Unknown controllers, bad files, rates, latencies, limits and roles are refused with exit 2
/// naming the flag, before any folder is written.
#[test]
fn bad_prosthesis_input_is_refused_naming_the_flag() {
    let dir = temp_dir("prosthesis-bad");
    let file = dir.join("c.toml");
    std::fs::write(&file, "controller = \"passive\"\n[knee]\nstiffness_nm_per_rad = 1e9\ndamping_nm_s_per_rad = 0\nequilibrium_deg = 0\n[ankle]\nstiffness_nm_per_rad = 1\ndamping_nm_s_per_rad = 0\nequilibrium_deg = 0\n").unwrap();
    let f = file.to_str().unwrap();
    for (args, needles) in [
        (
            vec!["--prosthesis", "nope"],
            vec!["--prosthesis", "oracle, zero, passive"],
        ),
        (
            vec!["--prosthesis", f],
            vec!["knee.stiffness_nm_per_rad", "0 to 10000"],
        ),
        (
            vec!["--prosthesis", "zero", "--prosthesis-rate", "0.5"],
            vec!["--prosthesis-rate", "1 to 100000"],
        ),
        (
            vec!["--prosthesis", "zero", "--prosthesis-rate", "fast"],
            vec!["--prosthesis-rate"],
        ),
        (
            vec!["--prosthesis", "zero", "--prosthesis-latency", "5000"],
            vec!["latency", "0 to 1000"],
        ),
        (
            vec!["--prosthesis", "zero", "--prosthesis-limits", "ossur"],
            vec!["--prosthesis-limits", "osl or none"],
        ),
        (
            vec!["--prosthesis", "zero", "--prosthesis-leg", "left"],
            vec!["--prosthesis-leg", "stance or swing"],
        ),
        (
            vec![
                "--prosthesis",
                "zero",
                "--double-support",
                "--gaits",
                "/nonexistent",
            ],
            vec!["--gaits", "bundled two-domain gaits"],
        ),
    ] {
        let mut a = vec!["walk", "--subject", "average", "--steps", "2"];
        a.extend(args);
        let out = biped(&a);
        refused(&out, &needles);
        assert_eq!(out.status.code(), Some(2), "{a:?}");
    }
    let study = dir.join("s");
    let out = biped(&[
        "table1",
        "--sims",
        "2",
        "--prosthesis",
        "nope",
        "--out",
        study.to_str().unwrap(),
    ]);
    refused(&out, &["--prosthesis"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(!study.exists(), "no folder before the device is checked");
    std::fs::remove_dir_all(&dir).ok();
}

/// `biped animate --prosthesis` draws the prosthetic leg in its own colour through the steps:
/// the stance leg's stroke is the prosthesis's in the steps it stands on it and the intact
/// leg's in the others; without a device the legs are drawn by role and no leg is orange.
#[test]
fn animate_draws_the_prosthetic_leg_in_its_own_colour() {
    let dir = temp_dir("animate-prosthesis");
    let with = dir.join("with.svg");
    let without = dir.join("without.svg");
    let w = with.to_str().unwrap();
    ok(&biped(&[
        "animate",
        "--steps",
        "3",
        "--prosthesis",
        "oracle",
        "--out",
        w,
    ]));
    ok(&biped(&[
        "animate",
        "--steps",
        "3",
        "--out",
        without.to_str().unwrap(),
    ]));
    let svg = std::fs::read_to_string(&with).unwrap();
    assert!(svg.contains("prosthesis `oracle` (orange)"));
    // The stance leg's colours through the frames: orange in the first step (the prosthesis
    // lands first), grey in the second, orange in the third.
    let stance = svg
        .split("attributeName=\"stroke\" values=\"")
        .nth(1)
        .and_then(|s| s.split('"').next())
        .unwrap();
    let mut runs: Vec<&str> = Vec::new();
    for c in stance.split(';') {
        if runs.last() != Some(&c) {
            runs.push(c);
        }
    }
    assert_eq!(runs, ["#ff7f0e", "#7f7f7f", "#ff7f0e"]);
    let plain = std::fs::read_to_string(&without).unwrap();
    assert!(!plain.contains("#ff7f0e"));
    std::fs::remove_dir_all(&dir).ok();
}

/// A study with a device shards, merges and resumes as any study: every record holds the walk
/// intact and with the device on its stream, and the paired study (`prosthesis.json`, the
/// report's section) of two merged shards and of a resumed run are the uninterrupted run's,
/// byte for byte; resuming with another device is refused naming `--prosthesis`.
#[test]
fn a_study_with_a_device_shards_merges_and_resumes_to_the_same_paired_study() {
    let base = temp_dir("prosthesis-shards");
    let dir = |d: &str| base.join(d).to_str().unwrap().to_string();
    let study = [
        "table1",
        "--sims",
        "3",
        "--steps",
        "12",
        "--seed",
        "4",
        "--versions",
        "2,3",
        "--subjects",
        "average",
        "--prosthesis",
        "oracle",
    ];
    let run = |extra: &[&str]| {
        let mut args: Vec<&str> = study.to_vec();
        args.extend_from_slice(extra);
        ok(&biped(&args));
    };
    let read = |d: &str, f: &str| std::fs::read_to_string(base.join(d).join(f)).unwrap();
    run(&["--out", &dir("whole")]);
    let paired = read("whole", "prosthesis.json");
    assert!(paired.contains("\"controller\": \"oracle\""));
    assert!(read("whole", "walks.jsonl").contains("\"device\":"));
    assert!(read("whole", "report.md").contains("With the prosthesis `oracle`"));
    run(&["--shard", "1/2", "--out", &dir("s1")]);
    run(&["--shard", "2/2", "--out", &dir("s2")]);
    assert!(!base.join("s1/prosthesis.json").exists());
    ok(&biped(&[
        "merge",
        &dir("s1"),
        &dir("s2"),
        "--out",
        &dir("merged"),
    ]));
    for f in ["prosthesis.json", "walks.jsonl", "report.md"] {
        assert_eq!(read("merged", f), read("whole", f), "{f}");
    }
    // Cut the records short, resume: the same.
    run(&["--out", &dir("cut")]);
    let full = read("cut", "walks.jsonl");
    let lines: Vec<&str> = full.lines().collect();
    std::fs::write(
        base.join("cut/walks.jsonl"),
        lines[..lines.len() / 2].join("\n") + "\n",
    )
    .unwrap();
    std::fs::remove_file(base.join("cut/prosthesis.json")).unwrap();
    run(&["--out", &dir("cut"), "--resume"]);
    assert_eq!(read("cut", "prosthesis.json"), paired);
    assert_eq!(read("cut", "walks.jsonl"), full);
    // Another device is another study.
    let mut other: Vec<&str> = study.to_vec();
    let last = other.len() - 1;
    other[last] = "zero";
    let cut = dir("cut");
    other.extend_from_slice(&["--out", &cut, "--resume"]);
    refused(&biped(&other), &["--prosthesis", "zero"]);
    std::fs::remove_dir_all(&base).ok();
}
