//! Which file of a package a URDF's mesh `filename` names: `package://<pkg>/<path>`,
//! `file://<absolute path>` or a path relative to the URDF file.
//!
//! A file matches by its trailing path components: the most matching components win (so
//! `meshes/visual/base.stl` beats `meshes/collision/base.stl` for a visual), the shorter path
//! on a tie, then the first. A `package://` name needs its whole `<path>` to match (the package's own folder may
//! be named otherwise, or be the zip's root); a relative or absolute one at least the file name.
//! Case is ignored only when nothing matches with it (files zipped on Windows).

/// A path's components, `\` read as `/`, with `.` and empty parts dropped and `..` applied.
pub fn components(path: &str) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    for part in path.split(['/', '\\']) {
        match part {
            "" | "." => {}
            ".." => {
                out.pop();
            }
            p => out.push(p.to_string()),
        }
    }
    out
}

/// The index in `files` (paths within the package) of the file that mesh `filename` of the URDF
/// at `urdf_path` names, or `None`.
pub fn resolve(urdf_path: &str, filename: &str, files: &[String]) -> Option<usize> {
    let (wanted, least) = if let Some(rest) = filename.strip_prefix("package://") {
        let parts = components(rest);
        let least = parts.len().saturating_sub(1).max(1);
        (parts, least)
    } else if let Some(rest) = filename.strip_prefix("file://") {
        (components(rest), 1)
    } else {
        let mut dir = components(urdf_path);
        dir.pop();
        dir.extend(components(filename));
        (components(&dir.join("/")), 1)
    };
    if wanted.is_empty() {
        return None;
    }
    best_match(&wanted, least, files, |a, b| a == b)
        .or_else(|| best_match(&wanted, least, files, |a, b| a.eq_ignore_ascii_case(b)))
}

/// The file sharing the most trailing components with `wanted` (at least `least`), the
/// shortest on a tie, then the first.
fn best_match(
    wanted: &[String],
    least: usize,
    files: &[String],
    same: impl Fn(&str, &str) -> bool,
) -> Option<usize> {
    files
        .iter()
        .enumerate()
        .filter_map(|(i, f)| {
            let parts = components(f);
            let shared = parts
                .iter()
                .rev()
                .zip(wanted.iter().rev())
                .take_while(|(a, b)| same(a, b))
                .count();
            let key = (shared, std::cmp::Reverse(parts.len()), std::cmp::Reverse(i));
            (shared >= least).then_some(key)
        })
        .max()
        .map(|(_, _, std::cmp::Reverse(i))| i)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn files(list: &[&str]) -> Vec<String> {
        list.iter().map(|s| s.to_string()).collect()
    }

    #[test]
    fn relative_names_resolve_against_the_urdfs_folder() {
        let f = files(&[
            "so100/so100.urdf",
            "so100/assets/Base.stl",
            "other/assets/Base.stl",
        ]);
        assert_eq!(resolve("so100/so100.urdf", "assets/Base.stl", &f), Some(1));
        assert_eq!(
            resolve("so100/urdf/x.urdf", "../assets/Base.stl", &f),
            Some(1)
        );
        assert_eq!(
            resolve("so100/so100.urdf", "./assets//Base.stl", &f),
            Some(1)
        );
        assert_eq!(
            resolve("so100.urdf", "assets\\Base.stl", &f),
            Some(1),
            "the first on a tie"
        );
        assert_eq!(resolve("so100/so100.urdf", "assets/Missing.stl", &f), None);
        assert_eq!(resolve("so100/so100.urdf", "ASSETS/base.STL", &f), Some(1));
    }

    #[test]
    fn package_names_match_the_package_folder_or_the_root() {
        let f = files(&[
            "ur_description/urdf/ur5.urdf",
            "ur_description/meshes/ur5/visual/base.stl",
            "ur_description/meshes/ur5/collision/base.stl",
        ]);
        let urdf = "ur_description/urdf/ur5.urdf";
        assert_eq!(
            resolve(
                urdf,
                "package://ur_description/meshes/ur5/visual/base.stl",
                &f
            ),
            Some(1)
        );
        // The package's folder named otherwise (a zip of its contents).
        let g = files(&["urdf/ur5.urdf", "meshes/ur5/visual/base.stl"]);
        assert_eq!(
            resolve(
                "urdf/ur5.urdf",
                "package://ur_description/meshes/ur5/visual/base.stl",
                &g
            ),
            Some(1)
        );
        // The file name alone is not enough for a package name.
        let h = files(&["ur5.urdf", "base.stl"]);
        assert_eq!(
            resolve(
                "ur5.urdf",
                "package://ur_description/meshes/ur5/visual/base.stl",
                &h
            ),
            None
        );
        assert_eq!(
            resolve(
                urdf,
                "file:///home/me/ws/ur_description/meshes/ur5/visual/base.stl",
                &f
            ),
            Some(1)
        );
        assert_eq!(resolve(urdf, "package://", &f), None);
    }
}
