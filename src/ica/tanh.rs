//! A fast hyperbolic tangent for the FastICA contrast g(y) = tanh(a₁y).
//!
//! The platform's `tanh` was about 40 % of a fit. This one is branch-free,
//! so the compiler can vectorise the loop over a row of samples, and it is
//! computed by our own arithmetic only, so fits do not depend on the libm
//! version. It is accurate to a few 1e-16 absolute, far below the FastICA
//! tolerance (relative accuracy near 0 is not needed: g only enters means).

/// 1.5·2⁵²: adding it rounds a double of magnitude below 2⁵¹ to an integer.
const ROUNDER: f64 = 6_755_399_441_055_744.0;
/// ln 2 split so that k·LN2_HI is exact for |k| < 2¹¹ (Cody and Waite; fdlibm's constants).
const LN2_HI: f64 = f64::from_bits(0x3FE6_2E42_FEE0_0000); // 6.93147180369123816490e-01
const LN2_LO: f64 = f64::from_bits(0x3DEA_39EF_3579_3C76); // 1.90821492927058770002e-10
/// Beyond this |x|, tanh(x) rounds to ±1.
const SATURATION: f64 = 20.0;

/// tanh(x) as (1 − e)/(1 + e) with e = exp(−2|x|), the sign restored at the end.
#[inline]
pub fn tanh(x: f64) -> f64 {
    let e = exp_nonpositive(-2.0 * x.abs().min(SATURATION));
    ((1.0 - e) / (1.0 + e)).copysign(x)
}

/// exp(z) for z in [−2·SATURATION, 0]: z = k ln 2 + r with |r| ≤ ln 2 / 2,
/// exp(r) by its Taylor series to degree 13 (truncation below 1e-17) in
/// Horner form with fused multiply-adds (exactly rounded, so the same on
/// every machine; one instruction where the CPU has FMA), times 2^k built
/// directly in the exponent bits.
#[inline]
fn exp_nonpositive(z: f64) -> f64 {
    let shifted = z * std::f64::consts::LOG2_E + ROUNDER;
    let k = shifted - ROUNDER;
    let r = (z - k * LN2_HI) - k * LN2_LO;
    let mut p: f64 = 1.0 / 6_227_020_800.0; // 1/13!
    for c in [
        1.0 / 479_001_600.0,
        1.0 / 39_916_800.0,
        1.0 / 3_628_800.0,
        1.0 / 362_880.0,
        1.0 / 40_320.0,
        1.0 / 5_040.0,
        1.0 / 720.0,
        1.0 / 120.0,
        1.0 / 24.0,
        1.0 / 6.0,
        0.5,
        1.0,
        1.0,
    ] {
        p = p.mul_add(r, c);
    }
    // The low bits of `shifted` hold k; 2^k has the biased exponent k + 1023.
    let k_bits = shifted.to_bits().wrapping_sub(ROUNDER.to_bits());
    p * f64::from_bits(k_bits.wrapping_add(1023) << 52)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn agrees_with_the_library_tanh() {
        let mut worst = 0.0f64;
        for i in -300_000..=300_000 {
            let x = i as f64 * 1e-4;
            worst = worst.max((tanh(x) - x.tanh()).abs());
        }
        for x in [
            1e-300,
            -1e-20,
            1e-8,
            19.999,
            20.0,
            35.0,
            -1e10,
            f64::MAX,
            f64::INFINITY,
        ] {
            worst = worst.max((tanh(x) - x.tanh()).abs());
        }
        assert!(worst < 1e-15, "largest difference {worst:e}");
        assert_eq!(tanh(0.0), 0.0);
        assert_eq!(tanh(-40.0), -1.0);
    }

    #[test]
    fn exp_is_accurate_over_its_range() {
        for i in 0..=40_000 {
            let z = -(i as f64) * 1e-3;
            let rel = (exp_nonpositive(z) - z.exp()).abs() / z.exp();
            assert!(rel < 4e-16, "exp({z}) off by {rel:e}");
        }
    }
}
