//! The potential barrier a step must climb on the zero dynamics (the energy margin).

/// The potential barrier a step must climb on the zero dynamics (docs/control.md, "Energy
/// margin").
///
/// From phase s⁺ with ṡ⁺² = z⁺ the zero dynamics give `z(s) = Φ(s, s⁺) z⁺ + Ψ(s, s⁺)` with
/// `Φ(s, s⁺) = Φ(s)/Φ(s⁺)` and `Ψ(s, s⁺) = Ψ(s) − Φ(s, s⁺) Ψ(s⁺)`. Φ is positive, so the step
/// reaches s = 1 (ṡ never falls to zero: no backward fall) iff
/// `z⁺ > z_c(s⁺) = Φ(s⁺) · max_{s ≥ s⁺} (r(s) − r(s⁺))` with `r = −Ψ/Φ`. Since the zero
/// dynamics' kinetic energy at fixed s is proportional to ṡ², the **energy margin**
/// `1 − z_c(s⁺)/z⁺` is the fraction of the step's starting kinetic energy left at its hardest
/// point: 1 with no barrier, 0 at stalling, negative for a step that falls back.
#[derive(Clone, Debug, PartialEq)]
pub struct EnergyBarrier {
    /// Φ(s) on the grid s = i/n.
    phi: Vec<f64>,
    /// r(s) = −Ψ(s)/Φ(s) on the grid.
    r: Vec<f64>,
    /// max_{s_j ≥ s_i} r(s_j): the suffix maxima of r.
    r_ahead: Vec<f64>,
}

impl EnergyBarrier {
    pub(super) fn from_tables(phi: &[f64], psi: &[f64]) -> Self {
        let r: Vec<f64> = phi.iter().zip(psi).map(|(p, q)| -q / p).collect();
        let mut r_ahead = r.clone();
        for i in (0..r.len().saturating_sub(1)).rev() {
            r_ahead[i] = r_ahead[i].max(r_ahead[i + 1]);
        }
        EnergyBarrier {
            phi: phi.to_vec(),
            r,
            r_ahead,
        }
    }

    /// Grid index and weight for linear interpolation at s, clamped to [0, 1]: a step that
    /// starts before s = 0 (an early touchdown) is measured from s = 0.
    fn bracket(&self, s: f64) -> (usize, f64) {
        let n = self.phi.len() - 1;
        let x = (s.clamp(0.0, 1.0) * n as f64).min(n as f64);
        let i = (x.floor() as usize).min(n.saturating_sub(1));
        (i, x - i as f64)
    }

    /// The smallest ṡ⁺² with which a step starting at phase `s_plus` reaches s = 1 (0 when the
    /// step has no barrier ahead).
    pub fn critical_z(&self, s_plus: f64) -> f64 {
        let (i, w) = self.bracket(s_plus);
        let lerp = |v: &[f64]| v[i] * (1.0 - w) + v[(i + 1).min(v.len() - 1)] * w;
        let (phi, r) = (lerp(&self.phi), lerp(&self.r));
        let ahead = self.r_ahead[(i + 1).min(self.r.len() - 1)].max(r);
        (phi * (ahead - r)).max(0.0)
    }

    /// The energy margin `1 − z_c(s⁺)/z⁺` of a step starting at `s_plus` with ṡ⁺² = `z_plus`
    /// (−∞ for z⁺ ≤ 0).
    pub fn margin(&self, z_plus: f64, s_plus: f64) -> f64 {
        if !(z_plus > 0.0) {
            return f64::NEG_INFINITY;
        }
        1.0 - self.critical_z(s_plus) / z_plus
    }
}
