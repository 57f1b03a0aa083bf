//! Scratch: repeat the benchmark walk for profiling.
use biped_control::fixture::GaitFixture;
use biped_model::Subject;
use biped_variability::VariabilityModel;
use biped_variability::walk::walk_version;
fn main() {
    let f = GaitFixture::bundled(Subject::Average).unwrap();
    let m = VariabilityModel::bundled(3).unwrap();
    let t = std::time::Instant::now();
    for _ in 0..40 {
        std::hint::black_box(walk_version(&f, &m, 100, 2016, 76));
    }
    println!(
        "{:.2} ms per walk",
        t.elapsed().as_secs_f64() * 1000.0 / 40.0
    );
}
