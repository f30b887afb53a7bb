//! The sampled workspace as the viewport draws it: every sample coloured by its manipulability on
//! a ramp (dark blue for none, yellow for the most found; 64 steps, precomputed in the
//! renderer's linear RGB), all of them or only the section through the base; and the ramp's
//! legend. Plain Rust.

use linklab_kin::scene::Rgba;
use linklab_kin::workspace::STRIDE;

/// The ramp's stops (sRGB), from no manipulability to the most found (viridis).
pub const RAMP: [Rgba; 5] = [
    [0.267, 0.005, 0.329, 1.0],
    [0.231, 0.322, 0.545, 1.0],
    [0.129, 0.569, 0.549, 1.0],
    [0.369, 0.788, 0.384, 1.0],
    [0.992, 0.906, 0.145, 1.0],
];

/// The ramp at `t` in 0–1 (clamped; NaN is 0).
pub fn ramp(t: f32) -> Rgba {
    let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) };
    let x = t * (RAMP.len() - 1) as f32;
    let i = (x.floor() as usize).min(RAMP.len() - 2);
    let f = x - i as f32;
    [0, 1, 2, 3].map(|k| RAMP[i][k] + (RAMP[i + 1][k] - RAMP[i][k]) * f)
}

/// Steps of the ramp, precomputed in linear RGB for the renderer.
const RAMP_STEPS: usize = 64;

/// The points to draw and the manipulability the ramp's top stands for.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Cloud {
    /// Position (world, m) and colour (linear RGBA, the renderer's) of each point drawn.
    pub points: Vec<([f32; 3], [f32; 4])>,
    /// The largest manipulability among the samples (the ramp's top).
    pub w_max: f32,
    /// Samples taken (drawn or not).
    pub samples: usize,
}

/// The section's half thickness, as a fraction of the cloud's extent.
pub const SECTION_HALF: f32 = 0.02;

/// The cloud of `packed` samples (x, y, z, manipulability each); with `section_y = Some(y0)`
/// only the samples near the plane y = y0 through the base (within [`SECTION_HALF`] of the
/// samples' extent).
pub fn cloud(packed: &[f32], section_y: Option<f32>) -> Cloud {
    let samples = packed.chunks_exact(STRIDE);
    let extent = samples
        .clone()
        .flat_map(|s| s[..3].iter().map(|v| v.abs()))
        .filter(|v| v.is_finite())
        .fold(0.0f32, f32::max);
    let section = section_y.map(|y0| (y0, SECTION_HALF * extent));
    let w_max = samples
        .clone()
        .map(|s| s[3])
        .filter(|w| w.is_finite())
        .fold(0.0f32, f32::max);
    let scale = if w_max > 0.0 {
        (RAMP_STEPS - 1) as f32 / w_max
    } else {
        0.0
    };
    let colors: [[f32; 4]; RAMP_STEPS] =
        std::array::from_fn(|k| linklab_render::linear(ramp(k as f32 / (RAMP_STEPS - 1) as f32)));
    Cloud {
        points: samples
            .clone()
            .filter(|s| section.is_none_or(|(y0, half)| (s[1] - y0).abs() <= half))
            .map(|s| {
                let step = if s[3] > 0.0 {
                    (s[3] * scale).round() as usize
                } else {
                    0
                };
                ([s[0], s[1], s[2]], colors[step.min(RAMP_STEPS - 1)])
            })
            .collect(),
        w_max,
        samples: samples.len(),
    }
}

/// The workspace controls: "Workspace samples", "Section view", "Workspace" and "Clear workspace"
/// (events delegated by their data-field and data-action).
pub fn controls_html(samples: &str, section: bool) -> String {
    format!(
        r#"<label>Samples <input type="number" min="1" step="1" class="short" aria-label="Workspace samples" data-field="ws_samples" value="{}"></label> <label><input type="checkbox" data-field="ws_section"{}> Section view (the plane y = 0 through the base)</label> <button data-action="workspace">Workspace</button> <button data-action="clear_workspace">Clear workspace</button>"#,
        crate::plot::escape(samples),
        if section { " checked" } else { "" }
    )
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
        let all = cloud(&packed, None);
        assert_eq!((all.samples, all.points.len(), all.w_max), (3, 3, 2.0));
        assert_eq!(all.points[1].1, linklab_render::linear(RAMP[4]));
        assert_eq!(all.points[0].1, linklab_render::linear(RAMP[0]));
        let cut = cloud(&packed, Some(0.0));
        assert_eq!(
            cut.points.len(),
            2,
            "the sample at y = 0.5 is off the section"
        );
        assert_eq!(cut.samples, 3);
        assert!(legend_html(2.0).contains(" 2 (m³/s³"));
    }
}
