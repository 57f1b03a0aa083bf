//! `biped human-likeness` and `biped dfa` (the recorded quantities they rest on are tested in
//! `tests/human_likeness.rs`).

use super::{biped, json};
use biped_measures::WARM_UP_STEPS;
use biped_testkit::cli;
use std::process::Output;

fn fails_with(out: &Output, needle: &str) {
    cli::refused(out, &[needle]);
}

fn fixture(name: &str) -> String {
    format!(
        "{}/../../fixtures/nonan-stride-intervals/{name}",
        env!("CARGO_MANIFEST_DIR")
    )
}

#[test]
fn human_likeness_of_a_short_walk_agrees_with_biped_walk() {
    let strides = 20;
    let hl = json(&biped(&[
        "human-likeness",
        "--subject",
        "average",
        "--version",
        "3",
        "--strides",
        &strides.to_string(),
        "--seed",
        "7",
        "--json",
    ]));
    let steps = WARM_UP_STEPS + 2 * strides;
    let walk = json(&biped(&[
        "walk",
        "--subject",
        "average",
        "--version",
        "3",
        "--seed",
        "7",
        "--steps",
        &steps.to_string(),
        "--json",
    ]));
    assert!(
        hl["falls"].is_null(),
        "this walk completes: {}",
        hl["falls"]
    );
    let d: Vec<f64> = walk["steps"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["duration"].as_f64().unwrap())
        .collect();
    assert_eq!(d.len(), steps);
    let stride: Vec<f64> = d[WARM_UP_STEPS..]
        .chunks_exact(2)
        .map(|c| c[0] + c[1])
        .collect();
    let n = stride.len() as f64;
    let mean = stride.iter().sum::<f64>() / n;
    let sd = (stride.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
    let measure = |name: &str| -> serde_json::Value {
        hl["measures"]
            .as_array()
            .unwrap()
            .iter()
            .find(|m| m["name"] == name)
            .unwrap_or_else(|| panic!("{name}"))
            .clone()
    };
    for name in [
        "stride_time_mean_s",
        "stride_time_cv_percent",
        "stride_time_dfa_alpha",
        "step_length_cv_percent",
        "speed_mean_m_s",
        "speed_cv_percent",
        "hip_sd_deg",
        "knee_sd_deg",
        "ankle_sd_deg",
        "grf_peak_bw",
    ] {
        let m = measure(name);
        for key in [
            "model",
            "reference_low",
            "reference_high",
            "source",
            "within",
        ] {
            assert!(m.get(key).is_some(), "{name} lacks {key}");
        }
    }
    assert_eq!(hl["strides_measured"], strides);
    let m = measure("stride_time_mean_s")["model"].as_f64().unwrap();
    assert!((m - mean).abs() < 1e-12, "{m} against {mean}");
    let cv = measure("stride_time_cv_percent")["model"].as_f64().unwrap();
    assert!((cv - 100.0 * sd / mean).abs() < 1e-9, "{cv}");
    // 20 strides are too few for DFA: no value, and a note says how many are needed.
    assert!(measure("stride_time_dfa_alpha")["model"].is_null());
    let notes = hl["notes"].to_string();
    assert!(notes.contains("153"), "{notes}");
    // A verdict is exactly whether the value lies in the range.
    let g = measure("grf_peak_bw");
    let (v, lo, hi) = (
        g["model"].as_f64().unwrap(),
        g["reference_low"].as_f64().unwrap(),
        g["reference_high"].as_f64().unwrap(),
    );
    assert_eq!(g["within"].as_bool().unwrap(), lo <= v && v <= hi);
    // The text table has the same rows.
    let out = biped(&[
        "human-likeness",
        "--strides",
        "20",
        "--seed",
        "7",
        "--version",
        "periodic",
    ]);
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("| measure | model | adult reference (range) | source | within? |"));
    assert!(
        text.contains("stride time, CV [%] | 0"),
        "periodic: no variability\n{text}"
    );
}

#[test]
fn a_walk_that_falls_is_measured_up_to_its_fall() {
    // Version 1 falls within ten steps: nothing after the warm-up to measure, and it says so.
    let v = json(&biped(&[
        "human-likeness",
        "--version",
        "1",
        "--strides",
        "10",
        "--json",
    ]));
    let step = v["falls"].as_u64().expect("version 1 falls");
    assert!(step < 10);
    assert_eq!(v["strides_measured"], 0);
    assert!(v["notes"].to_string().contains("fell at step"));
    assert!(
        v["measures"]
            .as_array()
            .unwrap()
            .iter()
            .all(|m| m["model"].is_null() && m["within"].is_null())
    );
}

#[test]
fn human_likeness_rejects_bad_input() {
    fails_with(
        &biped(&["human-likeness", "--strides", "0"]),
        "`strides` = 0",
    );
    fails_with(
        &biped(&["human-likeness", "--strides", "18446744073709551615"]),
        "allowed 1 to 5000",
    );
    fails_with(
        &biped(&["human-likeness", "--version", "4"]),
        "invalid value '4' for '--version <VERSION>'",
    );
}

#[test]
fn dfa_reproduces_the_published_summary_of_the_adult_series() {
    for (file, n, cv, alpha) in [
        // α by the definition here (largest box ⌊N/9⌋ exactly); `summary_computed.csv`'s 0.943
        // and 0.957 come from a box list that ends one box smaller (a floating-point floor of
        // 10^log10(65) = 64.99…), reproduced in biped-measures' tests with that list.
        ("s206_selfpaced.csv", 589, 2.61, 0.9311),
        ("s208_selfpaced.csv", 652, 1.32, 0.9491),
    ] {
        let v = json(&biped(&["dfa", &fixture(file), "--json"]));
        assert_eq!(v["intervals"]["n"], n);
        assert!((v["intervals"]["cv_percent"].as_f64().unwrap() - cv).abs() < 0.005);
        assert!((v["dfa"]["alpha"].as_f64().unwrap() - alpha).abs() < 1e-4);
        let text = biped(&["dfa", &fixture(file)]);
        assert!(String::from_utf8_lossy(&text.stdout).contains("DFA alpha"));
    }
    // Column 2 is the default (the last); column 1 is the stride index, also positive.
    let v = json(&biped(&[
        "dfa",
        &fixture("s206_selfpaced.csv"),
        "--column",
        "2",
        "--json",
    ]));
    assert_eq!(v["intervals"]["n"], 589);
}

#[test]
fn dfa_reads_each_stride_series_of_a_walks_json() {
    // A walk's JSON, and its three stride series recomputed here from its steps.
    let dir = std::env::temp_dir().join(format!("biped-dfa-walk-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = biped(&[
        "walk",
        "--subject",
        "average",
        "--version",
        "3",
        "--steps",
        "340",
        "--seed",
        "3",
        "--json",
    ]);
    assert!(out.status.success());
    let file = dir.join("walk.json");
    std::fs::write(&file, &out.stdout).unwrap();
    let walk = json(&out);
    let steps = walk["steps"].as_array().unwrap();
    let get = |k: &str| -> Vec<f64> { steps.iter().map(|s| s[k].as_f64().unwrap()).collect() };
    let (d, l, v) = (get("duration"), get("length"), get("speed"));
    let pairs = |x: &[f64]| -> Vec<[f64; 2]> {
        x[WARM_UP_STEPS..]
            .chunks_exact(2)
            .map(|p| [p[0], p[1]])
            .collect()
    };
    let (dp, lp, vp) = (pairs(&d), pairs(&l), pairs(&v));
    let time: Vec<f64> = dp.iter().map(|p| p[0] + p[1]).collect();
    let length: Vec<f64> = lp.iter().map(|p| p[0] + p[1]).collect();
    let speed: Vec<f64> = dp
        .iter()
        .zip(&vp)
        .map(|(d, v)| (d[0] * v[0] + d[1] * v[1]) / (d[0] + d[1]))
        .collect();
    let path = file.to_str().unwrap();
    for (series, x) in [
        (None, &time),
        (Some("stride-time"), &time),
        (Some("stride-length"), &length),
        (Some("stride-speed"), &speed),
    ] {
        let mut args = vec!["dfa", path, "--json"];
        args.extend(series.iter().flat_map(|s| ["--series", *s]));
        let r = json(&biped(&args));
        assert_eq!(r["series"], series.unwrap_or("stride-time"));
        assert_eq!(r["intervals"]["n"], x.len());
        let mean = x.iter().sum::<f64>() / x.len() as f64;
        assert!((r["intervals"]["mean"].as_f64().unwrap() - mean).abs() < 1e-12);
        let a = biped_measures::dfa(x).unwrap().alpha;
        assert_eq!(r["dfa"]["alpha"].as_f64().unwrap(), a);
    }
    // Its text names the series and unit; the CSV recordings' report has no `series`.
    let text = biped(&["dfa", path, "--series", "stride-length"]);
    assert!(String::from_utf8_lossy(&text.stdout).contains("stride-length: N 165 strides"));
    assert!(String::from_utf8_lossy(&text.stdout).contains(" m, SD"));
    let csv = json(&biped(&["dfa", &fixture("s206_selfpaced.csv"), "--json"]));
    assert!(csv.get("series").is_none());
    // Refused: an unknown series, a series other than stride time of a recording, a column of
    // a walk, a JSON without steps.
    fails_with(
        &biped(&["dfa", path, "--series", "step-time"]),
        "stride-time, stride-length, stride-speed",
    );
    fails_with(
        &biped(&[
            "dfa",
            &fixture("s206_selfpaced.csv"),
            "--series",
            "stride-speed",
        ]),
        "allowed stride-time only",
    );
    fails_with(&biped(&["dfa", path, "--column", "2"]), "column");
    let bad = dir.join("bad.json");
    std::fs::write(&bad, "{\"subject\": \"average\"}").unwrap();
    fails_with(&biped(&["dfa", bad.to_str().unwrap()]), "steps");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn human_likeness_takes_persistent_offsets_from_a_file() {
    let candidate = format!(
        "{}/../../fixtures/variability/persistence_candidate.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    let args = ["human-likeness", "--strides", "30", "--seed", "4", "--json"];
    let off = json(&biped(&args));
    assert!(off["spec"].get("persistence").is_none());
    let mut with = args.to_vec();
    with.extend(["--persistence", &candidate]);
    let on = json(&biped(&with));
    assert_eq!(on["spec"]["persistence"]["hurst"], 0.95);
    assert_eq!(on["strides_measured"], 30);
    assert_ne!(
        on["gait"]["stride_time"]["mean"],
        off["gait"]["stride_time"]["mean"]
    );
    // A bad file names the field and its range; a missing one, the file.
    let dir = std::env::temp_dir().join(format!("biped-persist-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bad = dir.join("bad.toml");
    std::fs::write(&bad, "hurst = 0.99\noffset = [0.0, 0.0, 0.0, 0.0, 0.0]\n").unwrap();
    let mut refused = args.to_vec();
    refused.extend(["--persistence", bad.to_str().unwrap()]);
    fails_with(&biped(&refused), "persistence.hurst");
    fails_with(&biped(&refused), "0.5 <= hurst <= 0.95");
    let mut missing = args.to_vec();
    missing.extend(["--persistence", "/nonexistent/p.toml"]);
    fails_with(&biped(&missing), "/nonexistent/p.toml");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn dfa_rejects_bad_files() {
    let dir = std::env::temp_dir().join(format!("biped-dfa-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let write = |name: &str, text: &str| {
        let p = dir.join(name);
        std::fs::write(&p, text).unwrap();
        p.to_str().unwrap().to_string()
    };
    fails_with(&biped(&["dfa", &write("empty.csv", "")]), "empty");
    fails_with(
        &biped(&["dfa", &write("word.csv", "1,1.1\n2,abc\n")]),
        "line 2",
    );
    let short: String = (1..=100).map(|i| format!("{i},1.{i:03}\n")).collect();
    fails_with(&biped(&["dfa", &write("short.csv", &short)]), "153");
    fails_with(
        &biped(&["dfa", &write("neg.csv", "1,1.1\n2,-1.0\n")]),
        "line 2",
    );
    fails_with(
        &biped(&["dfa", &fixture("s206_selfpaced.csv"), "--column", "3"]),
        "column",
    );
    fails_with(&biped(&["dfa", "/nonexistent/file.csv"]), "cannot read");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn every_fall_records_the_step_before_it() {
    let dir = std::env::temp_dir().join(format!("biped-falls-{}", std::process::id()));
    let out = biped(&[
        "table1",
        "--versions",
        "1",
        "--subjects",
        "average",
        "--sims",
        "3",
        "--steps",
        "20",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let gait = json(&biped(&["gait", "show", "--subject", "average", "--json"]));
    let (stride, speed) = (
        gait["stride_period"].as_f64().unwrap(),
        gait["speed"].as_f64().unwrap(),
    );
    let lines = std::fs::read_to_string(dir.join("walks.jsonl")).unwrap();
    let mut checked = 0;
    for line in lines.lines() {
        let l: serde_json::Value = serde_json::from_str(line).unwrap();
        if l["completed"].as_bool().unwrap() {
            assert!(l.get("before_fall").is_none());
            continue;
        }
        // Version 1 always completes a step before it falls.
        let b = &l["before_fall"];
        let last = |key: &str| l[key].as_array().unwrap().last().unwrap().as_f64().unwrap();
        assert!(
            (b["duration_ratio"].as_f64().unwrap() - last("durations") / (stride / 2.0)).abs()
                < 1e-12
        );
        assert!((b["speed_ratio"].as_f64().unwrap() - last("speeds") / speed).abs() < 1e-12);
        // s⁻ is the replayed walk's last completed step's.
        let index = l["sim"].as_u64().unwrap().to_string();
        let w = json(&biped(&[
            "walk",
            "--subject",
            "average",
            "--version",
            "1",
            "--steps",
            "20",
            "--walk",
            &index,
            "--json",
        ]));
        let steps = w["steps"].as_array().unwrap();
        let s_minus = steps.last().unwrap()["s_minus"].as_f64().unwrap();
        assert_eq!(b["s_minus"].as_f64().unwrap(), s_minus);
        checked += 1;
    }
    assert_eq!(checked, 3, "version 1 falls within 20 steps");
    let report = std::fs::read_to_string(dir.join("report.md")).unwrap();
    assert!(report.contains("## How the walks fell"));
    assert!(report.contains("| 1 | 3 | 3 |"), "{report}");
    std::fs::remove_dir_all(&dir).ok();
}
