//! CPU picking: which link is under the pointer. The ray from the camera through the pixel is
//! tested against every solid of the scene (capped cylinders, oriented boxes, spheres, and a
//! mesh's bounding box); the nearest hit wins. Triads, the grid and the path are not pickable.

use linklab_kin::scene::Scene;
use nalgebra::Vector3;

use crate::camera::{Camera, Ray};

/// The nearest solid under a ray.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hit {
    /// Distance along the ray (m).
    pub t: f32,
    /// The link of the solid (`None`: base, tool flange, decorations).
    pub link: Option<u32>,
}

/// The link index under pixel (x, y) of a `width` × `height` viewport (origin top-left, any
/// consistent unit such as CSS pixels). `None` when the pointer is over empty space or over a
/// solid that belongs to no link (the base) and hides everything behind it.
pub fn pick(
    scene: &Scene,
    camera: &Camera,
    x: f32,
    y: f32,
    width: f32,
    height: f32,
) -> Option<u32> {
    let ray = camera.ray(x, y, width, height);
    nearest_hit(scene, &ray).and_then(|h| h.link)
}

/// The nearest cylinder or cuboid of `scene` hit by `ray` (in front of its origin).
pub fn nearest_hit(scene: &Scene, ray: &Ray) -> Option<Hit> {
    let mut best: Option<Hit> = None;
    let mut consider = |t: Option<f32>, link: Option<u32>| {
        if let Some(t) = t {
            if best.is_none_or(|b| t < b.t) {
                best = Some(Hit { t, link });
            }
        }
    };
    for c in &scene.cylinders {
        consider(
            ray_cylinder(ray, c.from.into(), c.to.into(), c.radius),
            c.link,
        );
    }
    for b in &scene.cuboids {
        let axes = b.half_axes.map(Vector3::from);
        consider(ray_obb(ray, b.center.into(), &axes), b.link);
    }
    for s in &scene.spheres {
        consider(ray_sphere(ray, s.center.into(), s.radius), s.link);
    }
    // A mesh by its bounding box: a part's box is close to its shape.
    for m in &scene.meshes {
        let axes = m.half_axes.map(Vector3::from);
        consider(ray_obb(ray, m.center.into(), &axes), m.link);
    }
    best
}

/// Distance along `ray` to the first hit (t > 0) with the capped cylinder from `from` to `to`.
pub fn ray_cylinder(ray: &Ray, from: Vector3<f32>, to: Vector3<f32>, radius: f32) -> Option<f32> {
    const EPS: f32 = 1e-9;
    let axis = to - from;
    let len = axis.norm();
    if len < EPS || radius <= 0.0 {
        return None;
    }
    let a = axis / len;
    let w = ray.origin - from;
    let d = ray.dir;
    let (wa, da) = (w.dot(&a), d.dot(&a));
    let w_perp = w - a * wa;
    let d_perp = d - a * da;
    let mut best: Option<f32> = None;
    let mut keep = |t: f32| {
        if t > 0.0 && best.is_none_or(|b| t < b) {
            best = Some(t);
        }
    };
    // Side: |w⊥ + t d⊥|² = r², with the axial coordinate inside [0, len].
    let qa = d_perp.dot(&d_perp);
    if qa > EPS {
        let qb = 2.0 * w_perp.dot(&d_perp);
        let qc = w_perp.dot(&w_perp) - radius * radius;
        let disc = qb * qb - 4.0 * qa * qc;
        if disc >= 0.0 {
            let s = disc.sqrt();
            for t in [(-qb - s) / (2.0 * qa), (-qb + s) / (2.0 * qa)] {
                let axial = wa + t * da;
                if (0.0..=len).contains(&axial) {
                    keep(t);
                }
            }
        }
    }
    // Caps: planes at axial 0 and len, inside the radius.
    if da.abs() > EPS {
        for plane in [0.0, len] {
            let t = (plane - wa) / da;
            let p = w_perp + d_perp * t;
            if p.dot(&p) <= radius * radius {
                keep(t);
            }
        }
    }
    best
}

/// Distance along `ray` to the first hit (t > 0) with the box at `center` with orthogonal
/// half-axes `half_axes` (slab test in the box's own axes).
pub fn ray_obb(ray: &Ray, center: Vector3<f32>, half_axes: &[Vector3<f32>; 3]) -> Option<f32> {
    const EPS: f32 = 1e-12;
    let mut t_min = f32::NEG_INFINITY;
    let mut t_max = f32::INFINITY;
    let oc = center - ray.origin;
    for axis in half_axes {
        let h = axis.norm();
        if h < 1e-9 {
            return None;
        }
        let u = axis / h;
        let p = u.dot(&oc);
        let q = u.dot(&ray.dir);
        if q.abs() < EPS {
            if p.abs() > h {
                return None;
            }
            continue;
        }
        let (mut t1, mut t2) = ((p - h) / q, (p + h) / q);
        if t1 > t2 {
            std::mem::swap(&mut t1, &mut t2);
        }
        t_min = t_min.max(t1);
        t_max = t_max.min(t2);
        if t_min > t_max {
            return None;
        }
    }
    if t_max <= 0.0 {
        None
    } else if t_min > 0.0 {
        Some(t_min)
    } else {
        Some(t_max)
    }
}

/// Distance along `ray` to the first hit (t > 0) with the sphere at `center` of `radius`.
pub fn ray_sphere(ray: &Ray, center: Vector3<f32>, radius: f32) -> Option<f32> {
    // |o + t d − c|² = r² with |d| = 1: t² − 2 t (d·(c − o)) + |c − o|² − r² = 0.
    let oc = center - ray.origin;
    let b = ray.dir.dot(&oc);
    let disc = b * b - (oc.norm_squared() - radius * radius);
    if disc < 0.0 {
        return None;
    }
    let root = disc.sqrt();
    [b - root, b + root].into_iter().find(|&t| t > 0.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::camera::StandardView;
    use linklab_kin::scene::{Cuboid, Cylinder};

    fn ray(o: [f32; 3], d: [f32; 3]) -> Ray {
        Ray {
            origin: o.into(),
            dir: Vector3::from(d).normalize(),
        }
    }

    #[test]
    fn sphere_front_inside_and_miss() {
        let c = Vector3::new(0.0, 0.0, 1.0);
        let front = ray_sphere(&ray([0.0, 0.0, 0.0], [0.0, 0.0, 1.0]), c, 0.25).unwrap();
        assert!((front - 0.75).abs() < 1e-6);
        // From inside, the far side; behind the origin, nothing.
        let inside = ray_sphere(&ray([0.0, 0.0, 1.0], [1.0, 0.0, 0.0]), c, 0.25).unwrap();
        assert!((inside - 0.25).abs() < 1e-6);
        assert_eq!(
            ray_sphere(&ray([0.0, 0.0, 0.0], [0.0, 0.0, -1.0]), c, 0.25),
            None
        );
        assert_eq!(
            ray_sphere(&ray([0.3, 0.0, 0.0], [0.0, 0.0, 1.0]), c, 0.25),
            None
        );
    }

    #[test]
    fn cylinder_side_cap_and_miss() {
        let (a, b) = (Vector3::new(0.0, 0.0, 0.0), Vector3::new(0.0, 0.0, 1.0));
        // Side hit from +x: surface at x = 0.1.
        let t = ray_cylinder(&ray([2.0, 0.0, 0.5], [-1.0, 0.0, 0.0]), a, b, 0.1).unwrap();
        assert!((t - 1.9).abs() < 1e-5, "{t}");
        // Cap hit from above.
        let t = ray_cylinder(&ray([0.05, 0.0, 3.0], [0.0, 0.0, -1.0]), a, b, 0.1).unwrap();
        assert!((t - 2.0).abs() < 1e-5, "{t}");
        // Past the end: misses.
        assert!(ray_cylinder(&ray([2.0, 0.0, 1.2], [-1.0, 0.0, 0.0]), a, b, 0.1).is_none());
        // Beside it: misses.
        assert!(ray_cylinder(&ray([2.0, 0.3, 0.5], [-1.0, 0.0, 0.0]), a, b, 0.1).is_none());
        // Behind the ray origin: misses.
        assert!(ray_cylinder(&ray([2.0, 0.0, 0.5], [1.0, 0.0, 0.0]), a, b, 0.1).is_none());
        // Oblique through the body.
        assert!(ray_cylinder(&ray([1.0, 1.0, 1.5], [-1.0, -1.0, -1.0]), a, b, 0.1).is_some());
    }

    #[test]
    fn obb_rotated_hit_and_miss() {
        let s = std::f32::consts::FRAC_1_SQRT_2;
        // A box rotated 45° about z, half sizes 0.2 (x'), 0.1 (y'), 0.3 (z).
        let axes = [
            Vector3::new(0.2 * s, 0.2 * s, 0.0),
            Vector3::new(-0.1 * s, 0.1 * s, 0.0),
            Vector3::new(0.0, 0.0, 0.3),
        ];
        let c = Vector3::new(1.0, 1.0, 0.0);
        // Along the box's x' diagonal from far away: enters at distance 0.2 from the centre.
        let o = [1.0 + 2.0 * s, 1.0 + 2.0 * s, 0.0];
        let t = ray_obb(&ray(o, [-1.0, -1.0, 0.0]), c, &axes).unwrap();
        assert!((t - 1.8).abs() < 1e-5, "{t}");
        // Above it: misses; from inside: exits.
        assert!(ray_obb(&ray([1.0, 1.0, 0.5], [1.0, 0.0, 0.0]), c, &axes).is_none());
        let t = ray_obb(&ray([1.0, 1.0, 0.0], [0.0, 0.0, 1.0]), c, &axes).unwrap();
        assert!((t - 0.3).abs() < 1e-5);
    }

    fn two_link_scene() -> Scene {
        Scene {
            cylinders: vec![
                Cylinder {
                    from: [0.0, 0.0, -0.05],
                    to: [0.0, 0.0, 0.0],
                    radius: 0.2,
                    color: [0.5; 4],
                    link: None,
                },
                Cylinder {
                    from: [0.0, 0.0, 0.0],
                    to: [0.0, 0.0, 0.5],
                    radius: 0.05,
                    color: [1.0; 4],
                    link: Some(0),
                },
                Cylinder {
                    from: [0.0, 0.0, 0.5],
                    to: [0.5, 0.0, 0.5],
                    radius: 0.05,
                    color: [1.0; 4],
                    link: Some(1),
                },
            ],
            cuboids: vec![Cuboid {
                center: [0.5, 0.0, 0.5],
                half_axes: [[0.08, 0.0, 0.0], [0.0, 0.08, 0.0], [0.0, 0.0, 0.08]],
                color: [1.0; 4],
                link: Some(2),
            }],
            bounds: ([-0.2, -0.2, -0.05], [0.6, 0.2, 0.6]),
            scale: 1.0,
            ..Scene::default()
        }
    }

    /// Pixel of a world point.
    fn pixel(cam: &Camera, p: [f32; 3], w: f32, h: f32) -> (f32, f32) {
        let c = cam.view_proj(w / h) * nalgebra::Vector4::new(p[0], p[1], p[2], 1.0);
        ((c.x / c.w + 1.0) * 0.5 * w, (1.0 - c.y / c.w) * 0.5 * h)
    }

    #[test]
    fn pick_finds_links_through_the_camera() {
        let scene = two_link_scene();
        let (w, h) = (400.0, 300.0);
        for view in [StandardView::Front, StandardView::Iso] {
            let cam = Camera::fitted(view, scene.bounds, w / h);
            let (x, y) = pixel(&cam, [0.0, 0.0, 0.25], w, h);
            assert_eq!(pick(&scene, &cam, x, y, w, h), Some(0), "{view:?}");
            let (x, y) = pixel(&cam, [0.25, 0.0, 0.5], w, h);
            assert_eq!(pick(&scene, &cam, x, y, w, h), Some(1), "{view:?}");
            // The box at the elbow is in front of (or around) the end of link 1.
            let (x, y) = pixel(&cam, [0.5, 0.0, 0.5], w, h);
            assert_eq!(pick(&scene, &cam, x, y, w, h), Some(2), "{view:?}");
            // Empty sky.
            assert_eq!(pick(&scene, &cam, 2.0, 2.0, w, h), None, "{view:?}");
        }
    }

    #[test]
    fn nearest_solid_wins() {
        // Seen from the front (camera on −y), a cylinder at y = −0.3 hides one at y = 0.
        let mut scene = two_link_scene();
        scene.cylinders.push(Cylinder {
            from: [-0.2, -0.3, 0.25],
            to: [0.2, -0.3, 0.25],
            radius: 0.04,
            color: [1.0; 4],
            link: Some(7),
        });
        let cam = Camera::fitted(StandardView::Front, scene.bounds, 1.0);
        let (x, y) = pixel(&cam, [0.0, -0.3, 0.25], 300.0, 300.0);
        assert_eq!(pick(&scene, &cam, x, y, 300.0, 300.0), Some(7));
        let hit = nearest_hit(&scene, &cam.ray(x, y, 300.0, 300.0)).unwrap();
        assert!(hit.t > 0.0);
        // The base hides what is behind it and belongs to no link.
        let cam = Camera::standard(StandardView::Top);
        let cam = Camera {
            target: [0.1, 0.1, 0.0],
            distance: 3.0,
            ..cam
        };
        let (x, y) = pixel(&cam, [0.1, 0.1, 0.0], 300.0, 300.0);
        assert_eq!(pick(&scene, &cam, x, y, 300.0, 300.0), None);
    }
}
