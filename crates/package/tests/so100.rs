//! The SO-100 arm as published (tests/fixtures/urdf-meshes/so100.zip: its URDF and 13 binary
//! STL meshes, TheRobotStudio/SO-ARM100), read as a .zip and as a folder's files.

use linklab_kin::robot::Geometry;
use linklab_kin::{fk, Model};
use linklab_package::{read, unzip, File};

fn zip_bytes() -> Vec<u8> {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../tests/fixtures/urdf-meshes/so100.zip"
    );
    std::fs::read(path).expect("the so100.zip fixture")
}

/// The triangle count a binary STL's header gives: an independent reading of the file.
fn header_triangles(bytes: &[u8]) -> usize {
    u32::from_le_bytes(bytes[80..84].try_into().unwrap()) as usize
}

#[test]
fn the_zip_gives_the_arm_and_every_mesh_its_visuals_name() {
    let files = unzip(&zip_bytes()).unwrap();
    assert_eq!(files.len(), 14);
    let package = read(vec![("so100.zip".into(), zip_bytes())], None).unwrap();
    assert_eq!(package.urdf, "so100.urdf");
    assert!(package.missing.is_empty(), "{:?}", package.missing);
    let robot = &package.imported.robot;
    // The longest chain runs to the moving jaw: 6 joints.
    assert_eq!(robot.links.len(), 6);
    assert_eq!(robot.links[5].name, "gripper");
    assert_eq!(robot.visuals.len(), 13);
    assert_eq!(package.meshes.len(), 13);
    for (name, mesh) in &package.meshes {
        let file = files
            .iter()
            .find(|(p, _)| p == name)
            .unwrap_or_else(|| panic!("{name} is a file of the zip"));
        assert_eq!(mesh.triangles(), header_triangles(&file.1), "{name}");
    }
    // Placed at home, the meshes (in m: the file's coordinates are metres) lie within the
    // arm's reach of the base and span most of it.
    let model = Model::new(robot.clone()).unwrap();
    let (frames, _) = fk::all_frames(&model, &robot.q_home());
    let reach = model.reach_bound_m(true);
    let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
    for v in &robot.visuals {
        let Geometry::Mesh { mesh, scale } = &v.geometry else {
            panic!("SO-100's visuals are meshes");
        };
        let m = &package.meshes.iter().find(|(n, _)| n == mesh).unwrap().1;
        let t = model.t_world_link(v.frame, &frames[v.frame])
            * linklab_kin::pose::pose_from_xyz_rpy(v.xyz, v.rpy);
        for p in m.vertices.chunks_exact(linklab_package::stl::VERTEX_FLOATS) {
            let local = nalgebra::Point3::new(
                p[0] as f64 * scale[0],
                p[1] as f64 * scale[1],
                p[2] as f64 * scale[2],
            );
            let w = t * local;
            for k in 0..3 {
                lo[k] = lo[k].min(w[k]);
                hi[k] = hi[k].max(w[k]);
            }
        }
    }
    let extent = (0..3).map(|k| hi[k] - lo[k]).fold(0.0, f64::max);
    assert!(
        extent > 0.5 * reach && extent < 2.5 * reach,
        "the meshes span {extent} m; the reach is {reach} m"
    );
}

#[test]
fn a_folder_reads_the_same_and_a_missing_mesh_is_named() {
    let mut folder: Vec<File> = unzip(&zip_bytes())
        .unwrap()
        .into_iter()
        .map(|(p, b)| (format!("SO100/{p}"), b))
        .collect();
    let whole = read(folder.clone(), None).unwrap();
    assert_eq!(
        (whole.urdf.as_str(), whole.meshes.len()),
        ("SO100/so100.urdf", 13)
    );
    folder.retain(|(p, _)| !p.ends_with("Upper_Arm.stl"));
    let part = read(folder, None).unwrap();
    assert_eq!(part.meshes.len(), 12);
    assert_eq!(
        part.missing,
        ["assets/Upper_Arm.stl (link 2) is not among the files"]
    );
}

#[test]
fn packages_that_cannot_be_read_say_why() {
    let files = unzip(&zip_bytes()).unwrap();
    let urdf = files
        .iter()
        .find(|(p, _)| p == "so100.urdf")
        .unwrap()
        .clone();
    let two = vec![urdf.clone(), ("copy.urdf".into(), urdf.1.clone())];
    let err = read(two, None).err().unwrap();
    assert!(
        err.contains("2 URDF files side by side (so100.urdf, copy.urdf)"),
        "{err}"
    );
    // The nearer the top wins.
    let nested = vec![urdf.clone(), ("old/so100.urdf".into(), urdf.1.clone())];
    assert_eq!(read(nested, None).unwrap().urdf, "so100.urdf");
    let xacro = vec![("robot.urdf.xacro".into(), b"<robot/>".to_vec())];
    assert!(read(xacro, None).err().unwrap().contains("expand it first"));
    let broken = vec![("arm.zip".into(), b"PK\x03\x04 not really".to_vec())];
    assert!(read(broken, None)
        .err()
        .unwrap()
        .starts_with("arm.zip: not a readable .zip"));
    // A mesh in a format LinkLab does not draw, and one that is not an STL inside; the chain
    // ended at the fixed jaw's link: its moving jaw is held still, still drawn.
    let text = String::from_utf8(urdf.1.clone())
        .unwrap()
        .replace("assets/Base.stl", "assets/Base.dae");
    let mut files = files.clone();
    files.push(("assets/Base.dae".into(), b"<COLLADA/>".to_vec()));
    files.retain(|(p, _)| p != "so100.urdf");
    files.push(("so100.urdf".into(), text.into_bytes()));
    let junk = files
        .iter()
        .position(|(p, _)| p.ends_with("Lower_Arm.stl"))
        .unwrap();
    files[junk].1 = b"garbage".to_vec();
    let p = read(files, Some("gripper")).unwrap();
    assert_eq!(
        (p.imported.robot.links.len(), p.imported.robot.visuals.len()),
        (5, 13)
    );
    assert!(p.missing.iter().any(|m| m == "assets/Base.dae (the base) is not an STL file; LinkLab draws STL meshes"), "{:?}", p.missing);
    assert!(
        p.missing
            .iter()
            .any(|m| m.starts_with("assets/Lower_Arm.stl (link 3): not a readable STL")),
        "{:?}",
        p.missing
    );
}
