//! Presets on the command line (docs/presets.md): `--preset paper|adult` on `table1`, `walk`,
//! `human-likeness` and `animate`, the default named in each `--help`, an unknown name refused
//! with the allowed ones, `--preset adult` the same study as no flag, and a study folder of one
//! preset refusing to resume with another.

use super::*;
use biped_testkit::cli::stderr;
use std::path::{Path, PathBuf};

/// Whether the paper preset's files are still byte-copies of the adult ones (docs/presets.md):
/// then both presets walk alike, and the tests below check that too.
fn paper_is_a_copy() -> bool {
    use biped_model::Subject;
    use biped_variability::preset::embedded_file;
    use biped_variability::{Preset, Version};
    let (paper, adult) = (Preset::Paper.file().unwrap(), Preset::Adult.file().unwrap());
    let same = |a: &str, b: &str| embedded_file(a).unwrap() == embedded_file(b).unwrap();
    Subject::ALL
        .iter()
        .all(|&s| same(paper.gaits.of(s), adult.gaits.of(s)))
        && Version::VARIABILITY.iter().all(|&v| {
            same(
                paper.variability.of(v).unwrap(),
                adult.variability.of(v).unwrap(),
            )
        })
        && paper.walk == adult.walk
}

fn temp(name: &str) -> PathBuf {
    std::env::temp_dir().join(format!("biped-preset-{name}-{}", std::process::id()))
}

#[test]
fn every_command_with_a_preset_names_its_default_and_refuses_an_unknown_one() {
    let svg = temp("unknown.svg");
    let svg = svg.to_str().unwrap();
    for args in [
        vec!["table1", "--sims", "1", "--steps", "1"],
        vec!["walk", "--subject", "slow"],
        vec!["human-likeness", "--strides", "1"],
        vec!["animate", "--steps", "1", "--out", svg],
    ] {
        let mut help = args[..1].to_vec();
        help.push("--help");
        let o = biped(&help);
        assert!(o.status.success());
        let text = String::from_utf8_lossy(&o.stdout);
        assert!(
            text.contains("--preset <PRESET>") && text.contains("[default: adult]"),
            "{}: {text}",
            args[0]
        );
        assert!(text.contains("paper, adult"), "{}: {text}", args[0]);

        let mut bad = args.clone();
        bad.extend_from_slice(&["--preset", "children"]);
        let o = biped(&bad);
        assert!(!o.status.success(), "{}", args[0]);
        assert_ne!(o.status.code(), Some(0));
        let e = stderr(&o);
        assert!(
            e.contains("unknown preset `children`: allowed paper, adult"),
            "{}: {e}",
            args[0]
        );
    }
    assert!(!Path::new(svg).exists());
}

/// The study's files, walk records sorted (they are appended as the walks finish).
fn study_files(dir: &Path) -> Vec<(String, String)> {
    let mut files: Vec<(String, String)> = biped_lab::study::STUDY_FILES
        .iter()
        .filter(|f| f.ends_with(".md") || f.ends_with(".csv") || f.ends_with(".json"))
        // A study without a device writes no prosthesis.json.
        .filter(|f| dir.join(f).exists() || **f != "prosthesis.json")
        .map(|f| (f.to_string(), std::fs::read_to_string(dir.join(f)).unwrap()))
        .collect();
    let mut walks: Vec<String> = std::fs::read_to_string(dir.join("walks.jsonl"))
        .unwrap()
        .lines()
        .map(String::from)
        .collect();
    walks.sort();
    files.push(("walks.jsonl".into(), walks.join("\n")));
    files
}

#[test]
fn preset_adult_is_the_default_study_byte_for_byte_and_another_preset_is_another_study() {
    let base = temp("studies");
    let dir = |name: &str| base.join(name).to_str().unwrap().to_string();
    let small = [
        "table1",
        "--sims",
        "2",
        "--steps",
        "12",
        "--seed",
        "5",
        "--threads",
        "2",
    ];
    let run = |extra: &[&str]| {
        let mut a: Vec<&str> = small.to_vec();
        a.extend_from_slice(extra);
        biped(&a)
    };
    let (plain, adult, paper) = (dir("plain"), dir("adult"), dir("paper"));
    for (out, preset) in [
        (&plain, None),
        (&adult, Some("adult")),
        (&paper, Some("paper")),
    ] {
        let mut extra = vec!["--out", out.as_str()];
        if let Some(p) = preset {
            extra.extend_from_slice(&["--preset", p]);
        }
        let o = run(&extra);
        assert!(o.status.success(), "{preset:?}: {}", stderr(&o));
    }
    // `--preset adult` is the default: every file the same, bit for bit.
    let default_files = study_files(Path::new(&plain));
    assert_eq!(default_files, study_files(Path::new(&adult)));
    let study: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(base.join("plain/study.json")).unwrap())
            .unwrap();
    assert!(study["spec"].get("preset").is_none(), "{study}");

    // The paper preset is recorded in its study and its report; while its files are
    // byte-copies of the adult ones, its walks are the same.
    let record: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(base.join("paper/study.json")).unwrap())
            .unwrap();
    assert_eq!(record["spec"]["preset"], "paper");
    let report = std::fs::read_to_string(base.join("paper/report.md")).unwrap();
    assert!(report.contains("preset paper"), "{report}");
    assert!(report.contains("docs/sweeps/paper.toml"), "{report}");
    let rows = |d: &str| -> serde_json::Value {
        let t: serde_json::Value = serde_json::from_str(
            &std::fs::read_to_string(base.join(d).join("table1.json")).unwrap(),
        )
        .unwrap();
        t["rows"].clone()
    };
    if paper_is_a_copy() {
        assert_eq!(rows("paper"), rows("plain"));
    }

    // Resuming a study of one preset with another is refused, naming the flag and both values,
    // and the folder is left as it was.
    let o = run(&["--out", &adult, "--resume", "--preset", "paper"]);
    assert!(!o.status.success());
    let e = stderr(&o);
    assert!(e.contains("different study"), "{e}");
    assert!(
        e.contains("`--preset`: the folder's study has adult, this run paper"),
        "{e}"
    );
    assert_eq!(study_files(Path::new(&adult)), default_files);
    let o = run(&["--out", &paper, "--resume"]);
    assert!(!o.status.success());
    assert!(
        stderr(&o).contains("`--preset`: the folder's study has paper, this run adult"),
        "{}",
        stderr(&o)
    );
    // The same preset resumes (nothing left to walk).
    let o = run(&["--out", &paper, "--resume", "--preset", "paper"]);
    assert!(o.status.success(), "{}", stderr(&o));

    // Merging shards of different presets is refused too.
    let merged = dir("merged");
    let o = biped(&["merge", &plain, &paper, "--out", &merged]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("--preset"), "{}", stderr(&o));
    let _ = std::fs::remove_dir_all(&base);
}

#[test]
fn walks_and_human_likeness_take_a_preset() {
    let walk = |preset: Option<&str>| {
        let mut a = vec![
            "walk",
            "--subject",
            "fast",
            "--version",
            "3",
            "--steps",
            "8",
            "--json",
        ];
        if let Some(p) = preset {
            a.extend_from_slice(&["--preset", p]);
        }
        json(&biped(&a))
    };
    let plain = walk(None);
    assert!(plain.get("preset").is_none());
    assert_eq!(walk(Some("adult")), plain);
    let paper = walk(Some("paper"));
    assert_eq!(paper["preset"], "paper");
    if paper_is_a_copy() {
        assert_eq!(paper["steps"], plain["steps"]);
    }

    let periodic = json(&biped(&[
        "walk",
        "--subject",
        "slow",
        "--steps",
        "3",
        "--json",
        "--preset",
        "paper",
    ]));
    assert_eq!(periodic["preset"], "paper");

    let h = |preset: &str| {
        json(&biped(&[
            "human-likeness",
            "--strides",
            "20",
            "--json",
            "--preset",
            preset,
        ]))
    };
    let (adult, paper) = (h("adult"), h("paper"));
    assert!(adult["spec"].get("preset").is_none());
    assert_eq!(paper["spec"]["preset"], "paper");
    if paper_is_a_copy() {
        assert_eq!(adult["measures"], paper["measures"]);
    }

    let svg = temp("walk.svg");
    let o = biped(&[
        "animate",
        "--steps",
        "2",
        "--preset",
        "paper",
        "--out",
        svg.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(std::fs::read_to_string(&svg).unwrap().starts_with("<svg"));
    let _ = std::fs::remove_file(&svg);
}

#[test]
fn each_preset_reproduces_its_documented_table_1_and_says_where_it_came_from() {
    use biped_lab::study::{StudyInputs, StudySpec, run_with};
    use biped_model::Subject;
    use biped_variability::{Preset, Version};
    use std::collections::BTreeSet;
    use std::sync::atomic::AtomicBool;
    for preset in [Preset::Adult, Preset::Paper] {
        let file = preset.file().unwrap();
        let p = preset.provenance().unwrap();
        assert_eq!(
            p.objective,
            preset.name(),
            "{preset}: chosen by its own objective"
        );
        assert!(p.objective_file().is_some() && p.sweep.starts_with("docs/sweeps/"));
        let sweep = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../..")
            .join(&p.sweep);
        assert!(
            sweep.is_file(),
            "{preset}: its sweep {} is in the repository",
            p.sweep
        );
        assert!(!p.notes.is_empty());
        let d = &file.documented;
        let spec = StudySpec {
            sims: d.sims,
            steps: d.steps,
            preset,
            contact_checks: preset.walk().unwrap().contact_checks,
            ..StudySpec::paper(d.seed)
        };
        let inputs = StudyInputs::bundled(&spec).unwrap();
        let lines = run_with(
            &spec,
            &inputs,
            2,
            None,
            &BTreeSet::new(),
            &AtomicBool::new(false),
            &|_| {},
        )
        .unwrap();
        let completed = |v: Version| {
            Subject::ALL.map(|s| {
                lines
                    .iter()
                    .filter(|l| l.version == v && l.subject == s && l.completed)
                    .count()
            })
        };
        assert_eq!(completed(Version::V1), d.version1, "{preset} version 1");
        assert_eq!(completed(Version::V2), d.version2, "{preset} version 2");
        assert_eq!(completed(Version::V3), d.version3, "{preset} version 3");
    }
}
