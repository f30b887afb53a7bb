//! The built-in robots, stored as design files (`crates/kin/presets/*.json`, written by
//! `scripts/gen_presets.py`) and parsed with the same codec as user files.

use crate::codec::parse_robot;
use crate::robot::Robot;

/// A built-in robot: its key (as in `preset:KEY`), display name and design file.
#[derive(Clone, Copy, Debug)]
pub struct Preset {
    pub key: &'static str,
    pub label: &'static str,
    json: &'static str,
}

macro_rules! preset {
    ($key:literal, $label:literal) => {
        Preset {
            key: $key,
            label: $label,
            json: include_str!(concat!("../presets/", $key, ".json")),
        }
    };
}

/// Every preset, in menu order.
pub const PRESETS: &[Preset] = &[
    preset!("puma560", "Puma 560"),
    preset!("stanford", "Stanford arm"),
    preset!("ur5", "UR5"),
    preset!("irb140", "ABB IRB 140"),
    preset!("irb6000", "ABB IRB 6000"),
    preset!("panda", "Franka Panda"),
    preset!("scara", "SCARA (Cobra 600)"),
    preset!("planar3", "Planar 3R"),
    preset!("redundant7", "7-DOF redundant"),
];

impl Preset {
    /// The design. Presets are checked by the test suite, so parsing cannot fail.
    pub fn robot(&self) -> Robot {
        parse_robot(self.json).unwrap_or_else(|e| panic!("preset {} is invalid: {e}", self.key))
    }
}

/// The preset with this key.
pub fn find(key: &str) -> Option<&'static Preset> {
    PRESETS.iter().find(|p| p.key == key)
}

/// The preset's design, or `None` for an unknown key.
pub fn robot(key: &str) -> Option<Robot> {
    find(key).map(Preset::robot)
}

/// All preset keys, comma-separated (for error messages).
pub fn keys() -> String {
    PRESETS.iter().map(|p| p.key).collect::<Vec<_>>().join(", ")
}

/// Every preset and [`puma_variant_for_tests`] with an offset on joint 2: what the exporters'
/// and converters' tests check.
#[cfg(test)]
pub(crate) fn designs_for_tests() -> Vec<Robot> {
    let mut robots: Vec<Robot> = PRESETS.iter().map(Preset::robot).collect();
    let mut puma = puma_variant_for_tests();
    puma.links[1].offset = 0.3;
    robots.push(puma);
    robots
}

/// The Puma 560 read as modified DH, with a base and a tool transform: the design the
/// exporters' and converters' tests check besides the presets.
#[cfg(test)]
pub(crate) fn puma_variant_for_tests() -> Robot {
    let mut puma = robot("puma560").expect("a preset");
    puma.convention = crate::robot::Convention::Modified;
    puma.base = Some([
        [0.0, -1.0, 0.0, 0.1],
        [1.0, 0.0, 0.0, 0.2],
        [0.0, 0.0, 1.0, 0.3],
        [0.0, 0.0, 0.0, 1.0],
    ]);
    puma.tool = Some([
        [1.0, 0.0, 0.0, 0.0],
        [0.0, 0.0, -1.0, 0.05],
        [0.0, 1.0, 0.0, 0.1],
        [0.0, 0.0, 0.0, 1.0],
    ]);
    puma
}
