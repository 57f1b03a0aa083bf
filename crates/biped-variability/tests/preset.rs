//! Named presets (docs/presets.md): every preset's files load and carry their provenance, the
//! files compiled in are those of `fixtures/`, and a bad name or field is an error naming the
//! allowed values.

use biped_control::human::gait::Gait;
use biped_model::Subject;
use biped_variability::preset::{EMBEDDED_FILES, PresetFile, embedded_file};
use biped_variability::walk::WalkSettings;
use biped_variability::{Preset, PresetError, VariabilityModel, Version};
use std::path::PathBuf;

fn fixtures() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../fixtures")
}

#[test]
fn every_preset_loads_its_gaits_and_models_and_reports_its_provenance() {
    for preset in Preset::ALL {
        let file = preset.file().unwrap();
        assert_eq!(file.name, preset.name());
        let p = preset.provenance().unwrap();
        assert_eq!(p.objective, preset.name(), "{preset}: its objective");
        assert!(p.objective_file().is_some());
        assert!(p.sweep.starts_with("docs/sweeps/"), "{preset}: {}", p.sweep);
        assert!(!p.notes.is_empty());
        for subject in Subject::ALL {
            let g = preset.gait(subject).unwrap();
            assert_eq!(g.subject(), subject);
        }
        for version in Version::VARIABILITY {
            assert_eq!(preset.model(version).unwrap().version, version);
        }
        let walk = preset.walk().unwrap();
        // The adult preset checks contact forces; the paper objective chose not to (the paper
        // does not say that it did). Both keep the default step limit.
        assert_eq!(walk.contact_checks, preset == Preset::Adult, "{preset}");
        assert_eq!(
            walk.step_duration_multiple,
            biped_control::human::walk::STEP_DURATION_MULTIPLE
        );
    }
    let adult = Preset::Adult.provenance().unwrap();
    assert_eq!(adult.sweep, "docs/sweeps/robust.toml");
    assert_eq!(adult.point, 9);
    let paper = Preset::Paper.provenance().unwrap();
    assert_eq!(paper.sweep, "docs/sweeps/paper.toml");
    assert_eq!(paper.point, 34);
}

#[test]
fn the_adult_preset_is_the_shipped_fixtures() {
    assert_eq!(Preset::DEFAULT, Preset::Adult);
    assert_eq!(Preset::default(), Preset::Adult);
    for subject in Subject::ALL {
        let a = Preset::Adult.gait_fixture(subject).unwrap();
        let b = biped_control::human::fixture::GaitFixture::bundled(subject).unwrap();
        assert_eq!(a, b);
    }
    for version in Version::VARIABILITY {
        assert_eq!(
            Preset::Adult.model(version).unwrap(),
            VariabilityModel::bundled(version).unwrap()
        );
    }
    assert_eq!(
        Preset::Adult.walk_settings().unwrap(),
        WalkSettings::default()
    );
}

#[test]
fn the_paper_preset_has_its_own_files_under_presets_paper() {
    let file = Preset::Paper.file().unwrap();
    for subject in Subject::ALL {
        assert!(file.gaits.of(subject).starts_with("presets/paper/gaits/"));
    }
    for version in Version::VARIABILITY {
        let path = file.variability.of(version).unwrap();
        assert!(path.starts_with("presets/paper/variability/"), "{path}");
    }
}

/// The files compiled into the crate are those in the workspace's `fixtures/` (run from the
/// workspace; a packaged crate has no `fixtures/` beside it and skips the comparison).
#[test]
fn the_embedded_files_are_the_fixtures() {
    let dir = fixtures();
    if !dir.is_dir() {
        return;
    }
    for path in EMBEDDED_FILES {
        let on_disk = std::fs::read_to_string(dir.join(path)).unwrap();
        assert_eq!(embedded_file(path), Some(on_disk.as_str()), "{path}");
    }
    for preset in Preset::ALL {
        let on_disk = std::fs::read_to_string(dir.join(preset.path())).unwrap();
        assert_eq!(preset.file_text(), on_disk, "{preset}");
    }
    assert_eq!(embedded_file("gaits/other.json"), None);
}

#[test]
fn preset_names_parse_and_an_unknown_name_lists_the_allowed_ones() {
    for preset in Preset::ALL {
        assert_eq!(preset.name().parse::<Preset>().unwrap(), preset);
        assert_eq!(preset.to_string(), preset.name());
    }
    let e = "children".parse::<Preset>().unwrap_err();
    assert!(matches!(e, PresetError::Unknown { .. }));
    assert_eq!(
        e.to_string(),
        "unknown preset `children`: allowed paper, adult"
    );
    assert!("Adult".parse::<Preset>().is_err());
}

#[test]
fn presets_are_written_by_name_in_json() {
    assert_eq!(serde_json::to_string(&Preset::Paper).unwrap(), "\"paper\"");
    let p: Preset = serde_json::from_str("\"adult\"").unwrap();
    assert_eq!(p, Preset::Adult);
    assert!(serde_json::from_str::<Preset>("\"other\"").is_err());
}

/// The adult file with `from` replaced by `to`, parsed as the adult preset.
fn edited(from: &str, to: &str) -> Result<PresetFile, PresetError> {
    let text = Preset::Adult.file_text();
    assert!(text.contains(from), "{from}");
    PresetFile::from_toml(&text.replacen(from, to, 1), "edited.toml", Preset::Adult)
}

fn field_error(e: PresetError) -> (String, String) {
    match e {
        PresetError::Field { field, allowed, .. } => (field, allowed),
        other => panic!("expected a field error, got {other}"),
    }
}

#[test]
fn a_bad_field_is_an_error_naming_the_field_and_the_allowed_values() {
    let (field, allowed) =
        field_error(edited("objective = \"adult\"", "objective = \"kids\"").unwrap_err());
    assert_eq!(field, "provenance.objective");
    assert!(
        allowed.contains("\"adult\"") && allowed.contains("\"paper\""),
        "{allowed}"
    );

    let (field, allowed) = field_error(
        edited(
            "step_duration_multiple = 5.0",
            "step_duration_multiple = 0.5",
        )
        .unwrap_err(),
    );
    assert_eq!(field, "walk.step_duration_multiple");
    assert_eq!(allowed, "1.2 <= step_duration_multiple <= 20");

    let (field, allowed) = field_error(
        edited("slow = \"gaits/slow.json\"", "slow = \"gaits/fast.json\"").unwrap_err(),
    );
    assert_eq!(field, "gaits.slow");
    assert!(
        allowed.contains("presets/paper/gaits/slow.json"),
        "{allowed}"
    );

    let (field, _) = field_error(
        edited(
            "version2 = \"variability/version2.toml\"",
            "version2 = \"/tmp/version2.toml\"",
        )
        .unwrap_err(),
    );
    assert_eq!(field, "variability.version2");

    let (field, _) = field_error(edited("name = \"adult\"", "name = \"paper\"").unwrap_err());
    assert_eq!(field, "name");

    // Unknown and missing fields are refused by the parser, naming them.
    let e = edited("[walk]", "[walk]\nspeed = 1.0").unwrap_err();
    assert!(e.to_string().contains("speed"), "{e}");
    let e = edited("contact_checks = true", "").unwrap_err();
    assert!(e.to_string().contains("contact_checks"), "{e}");
}

#[test]
fn a_step_limit_reaches_the_walk() {
    let gait = Gait::bundled(Subject::Average).unwrap();
    let t = gait.step_period();
    let default = biped_control::human::walk::walk_options_at(&gait, 1e-6);
    let same = biped_control::human::walk::walk_options_with(&gait, 1e-6, 5.0);
    assert_eq!(default.max_duration, same.max_duration);
    let short = biped_control::human::walk::walk_options_with(&gait, 1e-6, 1.01);
    assert_eq!(short.max_duration, 1.01 * t);
    // A periodic step lasts T*: a limit just above it lets the walk go on; the walk with the
    // default limit walks alike.
    let model = VariabilityModel::bundled(Version::V3).unwrap();
    let settings = WalkSettings {
        step_duration_multiple: 1.0001,
        ..WalkSettings::default()
    };
    let tight = biped_variability::walk::walk(
        &biped_variability::walk::WalkSpec::new(&gait, Some(&model), 20)
            .stream(2016, 0)
            .settings(settings),
    );
    let loose = biped_variability::walk::walk(
        &biped_variability::walk::WalkSpec::new(&gait, Some(&model), 20)
            .stream(2016, 0)
            .settings(WalkSettings::default()),
    );
    assert!(
        tight.record.steps.len() < loose.record.steps.len(),
        "a limit at T* ends the variable walk at its first long step"
    );
}

#[test]
fn a_preset_without_contact_checks_acts_as_no_contact_checks() {
    use biped_variability::preset::PresetWalk;
    let off = PresetWalk {
        contact_checks: false,
        step_duration_multiple: 3.0,
    };
    let s = off.apply(WalkSettings::default());
    assert!(!s.contact_checks);
    assert_eq!(s.step_duration_multiple, 3.0);
    assert_eq!(s.tolerance, WalkSettings::default().tolerance);
    // With the checks on, the flag still turns them off.
    let on = Preset::Adult.walk().unwrap();
    let flagged = on.apply(WalkSettings {
        contact_checks: false,
        ..WalkSettings::default()
    });
    assert!(!flagged.contact_checks);
}
