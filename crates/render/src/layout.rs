//! Several views on one canvas: the layouts (one, two or four views), the rectangle each view
//! draws into, and which view a pointer is over. Rectangles tile the canvas exactly, in
//! whatever unit the canvas size is given (device px for drawing, CSS px for pointers).

use crate::camera::{Camera, StandardView};

/// The most views a layout has.
pub const MAX_VIEWS: usize = 4;

/// How the canvas is split into views.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Layout {
    /// One view filling the canvas.
    #[default]
    One,
    /// Two views side by side (one above the other on a canvas taller than wide).
    Two,
    /// Four views, two by two.
    Four,
}

/// One view's camera and where on the target it draws: `x_px`, `y_px` from the top-left
/// corner, `width_px` × `height_px`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pane {
    pub camera: Camera,
    pub x_px: u32,
    pub y_px: u32,
    pub width_px: u32,
    pub height_px: u32,
}

impl Pane {
    /// `camera` drawing into the whole of a `width_px` × `height_px` target.
    pub fn whole(camera: Camera, width_px: u32, height_px: u32) -> Pane {
        Pane {
            camera,
            x_px: 0,
            y_px: 0,
            width_px,
            height_px,
        }
    }
}

impl Layout {
    /// The layout of `count` views (1, 2 or 4).
    pub fn of_count(count: usize) -> Option<Layout> {
        match count {
            1 => Some(Layout::One),
            2 => Some(Layout::Two),
            4 => Some(Layout::Four),
            _ => None,
        }
    }

    /// How many views it has.
    pub fn count(self) -> usize {
        match self {
            Layout::One => 1,
            Layout::Two => 2,
            Layout::Four => 4,
        }
    }

    /// The standard view each view opens in when the layout is chosen: iso and top, or iso,
    /// front, side and top; none for [`Layout::One`], whose view keeps its camera.
    pub fn standard_views(self) -> &'static [StandardView] {
        use StandardView::{Front, Iso, Side, Top};
        match self {
            Layout::One => &[],
            Layout::Two => &[Iso, Top],
            Layout::Four => &[Iso, Front, Side, Top],
        }
    }

    /// (columns, rows) of a `width` × `height` canvas.
    fn grid(self, width: f32, height: f32) -> (u32, u32) {
        match self {
            Layout::One => (1, 1),
            Layout::Two if width >= height => (2, 1),
            Layout::Two => (1, 2),
            Layout::Four => (2, 2),
        }
    }

    /// View `index`'s rectangle `[x, y, width, height]` on a `width` × `height` canvas, row by
    /// row from the top left; the edges are rounded so that the views tile the canvas.
    pub fn rect(self, index: usize, width: f32, height: f32) -> [f32; 4] {
        let (cols, rows) = self.grid(width, height);
        let (col, row) = (index as u32 % cols, (index as u32 / cols).min(rows - 1));
        let edge = |k: u32, n: u32, size: f32| (size * k as f32 / n as f32).round();
        let (x0, x1) = (edge(col, cols, width), edge(col + 1, cols, width));
        let (y0, y1) = (edge(row, rows, height), edge(row + 1, rows, height));
        [x0, y0, x1 - x0, y1 - y0]
    }

    /// The view at `(x, y)` of a `width` × `height` canvas (clamped to the canvas), with the
    /// point relative to that view's top-left corner and the view's size.
    pub fn hit(self, x: f32, y: f32, width: f32, height: f32) -> (usize, [f32; 4]) {
        let (cols, rows) = self.grid(width, height);
        // The column (row) is how many views' left (top) edges after the first lie at or before
        // the point.
        let col = (1..cols)
            .filter(|&k| self.rect(k as usize, width, height)[0] <= x)
            .count() as u32;
        let row = (1..rows)
            .filter(|&k| self.rect((k * cols) as usize, width, height)[1] <= y)
            .count() as u32;
        let index = (row * cols + col) as usize;
        let [x0, y0, w, h] = self.rect(index, width, height);
        (index, [x - x0, y - y0, w, h])
    }

    /// The panes to draw on a `width_px` × `height_px` target, one per view with its camera.
    pub fn panes(
        self,
        cameras: &[Camera; MAX_VIEWS],
        width_px: u32,
        height_px: u32,
    ) -> [Pane; MAX_VIEWS] {
        std::array::from_fn(|i| {
            let [x, y, w, h] = self.rect(i, width_px as f32, height_px as f32);
            Pane {
                camera: cameras[i],
                x_px: x as u32,
                y_px: y as u32,
                width_px: (w as u32).max(1),
                height_px: (h as u32).max(1),
            }
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn views_tile_the_canvas_without_gaps_or_overlaps() {
        for layout in [Layout::One, Layout::Two, Layout::Four] {
            for (w, h) in [(1280.0, 800.0), (801.0, 601.0), (300.0, 700.0), (3.0, 3.0)] {
                let area: f32 = (0..layout.count())
                    .map(|i| {
                        let [_, _, rw, rh] = layout.rect(i, w, h);
                        rw * rh
                    })
                    .sum();
                assert_eq!(area, w * h, "{layout:?} on {w}×{h}");
                // Every pixel centre is in the view that `hit` names, at the offset it gives.
                for (px, py) in [(0.5, 0.5), (w - 0.5, h - 0.5), (w / 2.0, h / 3.0)] {
                    let (i, [lx, ly, rw, rh]) = layout.hit(px, py, w, h);
                    let [x0, y0, ..] = layout.rect(i, w, h);
                    assert!(i < layout.count());
                    assert!((0.0..rw).contains(&lx) && (0.0..rh).contains(&ly));
                    assert_eq!((x0 + lx, y0 + ly), (px, py));
                }
            }
        }
    }

    #[test]
    fn two_views_split_the_long_side_and_four_go_row_by_row() {
        let cases = [
            (Layout::Two, 1, (1000.0, 500.0), [500.0, 0.0, 500.0, 500.0]),
            (Layout::Two, 1, (500.0, 1000.0), [0.0, 500.0, 500.0, 500.0]),
            (Layout::Four, 1, (800.0, 600.0), [400.0, 0.0, 400.0, 300.0]),
            (Layout::Four, 2, (800.0, 600.0), [0.0, 300.0, 400.0, 300.0]),
        ];
        for (layout, i, (w, h), rect) in cases {
            assert_eq!(layout.rect(i, w, h), rect, "{layout:?} view {i} on {w}×{h}");
        }
        assert_eq!(Layout::Four.hit(799.0, 599.0, 800.0, 600.0).0, 3);
        // Outside the canvas (a captured drag) clamps to the nearest view.
        assert_eq!(Layout::Four.hit(-5.0, 900.0, 800.0, 600.0).0, 2);
        assert_eq!(
            Layout::One.hit(10.0, 10.0, 800.0, 600.0),
            (0, [10.0, 10.0, 800.0, 600.0])
        );
    }

    #[test]
    fn layouts_by_count_and_their_standard_views() {
        for layout in [Layout::One, Layout::Two, Layout::Four] {
            assert_eq!(Layout::of_count(layout.count()), Some(layout));
        }
        assert!(Layout::One.standard_views().is_empty());
        assert_eq!(Layout::Two.standard_views().len(), 2);
        assert_eq!(Layout::Four.standard_views().len(), 4);
        assert_eq!(Layout::of_count(3), None);
    }

    #[test]
    fn panes_carry_each_views_camera_and_integer_rectangles() {
        let cameras = std::array::from_fn(|i| Camera {
            distance: 1.0 + i as f32,
            ..Camera::default()
        });
        let panes = Layout::Four.panes(&cameras, 801, 601);
        assert_eq!(panes[3].camera.distance, 4.0);
        assert_eq!((panes[3].x_px, panes[3].y_px), (401, 301));
        assert_eq!((panes[0].width_px, panes[3].width_px), (401, 400));
    }
}
