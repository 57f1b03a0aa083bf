//! `biped sweep`, `biped merge` of sweep shards and `biped calibrate`: deterministic whatever
//! the threads or shards, resumable, refusing what does not belong, and the issue's example file
//! running as written.

use super::biped;
use biped_testkit::cli::{self, ok};
use std::path::{Path, PathBuf};
use std::process::Output;

fn fails_with(out: &Output, needle: &str) {
    cli::refused(out, &[needle]);
}

fn temp(name: &str) -> PathBuf {
    cli::temp_dir(&format!("sweep-{name}"))
}

fn write(dir: &Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.to_str().unwrap().to_string()
}

/// Variability axes only: the bundled gaits, no design, so it is quick.
const SMALL: &str = r#"
seed = 3
sims = 1
steps = 8
strides = 12
long_walks = 2
lhs_points = 2
[axes]
"variability.magnitude_scale" = [0.5, 1.0, 1.5]
"variability.hip_scale" = { low = 0.5, high = 1.5 }
"#;

#[test]
fn a_sweep_is_the_same_on_any_threads_as_shards_and_after_a_resume() {
    let base = temp("det");
    let cfg = write(&base, "small.toml", SMALL);
    let run = |name: &str, extra: &[&str]| -> PathBuf {
        let out = base.join(name);
        let mut args = vec!["sweep", "--config", &cfg, "--out", out.to_str().unwrap()];
        args.extend_from_slice(extra);
        ok(&biped(&args));
        out
    };
    let one = run("one", &["--threads", "1"]);
    let two = run("two", &["--threads", "2"]);
    let json = |d: &Path| std::fs::read_to_string(d.join("sweep.json")).unwrap();
    assert_eq!(
        json(&one),
        json(&two),
        "sweep.json depends on the thread count"
    );
    let v: serde_json::Value = serde_json::from_str(&json(&one)).unwrap();
    assert_eq!(v["points"].as_array().unwrap().len(), 6);
    // Two long walks per subject: the count of those without a fall is recorded.
    for p in v["points"].as_array().unwrap() {
        for h in p["human"].as_array().unwrap() {
            let n = h["measures"]["long_walks_without_fall"].as_f64().unwrap();
            assert!((0.0..=2.0).contains(&n), "{h}");
            // Every walk completes exactly when the smallest completed fraction is 1.
            let fewest = h["measures"]["completed_fraction"].as_f64().unwrap();
            assert_eq!(n == 2.0, fewest == 1.0, "{h}");
        }
    }
    // Two shards merged.
    let a = run("a", &["--shard", "1/2"]);
    let b = run("b", &["--shard", "2/2"]);
    let merged = base.join("merged");
    ok(&biped(&[
        "merge",
        a.to_str().unwrap(),
        b.to_str().unwrap(),
        "--out",
        merged.to_str().unwrap(),
    ]));
    assert_eq!(
        json(&one),
        json(&merged),
        "merged shards differ from the whole sweep"
    );
    // An interrupted sweep (its last two records lost, the last line cut short) resumes to the
    // same result.
    let cut = base.join("cut");
    std::fs::create_dir_all(&cut).unwrap();
    std::fs::copy(one.join("sweep_config.json"), cut.join("sweep_config.json")).unwrap();
    let lines = std::fs::read_to_string(one.join("sweep.jsonl")).unwrap();
    let kept: Vec<&str> = lines.lines().take(4).collect();
    std::fs::write(cut.join("sweep.jsonl"), kept.join("\n") + "\n{\"index\":4,").unwrap();
    ok(&biped(&[
        "sweep",
        "--config",
        &cfg,
        "--out",
        cut.to_str().unwrap(),
        "--resume",
    ]));
    assert_eq!(json(&one), json(&cut));
    // An edited record is refused on resume, naming the file and line.
    let edited = lines.replacen("\"completed\":", "\"completed\":9", 1);
    std::fs::write(cut.join("sweep.jsonl"), edited).unwrap();
    fails_with(
        &biped(&[
            "sweep",
            "--config",
            &cfg,
            "--out",
            cut.to_str().unwrap(),
            "--resume",
        ]),
        "sweep.jsonl",
    );
    // Resume with another config: refused, naming what differs.
    let other = write(&base, "other.toml", &SMALL.replace("seed = 3", "seed = 4"));
    fails_with(
        &biped(&[
            "sweep",
            "--config",
            &other,
            "--out",
            one.to_str().unwrap(),
            "--resume",
        ]),
        "`seed`: the folder's sweep has 3, this run 4",
    );
    // A finished sweep is not overwritten without --force.
    fails_with(
        &biped(&["sweep", "--config", &cfg, "--out", one.to_str().unwrap()]),
        "--force",
    );
    // calibrate ranks it and prints the choice; a shard alone is refused.
    let c = biped(&["calibrate", "--sweep", one.to_str().unwrap()]);
    ok(&c);
    assert!(String::from_utf8_lossy(&c.stdout).contains("chosen: point"));
    fails_with(
        &biped(&["calibrate", "--sweep", a.to_str().unwrap()]),
        "merge the shards first",
    );
    let csv = std::fs::read_to_string(one.join("sweep.csv")).unwrap();
    assert_eq!(csv.lines().count(), 7);
    assert!(
        std::fs::read_to_string(one.join("tradeoff.svg"))
            .unwrap()
            .contains("<circle")
    );
    std::fs::remove_dir_all(&base).ok();
}

#[test]
fn sweep_configs_are_checked_before_any_work() {
    let base = temp("cfg");
    let out = base.join("out");
    for (text, needle) in [
        (
            "seed = 1\nsims = 2\nsteps = 3\n[axes]\n\"design.nonsense\" = [1.0]\n",
            "`design.nonsense`: unknown setting",
        ),
        (
            "seed = 1\nsims = 2\nsteps = 3\n[axes]\n\"variability.magnitude_scale\" = []\n",
            "empty list",
        ),
        (
            "seed = 1\nsims = 2\nsteps = 3\n[axes]\n\"variability.hip_scale\" = { low = 2.0, high = 1.0 }\n",
            "low 2 > high 1",
        ),
        (
            "seed = 1\nsims = 2\nsteps = 3\n[axes]\n\"design.max_restricted_eigenvalue\" = [1.5]\n",
            "outside the allowed",
        ),
        (
            "seed = 1\nsims = 0\nsteps = 3\n[axes]\n\"variability.s_c\" = [0.5]\n",
            "`sims` = 0",
        ),
        (
            "sims = 2\nsteps = 3\n[axes]\n\"variability.s_c\" = [0.5]\n",
            "seed",
        ),
        (
            "seed = 1\nsims = 2\nsteps = 3\nlong_walks = 0\n[axes]\n\"variability.s_c\" = [0.5]\n",
            "`long_walks` = 0: allowed 1 to 100",
        ),
    ] {
        let cfg = write(&base, "c.toml", text);
        fails_with(
            &biped(&["sweep", "--config", &cfg, "--out", out.to_str().unwrap()]),
            needle,
        );
        assert!(!out.exists(), "no folder before the config is checked");
    }
    fails_with(
        &biped(&["sweep", "--config", "/nonexistent.toml", "--out", "x"]),
        "cannot read",
    );
    std::fs::remove_dir_all(&base).ok();
}

/// The issue's example runs as written: two designs (one the bundled gaits, one designed and
/// cached), four points.
#[test]
fn the_example_sweep_runs_as_written() {
    let base = temp("example");
    let cfg = write(
        &base,
        "example.toml",
        "seed = 1\nsims = 4\nsteps = 30\n[axes]\n\"design.max_restricted_eigenvalue\" = [0.7, 0.9]\n\"variability.magnitude_scale\" = [0.5, 1.0]\n",
    );
    let out = base.join("out");
    ok(&biped(&[
        "sweep",
        "--config",
        &cfg,
        "--out",
        out.to_str().unwrap(),
    ]));
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("sweep.json")).unwrap()).unwrap();
    let points = v["points"].as_array().unwrap();
    assert_eq!(points.len(), 4);
    let designs: std::collections::BTreeSet<&str> = points
        .iter()
        .map(|p| p["design"].as_str().unwrap())
        .collect();
    assert_eq!(designs.len(), 2, "points that share a design share it");
    // Neither limit is the shipped one (0.75): both designs are new, and cached.
    assert!(!designs.contains("bundled"));
    for d in &designs {
        assert!(
            out.join("designs").join(d).join("average.json").is_file(),
            "{d}"
        );
    }
    for p in points {
        let limit = p["values"]["design.max_restricted_eigenvalue"]
            .as_f64()
            .unwrap();
        for d in p["designs"].as_array().unwrap() {
            // The confirmed eigenvalue may exceed the design limit by the zero-dynamics grid
            // error (docs/control.md).
            let e = d["restricted_eigenvalue"].as_f64().unwrap();
            assert!(e < limit + 0.03, "{e} against the limit {limit}");
        }
        assert_eq!(p["cells"].as_array().unwrap().len(), 9);
        assert_eq!(p["human"].as_array().unwrap().len(), 3);
    }
    std::fs::remove_dir_all(&base).ok();
}

/// Two seeds pooled, a walk axis, and the paper objective: quick (bundled gaits, short walks).
const PAPER_SMALL: &str = r#"
seed = 3
seeds = [1, 2]
sims = 2
steps = 6
strides = 12
[axes]
"walk.contact_checks" = [0, 1]
"variability.ankle_scale" = [1.0, 4.0]
"#;

#[test]
fn a_paper_sweep_pools_its_seeds_ranks_by_the_paper_objective_and_exports_its_choice() {
    let base = temp("paper");
    let cfg = write(&base, "paper.toml", PAPER_SMALL);
    let out = base.join("out");
    ok(&biped(&[
        "sweep",
        "--config",
        &cfg,
        "--out",
        out.to_str().unwrap(),
        "--threads",
        "2",
    ]));
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("sweep.json")).unwrap()).unwrap();
    let points = v["points"].as_array().unwrap();
    assert_eq!(points.len(), 4);
    for p in points {
        // Each cell pools both seeds' walks; the falls by direction and by what ended them add
        // up to the walks that did not complete.
        for c in p["cells"].as_array().unwrap() {
            assert_eq!(c["sims"], 4, "{c}");
            let falls: u64 = c["falls"]
                .as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_u64().unwrap())
                .sum();
            assert_eq!(falls, 4 - c["completed"].as_u64().unwrap(), "{c}");
            let reasons: u64 = c
                .get("reasons")
                .and_then(|r| r.as_object())
                .map_or(0, |r| r.values().map(|x| x.as_u64().unwrap()).sum());
            assert_eq!(reasons, falls, "{c}");
        }
        // Every measure the paper objective names is recorded.
        let paper = p["paper"].as_object().unwrap();
        for m in [
            "v1_completed_fraction",
            "v2_backward_fall_share",
            "v3_fig2_hip_knee_inside_band_fraction",
        ] {
            assert!(paper.contains_key(m), "{m} missing: {paper:?}");
        }
    }
    let csv = std::fs::read_to_string(out.join("sweep.csv")).unwrap();
    assert!(
        csv.lines()
            .next()
            .unwrap()
            .contains("paper_v2_completed_fraction")
    );
    // The paper ranking, and its choice written as a preset's files.
    let export = base.join("export");
    let c = biped(&[
        "calibrate",
        "--objective",
        "paper",
        "--sweep",
        out.to_str().unwrap(),
        "--export",
        export.to_str().unwrap(),
        "--json",
    ]);
    ok(&c);
    let r: serde_json::Value = serde_json::from_slice(&c.stdout).unwrap();
    assert_eq!(r["objective"], "paper");
    let ranking = r["paper_ranking"].as_array().unwrap();
    assert_eq!(ranking.len(), 4);
    let missed: Vec<u64> = ranking
        .iter()
        .map(|s| s["missed"].as_u64().unwrap())
        .collect();
    assert!(missed.windows(2).all(|w| w[0] <= w[1]), "{missed:?}");
    assert_eq!(r["chosen"]["index"], ranking[0]["index"]);
    for s in ["slow", "average", "fast"] {
        biped_control::human::fixture::GaitFixture::load(&export.join("gaits"), s.parse().unwrap())
            .unwrap();
    }
    let chosen = r["chosen"]["values"].as_object().unwrap();
    for v in 1..=3 {
        let path = export.join("variability").join(format!("version{v}.toml"));
        let m = biped_variability::VariabilityModel::load(&path).unwrap();
        // The point's recalibration and ankle setting are in the exported model.
        let bundled = biped_variability::VariabilityModel::bundled(m.version).unwrap();
        let scale = chosen["variability.ankle_scale"].as_f64().unwrap()
            * r["chosen"]["recalibration"][2].as_f64().unwrap();
        let ratio = m.swing_ankle.magnitude_scale / bundled.swing_ankle.magnitude_scale;
        assert!(
            (ratio / scale - 1.0).abs() < 1e-12,
            "version {v}: {ratio} against {scale}"
        );
    }
    // The adult ranking of the same sweep, and an unknown objective naming the allowed ones.
    ok(&biped(&["calibrate", "--sweep", out.to_str().unwrap()]));
    fails_with(
        &biped(&[
            "calibrate",
            "--objective",
            "papers",
            "--sweep",
            out.to_str().unwrap(),
        ]),
        "allowed paper, adult",
    );
    std::fs::remove_dir_all(&base).ok();
}

#[test]
fn a_sweep_from_the_paper_preset_starts_from_its_settings_and_gives_its_table_1() {
    use biped_variability::Preset;
    let base = temp("from-paper");
    let cfg = write(
        &base,
        "neutral.toml",
        "seed = 1\nsims = 30\nsteps = 100\nstrides = 12\n[axes]\n\"variability.magnitude_scale\" = [1.0]\n",
    );
    let out = base.join("out");
    ok(&biped(&[
        "sweep",
        "--config",
        &cfg,
        "--out",
        out.to_str().unwrap(),
        "--preset",
        "paper",
    ]));
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("sweep.json")).unwrap()).unwrap();
    let p = &v["points"][0];
    // The preset's own settings, under the axis.
    let settings = Preset::Paper.provenance().unwrap().settings;
    assert!(!settings.is_empty());
    for (k, x) in &settings {
        assert_eq!(p["values"][k].as_f64(), Some(*x), "{k}");
    }
    // A neutral axis on the paper preset's settings gives the preset's documented Table I: the
    // preset's files are what its settings design and calibrate.
    let d = Preset::Paper.file().unwrap().documented;
    assert_eq!((d.seed, d.sims, d.steps), (1, 30, 100));
    for (version, expected) in [(1, d.version1), (2, d.version2), (3, d.version3)] {
        let got: Vec<u64> = ["slow", "average", "fast"]
            .iter()
            .map(|s| {
                p["cells"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .find(|c| c["version"] == version && c["subject"] == *s)
                    .unwrap()["completed"]
                    .as_u64()
                    .unwrap()
            })
            .collect();
        let expected: Vec<u64> = expected.iter().map(|x| *x as u64).collect();
        assert_eq!(got, expected, "version {version}");
    }
    // A config that names the paper preset refuses `--preset adult`, naming both.
    let text = std::fs::read_to_string(&cfg).unwrap();
    let paper = write(&base, "paper.toml", &format!("preset = \"paper\"\n{text}"));
    let x = base.join("x");
    fails_with(
        &biped(&[
            "sweep",
            "--config",
            &paper,
            "--out",
            x.to_str().unwrap(),
            "--preset",
            "adult",
        ]),
        "names preset `paper`",
    );
    std::fs::remove_dir_all(&base).ok();
}

/// Everything in `dir` with its bytes (files only, by name).
fn snapshot(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut v: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_type().unwrap().is_file())
        .map(|e| {
            (
                e.file_name().to_string_lossy().into_owned(),
                std::fs::read(e.path()).unwrap(),
            )
        })
        .collect();
    v.sort();
    v
}

/// Two points, one long walk each: the quickest sweep.
const TINY: &str = r#"
seed = 5
sims = 1
steps = 6
strides = 8
[axes]
"variability.magnitude_scale" = [0.5, 1.0]
"#;

/// The sweep's folder is the results store's, as a study's: `--resume` on a folder whose
/// `sweep_config.json` is gone keeps its records, and `merge` refuses its own input as output,
/// a merged sweep without `--force`, and a folder holding files biped did not write.
#[test]
fn a_sweep_folder_refuses_what_a_study_folder_refuses() {
    let base = temp("store");
    let cfg = write(&base, "tiny.toml", TINY);
    let p = |d: &Path| d.to_str().unwrap().to_string();
    let sweep = |out: &Path, extra: &[&str]| {
        let o = p(out);
        let mut a = vec!["sweep", "--config", &cfg, "--out", &o];
        a.extend_from_slice(extra);
        biped(&a)
    };
    let (sh1, sh2) = (base.join("sh1"), base.join("sh2"));
    ok(&sweep(&sh1, &["--shard", "1/2"]));
    ok(&sweep(&sh2, &["--shard", "2/2"]));
    let manifest = std::fs::read_to_string(sh1.join("manifest.json")).unwrap();
    assert!(manifest.contains("\"kind\": \"sweep\""), "{manifest}");
    // 1. --resume without `sweep_config.json`: refused, the records kept.
    let lost = base.join("lost");
    std::fs::create_dir_all(&lost).unwrap();
    std::fs::copy(sh1.join("sweep.jsonl"), lost.join("sweep.jsonl")).unwrap();
    let before = snapshot(&lost);
    fails_with(&sweep(&lost, &["--resume"]), "no `sweep_config.json`");
    assert_eq!(snapshot(&lost), before, "the records are kept");
    // Nor without --resume, nor with --force (a records file without its config: not
    // replaced without --force).
    fails_with(&sweep(&lost, &[]), "--force");
    assert_eq!(snapshot(&lost), before);
    // 2. merge into one of its own inputs, however spelled.
    let shard1 = snapshot(&sh1);
    for out in [p(&sh1), format!("{}/.", p(&sh1))] {
        fails_with(
            &biped(&["merge", &p(&sh1), &p(&sh2), "--out", &out]),
            "is the input",
        );
        assert_eq!(snapshot(&sh1), shard1, "the shard is kept");
    }
    fails_with(
        &biped(&["merge", &p(&sh1), &format!("{}/.", p(&sh1)), "--out", "x"]),
        "are the same folder",
    );
    // 3. over a merged sweep without --force.
    let merged = base.join("merged");
    ok(&biped(&["merge", &p(&sh1), &p(&sh2), "--out", &p(&merged)]));
    let whole = snapshot(&merged);
    assert!(whole.iter().any(|(n, _)| n == "sweep.json"));
    fails_with(
        &biped(&["merge", &p(&sh1), &p(&sh2), "--out", &p(&merged)]),
        "finished sweep",
    );
    assert_eq!(snapshot(&merged), whole);
    ok(&biped(&[
        "merge",
        &p(&sh1),
        &p(&sh2),
        "--out",
        &p(&merged),
        "--force",
    ]));
    assert_eq!(snapshot(&merged), whole, "the same merge again");
    // 4. into a folder holding files biped did not write: refused with and without --force.
    std::fs::write(merged.join("notes.txt"), "mine").unwrap();
    let with_notes = snapshot(&merged);
    for extra in [&[][..], &["--force"][..]] {
        let (a, b, o) = (p(&sh1), p(&sh2), p(&merged));
        let mut args = vec!["merge", &a, &b, "--out", &o];
        args.extend_from_slice(extra);
        fails_with(&biped(&args), "`notes.txt`");
        assert_eq!(snapshot(&merged), with_notes);
    }
    // The sweep's own run refuses it too, with and without --force (the old sweep removed
    // every file on --force).
    fails_with(&sweep(&merged, &["--force"]), "`notes.txt`");
    assert_eq!(snapshot(&merged), with_notes);
    // Folders written before the manifest: the kind is inferred from `sweep_config.json`.
    let (old1, old2) = (base.join("old1"), base.join("old2"));
    for (from, to) in [(&sh1, &old1), (&sh2, &old2)] {
        std::fs::create_dir_all(to).unwrap();
        for f in ["sweep_config.json", "sweep.jsonl"] {
            std::fs::copy(from.join(f), to.join(f)).unwrap();
        }
    }
    let m2 = base.join("m2");
    ok(&biped(&["merge", &p(&old1), &p(&old2), "--out", &p(&m2)]));
    assert_eq!(
        std::fs::read(m2.join("sweep.json")).unwrap(),
        std::fs::read(merged.join("sweep.json")).unwrap()
    );
    // A study and a sweep are not merged together; a study's run refuses a sweep's folder.
    let study = base.join("study");
    ok(&biped(&[
        "table1",
        "--sims",
        "1",
        "--steps",
        "5",
        "--versions",
        "1",
        "--subjects",
        "average",
        "--out",
        &p(&study),
    ]));
    fails_with(
        &biped(&["merge", &p(&sh1), &p(&study), "--out", &p(&base.join("m3"))]),
        "merge folders of one kind",
    );
    fails_with(
        &biped(&[
            "table1",
            "--sims",
            "1",
            "--steps",
            "5",
            "--out",
            &p(&merged),
            "--force",
        ]),
        "it holds a sweep, not a study",
    );
    // A shard missing, a shard of another sweep, an input in use: refused as for studies.
    let m4 = base.join("m4");
    fails_with(
        &biped(&["merge", &p(&sh1), "--out", &p(&m4)]),
        "1 of the sweep's 2 points are missing, the first point 1",
    );
    let other_cfg = write(&base, "other.toml", &TINY.replace("seed = 5", "seed = 6"));
    let other = base.join("other2");
    ok(&biped(&[
        "sweep",
        "--config",
        &other_cfg,
        "--shard",
        "2/2",
        "--out",
        &p(&other),
    ]));
    fails_with(
        &biped(&["merge", &p(&sh1), &p(&other), "--out", &p(&m4)]),
        "holds a different sweep: `seed`",
    );
    std::fs::write(sh2.join(".lock"), "pid 1\nhost elsewhere\n").unwrap();
    fails_with(
        &biped(&["merge", &p(&sh1), &p(&sh2), "--out", &p(&m4)]),
        "in use by PID 1",
    );
    assert!(!m4.exists(), "nothing written for a refused merge");
    std::fs::remove_dir_all(&base).ok();
}

/// A sweep point with `model.double_support = 1` walks the two-domain gaits: its Table I cells
/// are `biped table1 --double-support`'s at the same seed, its designs are the two-domain
/// gaits' files, and a speed gain of its own changes the walks.
#[test]
fn a_double_support_sweep_point_is_the_double_support_study() {
    let base = temp("double-support");
    let cfg = write(
        &base,
        "ds.toml",
        "seed = 4\nsims = 3\nsteps = 12\nstrides = 12\nlong_walks = 1\n[axes]\n\"model.double_support\" = [1]\n\"double_support.speed_gain\" = [10, 0]\n",
    );
    let out = base.join("out");
    ok(&biped(&[
        "sweep",
        "--config",
        &cfg,
        "--out",
        out.to_str().unwrap(),
    ]));
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("sweep.json")).unwrap()).unwrap();
    let study = base.join("study");
    ok(&biped(&[
        "table1",
        "--double-support",
        "--sims",
        "3",
        "--steps",
        "12",
        "--seed",
        "4",
        "--out",
        study.to_str().unwrap(),
    ]));
    let t: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(study.join("table1.json")).unwrap()).unwrap();
    let steps = |cells: &serde_json::Value, key: &str| -> Vec<(u64, String, u64)> {
        cells
            .as_array()
            .unwrap()
            .iter()
            .map(|c| {
                (
                    c["version"].as_u64().unwrap(),
                    c["subject"].as_str().unwrap().to_string(),
                    c[key].as_u64().unwrap(),
                )
            })
            .collect()
    };
    // The point at the gaits' own gain (10) is the study.
    let default_point = &v["points"][0];
    assert_eq!(default_point["values"]["double_support.speed_gain"], 10.0);
    assert_eq!(
        steps(&default_point["cells"], "completed"),
        steps(&t["rows"], "completed")
    );
    let fit = default_point["designs"][0]["fit_rms_deg"].as_f64().unwrap();
    let file = biped_control::human::fixture::two_domain::TwoDomainGaitFixture::bundled(
        biped_model::Subject::Slow,
    )
    .unwrap();
    assert_eq!(fit, file.stats.fit_rms_deg);
    // Without speed regulation the walks differ (the hip's speed error is left alone).
    let record = |p: &serde_json::Value| p["human"].to_string();
    assert_ne!(record(&v["points"][0]), record(&v["points"][1]));
}
