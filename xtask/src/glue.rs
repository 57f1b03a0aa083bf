//! The parts of a generated model module that are not mechanics: the parameter table
//! (`Params::SPECS`, `to_array`, `from_array`, the default set) and the model type with its
//! constructor and `impl Model`, all from the model description (docs/codegen.md).

use crate::spec::{Guard, ModelSpec};
use std::fmt::Write;

/// A Rust `f64` literal that reads back to the same value.
fn float_literal(v: f64) -> String {
    let s = format!("{v:?}");
    if s.contains('.') || s.contains('e') {
        s
    } else {
        format!("{s}.0")
    }
}

/// `Params::SPECS`, `to_array` and `from_array`: the description's table of parameters, for
/// code that walks over them (the validation, tests drawing random sets, user interfaces), and
/// `validate` over it.
pub(crate) fn param_table(spec: &ModelSpec) -> String {
    let k = spec.params.len();
    let mut s = String::new();
    s.push_str("impl Params {\n");
    let _ = writeln!(
        s,
        "    /// Each field's name, allowed range, doc and typical span, in declaration order (from\n    /// the model description).\n    pub const SPECS: [ParamSpec; {k}] = ["
    );
    for p in spec.params {
        let typical = match p.typical {
            Some((lo, hi)) => format!("Some(({}, {}))", float_literal(lo), float_literal(hi)),
            None => "None".to_string(),
        };
        let _ = writeln!(
            s,
            "        ParamSpec {{ name: \"{}\", range: Range::{:?}, doc: \"{}\", typical: {typical} }},",
            p.name,
            p.range,
            p.doc.replace('\\', "\\\\").replace('"', "\\\"")
        );
    }
    s.push_str("    ];\n\n");
    let _ = writeln!(
        s,
        "    /// The fields in the order of [`Params::SPECS`].\n    pub fn to_array(&self) -> [f64; {k}] {{\n        [{}]\n    }}\n",
        spec.params
            .iter()
            .map(|p| format!("self.{}", p.name))
            .collect::<Vec<_>>()
            .join(", ")
    );
    let _ = writeln!(
        s,
        "    /// The parameter set of `values`, in the order of [`Params::SPECS`] (not validated: a\n    /// model's `new` validates).\n    pub fn from_array(values: [f64; {k}]) -> Self {{\n        Params {{"
    );
    for (i, p) in spec.params.iter().enumerate() {
        let _ = writeln!(s, "            {}: values[{i}],", p.name);
    }
    s.push_str("        }\n    }\n}\n\n");
    let _ = writeln!(
        s,
        "/// Check every field of `p` against its allowed range in [`Params::SPECS`]; the first\n/// violation is reported.\npub(crate) fn validate(p: &Params) -> Result<(), ParamError> {{\n    check_specs(\"{}\", &Params::SPECS, &p.to_array())\n}}\n",
        spec.name
    );
    s
}

/// The model type, its constructor, its default parameters (when the description gives every
/// default) and its `impl Model` over the module's generated functions.
pub(crate) fn model_type(spec: &ModelSpec, n: usize) -> String {
    let g = &spec.model;
    let ty = g.type_name;
    let ne = n + 2;
    let qv = format!("SVector<f64, {n}>");
    let mut s = String::new();
    let _ = writeln!(
        s,
        "/// {}\n#[derive(Clone, Debug, PartialEq)]\npub struct {ty} {{\n    params: Params,\n    /// Parameter-only coefficients of [`dynamics`] (computed once).\n    constants: Constants,\n}}\n",
        g.doc
    );
    let _ = writeln!(
        s,
        "impl {ty} {{\n    /// A model with validated parameters (the ranges of [`Params::SPECS`]).\n    pub fn new(params: Params) -> Result<Self, ParamError> {{\n        validate(&params)?;\n        Ok(Self::from_valid(params))\n    }}\n\n    /// A model of parameters known to be valid (the crate's own sets).\n    pub(crate) fn from_valid(params: Params) -> Self {{\n        {ty} {{\n            constants: constants(&params),\n            params,\n        }}\n    }}\n\n    /// The parameters.\n    pub fn params(&self) -> &Params {{\n        &self.params\n    }}\n}}\n"
    );
    let defaults: Option<Vec<f64>> = spec.params.iter().map(|p| p.default).collect();
    if let Some(values) = defaults {
        let _ = writeln!(
            s,
            "impl {ty} {{\n    /// The default parameters (from the model description): {}.\n    pub const DEFAULT: Params = Params {{",
            spec.params
                .iter()
                .zip(&values)
                .map(|(p, v)| format!("{} = {v}", p.name))
                .collect::<Vec<_>>()
                .join(", ")
        );
        for (p, v) in spec.params.iter().zip(&values) {
            let _ = writeln!(s, "        {}: {},", p.name, float_literal(*v));
        }
        s.push_str("    };\n}\n\n");
        let _ = writeln!(
            s,
            "impl Default for {ty} {{\n    fn default() -> Self {{\n        Self::from_valid(Self::DEFAULT)\n    }}\n}}\n"
        );
    }
    let coords = spec
        .coords
        .iter()
        .map(|(c, _)| format!("\"{c}\""))
        .collect::<Vec<_>>()
        .join(", ");
    // The guard from q and the swing contact point `swing` (which the events' one-pass
    // `hip_and_swing` computes anyway).
    let (guard, swing_binding) = match g.guard {
        Guard::LegSymmetry => (
            "crate::models::leg_symmetry_guard(q[0], q[1], self.params.slope)",
            "_swing",
        ),
        Guard::SwingFootHeight => ("swing.y", "swing"),
    };
    let touchdown_guard = match g.guard {
        Guard::LegSymmetry => guard.to_string(),
        Guard::SwingFootHeight => format!("{}(&self.params, q).y", g.swing_point),
    };
    let radius = match g.foot_radius {
        Some(name) => format!("self.params.{name}"),
        None => "0.0".to_string(),
    };
    assert_eq!(
        g.relabel.len(),
        n * n,
        "{}: the relabelling matrix must be {n} x {n}",
        spec.name
    );
    let relabel = g
        .relabel
        .iter()
        .map(|&v| format!("{}.0", v))
        .collect::<Vec<_>>()
        .join(", ");
    let (base, swing) = (g.base_point, g.swing_point);
    let _ = write!(
        s,
        "impl crate::Model<{n}, {ne}> for {ty} {{
    const NAME: &'static str = \"{name}\";
    const COORDINATES: [&'static str; {n}] = [{coords}];

    fn mass_matrix(&self, q: &{qv}) -> SMatrix<f64, {n}, {n}> {{
        mass_matrix(&self.params, q)
    }}
    fn coriolis_matrix(&self, q: &{qv}, dq: &{qv}) -> SMatrix<f64, {n}, {n}> {{
        coriolis_matrix(&self.params, q, dq)
    }}
    fn gravity(&self, q: &{qv}) -> {qv} {{
        gravity_vector(&self.params, q)
    }}
    #[inline]
    fn dynamics(&self, q: &{qv}, dq: &{qv}) -> (SMatrix<f64, {n}, {n}>, {qv}) {{
        dynamics(&self.params, &self.constants, q, dq)
    }}
    fn kinetic_energy(&self, q: &{qv}, dq: &{qv}) -> f64 {{
        kinetic_energy(&self.params, q, dq)
    }}
    fn potential_energy(&self, q: &{qv}) -> f64 {{
        potential_energy(&self.params, q)
    }}
    fn total_mass(&self) -> f64 {{
        total_mass(&self.params)
    }}
    fn hip(&self, q: &{qv}) -> Vector2<f64> {{
        hip(&self.params, q)
    }}
    fn hip_jacobian(&self, q: &{qv}) -> SMatrix<f64, 2, {n}> {{
        hip_jacobian(&self.params, q)
    }}
    fn hip_jdot_qdot(&self, q: &{qv}, dq: &{qv}) -> Vector2<f64> {{
        hip_jdot_qdot(&self.params, q, dq)
    }}
    fn hip_kinematics(&self, q: &{qv}, dq: &{qv}) -> (Vector2<f64>, SMatrix<f64, 2, {n}>, Vector2<f64>) {{
        hip_kinematics(&self.params, q, dq)
    }}
    fn stance_base(&self, q: &{qv}) -> Vector2<f64> {{
        {base}(&self.params, q)
    }}
    fn stance_base_jacobian(&self, q: &{qv}) -> SMatrix<f64, 2, {n}> {{
        {base}_jacobian(&self.params, q)
    }}
    fn swing_foot_bottom(&self, q: &{qv}) -> Vector2<f64> {{
        {swing}(&self.params, q)
    }}
    fn swing_foot_bottom_jacobian(&self, q: &{qv}) -> SMatrix<f64, 2, {n}> {{
        {swing}_jacobian(&self.params, q)
    }}
    fn swing_rolling_constraint(&self, q: &{qv}) -> Vector2<f64> {{
        swing_rolling(&self.params, q)
    }}
    fn swing_rolling_jacobian(&self, q: &{qv}) -> SMatrix<f64, 2, {n}> {{
        swing_rolling_jacobian(&self.params, q)
    }}
    fn swing_rolling_jdot_qdot(&self, q: &{qv}, dq: &{qv}) -> Vector2<f64> {{
        swing_rolling_jdot_qdot(&self.params, q, dq)
    }}
    fn swing_rolling_kinematics(&self, q: &{qv}, dq: &{qv}) -> (Vector2<f64>, SMatrix<f64, 2, {n}>, Vector2<f64>) {{
        swing_rolling_kinematics(&self.params, q, dq)
    }}
    fn mass_moment(&self, q: &{qv}) -> Vector2<f64> {{
        mass_moment(&self.params, q)
    }}
    fn mass_moment_jacobian(&self, q: &{qv}) -> SMatrix<f64, 2, {n}> {{
        mass_moment_jacobian(&self.params, q)
    }}
    fn mass_moment_jdot_qdot(&self, q: &{qv}, dq: &{qv}) -> Vector2<f64> {{
        mass_moment_jdot_qdot(&self.params, q, dq)
    }}
    fn extended_mass_matrix(&self, q: &{qv}) -> SMatrix<f64, {ne}, {ne}> {{
        extended_mass_matrix(&self.params, q)
    }}
    fn swing_contact_jacobian(&self, q: &{qv}) -> SMatrix<f64, 2, {ne}> {{
        swing_contact_jacobian(&self.params, q)
    }}
    fn extended_angular_momentum(&self, q: &{qv}, base: &Vector2<f64>, dqe: &SVector<f64, {ne}>, about: &Vector2<f64>) -> f64 {{
        extended_angular_momentum(&self.params, q, base, dqe, about)
    }}
    fn touchdown_guard(&self, q: &{qv}) -> f64 {{
        {touchdown_guard}
    }}
    #[inline]
    fn unactuated_row_and_hip(&self, q: &{qv}, dq: &{qv}) -> crate::RowAndHip<{n}> {{
        let (mass_row, bias, hip, hip_jacobian, hip_jdot_qdot) =
            unactuated_row_and_hip(&self.params, &self.constants, q, dq);
        crate::RowAndHip {{ mass_row, bias, hip, hip_jacobian, hip_jdot_qdot }}
    }}
    fn ground_reaction(&self, q: &{qv}, dq: &{qv}, qdd: &{qv}) -> Vector2<f64> {{
        // The Jacobian and J̇q̇ in one pass (shared sines and cosines, the same values).
        let (jacobian, jdq) = mass_moment_rate(&self.params, &self.constants, q, dq);
        jacobian * qdd + jdq - self.gravity_field() * self.total_mass()
    }}
    #[inline]
    fn hip_and_guard(&self, q: &{qv}) -> (Vector2<f64>, SMatrix<f64, 2, {n}>, f64) {{
        let (hip, jacobian, {swing_binding}) = hip_and_swing(&self.params, &self.constants, q);
        (hip, jacobian, {guard})
    }}
    #[inline]
    fn dynamics_with(&self, t: &crate::JointTrig<{n}>, q: &{qv}, dq: &{qv}) -> (SMatrix<f64, {n}, {n}>, {qv}) {{
        dynamics_with(&self.params, &self.constants, t, q, dq)
    }}
    #[inline]
    fn unactuated_row_and_hip_with(&self, t: &crate::JointTrig<{n}>, q: &{qv}, dq: &{qv}) -> crate::RowAndHip<{n}> {{
        let (mass_row, bias, hip, hip_jacobian, hip_jdot_qdot) =
            unactuated_row_and_hip_with(&self.params, &self.constants, t, q, dq);
        crate::RowAndHip {{ mass_row, bias, hip, hip_jacobian, hip_jdot_qdot }}
    }}
    #[inline]
    fn hip_kinematics_with(&self, t: &crate::JointTrig<{n}>, q: &{qv}, dq: &{qv}) -> (Vector2<f64>, SMatrix<f64, 2, {n}>, Vector2<f64>) {{
        hip_kinematics_with(&self.params, &self.constants, t, q, dq)
    }}
    #[inline]
    fn hip_and_guard_with(&self, t: &crate::JointTrig<{n}>, q: &{qv}) -> (Vector2<f64>, SMatrix<f64, 2, {n}>, f64) {{
        let (hip, jacobian, {swing_binding}) = hip_and_swing_with(&self.params, &self.constants, t, q);
        (hip, jacobian, {guard})
    }}
    #[inline]
    fn swing_rolling_kinematics_with(&self, t: &crate::JointTrig<{n}>, q: &{qv}, dq: &{qv}) -> (Vector2<f64>, SMatrix<f64, 2, {n}>, Vector2<f64>) {{
        swing_rolling_kinematics_with(&self.params, &self.constants, t, q, dq)
    }}
    #[inline]
    fn swing_rolling_jacobian_with(&self, t: &crate::JointTrig<{n}>, q: &{qv}) -> SMatrix<f64, 2, {n}> {{
        swing_rolling_jacobian_with(&self.params, &self.constants, t, q)
    }}
    fn ground_reaction_with(&self, t: &crate::JointTrig<{n}>, q: &{qv}, dq: &{qv}, qdd: &{qv}) -> Vector2<f64> {{
        let (jacobian, jdq) = mass_moment_rate_with(&self.params, &self.constants, t, q, dq);
        jacobian * qdd + jdq - self.gravity_field() * self.total_mass()
    }}
    fn gravity_field(&self) -> Vector2<f64> {{
        let p = &self.params;
        Vector2::new(p.g * p.slope.sin(), -p.g * p.slope.cos())
    }}
    fn foot_radius(&self) -> f64 {{
        {radius}
    }}
    fn relabel_matrix(&self) -> SMatrix<f64, {n}, {n}> {{
        SMatrix::<f64, {n}, {n}>::from_row_slice(&[{relabel}])
    }}
}}
",
        name = spec.name,
    );
    s
}

/// docs/parameters.md: every model's parameters with their ranges, defaults and meanings, so
/// the documentation cannot drift from the description.
pub(crate) fn parameters_doc(specs: &[ModelSpec]) -> String {
    let mut s = String::from(
        "<!-- @generated by `cargo xtask codegen` from xtask/src/models/. Do not edit by hand:\n     change the model description and regenerate. -->\n\n# Model parameters\n\nEvery parameter of every model, as the model descriptions in `xtask/src/models/` state them\n(docs/codegen.md). The same table generates each parameter struct (`CompassParams`, …), its\nvalidation (each model's `new` refuses a value outside the allowed range, naming the field) and\n`Params::SPECS`. The human model has no fixed defaults: its values come from Winter's\nanthropometry for the subject's height and mass (docs/model.md). *Typical span*: the values tests\ndraw random parameter sets from where scaling the default would not do.\n",
    );
    for spec in specs {
        let _ = write!(
            s,
            "\n## `{}`: `{}`, `{}Params`\n\n{}\n\n| parameter | allowed | default | typical span | meaning |\n|---|---|---|---|---|\n",
            spec.name,
            spec.model.type_name,
            capitalised(spec.name),
            spec.title
        );
        for p in spec.params {
            let default = p.default.map_or("–".to_string(), |v| format!("{v}"));
            let typical = p
                .typical
                .map_or("–".to_string(), |(lo, hi)| format!("{lo} to {hi}"));
            let _ = writeln!(
                s,
                "| `{}` | {} | {default} | {typical} | {} |",
                p.name,
                p.range.markdown(),
                p.doc
            );
        }
    }
    s
}

/// `human6` → `Human6`, `human6_arcs` → `Human6Arcs`: the prefix of the re-exported
/// parameter type.
fn capitalised(name: &str) -> String {
    name.split('_')
        .map(|part| {
            let mut c = part.chars();
            c.next()
                .map(|f| f.to_uppercase().chain(c).collect::<String>())
                .unwrap_or_default()
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::float_literal;

    #[test]
    fn float_literals_read_back_exactly() {
        for v in [10.0, 0.0525, 9.81, 0.02, 1e-7, 0.0, -0.3, 1.0 / 3.0] {
            let text = float_literal(v);
            assert!(text.contains('.') || text.contains('e'), "{text}");
            assert_eq!(
                text.parse::<f64>().unwrap().to_bits(),
                v.to_bits(),
                "{text}"
            );
        }
    }
}
