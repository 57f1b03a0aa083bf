//! A point's gaits: bundled, cached or designed (single support and two-domain), and their
//! outcomes in its record.

use super::point_settings::PERIODIC_GRF_STRIDES;
use crate::human_likeness::{self, HumanLikenessSpec};
use crate::study::{fnv1a64, write_atomic};
use crate::sweep::record::DesignOutcome;
use crate::sweep::settings;
use biped_control::human::design::GaitDesignError;
use biped_control::human::design::two_domain::TwoDomainDesignError;
use biped_control::human::design::two_domain::{design_two_domain, two_domain_design_settings};
use biped_control::human::design_settings::DesignSettings;
use biped_control::human::fixture::FixtureError;
use biped_control::human::fixture::GaitFixture;
use biped_control::human::fixture::two_domain::TwoDomainGaitFixture;
use biped_control::human::two_domain::TwoDomainGait;
use biped_model::Subject;
use biped_variability::Version;
use std::path::Path;

/// Why a point's gait could not be had: its file (bundled, or its gait), or its design. The
/// text is the underlying error's; it is a design's failure in the point's record.
#[derive(Debug, thiserror::Error)]
pub(super) enum GaitSourceError {
    /// A gait file could not be read, or its gait could not be built.
    #[error("{0}")]
    Fixture(#[from] FixtureError),
    /// A single-support gait could not be designed.
    #[error("{0}")]
    Design(#[from] GaitDesignError),
    /// A two-domain gait could not be designed.
    #[error("{0}")]
    TwoDomain(#[from] TwoDomainDesignError),
}

/// A point's single-support gait, or why there is none.
pub(super) type DesignedGait = Result<GaitFixture, GaitSourceError>;

/// A point's two-domain gait (its file and its gait), or why there is none.
pub(super) type TwoDomainDesign = Result<(TwoDomainGaitFixture, TwoDomainGait), GaitSourceError>;

/// The two-domain gait of `subject` for a point's double support: the bundled one, or designed
/// with its design settings (cached under `cache/double_support-<hash>/` when a cache is
/// given), with the point's speed gain.
pub(super) fn two_domain_gait(
    subject: Subject,
    choice: &settings::DoubleSupportChoice,
    cache: Option<&Path>,
) -> TwoDomainDesign {
    let fixture = match choice.design() {
        None => TwoDomainGaitFixture::bundled(subject)?,
        Some(double) => {
            let text = serde_json::to_string(&double).expect("settings serialise");
            let key = format!("{:016x}", fnv1a64(&[text.as_bytes()]));
            let dir = cache.map(|c| c.join(format!("double_support-{key}")));
            let cached = dir.as_ref().and_then(|d| {
                TwoDomainGaitFixture::load(d, subject)
                    .ok()
                    .filter(|f| f.double_support_settings == double)
            });
            match cached {
                Some(f) => f,
                None => {
                    let f = design_two_domain(subject, &two_domain_design_settings(), &double)?;
                    if let Some(d) = dir {
                        let d = d.join("double_support");
                        // A cache that cannot be written only costs time.
                        if std::fs::create_dir_all(&d).is_ok() {
                            let text =
                                serde_json::to_string_pretty(&f).expect("a gait file serialises");
                            let _ = write_atomic(
                                &d.join(format!("{}.json", subject.name())),
                                text + "\n",
                            );
                        }
                    }
                    f
                }
            }
        }
    };
    let mut gait = fixture.gait()?;
    if let Some(k) = choice.speed_gain {
        gait.gains.speed_gain = k;
    }
    Ok((fixture, gait))
}

/// The gait of `subject` for design settings `d` with key `key`: the bundled one, the cached
/// one in `cache`, or a new design (written to the cache).
pub(super) fn gait(
    subject: Subject,
    d: &DesignSettings,
    key: &str,
    cache: Option<&Path>,
) -> DesignedGait {
    if key == "bundled" {
        return Ok(GaitFixture::bundled(subject)?);
    }
    if let Some(dir) = cache {
        let dir = dir.join(key);
        if dir.join(format!("{}.json", subject.name())).is_file()
            && let Ok(f) = GaitFixture::load(&dir, subject)
            && f.settings == *d
        {
            return Ok(f);
        }
    }
    let f = biped_control::human::design::design_with(subject, d)?;
    if let Some(dir) = cache {
        let dir = dir.join(key);
        // A cache that cannot be written only costs time: the design is still used.
        if std::fs::create_dir_all(&dir).is_ok() {
            let _ = write_atomic(&dir.join(format!("{}.json", subject.name())), f.to_json());
        }
    }
    Ok(f)
}

/// A two-domain gait's outcome: its file's fit, eigenvalue (at its own speed gain), speed,
/// stride and per-leg peak ground reaction.
pub(super) fn two_domain_outcome(subject: Subject, r: &TwoDomainDesign) -> DesignOutcome {
    match r {
        Err(e) => DesignOutcome::failed(subject, e.to_string()),
        Ok((f, _)) => DesignOutcome {
            subject,
            failure: None,
            fit_rms_deg: Some(f.stats.fit_rms_deg),
            restricted_eigenvalue: Some(f.restricted_eigenvalue),
            speed: Some(f.speed),
            stride_period: Some(f.stride_period),
            grf_peak_bw: Some(f.stats.grf_peak_per_leg_bw),
        },
    }
}

pub(super) fn design_outcome(subject: Subject, r: &DesignedGait) -> DesignOutcome {
    match r {
        Err(e) => DesignOutcome::failed(subject, e.to_string()),
        Ok(f) => {
            let spec = HumanLikenessSpec {
                subject,
                version: Version::Periodic,
                strides: PERIODIC_GRF_STRIDES,
                seed: 0,
                sim: 0,
                contact_checks: true,
                preset: biped_variability::Preset::DEFAULT,
                double_support: false,
                clock: None,
                persistence: None,
            };
            let grf = f
                .gait()
                .ok()
                .and_then(|g| human_likeness::run_with(&g, None, &spec).ok())
                .and_then(|h| h.stance_reaction.map(|r| r.peak_bw));
            DesignOutcome {
                subject,
                failure: None,
                fit_rms_deg: Some(f.fit_rms_deg),
                restricted_eigenvalue: Some(f.restricted_eigenvalue),
                speed: Some(f.speed),
                stride_period: Some(f.stride_period),
                grf_peak_bw: grf,
            }
        }
    }
}
