//! The sines and cosines of a configuration's joint coordinates ([`JointTrig`]), computed once
//! and shared by the model functions evaluated at that configuration (docs/model.md, "Shared
//! trigonometry").

use nalgebra::SVector;

/// sin qᵢ and cos qᵢ of every joint coordinate of one configuration q. The `_with` forms of
/// the [`Model`](crate::Model) functions take one instead of computing their own: a caller
/// that evaluates several of them at the same q (a closed loop's flow, a domain's witnesses)
/// computes the sines and cosines once. The values are those [`crate::sin_cos`] gives, so every
/// result equals the plain function's to the bit. A `JointTrig` must be of the q it is passed
/// with.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointTrig<const N: usize> {
    /// sin qᵢ.
    pub sin: [f64; N],
    /// cos qᵢ.
    pub cos: [f64; N],
}

impl<const N: usize> JointTrig<N> {
    /// Every joint's sine and cosine at `q`.
    #[inline]
    pub fn new(q: &SVector<f64, N>) -> Self {
        let mut t = JointTrig {
            sin: [0.0; N],
            cos: [1.0; N],
        };
        for i in 0..N {
            (t.sin[i], t.cos[i]) = crate::sin_cos(q[i]);
        }
        t
    }

    /// Only the joints of `joints` (the others' sine 0, cosine 1): what a generated function
    /// that reads only those computes for itself.
    #[inline]
    pub(crate) fn of_joints(q: &SVector<f64, N>, joints: &[usize]) -> Self {
        if joints.len() == N {
            // Every joint (the list is 0..N, as the generator writes it): the unrolled loop.
            return Self::new(q);
        }
        let mut t = JointTrig {
            sin: [0.0; N],
            cos: [1.0; N],
        };
        for &i in joints {
            (t.sin[i], t.cos[i]) = crate::sin_cos(q[i]);
        }
        t
    }
}
