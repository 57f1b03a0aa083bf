//! Scratch: start curvature of the fixtures' mean motion.
use biped_control::fixture::GaitFixture;
use biped_model::Subject;
use std::path::Path;
fn main() {
    let gaits = std::env::var("GAITS").unwrap_or("fixtures/gaits".into());
    for subject in [Subject::Slow, Subject::Average, Subject::Fast] {
        let f = GaitFixture::load(Path::new(&gaits), subject).unwrap();
        let m = f.motion();
        let (_, d0, c0) = m.eval_polynomial(0.0);
        let (_, d1, c1) = m.eval_polynomial(1.0);
        println!(
            "{subject:?} h'(0) {:?}\n   h''(0) {:?}\n   h'(1) {:?} h''(1) {:?}",
            d0.as_slice(),
            c0.as_slice(),
            d1.as_slice(),
            c1.as_slice()
        );
    }
}
