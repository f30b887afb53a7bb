//! Colour arithmetic on the scene's sRGB colours: highlighting, ghosting and the conversion to
//! linear RGB that lighting works in (the shaders encode back to sRGB, `shaders/prelude.wgsl`).

use linklab_kin::scene::Rgba;

/// `c` moved a fraction `k` of the way towards white (alpha kept).
pub(crate) fn brighten(c: Rgba, k: f32) -> Rgba {
    [
        c[0] + (1.0 - c[0]) * k,
        c[1] + (1.0 - c[1]) * k,
        c[2] + (1.0 - c[2]) * k,
        c[3],
    ]
}

/// `keep` of `c` over `base`.
pub(crate) fn mix(base: Rgba, c: Rgba, keep: f32) -> Rgba {
    [0, 1, 2, 3].map(|k| base[k] + (c[k] - base[k]) * keep)
}

/// The sRGB transfer function's inverse: an sRGB channel value (0–1) as linear light.
pub(crate) fn srgb_to_linear(c: f32) -> f32 {
    let c = c.clamp(0.0, 1.0);
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// Scene colours are sRGB; lighting works in linear RGB.
pub fn linear(c: Rgba) -> [f32; 4] {
    [
        srgb_to_linear(c[0]),
        srgb_to_linear(c[1]),
        srgb_to_linear(c[2]),
        c[3],
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The sRGB encoding (IEC 61966-2-1), as `encode_srgb` in the shaders computes it.
    fn linear_to_srgb(c: f32) -> f32 {
        if c <= 0.0031308 {
            c * 12.92
        } else {
            1.055 * c.powf(1.0 / 2.4) - 0.055
        }
    }

    #[test]
    fn srgb_round_trip() {
        assert_eq!(srgb_to_linear(0.0), 0.0);
        assert!((srgb_to_linear(1.0) - 1.0).abs() < 1e-6);
        assert!((srgb_to_linear(0.5) - 0.214).abs() < 1e-3);
        for k in 0..=255 {
            let c = k as f32 / 255.0;
            let back = linear_to_srgb(srgb_to_linear(c));
            assert!((back - c).abs() < 1e-5, "{c} -> {back}");
        }
    }

    #[test]
    fn highlight_moves_towards_white_and_ghosts_towards_the_background() {
        assert_eq!(brighten([0.0, 0.5, 1.0, 0.7], 0.5), [0.5, 0.75, 1.0, 0.7]);
        let ghost = mix([0.0; 4], [1.0; 4], 0.4);
        assert!(ghost.iter().all(|v| (v - 0.4).abs() < 1e-7));
    }
}
