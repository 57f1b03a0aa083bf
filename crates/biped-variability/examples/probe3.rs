//! Scratch: ground reaction along the periodic step.
use biped_control::fixture::GaitFixture;
use biped_control::walk::walk_options;
use biped_hybrid::step::step_observed;
use biped_model::{Model, Subject};
use nalgebra::SVector;
use std::path::Path;

fn main() {
    let gaits = std::env::var("GAITS").unwrap_or("fixtures/gaits".into());
    for subject in [Subject::Slow, Subject::Average, Subject::Fast] {
        let f = GaitFixture::load(Path::new(&gaits), subject).unwrap();
        let human = f.model();
        let c = f.controller(&human);
        let mut c2 = f.controller(&human);
        let (q0, dq0) = f.fixed_point();
        let opts = walk_options(&f, &human);
        let w = human.total_mass() * 9.81;
        let mut rows = Vec::new();
        let _ = step_observed::<_, _, 6, 8, 12>(&human, &mut c2, &q0, &dq0, &opts, &mut |d| {
            let t = d.t_start();
            let x = d.eval(t);
            let q: SVector<f64, 6> = x.fixed_rows::<6>(0).into_owned();
            let dq: SVector<f64, 6> = x.fixed_rows::<6>(6).into_owned();
            let st = c.evaluate_at(&q, &dq).unwrap();
            let fr = human.ground_reaction(&q, &dq, &st.qdd) / w;
            rows.push((st.s, fr.y, fr.x, st.u));
        });
        println!("{subject:?}");
        for (s, fy, fx, u) in rows.iter().step_by(3) {
            println!(
                "  s {s:.3} Fn {fy:.3} Ft {fx:+.3} u {:?}",
                u.iter().map(|x| x.round()).collect::<Vec<_>>()
            );
        }
    }
}
