//! A plain `f32` description of what to draw for a posed robot, independent of any renderer:
//! link solids (cylinders along d and a), joint bodies, frame triads, the tool frame, the
//! trajectory path, way-points and the IK target ghost.

use nalgebra::Vector3;

use crate::model::Model;
use crate::pose::{pose_from_xyz_rpy, Pose};
use crate::robot::{Convention, Geometry, Robot, SceneObject, Shape};

/// RGBA, linear 0–1.
pub type Rgba = [f32; 4];

/// A solid cylinder from `from` to `to` (world, m).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cylinder {
    pub from: [f32; 3],
    pub to: [f32; 3],
    pub radius: f32,
    pub color: Rgba,
    /// Link index for picking and highlighting (`None`: base, tool, decorations).
    pub link: Option<u32>,
}

/// A solid box: centre, three half-axes (world, m; orthogonal).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cuboid {
    pub center: [f32; 3],
    pub half_axes: [[f32; 3]; 3],
    pub color: Rgba,
    pub link: Option<u32>,
}

/// A solid sphere (world, m).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sphere {
    pub center: [f32; 3],
    pub radius: f32,
    pub color: Rgba,
    pub link: Option<u32>,
}

/// A triangle mesh the renderer holds, as the scene needs to know it: the renderer's id for it
/// and its bounds in its own coordinates (before the visual's scale).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LoadedMesh {
    pub id: u32,
    pub lo: [f32; 3],
    pub hi: [f32; 3],
}

/// A loaded mesh drawn at a pose.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MeshPart {
    /// The renderer's id of the mesh ([`LoadedMesh::id`]).
    pub mesh: u32,
    /// Mesh coordinates → world: the images of the mesh's x, y, z axes (rotation times scale)
    /// and of its origin (m).
    pub columns: [[f32; 3]; 4],
    pub color: Rgba,
    pub link: Option<u32>,
    /// The mesh's bounding box in the world, for picking: centre and half-axes (m).
    pub center: [f32; 3],
    pub half_axes: [[f32; 3]; 3],
}

/// A coordinate frame drawn as x (red), y (green), z (blue) arrows of length `scale` (m).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Triad {
    /// Origin (world, m).
    pub origin: [f32; 3],
    /// Unit x, y, z axes (world).
    pub axes: [[f32; 3]; 3],
    pub scale: f32,
    pub highlighted: bool,
    /// Drawn faded (the IK target ghost).
    pub ghost: bool,
}

/// Everything a renderer draws for one frame.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Scene {
    pub cylinders: Vec<Cylinder>,
    pub cuboids: Vec<Cuboid>,
    pub spheres: Vec<Sphere>,
    pub meshes: Vec<MeshPart>,
    pub triads: Vec<Triad>,
    /// End-effector path of the planned trajectory (world, m).
    pub path: Vec<[f32; 3]>,
    /// Trajectory way-point markers (world, m).
    pub waypoints: Vec<[f32; 3]>,
    /// Closed loops of the manipulability ellipsoid (world, m): its three principal ellipses.
    pub ellipsoid: Vec<Vec<[f32; 3]>>,
    /// Axis-aligned bounds of the arm (world, m): min, max.
    pub bounds: ([f32; 3], [f32; 3]),
    /// A length that suits the arm's size (m): used for triads, grid spacing and the camera.
    pub scale: f32,
    /// Height of the ground (world z, m): the foot of the base, where the grid is drawn.
    pub ground_z: f32,
    pub background: Rgba,
    pub grid: Rgba,
    pub selected: Option<u32>,
}

/// What to include.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SceneOptions {
    /// Draw a triad at every link frame.
    pub show_frames: bool,
    /// Highlight this link (its solids and its frame).
    pub selected: Option<usize>,
    /// Trajectory end-effector path, world (m).
    pub path: Vec<[f64; 3]>,
    /// Trajectory way-points, world (m).
    pub waypoints: Vec<[f64; 3]>,
    /// IK target pose, drawn as a ghost frame.
    pub target: Option<Pose>,
    /// Link frames (n+1, world) of a second configuration drawn as a faded ghost arm: an IK
    /// solution previewed before the arm moves there.
    pub ghost: Option<Vec<Pose>>,
    /// Semi-axes of the velocity ellipsoid at the tool ([`crate::jacobian::velocity_ellipsoid`],
    /// m/s per unit joint speed), drawn as the motion of [`ELLIPSOID_SECONDS`].
    pub ellipsoid: Option<[Vector3<f64>; 3]>,
    /// Where the design's objects are drawn (world), one per object, when not where the design
    /// puts them (a program playing, an object gripped).
    pub object_poses: Option<Vec<Pose>>,
    /// The loaded mesh of each of the design's visuals (`None`: not a mesh, or its file not
    /// loaded); missing entries count as `None`. A frame with nothing drawable among its visuals
    /// is drawn as LinkLab's own solids.
    pub meshes: Vec<Option<LoadedMesh>>,
    /// Draw the links as LinkLab's solids between the joint origins even where the design has
    /// visuals (the kinematic skeleton).
    pub skeleton: bool,
}

/// The colour of an object that gives none.
pub const OBJECT_COLOR: &str = "#b08d57";

/// The manipulability ellipsoid is drawn as where the tool gets in this long (s) at unit joint
/// speed: its semi-axes (m/s) times this.
pub const ELLIPSOID_SECONDS: f64 = 0.2;
/// Segments per ellipse of the drawn ellipsoid.
const ELLIPSE_SEGMENTS: usize = 48;

/// Default link colours, cycled.
pub const PALETTE: [&str; 7] = [
    "#e07a5f", "#3d85c6", "#81b29a", "#f2cc8f", "#9b72cf", "#5fb0b7", "#e6a23c",
];

/// Parses `#rrggbb` into linear-ish RGBA (sRGB values / 255; the renderer's surface is sRGB).
pub fn parse_color(hex: &str) -> Option<Rgba> {
    let h = hex.strip_prefix('#')?;
    if h.len() != 6 {
        return None;
    }
    let c = |i: usize| {
        u8::from_str_radix(h.get(i..i + 2)?, 16)
            .ok()
            .map(|v| v as f32 / 255.0)
    };
    Some([c(0)?, c(2)?, c(4)?, 1.0])
}

fn v32(v: &Vector3<f64>) -> [f32; 3] {
    [v.x as f32, v.y as f32, v.z as f32]
}

fn axes32(p: &Pose) -> [[f32; 3]; 3] {
    let r = p.rotation.matrix();
    [0, 1, 2].map(|c| v32(&r.column(c).into_owned()))
}

/// Numbers in a line-list vertex as the renderer takes them in bulk (the workspace cloud):
/// position (world, m; 3) then linear RGBA (4).
pub const LINE_VERTEX_FLOATS: usize = 7;

/// The sRGB transfer function's inverse: an sRGB channel value (0–1, clamped) as linear light.
pub fn srgb_to_linear(c: f32) -> f32 {
    let c = c.clamp(0.0, 1.0);
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// A scene colour (sRGB) in the linear RGB that the renderer lights and blends in (alpha kept).
pub fn linear(c: Rgba) -> [f32; 4] {
    [
        srgb_to_linear(c[0]),
        srgb_to_linear(c[1]),
        srgb_to_linear(c[2]),
        c[3],
    ]
}

/// A length scale for the arm (m): its reach ([`Model::reach_bound_m`] within the joint
/// limits, the same bound the IK judges targets by, for DH and general links alike), at least
/// 0.1 m.
pub fn arm_reach(model: &Model) -> f64 {
    model.reach_bound_m(true).max(0.1)
}

/// Colour of the base's pedestal (sRGB).
const BASE_COLOR: Rgba = [0.45, 0.47, 0.52, 1.0];

/// Colour of the ghost arm (sRGB): a pale blue that reads as "not there yet" on any background.
pub const GHOST_COLOR: Rgba = [0.55, 0.7, 0.9, 1.0];

/// Link `i`'s corner between its d and a segments (world, m) from its frames `prev` (i) and `next`
/// (i + 1), and its joint axis: the origin and the frame whose z it is.
fn link_corner<'p>(
    convention: Convention,
    a: f64,
    prev: &'p Pose,
    next: &'p Pose,
) -> (Vector3<f64>, Vector3<f64>, &'p Pose) {
    let (o_prev, o_next) = (prev.translation.vector, next.translation.vector);
    match convention {
        Convention::Standard => {
            let z_prev: Vector3<f64> = prev.rotation.matrix().column(2).into_owned();
            // o_i = o_{i-1} + d·z_{i-1} + a·x_i with x_i ⟂ z_{i-1}: d is the projection.
            let d = (o_next - o_prev).dot(&z_prev);
            (o_prev + z_prev * d, o_prev, prev)
        }
        Convention::Modified => {
            let x_prev: Vector3<f64> = prev.rotation.matrix().column(0).into_owned();
            (o_prev + x_prev * a, o_next, next)
        }
        // A straight solid from joint origin to joint origin; the joint at the next one.
        Convention::General => ((o_prev + o_next) * 0.5, o_next, next),
    }
}

/// Draws object `o` at `t_world_object`.
fn add_object(scene: &mut Scene, o: &SceneObject, t_world_object: &Pose) {
    let color = o
        .color
        .as_deref()
        .and_then(parse_color)
        .or_else(|| parse_color(OBJECT_COLOR))
        .unwrap_or([0.7; 4]);
    add_solid(scene, &o.shape, t_world_object, color, None);
}

/// Draws `shape` centred at `t_world_solid` (a cylinder along its z).
fn add_solid(
    scene: &mut Scene,
    shape: &Shape,
    t_world_solid: &Pose,
    color: Rgba,
    link: Option<u32>,
) {
    let center = t_world_solid.translation.vector;
    let axes = axes32(t_world_solid);
    match *shape {
        Shape::Box { size } => scene.cuboids.push(Cuboid {
            center: v32(&center),
            half_axes: [0, 1, 2].map(|k| axes[k].map(|c| c * 0.5 * size[k] as f32)),
            color,
            link,
        }),
        Shape::Cylinder { radius, height } => {
            let half = t_world_solid.rotation.matrix().column(2) * (0.5 * height);
            scene.cylinders.push(Cylinder {
                from: v32(&(center - half)),
                to: v32(&(center + half)),
                radius: radius as f32,
                color,
                link,
            });
        }
        Shape::Sphere { radius } => scene.spheres.push(Sphere {
            center: v32(&center),
            radius: radius as f32,
            color,
            link,
        }),
    }
}

/// [`SceneOptions::meshes`] for `robot`: each mesh visual's [`LoadedMesh`] as `loaded` gives it
/// for the visual's mesh `filename` (`None` where that mesh is not loaded).
pub fn visual_meshes(
    robot: &Robot,
    loaded: impl Fn(&str) -> Option<LoadedMesh>,
) -> Vec<Option<LoadedMesh>> {
    robot
        .visuals
        .iter()
        .map(|v| match &v.geometry {
            Geometry::Mesh { mesh, .. } => loaded(mesh),
            Geometry::Solid(_) => None,
        })
        .collect()
}

/// Which frames (0 the base, k link k's) have something to draw among the design's visuals:
/// a solid, or a mesh that is loaded.
fn frames_with_visuals(robot: &Robot, meshes: &[Option<LoadedMesh>]) -> Vec<bool> {
    let mut drawn = vec![false; robot.links.len() + 1];
    for (i, v) in robot.visuals.iter().enumerate() {
        let drawable = match v.geometry {
            Geometry::Solid(_) => true,
            Geometry::Mesh { .. } => meshes.get(i).is_some_and(Option::is_some),
        };
        if drawable {
            if let Some(d) = drawn.get_mut(v.frame) {
                *d = true;
            }
        }
    }
    drawn
}

/// Draws the design's visuals at link frames `t_world_frames`, each in its own colour or else
/// its frame's `frame_colors` (0 the base); a mesh that is not loaded is left out.
fn add_visuals(
    scene: &mut Scene,
    model: &Model,
    t_world_frames: &[Pose],
    frame_colors: &[Rgba],
    meshes: &[Option<LoadedMesh>],
) {
    for (i, v) in model.robot().visuals.iter().enumerate() {
        let Some(t_world_frame) = t_world_frames.get(v.frame) else {
            continue;
        };
        let t_world_visual =
            model.t_world_link(v.frame, t_world_frame) * pose_from_xyz_rpy(v.xyz, v.rpy);
        let color = v
            .color
            .as_deref()
            .and_then(parse_color)
            .unwrap_or(frame_colors[v.frame]);
        let link = v.frame.checked_sub(1).map(|l| l as u32);
        match &v.geometry {
            Geometry::Solid(shape) => add_solid(scene, shape, &t_world_visual, color, link),
            Geometry::Mesh { scale, .. } => {
                let Some(Some(m)) = meshes.get(i) else {
                    continue;
                };
                let axes = axes32(&t_world_visual);
                let columns = [0, 1, 2].map(|k| axes[k].map(|c| c * scale[k] as f32));
                let origin = v32(&t_world_visual.translation.vector);
                let at = |p: [f32; 3]| {
                    [0, 1, 2].map(|r| origin[r] + (0..3).map(|k| columns[k][r] * p[k]).sum::<f32>())
                };
                let mid = [0, 1, 2].map(|k| 0.5 * (m.lo[k] + m.hi[k]));
                scene.meshes.push(MeshPart {
                    mesh: m.id,
                    columns: [columns[0], columns[1], columns[2], origin],
                    color,
                    link,
                    center: at(mid),
                    half_axes: [0, 1, 2].map(|k| columns[k].map(|c| c * 0.5 * (m.hi[k] - m.lo[k]))),
                });
            }
        }
    }
}

/// The scene for link frames `t_world_frames` (n+1, from [`crate::fk::link_frames`]) and tool pose.
pub fn build(
    model: &Model,
    t_world_frames: &[Pose],
    t_world_tool: &Pose,
    opts: &SceneOptions,
) -> Scene {
    let reach = arm_reach(model);
    let default_radius = (reach * 0.025).clamp(0.005, 0.2);
    let view = model.robot().view.clone().unwrap_or_default();
    let mut scene = Scene {
        scale: reach as f32,
        background: parse_color(&view.background).unwrap_or([0.1, 0.1, 0.12, 1.0]),
        grid: parse_color(&view.grid).unwrap_or([0.3, 0.3, 0.35, 1.0]),
        selected: opts.selected.map(|s| s as u32),
        ..Scene::default()
    };
    let base = &t_world_frames[0];
    let base_z: Vector3<f64> = base.rotation.matrix().column(2).into_owned();
    let base_foot = base.translation.vector - base_z * default_radius * 1.5;
    scene.ground_z = base_foot.z.min(base.translation.vector.z) as f32;
    let robot = model.robot();
    let visual_frames = if opts.skeleton {
        vec![false; robot.links.len() + 1]
    } else {
        frames_with_visuals(robot, &opts.meshes)
    };
    let frame_colors: Vec<Rgba> = std::iter::once(BASE_COLOR)
        .chain(robot.links.iter().enumerate().map(|(i, link)| {
            link.color
                .as_deref()
                .and_then(parse_color)
                .unwrap_or_else(|| parse_color(PALETTE[i % PALETTE.len()]).unwrap_or([0.8; 4]))
        }))
        .collect();
    if !visual_frames[0] {
        scene.cylinders.push(Cylinder {
            from: v32(&base_foot),
            to: v32(&base.translation.vector),
            radius: (default_radius * 3.0) as f32,
            color: BASE_COLOR,
            link: None,
        });
    }
    if !opts.skeleton {
        add_visuals(
            &mut scene,
            model,
            t_world_frames,
            &frame_colors,
            &opts.meshes,
        );
    }
    for (i, link) in robot.links.iter().enumerate() {
        let r = link.radius.unwrap_or(default_radius);
        let color = frame_colors[i + 1];
        let (prev, next) = (&t_world_frames[i], &t_world_frames[i + 1]);
        let (o_prev, o_next) = (prev.translation.vector, next.translation.vector);
        let (corner, axis_origin, axis_pose) = link_corner(model.convention(), link.a, prev, next);
        let id = Some(i as u32);
        if !visual_frames[i + 1] {
            for (a, b) in [(o_prev, corner), (corner, o_next)] {
                if (b - a).norm() > 1e-9 {
                    scene.cylinders.push(Cylinder {
                        from: v32(&a),
                        to: v32(&b),
                        radius: r as f32,
                        color,
                        link: id,
                    });
                }
            }
            let z: Vector3<f64> = axis_pose.rotation.matrix().column(2).into_owned();
            let joint_color = [color[0] * 0.7, color[1] * 0.7, color[2] * 0.7, 1.0];
            if link.is_revolute() {
                let h = z * r * 1.6;
                scene.cylinders.push(Cylinder {
                    from: v32(&(axis_origin - h)),
                    to: v32(&(axis_origin + h)),
                    radius: (r * 1.4) as f32,
                    color: joint_color,
                    link: id,
                });
            } else {
                let mut half_axes = axes32(axis_pose);
                for (k, ax) in half_axes.iter_mut().enumerate() {
                    let s = if k == 2 { r * 1.2 } else { r * 1.5 };
                    *ax = ax.map(|c| c * s as f32);
                }
                scene.cuboids.push(Cuboid {
                    center: v32(&corner),
                    half_axes,
                    color: joint_color,
                    link: id,
                });
            }
        }
        if opts.show_frames || opts.selected == Some(i) {
            scene.triads.push(Triad {
                origin: v32(&o_next),
                // The link's own frame (for an imported arm, the URDF's link frame).
                axes: axes32(&model.t_world_link(i + 1, next)),
                scale: (reach * 0.12) as f32,
                highlighted: opts.selected == Some(i),
                ghost: false,
            });
        }
    }
    // The tool: a short flange cylinder and its frame.
    let t_last = &t_world_frames[t_world_frames.len() - 1];
    let tool_origin = t_world_tool.translation.vector;
    if (tool_origin - t_last.translation.vector).norm() > 1e-9 && !visual_frames[robot.links.len()]
    {
        scene.cylinders.push(Cylinder {
            from: v32(&t_last.translation.vector),
            to: v32(&tool_origin),
            radius: (default_radius * 0.6) as f32,
            color: [0.75, 0.75, 0.78, 1.0],
            link: None,
        });
    }
    scene.triads.push(Triad {
        origin: v32(&tool_origin),
        axes: axes32(t_world_tool),
        scale: (reach * 0.18) as f32,
        highlighted: false,
        ghost: false,
    });
    if let Some(ghost) = opts
        .ghost
        .as_ref()
        .filter(|g| g.len() == t_world_frames.len())
    {
        let color = GHOST_COLOR;
        for (i, link) in model.robot().links.iter().enumerate() {
            let (prev, next) = (&ghost[i], &ghost[i + 1]);
            let (corner, _, _) = link_corner(model.convention(), link.a, prev, next);
            let radius = (link.radius.unwrap_or(default_radius) * 0.7) as f32;
            for (a, b) in [
                (prev.translation.vector, corner),
                (corner, next.translation.vector),
            ] {
                if (b - a).norm() > 1e-9 {
                    scene.cylinders.push(Cylinder {
                        from: v32(&a),
                        to: v32(&b),
                        radius,
                        color,
                        link: None,
                    });
                }
            }
        }
    }
    if let Some(target) = &opts.target {
        scene.triads.push(Triad {
            origin: v32(&target.translation.vector),
            axes: axes32(target),
            scale: (reach * 0.18) as f32,
            highlighted: false,
            ghost: true,
        });
    }
    if let Some(axes) = &opts.ellipsoid {
        let axes = axes.map(|a| a * ELLIPSOID_SECONDS);
        for (u, v) in [(0, 1), (1, 2), (2, 0)] {
            scene.ellipsoid.push(
                (0..=ELLIPSE_SEGMENTS)
                    .map(|k| {
                        let phi = std::f64::consts::TAU * k as f64 / ELLIPSE_SEGMENTS as f64;
                        v32(&(tool_origin + axes[u] * phi.cos() + axes[v] * phi.sin()))
                    })
                    .collect(),
            );
        }
    }
    let objects = &model.robot().objects;
    for (i, o) in objects.iter().enumerate() {
        let placed = opts.object_poses.as_ref().and_then(|p| p.get(i));
        add_object(
            &mut scene,
            o,
            &placed
                .copied()
                .unwrap_or_else(|| crate::objects::t_world_object(o)),
        );
    }
    scene.path = opts.path.iter().map(|p| p.map(|c| c as f32)).collect();
    scene.waypoints = opts.waypoints.iter().map(|p| p.map(|c| c as f32)).collect();
    // Bounds over every frame origin and the tool (padded by the base radius).
    let mut lo = [f32::INFINITY; 3];
    let mut hi = [f32::NEG_INFINITY; 3];
    for p in t_world_frames
        .iter()
        .map(|f| v32(&f.translation.vector))
        .chain([v32(&tool_origin)])
    {
        for k in 0..3 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    let pad = (default_radius * 3.0) as f32;
    scene.bounds = (lo.map(|v| v - pad), hi.map(|v| v + pad));
    scene
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{fk, presets};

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
    fn a_ghost_arm_is_drawn_faded_beside_the_arm_and_only_when_asked() {
        let model = Model::new(presets::robot("puma560").unwrap()).unwrap();
        let q = model.robot().q_home();
        let (frames, tool) = fk::all_frames(&model, &q);
        let plain = build(&model, &frames, &tool, &SceneOptions::default());
        assert!(plain.cylinders.iter().all(|c| c.color != GHOST_COLOR));
        let (ghost, _) = fk::all_frames(&model, &[0.5, 0.3, -0.2, 0.0, 0.4, 0.0]);
        let opts = SceneOptions {
            ghost: Some(ghost.clone()),
            ..SceneOptions::default()
        };
        let with = build(&model, &frames, &tool, &opts);
        let ghosts: Vec<_> = with
            .cylinders
            .iter()
            .filter(|c| c.color == GHOST_COLOR)
            .collect();
        assert!(
            (3..=2 * model.dof()).contains(&ghosts.len()),
            "{} ghost segments",
            ghosts.len()
        );
        assert!(
            ghosts.iter().all(|c| c.link.is_none()),
            "a ghost cannot be picked"
        );
        // The ghost's last segment ends at the ghost's flange.
        let end = ghost.last().unwrap().translation.vector;
        assert!(ghosts
            .iter()
            .any(|c| (0..3).all(|k| (c.to[k] - end[k] as f32).abs() < 1e-6)));
        // Frames of another arm are ignored.
        let wrong = SceneOptions {
            ghost: Some(ghost[..3].to_vec()),
            ..SceneOptions::default()
        };
        assert_eq!(
            build(&model, &frames, &tool, &wrong).cylinders.len(),
            plain.cylinders.len()
        );
    }

    #[test]
    fn the_ellipsoid_is_drawn_at_the_tool_and_flattens_at_a_singularity() {
        use crate::{jacobian, Data};
        let model = Model::new(presets::robot("puma560").unwrap()).unwrap();
        let mut data = Data::new(&model);
        let ellipses = |q: &[f64], data: &mut Data| {
            jacobian::jacob0(&model, data, q);
            let axes = jacobian::velocity_ellipsoid(&data.jacob0);
            let (frames, tool) = fk::all_frames(&model, q);
            let opts = SceneOptions {
                ellipsoid: Some(axes),
                ..SceneOptions::default()
            };
            (build(&model, &frames, &tool, &opts), tool, axes)
        };
        let q = [0.0, 0.8, -2.5, 0.0, 0.6, 0.0];
        let (scene, tool, axes) = ellipses(&q, &mut data);
        assert_eq!(scene.ellipsoid.len(), 3);
        let c = tool.translation.vector;
        for (k, ring) in scene.ellipsoid.iter().enumerate() {
            assert_eq!(ring.len(), ELLIPSE_SEGMENTS + 1, "a closed loop");
            // The first point of ring k is the tip of semi-axis k, drawn at ELLIPSOID_SECONDS.
            let tip = c + axes[k] * ELLIPSOID_SECONDS;
            assert!((0..3).all(|i| (ring[0][i] - tip[i] as f32).abs() < 1e-5));
        }
        // Forearm in line with the upper arm (the elbow singularity, q3 = −π/2 + atan2(a3, d4)):
        // the tool cannot move along the arm.
        let (a3, d4) = (model.robot().links[2].a, model.robot().links[3].d);
        let q3 = -std::f64::consts::FRAC_PI_2 + a3.atan2(d4);
        let stretched = [0.0, 0.0, q3, 0.0, 0.0, 0.0];
        let (_, _, flat) = ellipses(&stretched, &mut data);
        assert!(flat[2].norm() < 1e-3 * flat[0].norm(), "{flat:?}");
        assert!(axes[2].norm() > 1e-2 * axes[0].norm());
        let none = build(
            &model,
            &fk::all_frames(&model, &q).0,
            &tool,
            &SceneOptions::default(),
        );
        assert!(none.ellipsoid.is_empty());
    }
}
