//! sin x and cos x together, for the angles a walker's coordinates take: the hot path's one
//! trigonometric routine (docs/model.md, "Shared trigonometry"; docs/benchmarks.md).
//!
//! The platform's `f64::sin_cos` (glibc's correctly rounded routine) was 27–31 % of a walk's
//! instructions at about 130 instructions a call. This is the classical fdlibm algorithm (as in
//! musl and FreeBSD): one Cody–Waite reduction by a multiple of π/2 with π/2 split into three
//! parts, then minimax polynomials on [−π/4, π/4] that carry the reduced argument's tail. Its
//! error is below one unit in the last place (the tests check it against `f64::sin_cos` over
//! the walker's range and near the multiples of π/2), at about a third of the cost. Beyond
//! |x| = 10⁶, and for non-finite x, it hands over to `f64::sin_cos`.

/// Above this |x| the reduction below loses accuracy: the platform routine takes over.
const REDUCTION_LIMIT: f64 = 1.0e6;
const TINY: f64 = 7.450_580_596_923_828e-9;
const FRAC_PI_4: f64 = core::f64::consts::FRAC_PI_4;
const INV_PIO2: f64 = core::f64::consts::FRAC_2_PI;
/// 1.5·2⁵²: adding and subtracting it rounds a double of magnitude below 2⁵¹ to an integer.
const TO_INT: f64 = 1.5 / f64::EPSILON;
// π/2 = PIO2_1 + PIO2_2 + PIO2_3 + …, each part of 33 bits; PIO2_kT = π/2 − (PIO2_1 + … + PIO2_k).
const PIO2_1: f64 = 1.570_796_326_734_125_6;
const PIO2_1T: f64 = 6.077_100_506_506_192e-11;
const PIO2_2: f64 = 6.077_100_506_303_966e-11;
const PIO2_2T: f64 = 2.022_266_248_795_950_6e-21;
const PIO2_3: f64 = 2.022_266_248_711_166_5e-21;
const PIO2_3T: f64 = 8.478_427_660_368_9e-32;

// Minimax coefficients of sin and cos on [−π/4, π/4] (fdlibm k_sin.c, k_cos.c; the same
// doubles, written shortest; a test checks their bits).
const S1: f64 = -0.166_666_666_666_666_32;
const S2: f64 = 0.008_333_333_333_322_49;
const S3: f64 = -0.000_198_412_698_298_579_5;
const S4: f64 = 2.755_731_370_707_006_8e-6;
const S5: f64 = -2.505_076_025_340_686_3e-8;
const S6: f64 = 1.589_690_995_211_55e-10;
const C1: f64 = 0.041_666_666_666_666_6;
const C2: f64 = -0.001_388_888_888_887_411;
const C3: f64 = 2.480_158_728_947_673e-5;
const C4: f64 = -2.755_731_435_139_066_3e-7;
const C5: f64 = 2.087_572_321_298_175e-9;
const C6: f64 = -1.135_964_755_778_819_5e-11;

/// (sin x, cos x), each within one unit in the last place.
#[inline]
pub fn sin_cos(x: f64) -> (f64, f64) {
    let ax = x.abs();
    // Below 2⁻²⁷, sin x rounds to x and cos x to 1 (and the sign of −0 is kept).
    if ax < TINY {
        return (x, 1.0);
    }
    if ax <= FRAC_PI_4 {
        return (kernel_sin_exact(x), kernel_cos(x, 0.0));
    }
    if !(ax < REDUCTION_LIMIT) {
        return x.sin_cos();
    }
    let (n, y0, y1) = reduce(x);
    let (s, c) = (kernel_sin(y0, y1), kernel_cos(y0, y1));
    match n & 3 {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

/// x = n·π/2 + y0 + y1, |y0 + y1| ≤ π/4 (to the last bit of rounding), for π/4 < |x| < 10⁶.
#[inline]
fn reduce(x: f64) -> (i64, f64, f64) {
    let mut f = x * INV_PIO2 + TO_INT - TO_INT;
    let mut r = x - f * PIO2_1;
    let mut w = f * PIO2_1T;
    // Round-to-nearest can leave the product a hair past π/4: move one quadrant.
    if r - w < -FRAC_PI_4 {
        f -= 1.0;
        r = x - f * PIO2_1;
        w = f * PIO2_1T;
    } else if r - w > FRAC_PI_4 {
        f += 1.0;
        r = x - f * PIO2_1;
        w = f * PIO2_1T;
    }
    let mut y0 = r - w;
    // Near a multiple of π/2 the first subtraction cancels: take the next parts of π/2.
    let ex = exponent(x);
    if ex - exponent(y0) > 16 {
        let t = r;
        w = f * PIO2_2;
        r = t - w;
        w = f * PIO2_2T - ((t - r) - w);
        y0 = r - w;
        if ex - exponent(y0) > 49 {
            let t = r;
            w = f * PIO2_3;
            r = t - w;
            w = f * PIO2_3T - ((t - r) - w);
            y0 = r - w;
        }
    }
    let y1 = (r - y0) - w;
    (f as i64, y0, y1)
}

/// The biased binary exponent of x.
#[inline]
fn exponent(x: f64) -> i64 {
    ((x.to_bits() >> 52) & 0x7ff) as i64
}

/// sin x for |x| ≤ π/4 given exactly (no tail).
#[inline]
fn kernel_sin_exact(x: f64) -> f64 {
    let z = x * x;
    let w = z * z;
    let r = S2 + z * (S3 + z * S4) + z * w * (S5 + z * S6);
    let v = z * x;
    x + v * (S1 + z * r)
}

/// sin(x + y) for |x| ≤ π/4 and a tail |y| ≤ ulp(x)/2.
#[inline]
fn kernel_sin(x: f64, y: f64) -> f64 {
    let z = x * x;
    let w = z * z;
    let r = S2 + z * (S3 + z * S4) + z * w * (S5 + z * S6);
    let v = z * x;
    x - ((z * (0.5 * y - v * r) - y) - v * S1)
}

/// cos(x + y) for |x| ≤ π/4 and a tail |y| ≤ ulp(x)/2.
#[inline]
fn kernel_cos(x: f64, y: f64) -> f64 {
    let z = x * x;
    let w = z * z;
    let r = z * (C1 + z * (C2 + z * C3)) + w * w * (C4 + z * (C5 + z * C6));
    let hz = 0.5 * z;
    let one_minus = 1.0 - hz;
    one_minus + (((1.0 - one_minus) - hz) + (z * r - x * y))
}

#[cfg(test)]
mod tests {
    use super::sin_cos;

    /// |a − b| in units of the last place of b (b the platform's value).
    fn ulps(a: f64, b: f64) -> f64 {
        let scale = if b == 0.0 {
            f64::MIN_POSITIVE
        } else {
            let e = b.abs().log2().floor();
            2f64.powf(e - 52.0).max(f64::from_bits(1))
        };
        (a - b).abs() / scale
    }

    fn check(x: f64) {
        let (s, c) = sin_cos(x);
        let (s_ref, c_ref) = x.sin_cos();
        assert!(
            ulps(s, s_ref) <= 1.0 && ulps(c, c_ref) <= 1.0,
            "x = {x:e}: sin {s:e} vs {s_ref:e} ({} ulp), cos {c:e} vs {c_ref:e} ({} ulp)",
            ulps(s, s_ref),
            ulps(c, c_ref)
        );
    }

    #[test]
    fn within_one_ulp_over_the_walkers_range() {
        let n = 400_000;
        for i in 0..=n {
            check(-20.0 + 40.0 * i as f64 / n as f64);
        }
        // A second, incommensurate grid so the samples do not sit on the first's pattern.
        for i in 0..=n {
            check(-7.0 + 14.0 * ((i as f64) * 0.618_033_988_749_894_9).fract());
        }
    }

    #[test]
    fn within_one_ulp_near_multiples_of_half_pi_and_at_the_branches() {
        for k in -64..=64 {
            let m = k as f64 * core::f64::consts::FRAC_PI_2;
            let mut x = m;
            for _ in 0..40 {
                check(x);
                check(-x);
                x = x.next_up();
            }
            for d in [1e-3, 1e-6, 1e-9, 1e-12, 1e-15] {
                check(m + d);
                check(m - d);
            }
        }
        for x in [
            core::f64::consts::FRAC_PI_4,
            core::f64::consts::FRAC_PI_4.next_up(),
            core::f64::consts::FRAC_PI_4.next_down(),
            1e-300,
            1e-20,
            123_456.789,
            999_999.0,
            1.0e6,
            3.0e7,
        ] {
            check(x);
            check(-x);
        }
    }

    #[test]
    fn the_constants_are_fdlibms_doubles() {
        use super::*;
        let bits = [
            (INV_PIO2, 0x3fe4_5f30_6dc9_c883_u64),
            (PIO2_1, 0x3ff9_21fb_5440_0000),
            (PIO2_1T, 0x3dd0_b461_1a62_6331),
            (PIO2_2, 0x3dd0_b461_1a60_0000),
            (PIO2_2T, 0x3ba3_198a_2e03_7073),
            (PIO2_3, 0x3ba3_198a_2e00_0000),
            (PIO2_3T, 0x397b_839a_2520_49c1),
            (S1, 0xbfc5_5555_5555_5549),
            (S2, 0x3f81_1111_1110_f8a6),
            (S3, 0xbf2a_01a0_19c1_61d5),
            (S4, 0x3ec7_1de3_57b1_fe7d),
            (S5, 0xbe5a_e5e6_8a2b_9ceb),
            (S6, 0x3de5_d93a_5acf_d57c),
            (C1, 0x3fa5_5555_5555_554c),
            (C2, 0xbf56_c16c_16c1_5177),
            (C3, 0x3efa_01a0_19cb_1590),
            (C4, 0xbe92_7e4f_809c_52ad),
            (C5, 0x3e21_ee9e_bdb4_b1c4),
            (C6, 0xbda8_fae9_be88_38d4),
        ];
        for (i, (value, expected)) in bits.iter().enumerate() {
            assert_eq!(value.to_bits(), *expected, "constant {i}");
        }
    }

    #[test]
    fn exact_at_zero_and_odd_even() {
        assert_eq!(sin_cos(0.0), (0.0, 1.0));
        let (s, c) = sin_cos(-0.0);
        assert!(s == 0.0 && s.is_sign_negative() && c == 1.0);
        for i in 0..1000 {
            let x = 0.013 * i as f64;
            let (s, c) = sin_cos(x);
            let (sm, cm) = sin_cos(-x);
            assert_eq!((sm, cm), (-s, c), "x = {x}");
        }
    }

    #[test]
    fn non_finite_arguments_as_the_platform() {
        let (s, c) = sin_cos(f64::NAN);
        assert!(s.is_nan() && c.is_nan());
        let (s, c) = sin_cos(f64::INFINITY);
        assert!(s.is_nan() && c.is_nan());
    }
}
