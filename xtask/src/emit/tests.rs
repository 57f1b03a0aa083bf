use super::emitter::{JointTrig, Output, body_with};
use super::factored::factored_body;
use super::params::{ConstTable, ParamPoly, factor_output};
use super::sum::balanced_sum;
use crate::sym::{Arena, Id, Q};

/// A sum is split in halves down to pairs: every term once, in order, nested log₂ n deep,
/// a negative term subtracted.
#[test]
fn sums_are_balanced_trees() {
    let parts: Vec<String> = (0..7).map(|i| format!("t{i}")).collect();
    assert_eq!(
        balanced_sum(&parts),
        "((t0 + t1) + (t2 + t3)) + ((t4 + t5) + (t6))"
    );
    let signed = ["a".to_string(), "-b".to_string()];
    assert_eq!(balanced_sum(&signed), "a - b");
    assert_eq!(balanced_sum(&["x".to_string()]), "x");
    let long: Vec<String> = (0..130).map(|i| format!("t{i}")).collect();
    let text = balanced_sum(&long);
    let (mut depth, mut deepest) = (0, 0);
    for c in text.chars() {
        match c {
            '(' => depth += 1,
            ')' => depth -= 1,
            _ => {}
        }
        deepest = deepest.max(depth);
    }
    assert_eq!(deepest, 7, "130 terms nest ⌈log₂ 130⌉ − 1 deep");
    for i in 0..130 {
        assert_eq!(
            text.matches(&format!("t{i})")).count() + text.matches(&format!("t{i} ")).count(),
            1
        );
    }
}

/// p.a·p.b·cos q + 2·p.a·p.b·cos q + p.c·cos(p.d)·dq + p.c becomes
/// k0·cos q + k1·dq + k2 with k0 = 3·p.a·p.b, k1 = p.c·cos(p.d), k2 = p.c.
#[test]
fn factored_terms_group_by_state_monomial() {
    let mut a = Arena::new();
    let (pa, pb, pc, pd) = (a.sym("p.a"), a.sym("p.b"), a.sym("p.c"), a.sym("p.d"));
    let (q, dq) = (a.sym("q[0]"), a.sym("dq[0]"));
    let cq = a.cos(q);
    let ab = a.mul(pa, pb);
    let t1 = a.mul(ab, cq);
    let t2 = a.scale(Q::int(2), t1);
    let cd = a.cos(pd);
    let ccd = a.mul(pc, cd);
    let t3 = a.mul(ccd, dq);
    let e12 = a.add(t1, t2);
    let e123 = a.add(e12, t3);
    let e = a.add(e123, pc);
    let groups = factor_output(&a, e);
    assert_eq!(
        groups.len(),
        3,
        "{:?}",
        groups.iter().map(|g| &g.0).collect::<Vec<_>>()
    );
    let coef = |state: Vec<(Id, i32)>| -> ParamPoly {
        groups
            .iter()
            .find(|g| g.0 == state)
            .expect("group")
            .1
            .clone()
    };
    let mut ab_f = vec![(pa, 1), (pb, 1)];
    ab_f.sort();
    assert_eq!(coef(vec![(cq, 1)]), vec![(Q::int(3), ab_f)]);
    let mut c_f = vec![(pc, 1), (cd, 1)];
    c_f.sort();
    assert_eq!(coef(vec![(dq, 1)]), vec![(Q::int(1), c_f)]);
    assert_eq!(coef(vec![]), vec![(Q::int(1), vec![(pc, 1)])]);
    // Emitted: three products, the constant table holds the three polynomials.
    let mut table = ConstTable::default();
    let text = factored_body(
        &a,
        &[Output {
            place: "x".into(),
            expr: e,
        }],
        "",
        &mut table,
        JointTrig::Own,
    );
    assert_eq!(table.len(), 3, "{text}");
    assert_eq!(text.matches("k.0[").count(), 3, "{text}");
}

/// A shared-trigonometry body reads the joints' sines and cosines from `t`, says which, and
/// builds the angle sums from them as the plain body does; the plain body computes its own.
#[test]
fn shared_trigonometry_reads_the_joints_from_t() {
    let mut a = Arena::new();
    let (q0, q2, l) = (a.sym("q[0]"), a.sym("q[2]"), a.sym("p.l"));
    let sum = a.add(q0, q2);
    let s = a.sin(sum);
    let c0 = a.cos(q0);
    let ls = a.mul(l, s);
    let e = a.add(ls, c0);
    let outs = [Output {
        place: "x".into(),
        expr: e,
    }];
    let own = body_with(&a, &outs, "", JointTrig::Own, None);
    let mut joints = std::collections::BTreeSet::new();
    let shared = body_with(&a, &outs, "", JointTrig::Shared(&mut joints), None);
    assert!(
        own.contains("crate::sin_cos(q[0])") && own.contains("crate::sin_cos(q[2])"),
        "{own}"
    );
    assert!(!shared.contains("sin_cos"), "{shared}");
    assert!(
        shared.contains("(t.sin[0], t.cos[0])") && shared.contains("(t.sin[2], t.cos[2])"),
        "{shared}"
    );
    assert_eq!(joints.into_iter().collect::<Vec<_>>(), vec![0, 2]);
    // The same lines after the sines and cosines: the values are the same to the bit.
    let tail = |text: &str| text.lines().skip(2).collect::<Vec<_>>().join("\n");
    assert_eq!(tail(&own), tail(&shared));
}
