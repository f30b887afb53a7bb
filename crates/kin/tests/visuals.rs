//! A design's visuals (a URDF's `<visual>`s): read from a URDF, kept by the design file and the
//! URDF export, refused when wrong with their path, and drawn in place of LinkLab's own solids
//! frame by frame (a frame whose meshes are not loaded keeps the solids).

use linklab_kin::robot::{Geometry, Shape, Visual};
use linklab_kin::scene::{self, LoadedMesh, SceneOptions};
use linklab_kin::{codec, fk, urdf, Model, Pose};

/// A three-joint arm whose links show every kind of visual: the base a box, link 1 a cylinder
/// on a fixed child, link 2 a mesh in a named material, the tool a sphere; a branch (a camera
/// on a revolute joint) off the chain with a box of its own.
const ARM: &str = r#"<robot name="visual arm">
  <material name="steel"><color rgba="0.5 0.5 0.6 1"/></material>
  <link name="root"><visual><origin xyz="0 0 0.05"/><geometry><box size="0.2 0.2 0.1"/></geometry></visual></link>
  <joint name="j1" type="revolute"><parent link="root"/><child link="l1"/><origin xyz="0 0 0.1"/><axis xyz="0 0 1"/><limit lower="-3" upper="3"/></joint>
  <link name="l1"/>
  <joint name="l1_cover" type="fixed"><parent link="l1"/><child link="cover"/><origin xyz="0 0 0.2" rpy="0 1.5707963267948966 0"/></joint>
  <link name="cover"><visual><geometry><cylinder length="0.4" radius="0.05"/></geometry><material name="red"><color rgba="1 0 0 1"/></material></visual></link>
  <joint name="j2" type="revolute"><parent link="cover"/><child link="l2"/><origin xyz="0.2 0 0"/><axis xyz="0 1 0"/><limit lower="-2" upper="2"/></joint>
  <link name="l2"><visual><origin xyz="0.15 0 0" rpy="0.1 0.2 0.3"/><geometry><mesh filename="package://arm/meshes/upper.stl" scale="0.001 0.001 0.001"/></geometry><material name="steel"/></visual></link>
  <joint name="cam" type="revolute"><parent link="l2"/><child link="camera"/><origin xyz="0.1 0.05 0"/><axis xyz="1 0 0"/><limit lower="-1" upper="1"/></joint>
  <link name="camera"><visual><geometry><box size="0.03 0.03 0.03"/></geometry></visual></link>
  <joint name="j3" type="prismatic"><parent link="l2"/><child link="l3"/><origin xyz="0.3 0 0"/><axis xyz="1 0 0"/><limit lower="0" upper="0.1"/></joint>
  <link name="l3"/>
  <joint name="flange" type="fixed"><parent link="l3"/><child link="tip"/><origin xyz="0.05 0 0"/></joint>
  <link name="tip"><visual><geometry><sphere radius="0.02"/></geometry></visual></link>
</robot>"#;

fn arm() -> Model {
    Model::new(urdf::import(ARM, Some("tip")).unwrap().robot).unwrap()
}

/// Every visual's pose in the world at `q`.
fn placed(model: &Model, q: &[f64]) -> Vec<Pose> {
    let (frames, _) = fk::all_frames(model, q);
    model
        .robot()
        .visuals
        .iter()
        .map(|v| {
            model.t_world_link(v.frame, &frames[v.frame])
                * linklab_kin::pose::pose_from_xyz_rpy(v.xyz, v.rpy)
        })
        .collect()
}

#[test]
fn the_import_keeps_every_visual_on_the_frame_it_moves_with() {
    let model = arm();
    let v = &model.robot().visuals;
    assert_eq!(v.len(), 5, "{v:#?}");
    let frames: Vec<usize> = v.iter().map(|v| v.frame).collect();
    assert_eq!(
        frames,
        [0, 1, 2, 2, 3],
        "base, link 1, link 2 and its camera, link 3"
    );
    assert_eq!(
        v[0].geometry,
        Geometry::Solid(Shape::Box {
            size: [0.2, 0.2, 0.1]
        })
    );
    assert_eq!(v[1].color.as_deref(), Some("#ff0000"));
    assert_eq!(v[2].color.as_deref(), Some("#808099"), "the named material");
    assert_eq!(
        v[2].geometry,
        Geometry::Mesh {
            mesh: "package://arm/meshes/upper.stl".into(),
            scale: [0.001; 3]
        }
    );
    // Where link 2 is the frame itself, the file's own numbers are kept.
    assert_eq!((v[2].xyz, v[2].rpy), ([0.15, 0.0, 0.0], [0.1, 0.2, 0.3]));
    // At q = 0 the cylinder (folded through the fixed joint) is 0.3 m above the root, lying
    // along x; the cover's pitch of 90° turns the rest of the arm down: the tip's sphere is
    // 0.1 + 0.2 − 0.2 − 0.3 − 0.05 m up.
    let at_zero = placed(&model, &[0.0; 3]);
    let p = |k: usize| at_zero[k].translation.vector;
    assert!((p(1) - nalgebra::Vector3::new(0.0, 0.0, 0.3)).norm() < 1e-15);
    let cylinder_z = at_zero[1].rotation.matrix().column(2).into_owned();
    assert!((cylinder_z - nalgebra::Vector3::x()).norm() < 1e-15);
    assert!(
        (p(4) - nalgebra::Vector3::new(0.0, 0.0, -0.25)).norm() < 1e-12,
        "{}",
        p(4)
    );
    // The prismatic joint carries the sphere along its axis (down here).
    let slid = placed(&model, &[0.0, 0.0, 0.07]);
    assert!((slid[4].translation.vector.z + 0.32).abs() < 1e-12);
}

#[test]
fn the_design_file_and_the_urdf_export_keep_the_visuals() {
    let model = arm();
    let robot = model.robot().clone();
    let back = codec::parse_robot(&codec::robot_to_json(&robot)).unwrap();
    assert_eq!(back.visuals, robot.visuals);
    let exported = urdf::export(&model).text;
    let again = Model::new(urdf::import(&exported, None).unwrap().robot).unwrap();
    assert_eq!(again.robot().visuals.len(), robot.visuals.len());
    let q = [0.4, -0.7, 0.03];
    for (a, b) in placed(&model, &q).iter().zip(placed(&again, &q)) {
        let d = (a.translation.vector - b.translation.vector).norm()
            + (a.rotation.matrix() - b.rotation.matrix()).abs().max();
        assert!(d < 1e-12, "{d}");
    }
    for (a, b) in robot.visuals.iter().zip(&again.robot().visuals) {
        assert_eq!((&a.geometry, &a.color), (&b.geometry, &b.color));
    }
}

#[test]
fn bad_visuals_are_refused_with_their_path() {
    let mut robot = arm().robot().clone();
    robot.visuals.push(Visual {
        frame: 9,
        geometry: Geometry::Solid(Shape::Sphere { radius: -1.0 }),
        xyz: [f64::NAN, 0.0, 0.0],
        rpy: [0.0; 3],
        color: Some("red".into()),
    });
    robot.visuals.push(Visual {
        frame: 1,
        geometry: Geometry::Mesh {
            mesh: " ".into(),
            scale: [1.0, 0.0, 1.0],
        },
        xyz: [0.0; 3],
        rpy: [0.0; 3],
        color: None,
    });
    let err = Model::new(robot).unwrap_err();
    let paths: Vec<&str> = err.issues.iter().map(|i| i.path.as_str()).collect();
    for path in [
        "visuals[5].frame",
        "visuals[5].radius",
        "visuals[5].xyz[0]",
        "visuals[5].color",
        "visuals[6].mesh",
        "visuals[6].scale[1]",
    ] {
        assert!(paths.contains(&path), "{path} not in {paths:?}");
    }
    assert!(
        err.to_string().contains("0 is the base, 1 to 3 its links"),
        "{err}"
    );
    // In a file: unknown fields and wrong types are named too.
    let mut value = codec::robot_to_value(arm().robot());
    value["visuals"][0]["radius"] = 0.1.into();
    value["visuals"][1]["frame"] = "one".into();
    let err = codec::robot_from_value(&value).unwrap_err();
    let paths: Vec<&str> = err.issues.iter().map(|i| i.path.as_str()).collect();
    assert!(paths.contains(&"visuals[0].radius"), "{paths:?}");
    assert!(paths.contains(&"visuals[1].frame"), "{paths:?}");
}

#[test]
fn a_urdf_geometry_that_cannot_be_drawn_is_named_and_left_out() {
    let text = ARM.replace(
        r#"<sphere radius="0.02"/>"#,
        r#"<capsule radius="0.02" length="0.1"/>"#,
    );
    let imported = urdf::import(&text, Some("tip")).unwrap();
    assert_eq!(imported.robot.visuals.len(), 4);
    assert!(
        imported
            .warnings
            .iter()
            .any(|w| w.contains("link \"tip\"") && w.contains("<capsule>")),
        "{:?}",
        imported.warnings
    );
}

#[test]
fn visuals_replace_the_solids_of_their_frame_and_a_missing_mesh_keeps_them() {
    let model = arm();
    let q = [0.3, 0.2, 0.05];
    let (frames, tool) = fk::all_frames(&model, &q);
    let link_solids = |s: &scene::Scene, link: u32| {
        s.cylinders.iter().filter(|c| c.link == Some(link)).count()
            + s.cuboids.iter().filter(|c| c.link == Some(link)).count()
            + s.spheres.iter().filter(|c| c.link == Some(link)).count()
            + s.meshes.iter().filter(|c| c.link == Some(link)).count()
    };
    let skeleton = scene::build(
        &model,
        &frames,
        &tool,
        &SceneOptions {
            skeleton: true,
            ..SceneOptions::default()
        },
    );
    assert!(skeleton.meshes.is_empty() && skeleton.spheres.is_empty());
    // No mesh loaded: link 2 (frame 2, index 1) still has its camera box, so it shows that;
    // frames 0, 1 and 3 show their solids.
    let plain = scene::build(&model, &frames, &tool, &SceneOptions::default());
    assert_eq!(link_solids(&plain, 0), 1, "link 1: its cylinder only");
    assert_eq!(link_solids(&plain, 1), 1, "link 2: the camera box, no mesh");
    assert_eq!(link_solids(&plain, 2), 1, "link 3: the sphere");
    assert!(plain.meshes.is_empty());
    let loaded = LoadedMesh {
        id: 7,
        lo: [-10.0, -5.0, 0.0],
        hi: [10.0, 5.0, 20.0],
    };
    let opts = SceneOptions {
        meshes: vec![None, None, Some(loaded)],
        ..SceneOptions::default()
    };
    let with_mesh = scene::build(&model, &frames, &tool, &opts);
    assert_eq!(with_mesh.meshes.len(), 1);
    let part = with_mesh.meshes[0];
    assert_eq!((part.mesh, part.link), (7, Some(1)));
    // Its columns are the visual's axes scaled by 0.001; its origin the visual's.
    let t = placed(&model, &q)[2];
    for k in 0..3 {
        let axis = t.rotation.matrix().column(k) * 0.001;
        assert!((0..3).all(|r| (part.columns[k][r] as f64 - axis[r]).abs() < 1e-6));
    }
    // The pick box is the mesh's bounds placed: its centre (0, 0, 10) mm from the origin.
    let centre = t * nalgebra::Point3::new(0.0, 0.0, 0.01);
    assert!((0..3).all(|r| (part.center[r] as f64 - centre[r]).abs() < 1e-6));
    assert!(((nalgebra::Vector3::from(part.half_axes[0]).norm()) - 0.01).abs() < 1e-6);
    // A frame with visuals but none drawable keeps LinkLab's solids: an arm of meshes alone.
    let mut meshes_only = model.robot().clone();
    meshes_only
        .visuals
        .retain(|v| matches!(v.geometry, Geometry::Mesh { .. }));
    let meshes_only = Model::new(meshes_only).unwrap();
    let plain_arm = |m: &Model, opts: &SceneOptions| {
        let s = scene::build(m, &frames, &tool, opts);
        (s.cylinders.len(), s.cuboids.len(), s.meshes.len())
    };
    let bare = Model::new({
        let mut r = model.robot().clone();
        r.visuals.clear();
        r
    })
    .unwrap();
    assert_eq!(
        plain_arm(&meshes_only, &SceneOptions::default()),
        plain_arm(&bare, &SceneOptions::default())
    );
    let loaded_only = SceneOptions {
        meshes: vec![Some(loaded)],
        ..SceneOptions::default()
    };
    let (cyl, _, n_mesh) = plain_arm(&meshes_only, &loaded_only);
    assert_eq!(n_mesh, 1);
    assert!(cyl < plain_arm(&bare, &SceneOptions::default()).0);
}
