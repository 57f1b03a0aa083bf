//! The heel-to-toe foot's sole: three tangent circular arcs in the foot frame (heel, a
//! near-flat mid arc, forefoot about the metatarsal heads), and what rolling on it means
//! (docs/foot.md, "The sole").
//!
//! The foot frame has its origin at the model ankle and turns with the foot's absolute angle φ
//! (counter-clockwise positive, so φ > 0 is toe up; φ = q1 + q3 + q5 for the stance foot). The
//! sole is flat on the ground at φ = φ_flat ([`SoleDesign::flat_pitch`]: where the adults' foot
//! is flat in the model's joint conventions), its mid arc touching directly below its centre. A sole
//! point touches the ground where its outward normal points straight down, `n(φ) = (−sin φ,
//! −cos φ)` in the foot frame, so the arc in contact follows from φ alone: the heel above the
//! heel junction φ_hm, the forefoot below the toe junction φ_mt, the mid arc between. The arcs
//! are tangent at the junctions (one contact point and one normal under both descriptions), so
//! rolling across one keeps q and q̇: an identity reset.

use crate::params::ParamError;
use nalgebra::Vector2;

/// Which arc of the sole.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Arc {
    /// The heel rocker (toe up, φ > φ_hm).
    Heel = 0,
    /// The near-flat mid arc (foot flat, φ_mt ≤ φ ≤ φ_hm).
    Mid = 1,
    /// The forefoot rocker about the metatarsal heads (toe down, φ < φ_mt).
    Toe = 2,
}

impl Arc {
    /// Every arc, heel to toe.
    pub const ALL: [Arc; 3] = [Arc::Heel, Arc::Mid, Arc::Toe];

    /// The arc's name in records (`heel`, `mid`, `toe`).
    pub fn name(self) -> &'static str {
        match self {
            Arc::Heel => "heel",
            Arc::Mid => "mid",
            Arc::Toe => "toe",
        }
    }
}

/// The design parameters of a heel-to-toe sole (docs/foot.md, "The sole"), each a named,
/// documented number: radii, the two junction pitches, where the flat part is under the ankle.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SoleDesign {
    /// Radius r_h of the heel rocker \[m\].
    pub heel_radius: f64,
    /// Radius R_m of the near-flat mid arc \[m\] (larger than both rockers').
    pub mid_radius: f64,
    /// Radius r_t of the forefoot rocker about the metatarsal heads \[m\].
    pub toe_radius: f64,
    /// Foot pitch φ_hm − φ_flat at the heel–mid junction, from flat \[rad\] (≥ 0: the heel
    /// rolls onto the flat part as the toe comes down to φ_hm).
    pub heel_junction: f64,
    /// Foot pitch φ_mt − φ_flat at the mid–forefoot junction, heel-off, from flat \[rad\]
    /// (≤ 0).
    pub toe_junction: f64,
    /// Foot pitch φ_flat = q1 + q3 + q5 at which the sole is flat on the ground \[rad\].
    pub flat_pitch: f64,
    /// Height of the model ankle above flat ground with the foot flat (φ = 0) \[m\].
    pub ankle_height: f64,
    /// How far ahead of the ankle the flat foot touches the ground (the mid arc's lowest point
    /// at φ = 0) \[m\].
    pub flat_contact_forward: f64,
}

/// Reference values of the sole for a 1.75 m subject, scaled with height (docs/foot.md, "The
/// sole": each from the adult foot's pitch schedule and dimensions).
pub mod design {
    /// Height of the subject these numbers belong to \[m\].
    pub const REFERENCE_HEIGHT: f64 = 1.75;
    /// Heel rocker radius \[m\]: ≈0.44 rad of heel rocker for 3–4 cm of centre-of-pressure travel.
    pub const HEEL_RADIUS: f64 = 0.08;
    /// Mid arc radius \[m\]: ~12 cm of flat-foot travel within a few degrees of pitch.
    pub const MID_RADIUS: f64 = 2.0;
    /// Forefoot radius \[m\]: ≈1.1 rad of toe rocker from heel-off to toe-off for ~5 cm.
    pub const TOE_RADIUS: f64 = 0.045;
    /// Heel–mid junction pitch \[rad\] (1°).
    pub const HEEL_JUNCTION: f64 = 1.0 * std::f64::consts::PI / 180.0;
    /// Mid–forefoot junction pitch, heel-off \[rad\] (−2.5°).
    pub const TOE_JUNCTION: f64 = -2.5 * std::f64::consts::PI / 180.0;
    /// Pitch of the flat foot in the model's joint conventions \[rad\] (−4.5°): hip flexion −
    /// knee flexion + dorsiflexion averaged over 15–35 % of the cycle, when the adult foot is
    /// flat, is −4.3° in Dorschky P01 and −4.75° in Winter's data (the hip angle is measured
    /// from the pelvis, which the model does not have).
    pub const FLAT_PITCH: f64 = -4.5 * std::f64::consts::PI / 180.0;
    /// Ankle height above the flat sole / body height (Winter's 0.039).
    pub const ANKLE_HEIGHT_PER_HEIGHT: f64 = 0.039;
    /// Flat contact ahead of the ankle \[m\]: puts the forefoot's centre under the metatarsal
    /// heads (≈12 cm ahead of the ankle) and the heel strike's contact ≈3 cm behind it.
    pub const FLAT_CONTACT_FORWARD: f64 = 0.037;
}

impl SoleDesign {
    /// The reference sole for body height `height` \[m\] ([`design`], lengths scaled with
    /// height).
    pub fn for_height(height: f64) -> Self {
        let s = height / design::REFERENCE_HEIGHT;
        SoleDesign {
            heel_radius: design::HEEL_RADIUS * s,
            mid_radius: design::MID_RADIUS * s,
            toe_radius: design::TOE_RADIUS * s,
            heel_junction: design::HEEL_JUNCTION,
            toe_junction: design::TOE_JUNCTION,
            flat_pitch: design::FLAT_PITCH,
            ankle_height: design::ANKLE_HEIGHT_PER_HEIGHT * height,
            flat_contact_forward: design::FLAT_CONTACT_FORWARD * s,
        }
    }
}

/// One arc of a sole in the foot frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SoleArc {
    /// Radius \[m\].
    pub radius: f64,
    /// Centre in the foot frame (origin at the model ankle) \[m\].
    pub center: Vector2<f64>,
}

/// A sole of three tangent arcs (heel, mid, toe) with its two junction pitches.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sole {
    arcs: [SoleArc; 3],
    heel_junction: f64,
    toe_junction: f64,
}

/// `n(φ)`: the foot-frame direction from an arc's centre to its ground contact at pitch φ.
fn contact_direction(pitch: f64) -> Vector2<f64> {
    Vector2::new(-pitch.sin(), -pitch.cos())
}

fn out_of_range(field: &'static str, value: f64, allowed: &'static str) -> ParamError {
    ParamError::OutOfRange {
        model: "sole",
        field,
        value,
        allowed,
    }
}

impl Sole {
    /// The sole of `d`: the mid arc's centre above its flat contact, each rocker tangent to
    /// it at its junction; or which field is out of its range.
    pub fn new(d: &SoleDesign) -> Result<Self, ParamError> {
        let fields = [
            ("heel_radius", d.heel_radius),
            ("mid_radius", d.mid_radius),
            ("toe_radius", d.toe_radius),
            ("heel_junction", d.heel_junction),
            ("toe_junction", d.toe_junction),
            ("flat_pitch", d.flat_pitch),
            ("ankle_height", d.ankle_height),
            ("flat_contact_forward", d.flat_contact_forward),
        ];
        for (field, value) in fields {
            if !value.is_finite() {
                return Err(ParamError::NotFinite {
                    model: "sole",
                    field,
                    value,
                });
            }
        }
        for (field, value) in &fields[..3] {
            if *value <= 0.0 {
                return Err(out_of_range(field, *value, "> 0"));
            }
        }
        if d.heel_radius > d.mid_radius {
            return Err(out_of_range(
                "heel_radius",
                d.heel_radius,
                "≤ mid_radius (a convex sole)",
            ));
        }
        if d.toe_radius > d.mid_radius {
            return Err(out_of_range(
                "toe_radius",
                d.toe_radius,
                "≤ mid_radius (a convex sole)",
            ));
        }
        if !(0.0..=0.5).contains(&d.heel_junction) {
            return Err(out_of_range(
                "heel_junction",
                d.heel_junction,
                "0 to 0.5 rad",
            ));
        }
        if !(-0.5..=0.0).contains(&d.toe_junction) {
            return Err(out_of_range(
                "toe_junction",
                d.toe_junction,
                "−0.5 to 0 rad",
            ));
        }
        if !(-0.5..=0.5).contains(&d.flat_pitch) {
            return Err(out_of_range("flat_pitch", d.flat_pitch, "−0.5 to 0.5 rad"));
        }
        if d.ankle_height <= 0.0 {
            return Err(out_of_range("ankle_height", d.ankle_height, "> 0"));
        }
        // In the sole's own frame (flat at zero pitch), then turned so that it is flat at
        // φ_flat.
        let mid = Vector2::new(d.flat_contact_forward, d.mid_radius - d.ankle_height);
        let rocker = |radius: f64, junction: f64| {
            mid + (d.mid_radius - radius) * contact_direction(junction)
        };
        let (s, c) = d.flat_pitch.sin_cos();
        let to_foot = |v: Vector2<f64>| Vector2::new(c * v.x + s * v.y, -s * v.x + c * v.y);
        Ok(Sole {
            arcs: [
                SoleArc {
                    radius: d.heel_radius,
                    center: to_foot(rocker(d.heel_radius, d.heel_junction)),
                },
                SoleArc {
                    radius: d.mid_radius,
                    center: to_foot(mid),
                },
                SoleArc {
                    radius: d.toe_radius,
                    center: to_foot(rocker(d.toe_radius, d.toe_junction)),
                },
            ],
            heel_junction: d.flat_pitch + d.heel_junction,
            toe_junction: d.flat_pitch + d.toe_junction,
        })
    }

    /// A sole of one circle (radius `radius`, centre `center` in the foot frame) cut into
    /// three at the junction pitches `heel_junction ≥ toe_junction`: today's round foot
    /// described as a heel-to-toe foot (the regression case).
    pub fn single_arc(
        radius: f64,
        center: Vector2<f64>,
        heel_junction: f64,
        toe_junction: f64,
    ) -> Self {
        let arc = SoleArc { radius, center };
        Sole {
            arcs: [arc; 3],
            heel_junction,
            toe_junction,
        }
    }

    /// The arc `arc`.
    pub fn arc(&self, arc: Arc) -> SoleArc {
        self.arcs[arc as usize]
    }

    /// The heel–mid junction pitch φ_hm (absolute) \[rad\].
    pub fn heel_junction(&self) -> f64 {
        self.heel_junction
    }

    /// The mid–toe junction pitch φ_mt (heel-off, absolute) \[rad\].
    pub fn toe_junction(&self) -> f64 {
        self.toe_junction
    }

    /// The arc touching flat ground at foot pitch `pitch` (at a junction, the flatter one:
    /// both give the same contact point).
    #[inline]
    pub fn arc_at(&self, pitch: f64) -> Arc {
        if pitch > self.heel_junction {
            Arc::Heel
        } else if pitch < self.toe_junction {
            Arc::Toe
        } else {
            Arc::Mid
        }
    }

    /// The rolled distance s(φ) = ∫₀^φ r(ψ) dψ: a foot rolling from φ = 0 to φ moves its
    /// contact point by −s(φ) along the ground (continuous, piecewise linear in φ).
    pub fn rolled(&self, pitch: f64) -> f64 {
        let arc = self.arc_at(pitch);
        self.arc(arc).radius * pitch - self.roll_offset(arc)
    }

    /// `o_k = r_k·φ − s(φ)`, constant on arc k: the contact point of the arc's generated
    /// description (`x(C) = −r_k·φ`) moved by `o_k` is the rolled contact point `−s(φ)`.
    #[inline]
    pub fn roll_offset(&self, arc: Arc) -> f64 {
        let mid = self.arcs[1].radius;
        match arc {
            Arc::Heel => (self.arcs[0].radius - mid) * self.heel_junction,
            Arc::Mid => 0.0,
            Arc::Toe => (self.arcs[2].radius - mid) * self.toe_junction,
        }
    }

    /// The sole point touching the ground at pitch `pitch`, in the foot frame \[m\].
    pub fn contact_in_foot(&self, pitch: f64) -> Vector2<f64> {
        let arc = self.arc(self.arc_at(pitch));
        arc.center + arc.radius * contact_direction(pitch)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn reference() -> Sole {
        Sole::new(&SoleDesign::for_height(1.75)).unwrap()
    }

    #[test]
    fn arcs_are_tangent_at_the_junctions() {
        let sole = reference();
        for (a, b, pitch) in [
            (Arc::Heel, Arc::Mid, sole.heel_junction()),
            (Arc::Mid, Arc::Toe, sole.toe_junction()),
        ] {
            let (a, b) = (sole.arc(a), sole.arc(b));
            let pa = a.center + a.radius * contact_direction(pitch);
            let pb = b.center + b.radius * contact_direction(pitch);
            assert!((pa - pb).norm() < 1e-15, "{pa} vs {pb}");
        }
    }

    #[test]
    fn rolling_is_continuous_and_the_flat_foot_stands_at_ankle_height() {
        let sole = reference();
        for pitch in [sole.heel_junction(), sole.toe_junction()] {
            let jump = sole.rolled(pitch + 1e-12) - sole.rolled(pitch - 1e-12);
            assert!(jump.abs() < 1e-11, "{jump}");
        }
        // Flat at φ_flat: the contact straight below the ankle at the ankle's height.
        let d = SoleDesign::for_height(1.75);
        let flat = sole.contact_in_foot(d.flat_pitch);
        let (s, c) = d.flat_pitch.sin_cos();
        let height = -(s * flat.x + c * flat.y);
        assert!((height - d.ankle_height).abs() < 1e-15, "{height}");
        // s(φ) = R_m·φ on the mid arc (zero at φ = 0 on its continuation).
        assert_eq!(sole.rolled(d.flat_pitch), d.mid_radius * d.flat_pitch);
        // Heel strike toe up contacts behind the ankle, toe-off pitch ahead of it.
        assert!(sole.contact_in_foot(d.flat_pitch + 0.44).x < 0.0);
        assert!(sole.contact_in_foot(d.flat_pitch - 1.1).x > 0.12);
    }

    #[test]
    fn bad_designs_name_the_field() {
        let good = SoleDesign::for_height(1.75);
        let cases = [
            (
                SoleDesign {
                    heel_radius: -0.1,
                    ..good
                },
                "heel_radius",
            ),
            (
                SoleDesign {
                    toe_radius: 3.0,
                    ..good
                },
                "toe_radius",
            ),
            (
                SoleDesign {
                    heel_junction: -0.1,
                    ..good
                },
                "heel_junction",
            ),
            (
                SoleDesign {
                    toe_junction: 0.2,
                    ..good
                },
                "toe_junction",
            ),
            (
                SoleDesign {
                    ankle_height: 0.0,
                    ..good
                },
                "ankle_height",
            ),
            (
                SoleDesign {
                    flat_contact_forward: f64::NAN,
                    ..good
                },
                "flat_contact_forward",
            ),
        ];
        for (design, field) in cases {
            let e = Sole::new(&design).unwrap_err().to_string();
            assert!(e.contains(field), "{e}");
        }
    }
}
