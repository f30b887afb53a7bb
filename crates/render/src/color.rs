//! Colour arithmetic on the scene's sRGB colours: highlighting and ghosting. Their conversion to
//! the linear RGB that lighting works in is [`linklab_kin::scene::linear`] (the compute worker
//! colours the workspace cloud with it too); the shaders encode back to sRGB
//! (`shaders/prelude.wgsl`).

pub use linklab_kin::scene::linear;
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn highlight_moves_towards_white_and_ghosts_towards_the_background() {
        assert_eq!(brighten([0.0, 0.5, 1.0, 0.7], 0.5), [0.5, 0.75, 1.0, 0.7]);
        let ghost = mix([0.0; 4], [1.0; 4], 0.4);
        assert!(ghost.iter().all(|v| (v - 0.4).abs() < 1e-7));
    }
}
