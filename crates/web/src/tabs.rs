//! The work area beside the 3D view: its tabs (their names, their keys in the address
//! `?tab=trajectory`, the keyboard that moves between them) and the split between the view and
//! the work area (its range, its keys, how it is remembered).

/// A tab of the work area.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Tab {
    /// The link table and the link properties.
    #[default]
    Design,
    /// Sliders, jog, matrices, inverse kinematics and moves.
    Joints,
    Trajectory,
    /// The program and the objects it handles.
    Program,
    Simulation,
    Workspace,
    /// Designs, import and export, the share link.
    Files,
}

impl Tab {
    /// Every tab, in order (Alt+1 … Alt+7).
    pub const ALL: [Tab; 7] = [
        Tab::Design,
        Tab::Joints,
        Tab::Trajectory,
        Tab::Program,
        Tab::Simulation,
        Tab::Workspace,
        Tab::Files,
    ];

    /// Its name on the screen.
    pub fn label(self) -> &'static str {
        match self {
            Tab::Design => "Design",
            Tab::Joints => "Joints",
            Tab::Trajectory => "Trajectory",
            Tab::Program => "Program",
            Tab::Simulation => "Simulation",
            Tab::Workspace => "Workspace",
            Tab::Files => "Files",
        }
    }

    /// Its key in the address (`tab=trajectory`) and in element ids.
    pub fn key(self) -> &'static str {
        match self {
            Tab::Design => "design",
            Tab::Joints => "joints",
            Tab::Trajectory => "trajectory",
            Tab::Program => "program",
            Tab::Simulation => "simulation",
            Tab::Workspace => "workspace",
            Tab::Files => "files",
        }
    }

    fn index(self) -> usize {
        Tab::ALL.iter().position(|t| *t == self).unwrap_or(0)
    }

    /// The tab a `tab=` pair of a query or fragment (`k=v` pairs joined by `&`) names, the
    /// query's first; `None` when neither names one.
    pub fn from_params(query: &str, fragment: &str) -> Option<Tab> {
        [query, fragment].iter().find_map(|params| {
            params
                .split('&')
                .filter_map(|kv| kv.strip_prefix("tab="))
                .find_map(|key| Tab::ALL.into_iter().find(|t| t.key() == key))
        })
    }

    /// The tab a key pressed on the tab list goes to (WAI-ARIA tabs: arrows wrap, Home, End).
    pub fn after_key(self, key: &str) -> Option<Tab> {
        let n = Tab::ALL.len();
        let i = self.index();
        Some(match key {
            "ArrowRight" | "ArrowDown" => Tab::ALL[(i + 1) % n],
            "ArrowLeft" | "ArrowUp" => Tab::ALL[(i + n - 1) % n],
            "Home" => Tab::ALL[0],
            "End" => Tab::ALL[n - 1],
            _ => return None,
        })
    }

    /// The tab of Alt+`digit` ("1" … "7").
    pub fn of_digit(digit: &str) -> Option<Tab> {
        let d: usize = digit.parse().ok()?;
        Tab::ALL.get(d.checked_sub(1)?).copied()
    }
}

/// `query` (without `?`) with its `tab=` pair set to `tab` (others kept, in order).
pub fn query_with_tab(query: &str, tab: Tab) -> String {
    let mut pairs: Vec<String> = query
        .split('&')
        .filter(|kv| !kv.is_empty() && !kv.starts_with("tab="))
        .map(str::to_string)
        .collect();
    pairs.push(format!("tab={}", tab.key()));
    pairs.join("&")
}

/// The share of the window's width (or, in a narrow window, its height) the 3D view takes: at
/// least [`SPLIT_MIN`] (so that the view keeps 40 % of the window), at most [`SPLIT_MAX`].
pub const SPLIT_MIN: f64 = 0.48;
pub const SPLIT_MAX: f64 = 0.8;
/// The split a first visit opens with.
pub const SPLIT_DEFAULT: f64 = 0.52;
/// How far an arrow key moves the split.
const SPLIT_STEP: f64 = 0.02;

/// `share` kept within the split's range (the default for a non-number).
pub fn clamp_split(share: f64) -> f64 {
    if share.is_finite() {
        share.clamp(SPLIT_MIN, SPLIT_MAX)
    } else {
        SPLIT_DEFAULT
    }
}

/// The split after a key pressed on the splitter (arrows move it, Home / End to its ends); in
/// a narrow window the view is above, so Up / Down move it.
pub fn split_after_key(share: f64, key: &str) -> Option<f64> {
    Some(clamp_split(match key {
        "ArrowRight" | "ArrowDown" => share + SPLIT_STEP,
        "ArrowLeft" | "ArrowUp" => share - SPLIT_STEP,
        "Home" => SPLIT_MIN,
        "End" => SPLIT_MAX,
        _ => return None,
    }))
}

/// The split as remembered (a number in localStorage), clamped; the default when none is.
pub fn split_from_storage(stored: Option<&str>) -> f64 {
    stored
        .and_then(|s| s.trim().parse::<f64>().ok())
        .map_or(SPLIT_DEFAULT, clamp_split)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tabs_by_address_digit_and_key() {
        assert_eq!(
            Tab::from_params("backend=gl&tab=simulation", ""),
            Some(Tab::Simulation)
        );
        assert_eq!(Tab::from_params("", "d=1.abc&tab=files"), Some(Tab::Files));
        assert_eq!(
            Tab::from_params("tab=nope", "tab=joints"),
            Some(Tab::Joints)
        );
        assert_eq!(Tab::from_params("tab=", ""), None);
        assert_eq!(Tab::of_digit("1"), Some(Tab::Design));
        assert_eq!(Tab::of_digit("7"), Some(Tab::Files));
        assert_eq!(Tab::of_digit("0"), None);
        assert_eq!(Tab::of_digit("8"), None);
        assert_eq!(Tab::Design.after_key("ArrowLeft"), Some(Tab::Files));
        assert_eq!(Tab::Files.after_key("ArrowRight"), Some(Tab::Design));
        assert_eq!(Tab::Program.after_key("Home"), Some(Tab::Design));
        assert_eq!(Tab::Program.after_key("End"), Some(Tab::Files));
        assert_eq!(Tab::Program.after_key("a"), None);
        let labels: Vec<&str> = Tab::ALL.iter().map(|t| t.label()).collect();
        assert_eq!(
            labels,
            [
                "Design",
                "Joints",
                "Trajectory",
                "Program",
                "Simulation",
                "Workspace",
                "Files"
            ]
        );
        for t in Tab::ALL {
            assert_eq!(Tab::from_params(&query_with_tab("", t), ""), Some(t));
            assert_eq!(t.key(), t.label().to_ascii_lowercase());
        }
    }

    #[test]
    fn the_tab_pair_replaces_its_old_value_and_keeps_the_rest() {
        assert_eq!(
            query_with_tab("backend=gl&tab=design", Tab::Workspace),
            "backend=gl&tab=workspace"
        );
        assert_eq!(query_with_tab("", Tab::Files), "tab=files");
    }

    #[test]
    fn the_split_stays_in_its_range() {
        assert_eq!(split_from_storage(None), SPLIT_DEFAULT);
        assert_eq!(split_from_storage(Some("0.7")), 0.7);
        assert_eq!(split_from_storage(Some("0.1")), SPLIT_MIN);
        assert_eq!(split_from_storage(Some("NaN")), SPLIT_DEFAULT);
        assert_eq!(split_from_storage(Some("junk")), SPLIT_DEFAULT);
        assert_eq!(split_after_key(0.5, "ArrowRight"), Some(0.52));
        assert_eq!(split_after_key(0.5, "ArrowLeft"), Some(SPLIT_MIN));
        assert_eq!(split_after_key(SPLIT_MIN, "ArrowLeft"), Some(SPLIT_MIN));
        assert_eq!(split_after_key(0.5, "End"), Some(SPLIT_MAX));
        assert_eq!(split_after_key(0.5, "x"), None);
    }
}
