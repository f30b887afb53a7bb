//! Where the viewport's overlay labels go: the ends of the grid's x and y axes on the canvas,
//! and the grid's cell size in words. Plain Rust over the camera's projection.

use linklab_render::camera::Camera;

/// Space kept between an axis label's centre and the canvas edge (css px).
pub const LABEL_MARGIN_PX: f32 = 14.0;
/// Bisection steps locating where an axis leaves the canvas (2⁻¹⁶ of its length).
const BISECTION_STEPS: usize = 16;

/// Where the segment `origin` → `end` (world, m) leaves a `w` × `h` canvas, less the label
/// margin (by bisection: a line projects to a line), or `end` when it stays on; None when the
/// origin is not on the canvas.
pub fn axis_label_at(
    camera: &Camera,
    origin: [f32; 3],
    end: [f32; 3],
    w: f32,
    h: f32,
) -> Option<(f32, f32)> {
    let on_canvas = |t: f32| {
        let p = [0, 1, 2].map(|k| origin[k] + (end[k] - origin[k]) * t);
        camera.project(p, w, h).filter(|&(x, y)| {
            (LABEL_MARGIN_PX..=w - LABEL_MARGIN_PX).contains(&x)
                && (LABEL_MARGIN_PX..=h - LABEL_MARGIN_PX).contains(&y)
        })
    };
    let mut best = on_canvas(0.0)?;
    if let Some(p) = on_canvas(1.0) {
        return Some(p);
    }
    let (mut inside, mut outside) = (0.0, 1.0);
    for _ in 0..BISECTION_STEPS {
        let mid = 0.5 * (inside + outside);
        match on_canvas(mid) {
            Some(p) => {
                best = p;
                inside = mid;
            }
            None => outside = mid,
        }
    }
    Some(best)
}

/// The grid's cell size in words: "grid 50 mm", "grid 2 m".
pub fn grid_label(spacing_m: f32) -> String {
    let (value, unit) = if spacing_m < 1.0 {
        (spacing_m as f64 * 1000.0, "mm")
    } else {
        (spacing_m as f64, "m")
    };
    // 1-2-5 steps: three decimals are plenty, and hide f32 noise.
    format!("grid {} {unit}", (value * 1000.0).round() / 1000.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use linklab_render::camera::StandardView;

    #[test]
    fn grid_labels_use_millimetres_below_a_metre() {
        assert_eq!(grid_label(0.05), "grid 50 mm");
        assert_eq!(grid_label(0.2), "grid 200 mm");
        assert_eq!(grid_label(2.0), "grid 2 m");
    }

    #[test]
    fn an_axis_running_off_the_canvas_is_labelled_at_its_edge() {
        let camera = Camera::standard(StandardView::Top);
        let (w, h) = (400.0, 300.0);
        // A short axis stays on the canvas: labelled at its end.
        let short = axis_label_at(&camera, [0.0; 3], [0.01, 0.0, 0.0], w, h).unwrap();
        let end = camera.project([0.01, 0.0, 0.0], w, h).unwrap();
        assert!((short.0 - end.0).abs() < 1e-3 && (short.1 - end.1).abs() < 1e-3);
        // A very long one leaves it: labelled just inside the margin.
        let (x, y) = axis_label_at(&camera, [0.0; 3], [1e3, 0.0, 0.0], w, h).unwrap();
        assert!((x - (w - LABEL_MARGIN_PX)).abs() < 2.0, "x = {x}");
        assert!((LABEL_MARGIN_PX..=h - LABEL_MARGIN_PX).contains(&y));
        // An origin off the canvas: no label.
        assert_eq!(
            axis_label_at(&camera, [1e3, 0.0, 0.0], [2e3, 0.0, 0.0], w, h),
            None
        );
    }
}
