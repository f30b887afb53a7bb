//! An orbit camera for a z-up world: it circles a target point at a distance, with a yaw about
//! world z and a pitch above the xy plane. Right-handed view, depth 0..1 (wgpu clip space).

use linklab_kin::scene::Scene;
use nalgebra::{Matrix4, Vector3, Vector4};

/// Radians of orbit per pixel of pointer motion.
pub const ORBIT_RAD_PER_PX: f32 = 0.008;
/// Closest and farthest the camera may get to its target (m).
pub const MIN_DISTANCE: f32 = 1e-3;
pub const MAX_DISTANCE: f32 = 1e4;
/// How much room [`Camera::fit`] leaves around what it frames (1.25: what it frames spans 80 %
/// of the view along its tighter axis, so that an orbit keeps most of it in view).
pub const FIT_MARGIN: f32 = 1.25;

/// Zoom per css px of wheel travel (e^(this · px)), and per unit of a trackpad pinch's delta (a
/// wheel event with ctrlKey, whose deltas are much smaller).
const WHEEL_ZOOM_PER_PX: f64 = 0.0015;
const PINCH_ZOOM_PER_UNIT: f64 = 0.01;

/// The zoom factor (> 1: closer) of a wheel event: `delta_y` in units of `delta_mode` (0 px,
/// 1 lines, 2 pages of `page_px`), `pinch` when ctrlKey is set (a trackpad pinch). Wheel up
/// (negative delta) and pinch-out zoom in, as in three.js, Blender, MeshLab and map apps.
pub fn wheel_zoom_factor(delta_y: f64, delta_mode: u32, pinch: bool, page_px: f32) -> f32 {
    let px = match delta_mode {
        1 => delta_y * 16.0,
        2 => delta_y * f64::from(page_px),
        _ => delta_y,
    };
    if !px.is_finite() {
        return 1.0;
    }
    let rate = if pinch {
        PINCH_ZOOM_PER_UNIT
    } else {
        WHEEL_ZOOM_PER_PX
    };
    // One event zooms at most 4× either way.
    (-px * rate).clamp(-MAX_LN_ZOOM, MAX_LN_ZOOM).exp() as f32
}

/// ln 4: the most one wheel event zooms, either way.
const MAX_LN_ZOOM: f64 = 1.386_294_361_119_890_6;

/// The named views of the toolbar.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StandardView {
    /// Looking along +y (camera on −y): x to the right, z up.
    Front,
    /// Looking along −x (camera on +x): y to the right, z up.
    Side,
    /// Looking down −z: x to the right, y up.
    Top,
    /// From (+x, −y, +z), equal angles to the three axes.
    Iso,
}

impl StandardView {
    /// Every standard view.
    pub const ALL: [StandardView; 4] = [
        StandardView::Front,
        StandardView::Side,
        StandardView::Top,
        StandardView::Iso,
    ];

    /// Its name in lower case (`front`, `side`, `top`, `iso`).
    pub fn key(self) -> &'static str {
        match self {
            StandardView::Front => "front",
            StandardView::Side => "side",
            StandardView::Top => "top",
            StandardView::Iso => "iso",
        }
    }

    /// (yaw, pitch) in radians for this view.
    pub fn angles(self) -> (f32, f32) {
        use std::f32::consts::FRAC_PI_2;
        match self {
            StandardView::Front => (-FRAC_PI_2, 0.0),
            StandardView::Side => (0.0, 0.0),
            StandardView::Top => (-FRAC_PI_2, FRAC_PI_2),
            // atan(1/√2) = 35.26°: the direction (1, −1, 1).
            StandardView::Iso => (
                -std::f32::consts::FRAC_PI_4,
                (1.0f32 / 2.0f32.sqrt()).atan(),
            ),
        }
    }
}

/// A ray in world space (m); `dir` is a unit vector.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ray {
    pub origin: Vector3<f32>,
    pub dir: Vector3<f32>,
}

/// Orbit camera. The eye sits at `target + distance · (cos p cos y, cos p sin y, sin p)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// The point the camera looks at and orbits about (world, m).
    pub target: [f32; 3],
    /// Angle of the eye about world z, from +x (rad).
    pub yaw: f32,
    /// Elevation of the eye above the xy plane (rad), within ±π/2.
    pub pitch: f32,
    /// Eye-to-target distance (m).
    pub distance: f32,
    /// Vertical field of view (rad).
    pub fov_y: f32,
}

impl Default for Camera {
    fn default() -> Self {
        Camera::standard(StandardView::Iso)
    }
}

impl Camera {
    /// A camera in a standard view of the origin from 2 m, 45° vertical field of view.
    pub fn standard(view: StandardView) -> Camera {
        let (yaw, pitch) = view.angles();
        Camera {
            target: [0.0; 3],
            yaw,
            pitch,
            distance: 2.0,
            fov_y: 45f32.to_radians(),
        }
    }

    /// A camera in `view` that fits `bounds` (see [`Camera::fit`]).
    pub fn fitted(view: StandardView, bounds: ([f32; 3], [f32; 3]), aspect: f32) -> Camera {
        let mut c = Camera::standard(view);
        c.fit(bounds, aspect);
        c
    }

    /// Turns to a standard view, keeping target and distance.
    pub fn set_view(&mut self, view: StandardView) {
        let (yaw, pitch) = view.angles();
        self.yaw = yaw;
        self.pitch = pitch;
    }

    /// Frames `bounds` (world AABB min, max): [`Camera::fit_balls`] over its eight corners.
    pub fn fit(&mut self, bounds: ([f32; 3], [f32; 3]), aspect: f32) {
        let (lo, hi) = bounds;
        let ok = lo.iter().chain(hi.iter()).all(|v| v.is_finite());
        let (lo, hi) = if ok { (lo, hi) } else { ([-0.5; 3], [0.5; 3]) };
        let corners: Vec<([f32; 3], f32)> = (0..8)
            .map(|i| {
                (
                    [0, 1, 2].map(|k| if i >> k & 1 == 1 { hi[k] } else { lo[k] }),
                    0.0,
                )
            })
            .collect();
        self.fit_balls(&corners, aspect);
    }

    /// Frames balls (world centre (m), radius (m)) as seen from the current direction: aims at
    /// the middle of their extent across the view and comes as close as they allow inside the
    /// field of view (`aspect` = width / height) with a margin of [`FIT_MARGIN`], so they fill
    /// the view along its tighter axis. Non-finite balls are skipped; none keeps the camera.
    pub fn fit_balls(&mut self, balls: &[([f32; 3], f32)], aspect: f32) {
        let aspect = if aspect.is_finite() && aspect > 0.0 {
            aspect
        } else {
            1.0
        };
        let balls: Vec<(Vector3<f32>, f32)> = balls
            .iter()
            .filter(|(c, r)| c.iter().all(|v| v.is_finite()) && r.is_finite())
            .map(|&(c, r)| (Vector3::from(c), r.abs()))
            .collect();
        if balls.is_empty() {
            return;
        }
        let (right, up, forward) = self.basis();
        let mut x = [f32::INFINITY, f32::NEG_INFINITY];
        let mut y = [f32::INFINITY, f32::NEG_INFINITY];
        for (c, r) in &balls {
            let (cx, cy) = (c.dot(&right), c.dot(&up));
            x = [x[0].min(cx - r), x[1].max(cx + r)];
            y = [y[0].min(cy - r), y[1].max(cy + r)];
        }
        let depth = balls.iter().map(|(c, _)| c.dot(&forward)).sum::<f32>() / balls.len() as f32;
        let target = right * (0.5 * (x[0] + x[1])) + up * (0.5 * (y[0] + y[1])) + forward * depth;
        let tan_v = (0.5 * self.fov_y).tan().max(1e-3) / FIT_MARGIN;
        let tan_h = tan_v * aspect;
        // A ball at (x, y) across the view and z along it (from the target) is inside when
        // |x| + r ≤ (d + z)·tan_h and |y| + r ≤ (d + z)·tan_v, and in front of the near plane.
        let mut distance = MIN_DISTANCE;
        for (c, r) in &balls {
            let rel = c - target;
            let (cx, cy, cz) = (rel.dot(&right), rel.dot(&up), rel.dot(&forward));
            distance = distance
                .max(((cx.abs() + r) / tan_h).max((cy.abs() + r) / tan_v) - cz)
                .max((r - cz) / 0.9);
        }
        self.target = target.into();
        self.distance = distance.clamp(MIN_DISTANCE, MAX_DISTANCE);
    }

    /// Frames everything the scene draws ([`scene_balls`]: solids with their radii, triad tips,
    /// path and way-points) with [`Camera::fit_balls`]; the arm's bounds when it draws nothing.
    pub fn fit_scene(&mut self, scene: &Scene, aspect: f32) {
        let balls = scene_balls(scene);
        if balls.is_empty() {
            self.fit(scene.bounds, aspect);
        } else {
            self.fit_balls(&balls, aspect);
        }
    }

    /// Unit vector from the target towards the eye.
    pub fn back(&self) -> Vector3<f32> {
        let (sp, cp) = self.pitch.sin_cos();
        let (sy, cy) = self.yaw.sin_cos();
        Vector3::new(cp * cy, cp * sy, sp)
    }

    /// Camera basis (world): right, up, forward (unit, right-handed: right × up = −forward).
    /// Right depends on yaw only, so the top view (pitch = π/2) is well defined.
    pub fn basis(&self) -> (Vector3<f32>, Vector3<f32>, Vector3<f32>) {
        let forward = -self.back();
        let (sy, cy) = self.yaw.sin_cos();
        let right = Vector3::new(-sy, cy, 0.0);
        let up = right.cross(&forward);
        (right, up, forward)
    }

    /// Eye position (world, m).
    pub fn eye(&self) -> Vector3<f32> {
        Vector3::from(self.target) + self.back() * self.distance
    }

    /// Near and far clip distances (m), scaled with the orbit distance.
    pub fn clip_range(&self) -> (f32, f32) {
        (self.distance * 0.01, self.distance * 50.0)
    }

    /// World → view (camera looks down −z, y up).
    pub fn view_matrix(&self) -> Matrix4<f32> {
        let (r, u, f) = self.basis();
        let e = self.eye();
        #[rustfmt::skip]
        let m = Matrix4::new(
            r.x, r.y, r.z, -r.dot(&e),
            u.x, u.y, u.z, -u.dot(&e),
            -f.x, -f.y, -f.z, f.dot(&e),
            0.0, 0.0, 0.0, 1.0,
        );
        m
    }

    /// View → clip: right-handed perspective, depth 0 at near, 1 at far.
    pub fn projection_matrix(&self, aspect: f32) -> Matrix4<f32> {
        let aspect = if aspect.is_finite() && aspect > 0.0 {
            aspect
        } else {
            1.0
        };
        let (n, fa) = self.clip_range();
        let f = 1.0 / (0.5 * self.fov_y).tan();
        #[rustfmt::skip]
        let m = Matrix4::new(
            f / aspect, 0.0, 0.0, 0.0,
            0.0, f, 0.0, 0.0,
            0.0, 0.0, fa / (n - fa), n * fa / (n - fa),
            0.0, 0.0, -1.0, 0.0,
        );
        m
    }

    /// World → clip for a viewport of `aspect` = width / height.
    pub fn view_proj(&self, aspect: f32) -> Matrix4<f32> {
        self.projection_matrix(aspect) * self.view_matrix()
    }

    /// Orbits by a pointer drag of (dx, dy) pixels: right drags turn the scene right, down
    /// drags tilt it towards the viewer. Pitch stays within ±π/2.
    pub fn orbit(&mut self, dx_px: f32, dy_px: f32) {
        use std::f32::consts::{FRAC_PI_2, TAU};
        self.yaw = (self.yaw - dx_px * ORBIT_RAD_PER_PX).rem_euclid(TAU);
        self.pitch = (self.pitch + dy_px * ORBIT_RAD_PER_PX).clamp(-FRAC_PI_2, FRAC_PI_2);
    }

    /// Pans by a pointer drag of (dx, dy) pixels in a viewport `viewport_height_px` tall: the
    /// point under the pointer at the target's depth follows the pointer.
    pub fn pan(&mut self, dx_px: f32, dy_px: f32, viewport_height_px: f32) {
        let h = viewport_height_px.max(1.0);
        let m_per_px = 2.0 * self.distance * (0.5 * self.fov_y).tan() / h;
        let (r, u, _) = self.basis();
        let shift = (-r * dx_px + u * dy_px) * m_per_px;
        for k in 0..3 {
            self.target[k] += shift[k];
        }
    }

    /// Zooms by `factor`: > 1 moves closer (distance / factor), < 1 backs off.
    pub fn zoom(&mut self, factor: f32) {
        if factor.is_finite() && factor > 0.0 {
            self.distance = (self.distance / factor).clamp(MIN_DISTANCE, MAX_DISTANCE);
        }
    }

    /// Zooms by `factor` (> 1: closer) towards the pixel (`x`, `y`) of a `width` × `height`
    /// view: the point under it on the plane through the target facing the camera stays under
    /// it, as map apps and 3D editors zoom.
    pub fn zoom_at(&mut self, factor: f32, x: f32, y: f32, width: f32, height: f32) {
        if !(factor.is_finite() && factor > 0.0) {
            return;
        }
        let ray = self.ray(x, y, width, height);
        let before = self.distance;
        self.zoom(factor);
        let normal = self.back();
        let denom = ray.dir.dot(&normal);
        if denom.abs() < 1e-6 {
            return;
        }
        let target = Vector3::from(self.target);
        let s = (target - ray.origin).dot(&normal) / denom;
        let offset = ray.origin + ray.dir * s - target;
        let kept = self.distance / before;
        self.target = (target + offset * (1.0 - kept)).into();
    }

    /// Where world point `p_world` (m) appears in a `width` × `height` viewport: (x, y) from
    /// the top-left, in the units of width and height (the inverse of [`Camera::ray`]); None
    /// when the point is behind the camera.
    pub fn project(&self, p_world: [f32; 3], width: f32, height: f32) -> Option<(f32, f32)> {
        let (w, h) = (width.max(1.0), height.max(1.0));
        let clip = self.view_proj(w / h) * Vector4::new(p_world[0], p_world[1], p_world[2], 1.0);
        if !(clip.w > 1e-6) {
            return None;
        }
        let (ndc_x, ndc_y) = (clip.x / clip.w, clip.y / clip.w);
        Some(((ndc_x + 1.0) * 0.5 * w, (1.0 - ndc_y) * 0.5 * h))
    }

    /// The ray through pixel (x, y) (origin top-left, in the same units as width/height).
    pub fn ray(&self, x: f32, y: f32, width: f32, height: f32) -> Ray {
        let w = width.max(1.0);
        let h = height.max(1.0);
        let ndc_x = 2.0 * x / w - 1.0;
        let ndc_y = 1.0 - 2.0 * y / h;
        let t = (0.5 * self.fov_y).tan();
        let (r, u, f) = self.basis();
        let dir = (f + r * (ndc_x * t * w / h) + u * (ndc_y * t)).normalize();
        Ray {
            origin: self.eye(),
            dir,
        }
    }
}

/// Everything `scene` draws except the grid, as balls (world centre (m), radius (m)) for
/// [`Camera::fit_balls`]: cylinder ends (their radius), cuboids and meshes' boxes (their half
/// diagonal), spheres, triad origins and tips, path points and way-points.
pub fn scene_balls(scene: &Scene) -> Vec<([f32; 3], f32)> {
    let mut balls = Vec::new();
    for c in &scene.cylinders {
        balls.push((c.from, c.radius.abs()));
        balls.push((c.to, c.radius.abs()));
    }
    let half_diagonal = |half_axes: &[[f32; 3]; 3]| {
        half_axes
            .iter()
            .map(|a| a.iter().map(|v| v * v).sum::<f32>())
            .sum::<f32>()
            .sqrt()
    };
    for b in &scene.cuboids {
        balls.push((b.center, half_diagonal(&b.half_axes)));
    }
    for s in &scene.spheres {
        balls.push((s.center, s.radius.abs()));
    }
    // A mesh by its bounding box.
    for m in &scene.meshes {
        balls.push((m.center, half_diagonal(&m.half_axes)));
    }
    for t in &scene.triads {
        balls.push((t.origin, 0.0));
        for axis in &t.axes {
            balls.push(([0, 1, 2].map(|k| t.origin[k] + axis[k] * t.scale), 0.0));
        }
    }
    balls.extend(scene.path.iter().chain(&scene.waypoints).map(|p| (*p, 0.0)));
    balls
}

#[cfg(test)]
mod tests {
    use super::*;

    fn to_ndc(m: &Matrix4<f32>, p: [f32; 3]) -> Vector3<f32> {
        let c = m * Vector4::new(p[0], p[1], p[2], 1.0);
        Vector3::new(c.x / c.w, c.y / c.w, c.z / c.w)
    }

    #[test]
    fn target_projects_to_centre_with_depth_in_range() {
        for view in [
            StandardView::Front,
            StandardView::Side,
            StandardView::Top,
            StandardView::Iso,
        ] {
            let mut cam = Camera::standard(view);
            cam.target = [0.3, -0.2, 0.5];
            let p = to_ndc(&cam.view_proj(1.5), cam.target);
            assert!(p.x.abs() < 1e-5 && p.y.abs() < 1e-5, "{view:?}: {p:?}");
            assert!(p.z > 0.0 && p.z < 1.0, "{view:?}: depth {}", p.z);
        }
    }

    #[test]
    fn near_and_far_map_to_zero_and_one() {
        let cam = Camera::standard(StandardView::Side);
        let (n, f) = cam.clip_range();
        let eye = cam.eye();
        let fwd = cam.basis().2;
        let m = cam.view_proj(1.0);
        let pn = eye + fwd * n;
        let pf = eye + fwd * f;
        assert!(to_ndc(&m, pn.into()).z.abs() < 1e-4);
        assert!((to_ndc(&m, pf.into()).z - 1.0).abs() < 1e-4);
    }

    #[test]
    fn front_view_has_x_right_z_up_and_top_view_x_right_y_up() {
        let cam = Camera::standard(StandardView::Front);
        let m = cam.view_proj(1.0);
        assert!(to_ndc(&m, [0.5, 0.0, 0.0]).x > 0.1);
        assert!(to_ndc(&m, [0.0, 0.0, 0.5]).y > 0.1);
        let cam = Camera::standard(StandardView::Top);
        let m = cam.view_proj(1.0);
        let px = to_ndc(&m, [0.5, 0.0, 0.0]);
        let py = to_ndc(&m, [0.0, 0.5, 0.0]);
        assert!(px.x > 0.1 && px.y.abs() < 1e-4, "{px:?}");
        assert!(py.y > 0.1 && py.x.abs() < 1e-4, "{py:?}");
    }

    #[test]
    fn fit_keeps_every_corner_inside_the_viewport() {
        let bounds = ([-0.2, -0.9, 0.0], [1.1, 0.4, 1.6]);
        for aspect in [0.4, 1.0, 2.5] {
            for view in [
                StandardView::Front,
                StandardView::Side,
                StandardView::Top,
                StandardView::Iso,
            ] {
                let cam = Camera::fitted(view, bounds, aspect);
                let m = cam.view_proj(aspect);
                let mut widest = 0.0f32;
                for i in 0..8 {
                    let p = [0, 1, 2].map(|k| {
                        if i >> k & 1 == 1 {
                            bounds.1[k]
                        } else {
                            bounds.0[k]
                        }
                    });
                    let q = to_ndc(&m, p);
                    assert!(
                        q.x.abs() <= 1.0 && q.y.abs() <= 1.0,
                        "{view:?} {aspect}: {q:?}"
                    );
                    assert!(q.z > 0.0 && q.z < 1.0);
                    widest = widest.max(q.x.abs().max(q.y.abs()));
                }
                // Tight: the box reaches near the edge of the view along one axis.
                assert!(
                    widest > 0.7,
                    "{view:?} {aspect}: the box spans only {widest} of the half-view"
                );
            }
        }
    }

    #[test]
    fn orbit_pan_zoom() {
        let mut cam = Camera::standard(StandardView::Front);
        cam.orbit(0.0, 1e6);
        assert!((cam.pitch - std::f32::consts::FRAC_PI_2).abs() < 1e-6);
        let d = cam.distance;
        cam.zoom(2.0);
        assert!((cam.distance - d / 2.0).abs() < 1e-6);
        cam.zoom(0.0);
        assert!((cam.distance - d / 2.0).abs() < 1e-6);
        // Panning right by half the viewport moves the target left by half the visible width.
        let mut cam = Camera::standard(StandardView::Front);
        let half_h = cam.distance * (0.5 * cam.fov_y).tan();
        cam.pan(100.0, 0.0, 200.0);
        assert!((cam.target[0] + half_h).abs() < 1e-5, "{:?}", cam.target);
    }

    #[test]
    fn wheel_up_and_pinch_out_zoom_in() {
        // Wheel up (negative deltaY) and a pinch-out (ctrlKey, negative deltaY) come closer.
        assert!(wheel_zoom_factor(-100.0, 0, false, 600.0) > 1.0);
        assert!(wheel_zoom_factor(100.0, 0, false, 600.0) < 1.0);
        assert!(wheel_zoom_factor(-3.0, 0, true, 600.0) > 1.0);
        assert!(wheel_zoom_factor(3.0, 0, true, 600.0) < 1.0);
        // A pinch's small deltas zoom about as much as a wheel notch.
        let notch = wheel_zoom_factor(-100.0, 0, false, 600.0);
        let pinch = wheel_zoom_factor(-15.0, 0, true, 600.0);
        assert!((notch.ln() - pinch.ln()).abs() < 0.05, "{notch} {pinch}");
        // Lines and pages count as pixels; no event zooms more than 4×.
        assert_eq!(
            wheel_zoom_factor(-1.0, 1, false, 600.0),
            wheel_zoom_factor(-16.0, 0, false, 600.0)
        );
        assert!((wheel_zoom_factor(-10.0, 2, false, 600.0) - 4.0).abs() < 1e-5);
        assert_eq!(wheel_zoom_factor(f64::NAN, 0, false, 600.0), 1.0);
    }

    #[test]
    fn zoom_at_keeps_the_point_under_the_pointer() {
        let (w, h) = (640.0, 360.0);
        let mut cam = Camera::standard(StandardView::Iso);
        cam.target = [0.2, 0.1, 0.4];
        let (x, y) = (500.0, 80.0);
        let ray = cam.ray(x, y, w, h);
        let normal = cam.back();
        let s = (Vector3::from(cam.target) - ray.origin).dot(&normal) / ray.dir.dot(&normal);
        let p = ray.origin + ray.dir * s;
        for factor in [1.5, 0.5] {
            let mut c = cam;
            c.zoom_at(factor, x, y, w, h);
            assert!((c.distance - cam.distance / factor).abs() < 1e-5);
            let (px, py) = c.project(p.into(), w, h).unwrap();
            assert!(
                (px - x).abs() < 1e-2 && (py - y).abs() < 1e-2,
                "{factor}: {px} {py}"
            );
        }
        // At the centre it is a plain zoom.
        let mut c = cam;
        c.zoom_at(2.0, w / 2.0, h / 2.0, w, h);
        assert!((Vector3::from(c.target) - Vector3::from(cam.target)).norm() < 1e-5);
    }

    #[test]
    fn centre_ray_points_at_target() {
        let cam = Camera::standard(StandardView::Iso);
        let ray = cam.ray(160.0, 120.0, 320.0, 240.0);
        let to_target = (Vector3::from(cam.target) - ray.origin).normalize();
        assert!((ray.dir - to_target).norm() < 1e-5);
        // A pixel ray projects back to that pixel.
        let ray = cam.ray(40.0, 200.0, 320.0, 240.0);
        let p = ray.origin + ray.dir * 1.7;
        let q = to_ndc(&cam.view_proj(320.0 / 240.0), p.into());
        assert!((q.x - (2.0 * 40.0 / 320.0 - 1.0)).abs() < 1e-4);
        assert!((q.y - (1.0 - 2.0 * 200.0 / 240.0)).abs() < 1e-4);
    }

    #[test]
    fn project_inverts_ray() {
        let mut cam = Camera::standard(StandardView::Iso);
        cam.orbit(37.0, -12.0);
        let (x, y) = cam
            .project(cam.target, 320.0, 240.0)
            .expect("target in front");
        assert!(
            (x - 160.0).abs() < 1e-3 && (y - 120.0).abs() < 1e-3,
            "{x} {y}"
        );
        let ray = cam.ray(40.0, 200.0, 320.0, 240.0);
        let (x, y) = cam
            .project((ray.origin + ray.dir * 2.3).into(), 320.0, 240.0)
            .unwrap();
        assert!(
            (x - 40.0).abs() < 1e-2 && (y - 200.0).abs() < 1e-2,
            "{x} {y}"
        );
        let behind = ray.origin - ray.dir;
        assert_eq!(cam.project(behind.into(), 320.0, 240.0), None);
    }
}
