//! The panels' buttons, one enum per toolbar, each action with the `data-action` key its button
//! carries: a handler matches on the enum (every action handled), and a key the markup and the
//! enum disagree on is a test failure here, not a click silently ignored.

/// Defines an action enum with its `data-action` keys: `ALL`, `key` and `parse`.
macro_rules! actions {
    ($(
        $(#[$meta:meta])*
        pub enum $name:ident {
            $($(#[$variant_meta:meta])* $variant:ident = $key:literal),+ $(,)?
        }
    )+) => {$(
        $(#[$meta])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq)]
        pub enum $name {
            $($(#[$variant_meta])* $variant,)+
        }

        impl $name {
            /// Every action, in toolbar order.
            pub const ALL: &'static [Self] = &[$(Self::$variant),+];

            /// The key its button carries in `data-action`.
            pub fn key(self) -> &'static str {
                match self {
                    $(Self::$variant => $key,)+
                }
            }

            /// The action whose key is `key`; None for an unknown key.
            pub fn parse(key: &str) -> Option<Self> {
                match key {
                    $($key => Some(Self::$variant),)+
                    _ => None,
                }
            }
        }
    )+};
}

actions! {
    /// The link table's row actions, on the selected link.
    pub enum LinkAction {
        Add = "add",
        Before = "before",
        After = "after",
        Duplicate = "duplicate",
        Up = "up",
        Down = "down",
        Delete = "delete",
    }

    /// The way-point table's actions, on the selected way-point.
    pub enum WaypointAction {
        Add = "add",
        Delete = "delete",
        Up = "up",
        Down = "down",
        /// "Import CSV": opens the file picker.
        Csv = "csv",
    }

    /// The objects panel's actions; `Delete` is a row's (with its `data-object`).
    pub enum ObjectAction {
        AddBox = "box",
        AddCylinder = "cylinder",
        AddSphere = "sphere",
        Grip = "grip",
        Release = "release",
        Delete = "delete",
    }

    /// The designs panel's file buttons.
    pub enum FileAction {
        Save = "save",
        ExportJson = "json",
        ExportPython = "py",
        ExportUrdf = "urdf",
        ImportJson = "import",
        /// A URDF alone, or with its meshes (several files, or a `.zip`).
        ImportUrdf = "import-urdf",
        ImportUrdfFolder = "import-urdf-folder",
        ConvertToDh = "to-dh",
        CopyLink = "link",
    }

    /// A saved design's buttons (with its `data-entry`).
    pub enum DesignAction {
        Open = "open",
        Rename = "rename",
        Delete = "delete",
    }

    /// The simulation panel's buttons.
    pub enum SimulationAction {
        Simulate = "simulate",
        Cancel = "cancel",
        Export = "export",
    }

    /// The workspace controls' buttons.
    pub enum WorkspaceAction {
        Sample = "workspace",
        Clear = "clear_workspace",
        Cancel = "cancel",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every `data-action` key written as a literal in `source`'s code (its tests left out):
    /// `data-action="KEY"` in markup and raw strings, `data-action=\"KEY\"` in escaped ones.
    fn keys_in(source: &str) -> Vec<&str> {
        const ATTR: &str = "data-action=";
        let code = source.split("#[cfg(test)]").next().unwrap_or(source);
        code.match_indices(ATTR)
            .filter_map(|(at, _)| {
                let rest = &code[at + ATTR.len()..];
                let rest = rest.strip_prefix('\\').unwrap_or(rest);
                let rest = rest.strip_prefix('"')?;
                let end = rest.find(['"', '\\'])?;
                Some(&rest[..end])
            })
            .collect()
    }

    /// Every key in `files` (name, source) parses with `parse`, and every action of `all` has
    /// its key in one of them.
    fn check<A: Copy + std::fmt::Debug>(
        files: &[(&str, &str)],
        parse: fn(&str) -> Option<A>,
        all: &[A],
        key: fn(A) -> &'static str,
    ) {
        let mut found = Vec::new();
        for (name, source) in files {
            for k in keys_in(source) {
                assert!(
                    parse(k).is_some(),
                    "{name}: data-action=\"{k}\" is no action"
                );
                found.push(k);
            }
        }
        let names: Vec<&str> = files.iter().map(|(name, _)| *name).collect();
        for &a in all {
            let k = key(a);
            assert!(
                found.contains(&k),
                "{a:?} (\"{k}\") has no button in {names:?}"
            );
        }
    }

    #[test]
    fn the_scanner_reads_both_quotings() {
        let source = concat!(
            r#"<button data-action="add">"#,
            "format!(\"<b data-action=\\\"import-urdf\\\" data-entry={k}>\")",
            r#"target_with(&ev, "data-action")"#,
            "data-action=LinkAction::Add.key()",
        );
        assert_eq!(keys_in(source), ["add", "import-urdf"]);
        assert_eq!(
            keys_in("data-action=\"x\"\n#[cfg(test)]\ndata-action=\"y\""),
            ["x"]
        );
    }

    #[test]
    fn every_key_parses_back_and_unknown_ones_do_not() {
        fn round_trip<A: Copy + PartialEq + std::fmt::Debug>(
            all: &[A],
            parse: fn(&str) -> Option<A>,
            key: fn(A) -> &'static str,
        ) {
            for &a in all {
                assert_eq!(parse(key(a)), Some(a));
            }
            let mut keys: Vec<&str> = all.iter().map(|&a| key(a)).collect();
            keys.sort_unstable();
            keys.dedup();
            assert_eq!(keys.len(), all.len(), "two actions share a key");
            assert_eq!(parse(""), None);
            assert_eq!(parse("no-such-action"), None);
        }
        round_trip(LinkAction::ALL, LinkAction::parse, LinkAction::key);
        round_trip(
            WaypointAction::ALL,
            WaypointAction::parse,
            WaypointAction::key,
        );
        round_trip(ObjectAction::ALL, ObjectAction::parse, ObjectAction::key);
        round_trip(FileAction::ALL, FileAction::parse, FileAction::key);
        round_trip(DesignAction::ALL, DesignAction::parse, DesignAction::key);
        round_trip(
            SimulationAction::ALL,
            SimulationAction::parse,
            SimulationAction::key,
        );
        round_trip(
            WorkspaceAction::ALL,
            WorkspaceAction::parse,
            WorkspaceAction::key,
        );
        assert_eq!(LinkAction::parse("before"), Some(LinkAction::Before));
        assert_eq!(FileAction::ImportUrdfFolder.key(), "import-urdf-folder");
    }

    #[test]
    fn the_markup_and_the_enums_agree() {
        check(
            &[(
                "components/link_table.rs",
                include_str!("components/link_table.rs"),
            )],
            LinkAction::parse,
            LinkAction::ALL,
            LinkAction::key,
        );
        check(
            &[(
                "components/trajectory.rs",
                include_str!("components/trajectory.rs"),
            )],
            WaypointAction::parse,
            WaypointAction::ALL,
            WaypointAction::key,
        );
        check(
            &[
                (
                    "components/objects.rs",
                    include_str!("components/objects.rs"),
                ),
                ("markup/objects.rs", include_str!("markup/objects.rs")),
            ],
            ObjectAction::parse,
            ObjectAction::ALL,
            ObjectAction::key,
        );
        check(
            &[(
                "components/library.rs",
                include_str!("components/library.rs"),
            )],
            FileAction::parse,
            FileAction::ALL,
            FileAction::key,
        );
        check(
            &[("markup/library.rs", include_str!("markup/library.rs"))],
            DesignAction::parse,
            DesignAction::ALL,
            DesignAction::key,
        );
        check(
            &[(
                "components/simulation.rs",
                include_str!("components/simulation.rs"),
            )],
            SimulationAction::parse,
            SimulationAction::ALL,
            SimulationAction::key,
        );
        check(
            &[(
                "components/workspace.rs",
                include_str!("components/workspace.rs"),
            )],
            WorkspaceAction::parse,
            WorkspaceAction::ALL,
            WorkspaceAction::key,
        );
    }

    #[test]
    fn the_other_templates_carry_no_actions() {
        for (name, source) in [
            ("markup/link_table.rs", include_str!("markup/link_table.rs")),
            ("markup/matrices.rs", include_str!("markup/matrices.rs")),
            ("markup/properties.rs", include_str!("markup/properties.rs")),
            ("markup/time_plot.rs", include_str!("markup/time_plot.rs")),
            ("markup/trajectory.rs", include_str!("markup/trajectory.rs")),
        ] {
            assert_eq!(keys_in(source), Vec::<&str>::new(), "{name}");
        }
    }
}
