//! What a design change invalidates. Three counters, one per part of the design:
//! - the model: the arm's kinematics and dynamics (links' joints, DH or origin and axis, limits,
//!   home, inertial and friction values), base, tool, gravity, payload;
//! - the plan inputs besides the model: way-points, the program, the objects (but their colours);
//! - the appearance: names, colours, drawn radii, view settings, visuals.
//!
//! A planned trajectory, a program run or a simulation stays current while the model and the plan
//! inputs are unchanged, so a colour change keeps them (and the camera, which refits only on a
//! new arm).

use linklab_kin::robot::{SceneObject, TrajectorySpec, ViewSettings, Visual};
use linklab_kin::Robot;

/// Changes counted so far, by part.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Revisions {
    pub model: u64,
    pub plan: u64,
    pub appearance: u64,
}

/// Which parts one change touched.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Changed {
    pub model: bool,
    pub plan: bool,
    pub appearance: bool,
}

impl Changed {
    /// Whether what plans are computed from changed.
    pub fn plan_inputs(self) -> bool {
        self.model || self.plan
    }
}

impl Revisions {
    /// Counts the change from `before` to `after` in the parts it touched.
    pub fn count(&mut self, before: &Robot, after: &Robot) -> Changed {
        let changed = changed(before, after);
        self.model += u64::from(changed.model);
        self.plan += u64::from(changed.plan);
        self.appearance += u64::from(changed.appearance);
        changed
    }

    /// Grows with every change of any part.
    pub fn any(self) -> u64 {
        self.model + self.plan + self.appearance
    }

    /// Grows with every change of what plans are computed from (model or plan inputs).
    pub fn plan_inputs(self) -> u64 {
        self.model + self.plan
    }
}

/// Which parts differ between two designs.
pub fn changed(before: &Robot, after: &Robot) -> Changed {
    if before == after {
        return Changed::default();
    }
    Changed {
        model: model_part(before) != model_part(after),
        plan: plan_part(before) != plan_part(after),
        appearance: appearance_part(before) != appearance_part(after),
    }
}

/// The design without its appearance and plan inputs.
fn model_part(r: &Robot) -> Robot {
    let mut m = r.clone();
    m.name.clear();
    m.view = None;
    m.visuals.clear();
    m.trajectory = None;
    m.program = None;
    m.objects.clear();
    for l in &mut m.links {
        l.name.clear();
        l.color = None;
        l.radius = None;
    }
    m
}

/// The plan inputs besides the model: way-points, program, objects without their colours.
fn plan_part(r: &Robot) -> (Option<&TrajectorySpec>, Option<&str>, Vec<SceneObject>) {
    let objects = r
        .objects
        .iter()
        .map(|o| SceneObject {
            color: None,
            ..o.clone()
        })
        .collect();
    (r.trajectory.as_ref(), r.program.as_deref(), objects)
}

/// Link name, colour and drawn radius (m).
type LinkLook<'a> = (&'a str, Option<&'a str>, Option<f64>);

/// What a design looks like: its names, colours, drawn radii, view settings, visuals, object
/// colours.
#[derive(PartialEq)]
struct Appearance<'a> {
    name: &'a str,
    view: Option<&'a ViewSettings>,
    visuals: &'a [Visual],
    links: Vec<LinkLook<'a>>,
    object_colors: Vec<Option<&'a str>>,
}

fn appearance_part(r: &Robot) -> Appearance<'_> {
    Appearance {
        name: &r.name,
        view: r.view.as_ref(),
        visuals: &r.visuals,
        links: r
            .links
            .iter()
            .map(|l| (l.name.as_str(), l.color.as_deref(), l.radius))
            .collect(),
        object_colors: r.objects.iter().map(|o| o.color.as_deref()).collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use linklab_kin::presets;

    #[test]
    fn each_change_is_counted_in_the_part_it_touches() {
        let puma = presets::robot("puma560").unwrap();
        let mut r = Revisions::default();
        let mut recolour = puma.clone();
        recolour.links[2].color = Some("#112233".into());
        assert_eq!(
            r.count(&puma, &recolour),
            Changed {
                appearance: true,
                ..Changed::default()
            }
        );
        assert_eq!((r.plan_inputs(), r.any()), (0, 1));
        let mut longer = recolour.clone();
        longer.links[1].a += 0.01;
        assert!(r.count(&recolour, &longer).model);
        let mut program = longer.clone();
        program.program = Some("Home\n".into());
        let c = r.count(&longer, &program);
        assert!(c.plan && !c.model && !c.appearance);
        assert_eq!(r.count(&program, &program), Changed::default());
        assert_eq!(
            r,
            Revisions {
                model: 1,
                plan: 1,
                appearance: 1
            }
        );
        let mut renamed = program.clone();
        renamed.name = "another".into();
        renamed.links[0].name = "waist".into();
        renamed.links[0].radius = Some(0.05);
        let c = r.count(&program, &renamed);
        assert!(c.appearance && !c.plan_inputs());
    }
}
