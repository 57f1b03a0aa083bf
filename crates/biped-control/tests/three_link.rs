use biped_control::three_link::*;
use biped_hybrid::impact;
use biped_hybrid::step::{join, split, step};
use biped_model::{Model, ThreeLink};

#[test]
fn probe() {
    let plain = ThreeLink::default();
    let mut ctrl = controller(&plain, &plain);
    let (q0, dq0) = initial_pre_impact();
    println!("q0 {q0:?} dq0 {dq0:?}");
    let imp = impact(&plain, &q0, &dq0).unwrap();
    let x = join::<3, 6>(&imp.q_plus, &imp.dq_plus);
    println!("x+ {x:?}");
    let (q, dq) = split::<3, 6>(&x);
    let r = step::<_, _, 3, 5, 6>(&plain, &mut ctrl, &q, &dq, &step_options());
    println!(
        "plain guard: {:?}",
        r.map(|s| (s.duration, s.q_minus, s.length))
    );
    let t = std::time::Instant::now();
    let res = run(30);
    println!("{:?}", t.elapsed());
    match res {
        Ok(r) => println!("{}", serde_json::to_string_pretty(&r).unwrap()),
        Err(e) => println!("ERR {e}"),
    }
}
