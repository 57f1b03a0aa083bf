//! The functions of the walks' hot paths: the dynamics in factored form, the combined
//! functions sharing their trigonometry (`unactuated_row_and_hip`, `hip_and_swing`,
//! `mass_moment_rate`), the shared-trigonometry forms of the kinematics a flow evaluates
//! together, and the table of parameter-only constants they read (docs/codegen.md).

use super::text::{
    jacobian_outputs, kinematics_outputs, mat, matrix_outputs, mirror, vector_outputs, zeros,
};
use crate::emit::{self, JointTrig, Output};
use crate::mechanics::Derived;
use crate::spec::ModelSpec;
use crate::sym::Arena;
use std::collections::BTreeSet;
use std::fmt::Write;

/// A factored hot-path function taking `(p, k, q[, dq])` in its two forms: the `_with` form,
/// which reads the joints' sines and cosines from `t: &JointTrig<N>`, and the simple form,
/// which computes those it reads (`joints`) and calls it, for a caller that evaluates one
/// function at a state. `locals` are the `_with` form's output variables, `result` what it
/// returns.
struct TrigPair<'a> {
    name: &'a str,
    n: usize,
    with_dq: bool,
    /// Whether the `_with` form is `#[inline]` (the combined functions' are, so that a caller
    /// using part of their outputs computes no more; the full dynamics' is not).
    inline_with: bool,
    ret: &'a str,
    joints: &'a BTreeSet<usize>,
    locals: &'a [String],
    body: &'a str,
    result: &'a str,
}

impl TrigPair<'_> {
    fn write(&self, s: &mut String) {
        let TrigPair { name, n, ret, .. } = *self;
        let qv = format!("SVector<f64, {n}>");
        let (dq_param, dq_arg) = if self.with_dq {
            (format!(", dq: &{qv}"), ", dq")
        } else {
            (String::new(), "")
        };
        let list = self
            .joints
            .iter()
            .map(|i| i.to_string())
            .collect::<Vec<_>>()
            .join(", ");
        let inline = if self.inline_with { "#[inline]\n" } else { "" };
        let _ = write!(
            s,
            "#[inline]\npub fn {name}(p: &Params, k: &Constants, q: &{qv}{dq_param}) -> {ret} {{\n    {name}_with(p, k, &JointTrig::of_joints(q, &[{list}]), q{dq_arg})\n}}\n\n/// [`{name}`] with the joints' sines and cosines from `t` ([`JointTrig`] of the same `q`): the\n/// form for a caller that evaluates several functions at one state.\n{inline}pub fn {name}_with(p: &Params, k: &Constants, t: &JointTrig<{n}>, q: &{qv}{dq_param}) -> {ret} {{\n"
        );
        for l in self.locals {
            let _ = writeln!(s, "    {l}");
        }
        s.push_str(self.body);
        let _ = write!(s, "    {}\n}}\n\n", self.result);
    }
}

/// Append the hot-path functions of the model `d` (of `spec`) to `s`.
pub(super) fn emit(s: &mut String, a: &mut Arena, d: &Derived, spec: &ModelSpec) {
    let n = d.n;
    let qv = format!("SVector<f64, {n}>");
    // Dynamics: D and the bias C q̇ + G together (shared subexpressions, the hot path).
    let _ = writeln!(
        s,
        "/// Mass matrix D(q) and bias h(q, q̇) = C(q, q̇) q̇ + G(q), computed together (the hot path)."
    );
    let mut outs = matrix_outputs(&d.mass_matrix, "d", true);
    for i in 0..n {
        let bias = a.add(d.coriolis_times_dq[i], d.gravity[i]);
        outs.push(Output {
            place: format!("h[{i}]"),
            expr: bias,
        });
    }
    let mut table = emit::ConstTable::default();
    let mut joints = BTreeSet::new();
    let body = emit::factored_body(a, &outs, "    ", &mut table, JointTrig::Shared(&mut joints));
    let ret = format!("({}, {qv})", mat(n, n));
    TrigPair {
        name: "dynamics",
        n,
        with_dq: true,
        inline_with: false,
        ret: &ret,
        joints: &joints,
        locals: &[
            format!("let mut d = {};", zeros(n, n)),
            format!("let mut h = {};", zeros(n, 1)),
        ],
        body: &(body + &mirror(n, "d")),
        result: "(d, h)",
    }
    .write(s);

    // The closed loop's hot path when coordinate 0 is the unactuated one and the phase variable
    // is the hip's progression: row 0 of D and of the bias, and the hip's kinematics, sharing
    // their trigonometry (docs/benchmarks.md).
    let point = |name: &str| {
        d.points
            .iter()
            .find(|p| p.name == name)
            .unwrap_or_else(|| panic!("{}: no point {name}", spec.name))
    };
    let hip = point("hip");
    let (hip_jac, hip_jdq) = (
        hip.jacobian.as_ref().expect("the hip's Jacobian"),
        hip.jdot_qdot.expect("the hip's J̇q̇"),
    );
    let keep: Vec<bool> = outs
        .iter()
        .map(|o| o.place.starts_with("d[(0, ") || o.place == "h[0]")
        .collect();
    let plain = kinematics_outputs(hip.position, hip_jac, hip_jdq);
    let _ = writeln!(
        s,
        "/// Row 0 of D(q) and of the bias C(q, q̇) q̇ + G(q), and the hip's position, Jacobian and\n/// J̇q̇, computed together: all the closed loop's q̈ needs when q\\[0\\] is unactuated and the\n/// phase variable is the hip's progression. Each value equals that of [`dynamics`] and\n/// [`hip_kinematics`] to the bit."
    );
    let mut joints = BTreeSet::new();
    let body = emit::subset_and_plain_body(
        a,
        &outs,
        &keep,
        &[&plain],
        "    ",
        &mut table,
        JointTrig::Shared(&mut joints),
    );
    let ret = format!(
        "({}, f64, Vector2<f64>, {}, Vector2<f64>)",
        mat(1, n),
        mat(2, n)
    );
    TrigPair {
        name: "unactuated_row_and_hip",
        n,
        with_dq: true,
        inline_with: true,
        ret: &ret,
        joints: &joints,
        locals: &[
            format!("let mut d = {};", zeros(1, n)),
            format!("let mut h = {};", zeros(1, 1)),
            "let mut r = Vector2::zeros();".into(),
            format!("let mut j = {};", zeros(2, n)),
            "let mut b = Vector2::zeros();".into(),
        ],
        body: &body,
        result: "(d, h[0], r, j, b)",
    }
    .write(s);

    // The touchdown events' kinematics at every sample point: the swing point and the hip.
    let swing = d
        .points
        .iter()
        .find(|p| p.name == "swing_foot_bottom")
        .unwrap_or_else(|| point("swing_foot"));
    // Each group as its own function computes it: [`hip`], [`hip_jacobian`], the swing point.
    let hip_position = vector_outputs("r", hip.position);
    let hip_jacobian = jacobian_outputs("j", hip_jac);
    let swing_position = vector_outputs("w", swing.position);
    let _ = writeln!(
        s,
        "/// The hip's position and Jacobian and [`{}`], computed together (the touchdown events'\n/// sample points). Each value equals that of the separate functions to the bit.",
        swing.name
    );
    let mut joints = BTreeSet::new();
    let body = emit::subset_and_plain_body(
        a,
        &[],
        &[],
        &[&hip_position, &hip_jacobian, &swing_position],
        "    ",
        &mut table,
        JointTrig::Shared(&mut joints),
    );
    let ret = format!("(Vector2<f64>, {}, Vector2<f64>)", mat(2, n));
    TrigPair {
        name: "hip_and_swing",
        n,
        with_dq: false,
        inline_with: true,
        ret: &ret,
        joints: &joints,
        locals: &[
            "let mut r = Vector2::zeros();".into(),
            format!("let mut j = {};", zeros(2, n)),
            "let mut w = Vector2::zeros();".into(),
        ],
        body: &body,
        result: "(r, j, w)",
    }
    .write(s);

    // The ground reaction at every accepted step's end: the mass moment's Jacobian and J̇q̇.
    let moment = point("mass_moment");
    let moment_jacobian = jacobian_outputs(
        "j",
        moment
            .jacobian
            .as_ref()
            .expect("the mass moment's Jacobian"),
    );
    let moment_jdq = moment.jdot_qdot.expect("the mass moment's J̇q̇");
    let moment_rate = vector_outputs("b", moment_jdq);
    let _ = writeln!(
        s,
        "/// [`mass_moment_jacobian`] and [`mass_moment_jdot_qdot`] computed together (the ground\n/// reaction). Each value equals that of the separate functions to the bit."
    );
    let mut joints = BTreeSet::new();
    let body = emit::subset_and_plain_body(
        a,
        &[],
        &[],
        &[&moment_jacobian, &moment_rate],
        "    ",
        &mut table,
        JointTrig::Shared(&mut joints),
    );
    let ret = format!("({}, Vector2<f64>)", mat(2, n));
    TrigPair {
        name: "mass_moment_rate",
        n,
        with_dq: true,
        inline_with: true,
        ret: &ret,
        joints: &joints,
        locals: &[
            format!("let mut j = {};", zeros(2, n)),
            "let mut b = Vector2::zeros();".into(),
        ],
        body: &body,
        result: "(j, b)",
    }
    .write(s);

    // The kinematics a constrained phase's flow and witnesses evaluate at one state with the
    // functions above: the hip's and the swing foot's rolling contact's, in their shared form
    // (the parameters' sines and cosines from the table).
    for (name, with_rate) in [
        ("hip", true),
        ("swing_rolling", true),
        ("swing_rolling", false),
    ] {
        let pt = point(name);
        let jac = jacobian_outputs("j", pt.jacobian.as_ref().expect("a Jacobian"));
        let mut joints = BTreeSet::new();
        if with_rate {
            let jdq = pt.jdot_qdot.expect("a J̇q̇");
            let outs =
                kinematics_outputs(pt.position, pt.jacobian.as_ref().expect("a Jacobian"), jdq);
            let body = emit::body_with(
                a,
                &outs,
                "    ",
                JointTrig::Shared(&mut joints),
                Some(&mut table),
            );
            let _ = writeln!(
                s,
                "/// [`{name}_kinematics`] with the joints' sines and cosines from `t` and the parameters'\n/// from `k`, the same values to the bit.\n#[inline]\npub fn {name}_kinematics_with(p: &Params, k: &Constants, t: &JointTrig<{n}>, q: &{qv}, dq: &{qv}) -> (Vector2<f64>, {}, Vector2<f64>) {{",
                mat(2, n)
            );
            s.push_str("    let mut r = Vector2::zeros();\n");
            let _ = writeln!(s, "    let mut j = {};", zeros(2, n));
            s.push_str("    let mut b = Vector2::zeros();\n");
            s.push_str(&body);
            s.push_str("    (r, j, b)\n}\n\n");
        } else {
            let body = emit::body_with(
                a,
                &jac,
                "    ",
                JointTrig::Shared(&mut joints),
                Some(&mut table),
            );
            let _ = writeln!(
                s,
                "/// [`{name}_jacobian`] with the joints' sines and cosines from `t` and the parameters'\n/// from `k`, the same values to the bit.\n#[inline]\npub fn {name}_jacobian_with(p: &Params, k: &Constants, t: &JointTrig<{n}>, q: &{qv}) -> {} {{",
                mat(2, n)
            );
            let _ = writeln!(s, "    let mut j = {};", zeros(2, n));
            s.push_str(&body);
            s.push_str("    j\n}\n\n");
        }
    }
    let _ = writeln!(
        s,
        "/// The parameter-only coefficients of [`dynamics`] and the functions sharing its table: {} products\n/// of parameters and parameters' sines and cosines, computed once per parameter set so the hot\n/// path multiplies each state monomial once.\n#[derive(Clone, Copy, Debug, PartialEq)]\npub struct Constants(pub [f64; {}]);\n",
        table.len(),
        table.len()
    );
    let _ = writeln!(
        s,
        "/// [`Constants`] of `p`.\npub fn constants(p: &Params) -> Constants {{"
    );
    s.push_str(&table.body(a, "    "));
    s.push_str("}\n\n");
}
