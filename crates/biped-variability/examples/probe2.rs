//! Scratch: the start-of-step states of one walk and their ground reaction under variants.
use biped_control::controller::{Actuators, Controller, Feedback};
use biped_control::fixture::GaitFixture;
use biped_control::motion::MeanMotion;
use biped_control::walk::{walk, walk_options};
use biped_hybrid::step::DynamicsAt;
use biped_model::{Model, Subject};
use biped_variability::generator::{Correction, Generator, StepMotion};
use biped_variability::model::VariabilityModel;
use biped_variability::walk::start_difference;
use nalgebra::SVector;
use std::path::Path;

fn main() {
    let var = std::env::var("VAR").unwrap_or("fixtures/variability/version3.toml".into());
    let idx: u64 = std::env::var("WALK")
        .map(|e| e.parse().unwrap())
        .unwrap_or(0);
    let model = VariabilityModel::load(Path::new(&var)).unwrap();
    let gaits = std::env::var("GAITS").unwrap_or("fixtures/gaits".into());
    let f = GaitFixture::load(Path::new(&gaits), Subject::Average).unwrap();
    let human = f.model();
    let mean = MeanMotion::new(f.motion());
    let t_star = f.step_period;
    let mut generator = Generator::new(&model, t_star, 2016, idx);
    let (q0, dq0) = f.fixed_point();
    let first = generator.draw(&start_difference(&human, &f, &mean, &q0, &dq0));
    let mut controller = Controller {
        model: &human,
        motion: StepMotion {
            mean,
            draw: first,
            t_star,
        },
        phase: f.phase(),
        actuators: Actuators::human6(),
        feedback: Feedback::default(),
    };
    let opts = walk_options(&f, &human);
    let phase = f.phase();
    let s_of = |q: &SVector<f64, 6>| phase.s_of_theta(phase.variable.theta(&human, q));
    let mut starts = Vec::new();
    let rec = walk(
        &human,
        &mut controller,
        q0,
        dq0,
        100,
        &opts,
        &s_of,
        &mut |c, index, q, dq| {
            let draw = if index == 0 {
                first
            } else {
                generator.draw(&start_difference(&human, &f, &mean, q, dq))
            };
            c.motion.draw = draw;
            starts.push((*q, *dq, draw));
        },
        None,
    );
    let w = human.total_mass() * 9.81;
    let mm = human.total_mass();
    println!("outcome {:?}", rec.outcome);
    for (k, (q, dq, draw)) in starts.iter().enumerate() {
        let full = Controller {
            model: &human,
            motion: StepMotion {
                mean,
                draw: *draw,
                t_star,
            },
            phase: f.phase(),
            actuators: Actuators::human6(),
            feedback: Feedback::default(),
        };
        let meanc = Controller {
            model: &human,
            motion: mean,
            phase: f.phase(),
            actuators: Actuators::human6(),
            feedback: Feedback::default(),
        };
        let fn_of = |qdd: &SVector<f64, 6>| human.ground_reaction(q, dq, qdd) / w;
        let cf = full.evaluate_at(q, dq).unwrap();
        let cm = meanc.evaluate_at(q, dq).unwrap();
        // lambda = 1 correction, several s_c, no Fourier
        let mut extra = String::new();
        for sc in [0.5, 0.9] {
            let mut dr = *draw;
            let d0 = start_difference(&human, &f, &mean, q, dq);
            for j in 0..5 {
                dr.fourier[j].a = [0.0; 2];
                dr.fourier[j].b = [0.0; 2];
                dr.correction[j] = Correction::solve(d0.position[j], d0.velocity[j], d0.s_plus, sc);
            }
            let cc = Controller {
                model: &human,
                motion: StepMotion {
                    mean,
                    draw: dr,
                    t_star,
                },
                phase: f.phase(),
                actuators: Actuators::human6(),
                feedback: Feedback::default(),
            };
            let st = cc.evaluate_at(q, dq).unwrap();
            extra += &format!(" l1[{sc}] {:+.3}", fn_of(&st.qdd).y);
        }
        let dynm = DynamicsAt::new(&human, q, dq).unwrap();
        let passive = dynm.acceleration(&SVector::zeros());
        extra += &format!(" passive {:+.3}", fn_of(&passive).y);
        print!("{extra}");
        let vcom = human.mass_moment_jacobian(q) * dq / mm;
        let d = start_difference(&human, &f, &mean, q, dq);
        let prev_sm = if k > 0 { rec.steps[k - 1].s_minus } else { 1.0 };
        let prev_T = if k > 0 {
            rec.steps[k - 1].duration
        } else {
            t_star
        };
        println!(
            "{k:3} prevs- {prev_sm:.4} prevT {prev_T:.4} s+ {:.4} ds {:.3} Fn full {:+.3} mean {:+.3} vcom ({:.3},{:.3}) dP {:?} dV {:?}",
            d.s_plus,
            cf.ds,
            fn_of(&cf.qdd).y,
            fn_of(&cm.qdd).y,
            vcom.x,
            vcom.y,
            d.position
                .iter()
                .map(|x| (x * 1000.0).round() / 1000.0)
                .collect::<Vec<_>>(),
            d.velocity
                .iter()
                .map(|x| (x * 100.0).round() / 100.0)
                .collect::<Vec<_>>()
        );
    }
}
