//! `sin` and `cos` of angles together, much faster than two libm calls: Cody–Waite reduction to
//! [−π/4, π/4] and the fdlibm minimax kernels (≤ 1 ulp there), with the quadrant applied by bit
//! masks so there is no data-dependent branch. [`sin_cos_block`] does a fixed-size array lane by
//! lane, which LLVM turns into packed SIMD; it is the hot first step of FK, Jacobians, RNE and IK.
// fdlibm's published constants carry more digits than an f64 holds; kept verbatim.
#![allow(clippy::excessive_precision)]

/// π/2 split so that `k · PIO2_1` is exact for |k| < 2²⁰ (fdlibm's constants).
const PIO2_1: f64 = 1.570_796_326_734_125_614_17e0;
const PIO2_2: f64 = 6.077_100_506_303_965_976_60e-11;
const PIO2_3: f64 = 2.022_266_248_711_166_455_80e-21;
const TWO_OVER_PI: f64 = std::f64::consts::FRAC_2_PI;
/// Beyond this (rad) the three-part reduction loses accuracy: defer to libm.
const REDUCTION_LIMIT: f64 = 1.0e5;
/// 1.5·2⁵²: adding and subtracting it rounds |y| < 2⁵¹ to the nearest integer, which then sits
/// in the low mantissa bits of the sum (two's complement for negative y).
const ROUND_MAGIC: f64 = 6_755_399_441_055_744.0;

const S1: f64 = -1.666_666_666_666_663_243_48e-1;
const S2: f64 = 8.333_333_333_322_489_461_24e-3;
const S3: f64 = -1.984_126_982_985_794_931_34e-4;
const S4: f64 = 2.755_731_370_707_006_767_89e-6;
const S5: f64 = -2.505_076_025_340_686_341_95e-8;
const S6: f64 = 1.589_690_995_211_550_102_21e-10;

const C1: f64 = 4.166_666_666_666_660_190_37e-2;
const C2: f64 = -1.388_888_888_887_410_957_49e-3;
const C3: f64 = 2.480_158_728_947_672_941_78e-5;
const C4: f64 = -2.755_731_435_139_066_330_35e-7;
const C5: f64 = 2.087_572_321_298_174_827_90e-9;
const C6: f64 = -1.135_964_755_778_819_482_65e-11;

/// sin on [−π/4, π/4].
#[inline(always)]
fn kernel_sin(x: f64, z: f64) -> f64 {
    let r = S2 + z * (S3 + z * (S4 + z * (S5 + z * S6)));
    x + x * z * (S1 + z * r)
}

/// cos on [−π/4, π/4].
#[inline(always)]
fn kernel_cos(z: f64) -> f64 {
    let r = z * (C1 + z * (C2 + z * (C3 + z * (C4 + z * (C5 + z * C6)))));
    let hz = 0.5 * z;
    let w = 1.0 - hz;
    w + (((1.0 - w) - hz) + z * r)
}

/// `(sin x, cos x)` for |x| < [`REDUCTION_LIMIT`], branch-free; garbage (but no panic) outside.
#[inline(always)]
fn sin_cos_reduced(x: f64) -> (f64, f64) {
    let shifted = x * TWO_OVER_PI + ROUND_MAGIC;
    let k = shifted - ROUND_MAGIC;
    let quadrant = shifted.to_bits();
    let r = ((x - k * PIO2_1) - k * PIO2_2) - k * PIO2_3;
    let z = r * r;
    let (s, c) = (kernel_sin(r, z).to_bits(), kernel_cos(z).to_bits());
    // Odd quadrant: swap sin and cos. Negate sin in quadrants 2, 3 and cos in 1, 2.
    let swap = 0u64.wrapping_sub(quadrant & 1);
    let (s, c) = ((s & !swap) | (c & swap), (c & !swap) | (s & swap));
    let s_sign = (quadrant & 2) << 62;
    let c_sign = (quadrant.wrapping_add(1) & 2) << 62;
    (f64::from_bits(s ^ s_sign), f64::from_bits(c ^ c_sign))
}

/// `(sin x, cos x)` for `x` in radians.
#[inline(always)]
pub fn sin_cos(x: f64) -> (f64, f64) {
    if x.abs() < REDUCTION_LIMIT {
        sin_cos_reduced(x)
    } else {
        x.sin_cos()
    }
}

/// Lane-wise [`sin_cos`] of `N` angles (rad): `(sin, cos)` arrays. The whole block is computed
/// branch-free (vectorizable); lanes with |x| ≥ 10⁵ or NaN are then redone with libm, so the
/// result matches [`sin_cos`] lane for lane.
#[inline(always)]
pub fn sin_cos_block<const N: usize>(x: &[f64; N]) -> ([f64; N], [f64; N]) {
    let mut s = [0.0; N];
    let mut c = [0.0; N];
    for ((s, c), &x) in s.iter_mut().zip(c.iter_mut()).zip(x) {
        (*s, *c) = sin_cos_reduced(x);
    }
    // One vectorizable test for the whole block (no early exit); the rare fix-up is out of line.
    let in_range = x
        .iter()
        .fold(true, |ok, v| ok & (v.abs() < REDUCTION_LIMIT));
    if !in_range {
        libm_fixup(x, &mut s, &mut c);
    }
    (s, c)
}

/// Redoes with libm the lanes of a block that are out of the reduction's range or NaN.
#[cold]
#[inline(never)]
fn libm_fixup(x: &[f64], s: &mut [f64], c: &mut [f64]) {
    for ((&x, s), c) in x.iter().zip(s).zip(c) {
        if !(x.abs() < REDUCTION_LIMIT) {
            (*s, *c) = x.sin_cos();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::{sin_cos, sin_cos_block};

    #[test]
    fn agrees_with_libm_to_an_ulp_or_two() {
        let mut x = -1000.0;
        let mut worst = 0.0f64;
        while x < 1000.0 {
            let (s, c) = sin_cos(x);
            worst = worst.max((s - x.sin()).abs()).max((c - x.cos()).abs());
            x += 0.0137;
        }
        assert!(worst < 4e-16, "worst error {worst:e}");
        for x in [
            0.0,
            -0.0,
            std::f64::consts::FRAC_PI_2,
            std::f64::consts::PI,
            1e-300,
            5e5,
            -7.5e6,
        ] {
            let (s, c) = sin_cos(x);
            assert!(
                (s - x.sin()).abs() < 1e-15 && (c - x.cos()).abs() < 1e-15,
                "x = {x}"
            );
        }
        let (s, c) = sin_cos(f64::NAN);
        assert!(s.is_nan() && c.is_nan());
    }

    #[test]
    fn block_matches_scalar_and_libm_with_out_of_range_lanes() {
        let x = [
            0.3,
            f64::NAN,
            -2.5,
            5e5,
            99_999.9,
            -1e5,
            f64::INFINITY,
            -0.0,
            7.0 * std::f64::consts::FRAC_PI_4,
        ];
        let (s, c) = sin_cos_block(&x);
        for i in 0..x.len() {
            let (ss, cs) = sin_cos(x[i]);
            assert_eq!(
                (s[i].to_bits(), c[i].to_bits()),
                (ss.to_bits(), cs.to_bits()),
                "lane {i}"
            );
            if x[i].is_finite() {
                assert!(
                    (s[i] - x[i].sin()).abs() < 4e-16 * x[i].abs().max(1.0)
                        && (c[i] - x[i].cos()).abs() < 4e-16 * x[i].abs().max(1.0),
                    "x = {}",
                    x[i]
                );
            } else {
                assert!(s[i].is_nan() && c[i].is_nan(), "x = {}", x[i]);
            }
        }
        // An all-normal block, every quadrant, against libm.
        let mut worst = 0.0f64;
        let mut x0 = -50.0;
        while x0 < 50.0 {
            let xs: [f64; 8] = std::array::from_fn(|k| x0 + 0.0031 * k as f64);
            let (s, c) = sin_cos_block(&xs);
            for k in 0..8 {
                worst = worst
                    .max((s[k] - xs[k].sin()).abs())
                    .max((c[k] - xs[k].cos()).abs());
            }
            x0 += 0.0293;
        }
        assert!(worst < 4e-16, "worst error {worst:e}");
    }
}
