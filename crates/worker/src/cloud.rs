//! The sampled workspace as the viewport draws it, built here in the worker so that the page only
//! uploads it: every sample a short dash (lines are one pixel on every backend, where WebGPU points
//! have no size) coloured by its manipulability on a ramp (dark blue for none, yellow for the
//! most found; 64 steps in linear RGB), all of them and, apart, the section through the base;
//! and the ramp's legend. Plain Rust.

use linklab_kin::scene::{linear, Rgba, LINE_VERTEX_FLOATS};
use linklab_kin::workspace::STRIDE;

/// The ramp's stops (sRGB), from no manipulability to the most found (viridis).
pub const RAMP: [Rgba; 5] = [
    [0.267, 0.005, 0.329, 1.0],
    [0.231, 0.322, 0.545, 1.0],
    [0.129, 0.569, 0.549, 1.0],
    [0.369, 0.788, 0.384, 1.0],
    [0.992, 0.906, 0.145, 1.0],
];

/// Steps of the ramp, precomputed in linear RGB.
const RAMP_STEPS: usize = 64;

/// The section's half thickness, as a fraction of the cloud's extent.
pub const SECTION_HALF: f32 = 0.02;

/// A dash's half length, as a fraction of the arm's length scale (`scene::arm_reach`).
pub const DASH_HALF: f32 = 0.003;

/// The ramp at `t` in 0–1 (clamped; NaN is 0).
pub fn ramp(t: f32) -> Rgba {
    let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) };
    let x = t * (RAMP.len() - 1) as f32;
    let i = (x.floor() as usize).min(RAMP.len() - 2);
    let f = x - i as f32;
    [0, 1, 2, 3].map(|k| RAMP[i][k] + (RAMP[i + 1][k] - RAMP[i][k]) * f)
}

/// The dashes to draw, as the renderer's line vertices (`LINE_VERTEX_FLOATS` numbers each, two a
/// sample), and the manipulability the ramp's top stands for.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Cloud {
    /// Every sample (thinned to the view's limit, when it has one).
    pub whole: Vec<f32>,
    /// Only the samples near the plane y = y0 through the base (thinned the same way).
    pub section: Vec<f32>,
    /// The largest manipulability among the samples (the ramp's top).
    pub w_max: f32,
    /// Samples taken (drawn or not).
    pub samples: usize,
}

/// Every k-th dash (two vertices) of the line vertices `vertices`, k as small as leaves at most
/// `max` vertices: what a view that must draw fewer gets.
pub fn thin(vertices: Vec<f32>, max: usize) -> Vec<f32> {
    let dash = 2 * LINE_VERTEX_FLOATS;
    let dashes = vertices.len() / dash;
    let k = dashes.div_ceil((max / 2).max(1)).max(1);
    if k == 1 {
        return vertices;
    }
    vertices
        .chunks_exact(dash)
        .step_by(k)
        .flatten()
        .copied()
        .collect()
}

/// The cloud of `packed` samples (x, y, z, manipulability each; `workspace::STRIDE`), each a dash
/// [`DASH_HALF`] × `reach_m` (the arm's length scale) either side of it along (1, 1, 1)/√3; the
/// section keeps the samples within [`SECTION_HALF`] of the samples' extent of the plane
/// y = `section_y`. With `max_vertices`, both are [`thin`]ned to it.
pub fn cloud(packed: &[f32], section_y: f32, reach_m: f32, max_vertices: Option<usize>) -> Cloud {
    let dash_half_m = DASH_HALF * reach_m;
    let samples = packed.chunks_exact(STRIDE);
    let finite_max = |values: &mut dyn Iterator<Item = f32>| {
        values.filter(|v| v.is_finite()).fold(0.0f32, f32::max)
    };
    let extent = finite_max(&mut samples.clone().flat_map(|s| s[..3].iter().map(|v| v.abs())));
    let w_max = finite_max(&mut samples.clone().map(|s| s[3]));
    let half = SECTION_HALF * extent;
    let scale = if w_max > 0.0 {
        (RAMP_STEPS - 1) as f32 / w_max
    } else {
        0.0
    };
    let colors: [[f32; 4]; RAMP_STEPS] =
        std::array::from_fn(|k| linear(ramp(k as f32 / (RAMP_STEPS - 1) as f32)));
    let d = dash_half_m / 3f32.sqrt();
    let mut out = Cloud {
        whole: Vec::with_capacity(2 * LINE_VERTEX_FLOATS * samples.len()),
        w_max,
        samples: samples.len(),
        ..Cloud::default()
    };
    for s in samples {
        let step = if s[3] > 0.0 {
            (s[3] * scale).round() as usize
        } else {
            0
        };
        let color = colors[step.min(RAMP_STEPS - 1)];
        let in_section = (s[1] - section_y).abs() <= half;
        for o in [-d, d] {
            let vertex = [s[0] + o, s[1] + o, s[2] + o];
            out.whole.extend(vertex.iter().chain(&color));
            if in_section {
                out.section.extend(vertex.iter().chain(&color));
            }
        }
    }
    if let Some(max) = max_vertices {
        out.whole = thin(std::mem::take(&mut out.whole), max);
        out.section = thin(std::mem::take(&mut out.section), max);
    }
    out
}

/// The legend: the ramp as a drawn bar between 0 and `w_max`.
pub fn legend_html(w_max: f32) -> String {
    let stops: String = RAMP
        .iter()
        .enumerate()
        .map(|(k, c)| {
            let hex = c[..3]
                .iter()
                .map(|v| format!("{:02x}", (v * 255.0).round() as u8))
                .collect::<String>();
            format!(
                r##"<rect x="{}" y="0" width="20" height="10" fill="#{hex}"/>"##,
                k * 20
            )
        })
        .collect();
    format!(
        r#"manipulability 0 <svg class="ramp" viewBox="0 0 100 10" width="100" height="10" aria-hidden="true">{stops}</svg> {} (m³/s³, translational)"#,
        linklab_kin::human::number(w_max as f64)
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn colours_follow_the_manipulability_and_the_section_keeps_the_plane() {
        assert_eq!(ramp(0.0), RAMP[0]);
        assert_eq!(ramp(1.0), RAMP[4]);
        assert_eq!(ramp(f32::NAN), RAMP[0]);
        let mid = ramp(0.125);
        assert!((mid[2] - 0.5 * (RAMP[0][2] + RAMP[1][2])).abs() < 1e-6);
        let packed = [0.1, 0.0, 0.2, 0.0, 0.3, 0.5, 0.1, 2.0, 0.2, -0.01, 0.4, 1.0];
        let c = cloud(&packed, 0.0, 3f32.sqrt() * 0.01 / DASH_HALF, None);
        let vertex =
            |buf: &[f32], k: usize| buf[k * LINE_VERTEX_FLOATS..][..LINE_VERTEX_FLOATS].to_vec();
        assert_eq!((c.samples, c.w_max), (3, 2.0));
        assert_eq!(c.whole.len(), 3 * 2 * LINE_VERTEX_FLOATS);
        // The second sample's dash: 0.01 either side along (1, 1, 1), the ramp's top colour.
        let (a, b) = (vertex(&c.whole, 2), vertex(&c.whole, 3));
        assert!((a[0] - 0.29).abs() < 1e-5 && (b[2] - 0.11).abs() < 1e-5);
        assert_eq!(a[3..], linear(RAMP[4]));
        assert_eq!(vertex(&c.whole, 0)[3..], linear(RAMP[0]));
        assert_eq!(
            c.section.len(),
            2 * 2 * LINE_VERTEX_FLOATS,
            "the sample at y = 0.5 is off the section"
        );
        assert_eq!(vertex(&c.section, 2)[..3], vertex(&c.whole, 4)[..3]);
        assert!(legend_html(2.0).contains(" 2 (m³/s³"));
        let thinned = cloud(&packed, 0.0, 1.0, Some(4));
        assert_eq!(
            thinned.whole.len(),
            2 * 2 * LINE_VERTEX_FLOATS,
            "every 2nd of 3 dashes"
        );
        assert_eq!(
            thinned.whole[..2 * LINE_VERTEX_FLOATS],
            cloud(&packed, 0.0, 1.0, None).whole[..2 * LINE_VERTEX_FLOATS]
        );
        assert_eq!(thinned.samples, 3);
    }

    #[test]
    fn a_thinned_cloud_keeps_whole_dashes_evenly_up_to_the_limit() {
        let dash = 2 * LINE_VERTEX_FLOATS;
        let all: Vec<f32> = (0..10 * dash).map(|k| (k / dash) as f32).collect();
        let few = thin(all.clone(), 8);
        assert_eq!(
            few.len(),
            4 * dash,
            "every 3rd of 10 dashes: 4 of them, 8 vertices"
        );
        let firsts: Vec<f32> = few.chunks_exact(dash).map(|d| d[0]).collect();
        assert_eq!(firsts, [0.0, 3.0, 6.0, 9.0]);
        assert!(
            few.chunks_exact(dash).all(|d| d.iter().all(|&v| v == d[0])),
            "whole dashes"
        );
        assert_eq!(thin(all.clone(), 1000), all, "under the limit: all of it");
    }
}
