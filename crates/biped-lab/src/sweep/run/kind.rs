//! A sweep as a kind of run of the results store: its configuration file and records.

use super::point_settings::SWEEP_FILES;
use crate::LabError;
use crate::store::ConfigError;
use crate::study::Shard;
use crate::sweep::config::SweepConfig;
use crate::sweep::record::PointRecord;
use std::path::Path;

/// A sweep, as a kind of run of the results store (`crate::store`).
#[derive(Clone, Copy, Debug)]
pub struct SweepKind;

impl crate::store::Kind for SweepKind {
    const KIND: &'static str = "sweep";
    const CONFIG_FILE: &'static str = "sweep_config.json";
    const RECORDS_FILE: &'static str = "sweep.jsonl";
    const FINISHED_FILE: &'static str = "sweep.json";
    const FILES: &'static [&'static str] = &SWEEP_FILES;
    const DIRS: &'static [&'static str] = &["designs"];
    const ITEM: &'static str = "point";
    const RECORD_NOUN: &'static str = "sweep record";
    type Run = SweepConfig;
    type Record = PointRecord;

    fn config_text(config: &SweepConfig, shard: Option<Shard>) -> String {
        let v = serde_json::json!({ "config": config, "shard": shard.map(|s| s.to_string()) });
        serde_json::to_string_pretty(&v).expect("serialises") + "\n"
    }

    fn parse_config(text: &str) -> Result<(SweepConfig, Option<Shard>), ConfigError> {
        const WHAT: &str = "sweep's config";
        let parse = |source| ConfigError::Parse { what: WHAT, source };
        let invalid = |reason: String| ConfigError::Invalid { what: WHAT, reason };
        let v: serde_json::Value = serde_json::from_str(text).map_err(parse)?;
        let config: SweepConfig = serde_json::from_value(v["config"].clone()).map_err(parse)?;
        config.validate().map_err(|e| invalid(e.to_string()))?;
        let shard = match &v["shard"] {
            serde_json::Value::Null => None,
            serde_json::Value::String(t) => {
                Some(t.parse::<Shard>().map_err(|e| invalid(e.to_string()))?)
            }
            other => return Err(invalid(format!("`shard` is {other}"))),
        };
        Ok((config, shard))
    }

    fn differences(old: &SweepConfig, new: &SweepConfig, mine: &str, theirs: &str) -> Vec<String> {
        let (o, n) = (serde_json::json!(old), serde_json::json!(new));
        let (Some(o), Some(n)) = (o.as_object(), n.as_object()) else {
            return Vec::new();
        };
        let mut keys: Vec<&String> = o.keys().chain(n.keys()).collect();
        keys.sort();
        keys.dedup();
        keys.into_iter()
            .filter(|k| o.get(*k) != n.get(*k))
            .map(|k| {
                let show = |v: Option<&serde_json::Value>| {
                    v.map_or("nothing".to_string(), |v| v.to_string())
                };
                format!(
                    "`{k}`: {mine} has {}, {theirs} {}",
                    show(o.get(k)),
                    show(n.get(k))
                )
            })
            .collect()
    }

    fn count(config: &SweepConfig) -> u64 {
        config.point_count() as u64
    }
}

/// Read the checked records of `dir/sweep.jsonl` (a cut-short last line is dropped).
pub fn read_records(dir: &Path, config: &SweepConfig) -> Result<Vec<PointRecord>, LabError> {
    crate::store::read_records::<SweepKind>(dir, config, None)
}

/// Read `dir/sweep_config.json`: the sweep and the shard the folder holds.
pub fn read_config(dir: &Path) -> Result<(SweepConfig, Option<Shard>), LabError> {
    crate::store::read_config::<SweepKind>(dir)?.ok_or_else(|| {
        crate::store::folder_error(dir, "no `sweep_config.json`: not a sweep folder".into())
    })
}
