//! The ground grid: spacing, extent and height for a scene, and its line vertices.

use linklab_kin::scene::{Rgba, Scene};

use crate::color::{brighten, linear};
use crate::gpu::LineVertex;

/// The scene's length scale (m), 1 when it has none.
pub(crate) fn scene_scale(scene: &Scene) -> f32 {
    if scene.scale.is_finite() && scene.scale > 0.0 {
        scene.scale
    } else {
        1.0
    }
}

/// The ground grid of a scene: square cells of `spacing_m` (a 1-2-5 step near a tenth of the
/// scale, the arm's reach),
/// `cells` of them on each side of the world origin, wide enough for the bounds, at height
/// `z_m`, the scene's ground.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Grid {
    pub spacing_m: f32,
    pub cells: i32,
    pub z_m: f32,
}

impl Grid {
    pub fn of(scene: &Scene) -> Grid {
        let scale = scene_scale(scene);
        let spacing_m = nice_step(scale / 10.0);
        let (lo, hi) = scene.bounds;
        let reach = [lo[0], lo[1], hi[0], hi[1]]
            .iter()
            .filter(|v| v.is_finite())
            .fold(scale, |m, v| m.max(v.abs()));
        let cells = ((reach * 1.25 / spacing_m).ceil() as i32).clamp(4, 100);
        let z_m = if scene.ground_z.is_finite() {
            scene.ground_z
        } else {
            0.0
        };
        Grid {
            spacing_m,
            cells,
            z_m,
        }
    }

    /// Half the grid's width (m): where the x and y axis lines end.
    pub fn half_m(&self) -> f32 {
        self.cells as f32 * self.spacing_m
    }

    /// Appends the grid's line vertices in `color` (sRGB) to `out`; the lines through the
    /// origin, the x and y axes, a little brighter.
    pub(crate) fn lines(&self, color: Rgba, out: &mut Vec<LineVertex>) {
        let (spacing, n, half, z) = (self.spacing_m, self.cells, self.half_m(), self.z_m);
        let axis_color = linear(brighten(color, 0.25));
        let color = linear(color);
        for i in -n..=n {
            let s = i as f32 * spacing;
            let c = if i == 0 { axis_color } else { color };
            for (a, b) in [([s, -half, z], [s, half, z]), ([-half, s, z], [half, s, z])] {
                out.push(LineVertex {
                    position: a,
                    color: c,
                });
                out.push(LineVertex {
                    position: b,
                    color: c,
                });
            }
        }
    }
}

/// The 1-2-5 series value nearest above `x` (x > 0).
fn nice_step(x: f32) -> f32 {
    let x = if x.is_finite() && x > 0.0 { x } else { 0.25 };
    let e = 10f32.powf(x.log10().floor());
    let m = x / e;
    e * if m < 1.5 {
        1.0
    } else if m < 3.5 {
        2.0
    } else if m < 7.5 {
        5.0
    } else {
        10.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nice_steps() {
        assert_eq!(nice_step(0.25), 0.2);
        assert!((nice_step(0.04) - 0.05).abs() < 1e-7);
        assert!((nice_step(0.7) - 0.5).abs() < 1e-6);
        assert!((nice_step(0.9) - 1.0).abs() < 1e-6);
    }

    #[test]
    fn the_grid_lies_on_the_scene_ground_and_covers_its_bounds() {
        let scene = Scene {
            scale: 1.0,
            ground_z: -0.3,
            bounds: ([-2.0, -0.5, 0.0], [1.0, 0.5, 1.0]),
            ..Scene::default()
        };
        let grid = Grid::of(&scene);
        assert_eq!(grid.z_m, -0.3);
        // A tenth of the 1 m scale.
        assert_eq!(grid.spacing_m, 0.1);
        assert!(grid.half_m() >= 2.0);
        let mut lines = Vec::new();
        grid.lines([0.5, 0.5, 0.5, 1.0], &mut lines);
        // Two lines (four vertices) per grid coordinate, all on the ground.
        assert_eq!(lines.len(), 4 * (2 * grid.cells as usize + 1));
        assert!(lines.iter().all(|v| v.position[2] == -0.3));
    }
}
