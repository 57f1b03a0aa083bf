//! The error norms of the step-size control and the finiteness test (a leaf: it uses nothing else
//! of the integrator).

use nalgebra::SVector;

/// Whether every component of `v` is finite.
pub(crate) fn all_finite<const D: usize>(v: &SVector<f64, D>) -> bool {
    v.iter().all(|c| c.is_finite())
}

/// RMS norm of `e` scaled by `atol + rtol·max(|x|, |y|)` (HNW I eq. (II.4.11)).
pub(crate) fn error_norm<const D: usize>(
    e: &SVector<f64, D>,
    x: &SVector<f64, D>,
    y: &SVector<f64, D>,
    atol: f64,
    rtol: f64,
) -> f64 {
    if D == 0 {
        return 0.0;
    }
    let mut sum = 0.0;
    for i in 0..D {
        let sc = atol + rtol * x[i].abs().max(y[i].abs());
        let r = if sc > 0.0 {
            e[i] / sc
        } else if e[i] == 0.0 {
            0.0
        } else {
            f64::INFINITY
        };
        sum += r * r;
    }
    (sum / D as f64).sqrt()
}

/// The combined error of `dop853.f`: with the RMS norms `n5 = ‖h e5‖` and `n3 = ‖h e3‖` (scale
/// `atol + rtol·max(|x|, |y|)`), `err = n5² / sqrt(n5² + 0.01 n3²)`.
pub(crate) fn dop853_error_norm<const D: usize>(
    e5: &SVector<f64, D>,
    e3: &SVector<f64, D>,
    h: f64,
    x: &SVector<f64, D>,
    y: &SVector<f64, D>,
    atol: f64,
    rtol: f64,
) -> f64 {
    if D == 0 {
        return 0.0;
    }
    let (mut s5, mut s3) = (0.0, 0.0);
    for i in 0..D {
        let sc = atol + rtol * x[i].abs().max(y[i].abs());
        let scaled = |e: f64| {
            if sc > 0.0 {
                e / sc
            } else if e == 0.0 {
                0.0
            } else {
                f64::INFINITY
            }
        };
        s5 += scaled(e5[i]).powi(2);
        s3 += scaled(e3[i]).powi(2);
    }
    let deno = s5 + 0.01 * s3;
    if deno == 0.0 {
        0.0
    } else if !deno.is_finite() {
        // A component with zero scale and nonzero error, or overflow: reject.
        f64::INFINITY
    } else {
        h.abs() * s5 / (D as f64 * deno).sqrt()
    }
}
