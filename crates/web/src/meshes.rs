//! The meshes of an arm imported from a URDF with its mesh files, as the viewport draws them:
//! each under the `filename` its visuals name it by, with its bounds and vertices
//! ([`linklab_render::MESH_VERTEX_FLOATS`] numbers a vertex).

use linklab_kin::robot::{Geometry, Robot};
use linklab_kin::scene::LoadedMesh;

/// One mesh.
#[derive(Clone, Debug, PartialEq)]
pub struct Mesh {
    /// The `filename` the design's visuals name it by.
    pub name: String,
    /// Its bounds in its own coordinates.
    pub lo: [f32; 3],
    pub hi: [f32; 3],
    pub vertices: Vec<f32>,
}

/// The meshes loaded for the design; a mesh's id for the renderer is its index.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Meshes(pub Vec<Mesh>);

impl Meshes {
    /// The mesh the visuals call `name`, as the scene takes it.
    pub fn loaded(&self, name: &str) -> Option<LoadedMesh> {
        let id = self.0.iter().position(|m| m.name == name)?;
        let m = &self.0[id];
        Some(LoadedMesh {
            id: id as u32,
            lo: m.lo,
            hi: m.hi,
        })
    }

    /// Whether they serve `robot`: some of its visuals name one of them.
    pub fn serve(&self, robot: &Robot) -> bool {
        robot.visuals.iter().any(|v| match &v.geometry {
            Geometry::Mesh { mesh, .. } => self.0.iter().any(|m| &m.name == mesh),
            Geometry::Solid(_) => false,
        })
    }

    /// Bytes their vertices take.
    pub fn bytes(&self) -> usize {
        self.0.iter().map(|m| 4 * m.vertices.len()).sum()
    }

    /// Triangles in all.
    pub fn triangles(&self) -> usize {
        self.0.iter().map(|m| m.vertices.len()).sum::<usize>()
            / (3 * linklab_render::MESH_VERTEX_FLOATS)
    }
}

/// What the app says of an arm's visuals after an import: how many meshes it draws, which it
/// could not have (their frames drawn as LinkLab's solids), and that a share link carries
/// neither visuals nor meshes.
pub fn import_notice(robot: &Robot, meshes: &Meshes, missing: &[String]) -> String {
    let wanted = robot
        .visuals
        .iter()
        .filter(|v| matches!(v.geometry, Geometry::Mesh { .. }))
        .count();
    let mut out = String::new();
    if wanted > 0 {
        out.push_str(&format!(
            "Drawn with {} of its meshes ({} triangles).",
            meshes.0.len(),
            meshes.triangles()
        ));
    }
    if !missing.is_empty() {
        let (count, whose) = match missing.len() {
            1 => ("One mesh is".to_string(), "its link is"),
            n => (format!("{n} meshes are"), "their links are"),
        };
        out.push_str(&format!(
            " {count} not drawn ({whose} shown as LinkLab's solids): {}.",
            missing.join("; ")
        ));
    }
    if !robot.visuals.is_empty() {
        out.push_str(SHARE_LINK_LEAVES_OUT);
    }
    out.trim_start().to_string()
}

/// Said wherever a share link is made of an arm with visuals.
pub const SHARE_LINK_LEAVES_OUT: &str =
    " A share link carries the arm, not its visuals or meshes: it opens as LinkLab's solids.";

#[cfg(test)]
mod tests {
    use super::*;
    use linklab_kin::robot::{Shape, Visual};

    fn visual(geometry: Geometry) -> Visual {
        Visual {
            frame: 1,
            geometry,
            xyz: [0.0; 3],
            rpy: [0.0; 3],
            color: None,
        }
    }

    #[test]
    fn meshes_are_found_by_the_name_the_visuals_give() {
        let mut robot = linklab_kin::presets::robot("puma560").unwrap();
        let meshes = Meshes(vec![Mesh {
            name: "package://arm/a.stl".into(),
            lo: [0.0; 3],
            hi: [1.0; 3],
            vertices: vec![0.0; 18 * 2],
        }]);
        assert!(!meshes.serve(&robot));
        robot
            .visuals
            .push(visual(Geometry::Solid(Shape::Sphere { radius: 0.1 })));
        robot.visuals.push(visual(Geometry::Mesh {
            mesh: "package://arm/a.stl".into(),
            scale: [1.0; 3],
        }));
        assert!(meshes.serve(&robot));
        assert_eq!(meshes.loaded("package://arm/a.stl").map(|m| m.id), Some(0));
        assert_eq!(meshes.loaded("b.stl"), None);
        assert_eq!((meshes.triangles(), meshes.bytes()), (2, 144));
        let notice = import_notice(
            &robot,
            &meshes,
            &["b.stl (link 2) is not among the files".into()],
        );
        assert!(
            notice.starts_with("Drawn with 1 of its meshes (2 triangles). One mesh is not drawn (its link is shown as LinkLab's solids): b.stl (link 2) is not among the files."),
            "{notice}"
        );
        assert!(
            notice.ends_with("it opens as LinkLab's solids."),
            "{notice}"
        );
        robot.visuals.clear();
        assert_eq!(import_notice(&robot, &Meshes::default(), &[]), "");
    }
}
