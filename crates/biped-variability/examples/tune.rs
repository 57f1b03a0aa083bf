use biped_control::fixture::GaitFixture;
use biped_model::Subject;
use biped_variability::VariabilityModel;
use biped_variability::tuning::*;
fn main() {
    let f = GaitFixture::bundled(Subject::Average).unwrap();
    let m = VariabilityModel::bundled(2).unwrap();
    let mut ts = Vec::new();
    for lp in LAMBDA_P_GRID {
        for lv in LAMBDA_V_GRID {
            let t = trial(&f, &m, lp, lv, 10, 100, 2016);
            println!(
                "{lp} {lv}: completed {}/{} steps {} at-limit {:.4} rms {:.3} deg adm {}",
                t.completed,
                t.walks,
                t.steps,
                t.at_limit_fraction,
                t.rms_coefficient_deg,
                t.admissible()
            );
            ts.push(t);
        }
    }
    println!("choice {:?}", choose(&ts));
}
