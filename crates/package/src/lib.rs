//! A URDF imported together with its meshes: the files of a folder, or a `.zip`, become the arm
//! ([`linklab_kin::urdf::import`]) and its STL meshes ready to draw ([`stl::TriMesh`]), each
//! named by the `filename` its visuals give, with every mesh that could not be had named and
//! why (its frame is then drawn as LinkLab's own solids).
//!
//! Used by the app's compute worker ("Import URDF" with a folder or a `.zip`) and by the
//! renderer's tests.

pub mod resolve;
pub mod stl;

use std::io::Read;

use linklab_kin::robot::Geometry;
use linklab_kin::urdf::Imported;

pub use stl::TriMesh;

/// The most bytes a package may unpack to (a zip bomb is refused, not unpacked).
pub const MAX_PACKAGE_BYTES: u64 = 512 << 20;

/// One file of a package: its path within the package (`/`-separated) and its bytes.
pub type File = (String, Vec<u8>);

/// What a package holds for LinkLab.
pub struct Package {
    /// The URDF's path within the package.
    pub urdf: String,
    pub imported: Imported,
    /// The meshes found, each under the `filename` the visuals name it by.
    pub meshes: Vec<(String, TriMesh)>,
    /// One sentence per mesh not drawn: not in the files, not STL, or not readable.
    pub missing: Vec<String>,
}

/// The files of a `.zip` (folders left out).
pub fn unzip(bytes: &[u8]) -> Result<Vec<File>, String> {
    let mut archive = zip::ZipArchive::new(std::io::Cursor::new(bytes))
        .map_err(|e| format!("not a readable .zip: {e}"))?;
    let mut out = Vec::with_capacity(archive.len());
    let mut total = 0u64;
    for i in 0..archive.len() {
        let mut entry = archive
            .by_index(i)
            .map_err(|e| format!("entry {} of the .zip: {e}", i + 1))?;
        if entry.is_dir() {
            continue;
        }
        let name = entry
            .name()
            .map_err(|e| format!("entry {} of the .zip: {e}", i + 1))?
            .to_string();
        let mut data = Vec::new();
        // Read at most what is left of the budget, plus one byte to see it overflow.
        let room = MAX_PACKAGE_BYTES - total;
        (&mut entry)
            .take(room + 1)
            .read_to_end(&mut data)
            .map_err(|e| format!("{name} in the .zip: {e}"))?;
        total += data.len() as u64;
        if total > MAX_PACKAGE_BYTES {
            return Err(format!(
                "the .zip unpacks to more than {} MB",
                MAX_PACKAGE_BYTES >> 20
            ));
        }
        out.push((name, data));
    }
    Ok(out)
}

/// Whether `path` names a URDF file.
fn is_urdf(path: &str) -> bool {
    let lower = path.to_ascii_lowercase();
    lower.ends_with(".urdf")
}

/// The URDF of a package: its one `.urdf` file, or the one nearest the top when several are.
fn find_urdf(files: &[File]) -> Result<usize, String> {
    let depth = |i: usize| resolve::components(&files[i].0).len();
    let urdfs: Vec<usize> = (0..files.len()).filter(|&i| is_urdf(&files[i].0)).collect();
    let Some(&top) = urdfs.iter().min_by_key(|&&i| depth(i)) else {
        let xacro = files
            .iter()
            .any(|(p, _)| p.to_ascii_lowercase().ends_with(".xacro"));
        return Err(if xacro {
            "no .urdf file among the files, only .xacro: expand it first (`xacro robot.urdf.xacro > robot.urdf`)".into()
        } else {
            "no .urdf file among the files".into()
        });
    };
    let tied: Vec<&str> = urdfs
        .iter()
        .filter(|&&i| depth(i) == depth(top))
        .map(|&i| files[i].0.as_str())
        .collect();
    if tied.len() > 1 {
        return Err(format!(
            "{} URDF files side by side ({}): give only the one to import",
            tied.len(),
            tied.join(", ")
        ));
    }
    Ok(top)
}

/// Reads a package: `files` (a folder's, or a single `.zip` that is unpacked first), its URDF's
/// chain ending at link `tip` (else the longest), and every STL mesh its visuals name.
pub fn read(mut files: Vec<File>, tip: Option<&str>) -> Result<Package, String> {
    if let [(name, bytes)] = files.as_slice() {
        if name.to_ascii_lowercase().ends_with(".zip") {
            files = unzip(bytes).map_err(|e| format!("{name}: {e}"))?;
        }
    }
    let u = find_urdf(&files)?;
    let urdf = files[u].0.clone();
    let text = std::str::from_utf8(&files[u].1).map_err(|_| format!("{urdf} is not UTF-8 text"))?;
    let imported = linklab_kin::urdf::import(text, tip).map_err(|e| format!("{urdf}: {e}"))?;
    let paths: Vec<String> = files.iter().map(|(p, _)| p.clone()).collect();
    let mut meshes: Vec<(String, TriMesh)> = Vec::new();
    let mut missing = Vec::new();
    let mut seen: Vec<&str> = Vec::new();
    for v in &imported.robot.visuals {
        let Geometry::Mesh { mesh: name, .. } = &v.geometry else {
            continue;
        };
        if seen.contains(&name.as_str()) {
            continue;
        }
        seen.push(name);
        let on = match v.frame {
            0 => "the base".to_string(),
            k => format!("link {k}"),
        };
        let Some(i) = resolve::resolve(&urdf, name, &paths) else {
            missing.push(format!("{name} ({on}) is not among the files"));
            continue;
        };
        if !files[i].0.to_ascii_lowercase().ends_with(".stl") {
            missing.push(format!(
                "{name} ({on}) is not an STL file; LinkLab draws STL meshes"
            ));
            continue;
        }
        match TriMesh::from_stl(&files[i].1) {
            Ok(m) => meshes.push((name.clone(), m)),
            Err(e) => missing.push(format!("{name} ({on}): {e}")),
        }
    }
    Ok(Package {
        urdf,
        imported,
        meshes,
        missing,
    })
}
