//! Long sums as balanced trees.

/// `parts` summed as a balanced tree, `(a + b) + (c + d)`, instead of left to right: the
/// additions of a long sum then do not wait for each other (a chain of n dependent additions
/// costs n times the latency of one; the tree, log₂ n), and the rounding error grows with
/// log₂ n instead of n.
pub(super) fn balanced_sum(parts: &[String]) -> String {
    match parts {
        [] => "0.0".to_string(),
        [one] => one.clone(),
        [a, b] => match b.strip_prefix('-') {
            Some(b) => format!("{a} - {b}"),
            None => format!("{a} + {b}"),
        },
        _ => {
            let (left, right) = parts.split_at(parts.len().div_ceil(2));
            format!("({}) + ({})", balanced_sum(left), balanced_sum(right))
        }
    }
}
