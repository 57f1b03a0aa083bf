//! Comparing the generated model with the oracle, quantity by quantity.

use super::*;

pub(crate) fn mat<const R: usize, const C: usize>(a: [[f64; C]; R]) -> SMatrix<f64, R, C> {
    SMatrix::from_fn(|r, c| a[r][c])
}

pub(crate) fn point(p: V2<f64>) -> Vector2<f64> {
    Vector2::new(p.x, p.y)
}

/// Largest discrepancy seen for one quantity.
#[derive(Clone, Copy, Default)]
pub(crate) struct Worst {
    /// max |generated − oracle|
    pub(crate) abs: f64,
    /// max |generated − oracle| / (1 + scale)
    pub(crate) rel: f64,
}

/// Compares generated against oracle values, keeps the worst discrepancy per quantity, and
/// collects every failure of the current state.
pub(crate) struct Checker {
    pub(crate) model: &'static str,
    pub(crate) worst: BTreeMap<&'static str, Worst>,
    pub(crate) failures: Vec<String>,
    pub(crate) states: usize,
}

impl Checker {
    pub(crate) fn new(model: &'static str) -> Self {
        Checker {
            model,
            worst: BTreeMap::new(),
            failures: Vec::new(),
            states: 0,
        }
    }

    /// Pass iff max|a − b| ≤ TOL·(1 + max|oracle|).
    pub(crate) fn compare<const R: usize, const C: usize>(
        &mut self,
        what: &'static str,
        generated: &SMatrix<f64, R, C>,
        oracle: &SMatrix<f64, R, C>,
    ) {
        let scale = oracle.amax();
        let err = (generated - oracle).amax();
        let rel = err / (1.0 + scale);
        let w = self.worst.entry(what).or_default();
        w.abs = w.abs.max(err);
        w.rel = w.rel.max(rel);
        // Phrased as "within tolerance" so that a NaN fails too.
        let within = err <= TOL * (1.0 + scale);
        if !within {
            self.failures.push(format!(
                "{what}: max |generated - oracle| = {err:e} > {TOL:e}·(1 + {scale:e})\n  generated:{generated}  oracle:{oracle}"
            ));
        }
    }

    pub(crate) fn compare_scalar(&mut self, what: &'static str, generated: f64, oracle: f64) {
        self.compare(
            what,
            &SMatrix::<f64, 1, 1>::new(generated),
            &SMatrix::<f64, 1, 1>::new(oracle),
        );
    }

    /// Every generated quantity against the oracle at one state; `Err` lists all mismatches.
    pub(crate) fn check_state<W: Walker<N>, M: Model<N, NE>, const N: usize, const NE: usize>(
        &mut self,
        walker: &W,
        model: &M,
        state: &RandomState<N, NE>,
    ) -> Result<(), String> {
        self.states += 1;
        let RandomState {
            q,
            dq,
            base,
            dqe,
            about,
        } = *state;
        let (qv, dqv) = (SVector::<f64, N>::from(q), SVector::<f64, N>::from(dq));
        let pinned = Pinned(walker);
        let tape = Tape::new(&pinned, &q);
        let plain: Chain<f64> = pinned.eval(&q);

        // Equations of motion.
        let d = mat(tape.mass_matrix());
        let c = mat(tape.coriolis_matrix(&dq));
        let g = SVector::<f64, N>::from(tape.grad(|c| potential(c, walker.gravity())));
        self.compare("D (mass_matrix)", &model.mass_matrix(&qv), &d);
        self.compare("C (coriolis_matrix)", &model.coriolis_matrix(&qv, &dqv), &c);
        self.compare("G (gravity)", &model.gravity(&qv), &g);
        let (d_fast, bias) = model.dynamics(&qv, &dqv);
        self.compare("D (dynamics)", &d_fast, &d);
        self.compare("C dq + G (dynamics)", &bias, &(c * dqv + g));

        // Energies and mass.
        self.compare_scalar(
            "kinetic_energy",
            model.kinetic_energy(&qv, &dqv),
            kinetic_energy(&pinned, &q, &dq),
        );
        self.compare_scalar(
            "potential_energy",
            model.potential_energy(&qv),
            potential(&plain, walker.gravity()),
        );
        let total: f64 = plain.bodies.iter().map(|b| b.mass).sum();
        self.compare_scalar("total_mass", model.total_mass(), total);

        // Points, their Jacobians and J̇q̇.
        self.compare("hip", &model.hip(&qv), &point(plain.hip));
        self.compare(
            "hip_jacobian",
            &model.hip_jacobian(&qv),
            &mat(tape.point_jacobian(|c| c.hip)),
        );
        self.compare(
            "hip_jdot_qdot",
            &model.hip_jdot_qdot(&qv, &dqv),
            &Vector2::from(jdot_xdot(&pinned, &q, &dq, |c| c.hip)),
        );
        self.compare("stance_base", &model.stance_base(&qv), &point(plain.base));
        self.compare(
            "stance_base_jacobian",
            &model.stance_base_jacobian(&qv),
            &mat(tape.point_jacobian(|c| c.base)),
        );
        self.compare(
            "swing_foot_bottom",
            &model.swing_foot_bottom(&qv),
            &point(plain.swing_bottom),
        );
        self.compare(
            "swing_foot_bottom_jacobian",
            &model.swing_foot_bottom_jacobian(&qv),
            &mat(tape.point_jacobian(|c| c.swing_bottom)),
        );
        // The second foot's rolling contact: its point, the rolling constraint's Jacobian and
        // J̇q̇, and J q̇ as the velocity of the foot's material point at the contact.
        self.compare(
            "swing_contact_point",
            &model.swing_contact_point(&qv),
            &point(plain.swing_bottom),
        );
        self.compare(
            "swing_rolling_constraint",
            &model.swing_rolling_constraint(&qv),
            &point(plain.swing_contact),
        );
        let rolling_jacobian = model.swing_rolling_jacobian(&qv);
        self.compare(
            "swing_rolling_jacobian",
            &rolling_jacobian,
            &mat(tape.point_jacobian(|c| c.swing_contact)),
        );
        self.compare(
            "swing_rolling J dq (material)",
            &(rolling_jacobian * dqv),
            &Vector2::from(swing_contact_material_velocity(&pinned, &q, &dq)),
        );
        self.compare(
            "swing_rolling_jdot_qdot",
            &model.swing_rolling_jdot_qdot(&qv, &dqv),
            &Vector2::from(jdot_xdot(&pinned, &q, &dq, |c| c.swing_contact)),
        );
        self.compare(
            "mass_moment",
            &model.mass_moment(&qv),
            &point(mass_moment(&plain)),
        );
        self.compare(
            "mass_moment_jacobian",
            &model.mass_moment_jacobian(&qv),
            &mat(tape.point_jacobian(mass_moment)),
        );
        self.compare(
            "mass_moment_jdot_qdot",
            &model.mass_moment_jdot_qdot(&qv, &dqv),
            &Vector2::from(jdot_xdot(&pinned, &q, &dq, mass_moment)),
        );

        // The impact map's floating-base quantities. D_e must not depend on the base position,
        // so the oracle evaluates it at an arbitrary one.
        let floating = Floating::<W, N>(walker);
        let qe: [f64; NE] = std::array::from_fn(|i| if i < N { q[i] } else { base[i - N] });
        let tape_e = Tape::<NE>::new(&floating, &qe);
        self.compare(
            "D_e (extended_mass_matrix)",
            &model.extended_mass_matrix(&qv),
            &mat(tape_e.mass_matrix()),
        );
        self.compare(
            "E (swing_contact_jacobian)",
            &model.swing_contact_jacobian(&qv),
            &mat(tape_e.point_jacobian(|c| c.swing_contact)),
        );
        self.compare_scalar(
            "extended_angular_momentum",
            model.extended_angular_momentum(
                &qv,
                &Vector2::from(base),
                &SVector::<f64, NE>::from(dqe),
                &Vector2::from(about),
            ),
            angular_momentum(&floating, &qe, &dqe, about),
        );

        if self.failures.is_empty() {
            Ok(())
        } else {
            let all = std::mem::take(&mut self.failures).join("\n");
            Err(format!(
                "{}: mismatch at q = {q:?}, dq = {dq:?}, base = {base:?}, dqe = {dqe:?}, about = {about:?}\n{all}",
                self.model
            ))
        }
    }

    /// `STATES` random states of one parameter set; panics with both values on a mismatch.
    pub(crate) fn run<
        W: Walker<N> + std::fmt::Debug,
        M: Model<N, NE>,
        const N: usize,
        const NE: usize,
    >(
        &mut self,
        label: &str,
        walker: &W,
        model: &M,
        rng: &mut Rng,
    ) {
        for _ in 0..STATES {
            let state = RandomState::draw(rng);
            if let Err(msg) = self.check_state(walker, model, &state) {
                panic!("[{label}] {msg}\nparameters: {walker:?}");
            }
        }
    }

    pub(crate) fn report(&self) {
        println!(
            "{}: {} states; largest discrepancy per quantity:",
            self.model, self.states
        );
        for (what, w) in &self.worst {
            println!("  {what:<30} abs {:9.2e}   rel {:9.2e}", w.abs, w.rel);
        }
    }
}
