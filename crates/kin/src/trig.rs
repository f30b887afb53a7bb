//! `sin` and `cos` of one angle together, about twice as fast as two libm calls: Cody–Waite
//! reduction to [−π/4, π/4] and the fdlibm minimax kernels (≤ 1 ulp there). Used once per joint
//! in every DH transform, the hottest line of FK, Jacobians, RNE and IK.
// fdlibm's published constants carry more digits than an f64 holds; kept verbatim.
#![allow(clippy::excessive_precision)]

/// π/2 split so that `k · PIO2_1` is exact for |k| < 2²⁰ (fdlibm's constants).
const PIO2_1: f64 = 1.570_796_326_734_125_614_17e0;
const PIO2_2: f64 = 6.077_100_506_303_965_976_60e-11;
const PIO2_3: f64 = 2.022_266_248_711_166_455_80e-21;
const TWO_OVER_PI: f64 = std::f64::consts::FRAC_2_PI;
/// Beyond this the three-part reduction loses accuracy: defer to libm.
const REDUCTION_LIMIT: f64 = 1.0e5;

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

#[inline(always)]
fn kernel_sin(x: f64) -> f64 {
    let z = x * x;
    let r = S2 + z * (S3 + z * (S4 + z * (S5 + z * S6)));
    x + x * z * (S1 + z * r)
}

#[inline(always)]
fn kernel_cos(x: f64) -> f64 {
    let z = x * x;
    let r = z * (C1 + z * (C2 + z * (C3 + z * (C4 + z * (C5 + z * C6)))));
    let hz = 0.5 * z;
    let w = 1.0 - hz;
    w + (((1.0 - w) - hz) + z * r)
}

/// `(sin x, cos x)` for `x` in radians.
#[inline(always)]
pub fn sin_cos(x: f64) -> (f64, f64) {
    if !(x.abs() < REDUCTION_LIMIT) {
        return x.sin_cos();
    }
    // Round to nearest by truncation (f64::round is a libm call on baseline x86-64).
    let y = x * TWO_OVER_PI;
    let ki = (y + 0.5f64.copysign(y)) as i64;
    let k = ki as f64;
    let r = ((x - k * PIO2_1) - k * PIO2_2) - k * PIO2_3;
    let (s, c) = (kernel_sin(r), kernel_cos(r));
    // Quadrant without branches: swap on odd k, negate sin on k ≡ 2,3 and cos on k ≡ 1,2.
    let swap = ki & 1 == 1;
    let (s, c) = if swap { (c, s) } else { (s, c) };
    let s_neg = ki & 2 == 2;
    let c_neg = ((ki + 1) & 2) == 2;
    (if s_neg { -s } else { s }, if c_neg { -c } else { c })
}

#[cfg(test)]
mod tests {
    use super::sin_cos;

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
}
