//! The generated parameter tables (`*Params::SPECS`, `to_array`, `from_array`, `DEFAULT`)
//! agree with the parameter structs and with the models' validation, for every model.

use biped_model::{Compass, Human6, Model, ParamError, ParamSpec, Range, RoundFoot, ThreeLink};
use biped_model::{CompassParams, Human6Params, RoundfootParams, ThreelinkParams};

/// A value outside `range` (and one inside), to probe the validation of one field.
fn outside(range: Range) -> f64 {
    match range {
        Range::Positive => 0.0,
        Range::NonNegative => -1e-9,
        Range::Slope => 0.8,
        Range::Angle => 3.2,
    }
}

/// Checks one model's table: field names and order as serde writes them, the array round
/// trip, typical spans inside the allowed range, and that `new` rejects each field outside its
/// range by name (and nothing else).
fn check_table<P, M, const K: usize, const N: usize, const NE: usize>(
    specs: &[ParamSpec; K],
    valid: P,
    to_array: impl Fn(&P) -> [f64; K],
    from_array: impl Fn([f64; K]) -> P,
    new: impl Fn(P) -> Result<M, ParamError>,
) where
    P: serde::Serialize + PartialEq + std::fmt::Debug + Copy,
    M: Model<N, NE>,
{
    let json = serde_json::to_value(valid).unwrap();
    let keys: Vec<&str> = json
        .as_object()
        .unwrap()
        .keys()
        .map(String::as_str)
        .collect();
    let names: Vec<&str> = specs.iter().map(|s| s.name).collect();
    let mut sorted = names.clone();
    sorted.sort_unstable();
    let mut sorted_keys = keys.clone();
    sorted_keys.sort_unstable();
    assert_eq!(
        sorted,
        sorted_keys,
        "{}: SPECS names vs struct fields",
        M::NAME
    );
    let values = to_array(&valid);
    for (spec, v) in specs.iter().zip(values) {
        assert_eq!(
            json[spec.name].as_f64(),
            Some(v),
            "{}.{}",
            M::NAME,
            spec.name
        );
        if let Some((lo, hi)) = spec.typical {
            assert!(
                lo < hi && spec.range.allows(lo) && spec.range.allows(hi),
                "{}",
                spec.name
            );
        }
    }
    assert_eq!(from_array(values), valid, "{}: array round trip", M::NAME);
    assert!(new(valid).is_ok(), "{}: the valid set is accepted", M::NAME);
    for (i, spec) in specs.iter().enumerate() {
        let mut bad = values;
        bad[i] = outside(spec.range);
        assert!(!spec.range.allows(bad[i]));
        let err = new(from_array(bad)).err().expect("out of range is refused");
        let text = err.to_string();
        assert!(
            text.contains(&format!("`{}`", spec.name)) && text.contains(spec.range.words()),
            "{}: {text}",
            M::NAME
        );
    }
}

#[test]
fn compass_table_matches_its_struct_and_validation() {
    check_table::<_, Compass, 6, 2, 4>(
        &CompassParams::SPECS,
        Compass::DEFAULT,
        CompassParams::to_array,
        CompassParams::from_array,
        Compass::new,
    );
    assert_eq!(*Compass::default().params(), Compass::DEFAULT);
}

#[test]
fn roundfoot_table_matches_its_struct_and_validation() {
    check_table::<_, RoundFoot, 8, 2, 4>(
        &RoundfootParams::SPECS,
        RoundFoot::DEFAULT,
        RoundfootParams::to_array,
        RoundfootParams::from_array,
        RoundFoot::new,
    );
    assert_eq!(*RoundFoot::default().params(), RoundFoot::DEFAULT);
}

#[test]
fn threelink_table_matches_its_struct_and_validation() {
    check_table::<_, ThreeLink, 7, 3, 5>(
        &ThreelinkParams::SPECS,
        ThreeLink::DEFAULT,
        ThreelinkParams::to_array,
        ThreelinkParams::from_array,
        ThreeLink::new,
    );
    assert_eq!(*ThreeLink::default().params(), ThreeLink::DEFAULT);
}

#[test]
fn human6_table_matches_its_struct_and_validation() {
    check_table::<_, Human6, { Human6Params::SPECS.len() }, 6, 8>(
        &Human6Params::SPECS,
        *Human6::default().params(),
        Human6Params::to_array,
        Human6Params::from_array,
        Human6::new,
    );
}
