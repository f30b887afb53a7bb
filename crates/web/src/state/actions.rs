//! The link-table actions: cell edits, add / insert / delete / move / duplicate.

use linklab_kin::robot::{default_qlim, Convention, JointType, Link, LinkField};
use linklab_kin::ValidationError;

use super::errors::no_link;
use super::store::Store;
use crate::units::{Quantity, Units};

/// An editable link-table cell: a DH parameter, a general link's origin or axis component, or
/// one of the joint's own values.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Field {
    A,
    Alpha,
    D,
    Theta,
    /// A general link's origin: x, y, z (m), then roll, pitch, yaw (rad).
    Origin(usize),
    /// A general link's joint axis, component 0–2.
    Axis(usize),
    Offset,
    QlimLo,
    QlimHi,
    Home,
}

impl Field {
    pub const ALL: [Field; 17] = [
        Field::A,
        Field::Alpha,
        Field::D,
        Field::Theta,
        Field::Origin(0),
        Field::Origin(1),
        Field::Origin(2),
        Field::Origin(3),
        Field::Origin(4),
        Field::Origin(5),
        Field::Axis(0),
        Field::Axis(1),
        Field::Axis(2),
        Field::Offset,
        Field::QlimLo,
        Field::QlimHi,
        Field::Home,
    ];

    /// The cells (indices into [`Field::ALL`]) of a design of convention `c`: the four DH
    /// parameters, or a general link's origin and axis; then the joint's own values.
    pub fn columns(c: Convention) -> impl Iterator<Item = usize> {
        let (first, last) = if c == Convention::General {
            (4, 13)
        } else {
            (0, 4)
        };
        (first..last).chain(13..17)
    }

    /// Column heading.
    pub fn label(self) -> &'static str {
        match self {
            Field::A => "a",
            Field::Alpha => "α",
            Field::D => "d",
            Field::Theta => "θ",
            Field::Origin(k) => ["x", "y", "z", "roll", "pitch", "yaw"][k],
            Field::Axis(k) => ["axis x", "axis y", "axis z"][k],
            Field::Offset => "offset",
            Field::QlimLo => "min",
            Field::QlimHi => "max",
            Field::Home => "home",
        }
    }

    /// The cell's place in the design, `links[2].qlim[0]` (for messages and marking the cell).
    pub fn path(self, link: usize) -> String {
        match self {
            Field::A => LinkField::A.path(link, &[]),
            Field::Alpha => LinkField::Alpha.path(link, &[]),
            Field::D => LinkField::D.path(link, &[]),
            Field::Theta => LinkField::Theta.path(link, &[]),
            Field::Origin(k) => format!(
                "{}.{}[{}]",
                LinkField::Origin.path(link, &[]),
                if k < 3 { "xyz" } else { "rpy" },
                k % 3
            ),
            Field::Axis(k) => LinkField::Axis.path(link, &[k]),
            Field::Offset => LinkField::Offset.path(link, &[]),
            Field::QlimLo => LinkField::Qlim.path(link, &[0]),
            Field::QlimHi => LinkField::Qlim.path(link, &[1]),
            Field::Home => LinkField::Home.path(link, &[]),
        }
    }

    /// The quantity this cell holds for a joint type (offset, limits and home follow the joint).
    pub fn quantity(self, joint: JointType) -> Quantity {
        let joint_q = if joint == JointType::Revolute {
            Quantity::Angle
        } else {
            Quantity::Length
        };
        match self {
            Field::A | Field::D => Quantity::Length,
            Field::Alpha | Field::Theta => Quantity::Angle,
            Field::Origin(k) if k < 3 => Quantity::Length,
            Field::Origin(_) => Quantity::Angle,
            Field::Axis(_) => Quantity::Plain,
            Field::Offset | Field::QlimLo | Field::QlimHi | Field::Home => joint_q,
        }
    }

    pub fn get(self, l: &Link) -> f64 {
        let origin = l.origin.unwrap_or_default();
        match self {
            Field::A => l.a,
            Field::Alpha => l.alpha,
            Field::D => l.d,
            Field::Theta => l.theta,
            Field::Origin(k) if k < 3 => origin.xyz[k],
            Field::Origin(k) => origin.rpy[k - 3],
            Field::Axis(k) => l.joint_axis()[k],
            Field::Offset => l.offset,
            Field::QlimLo => l.qlim[0],
            Field::QlimHi => l.qlim[1],
            Field::Home => l.home,
        }
    }

    fn set(self, l: &mut Link, v: f64) {
        match self {
            Field::A => l.a = v,
            Field::Alpha => l.alpha = v,
            Field::D => l.d = v,
            Field::Theta => l.theta = v,
            Field::Origin(k) if k < 3 => l.origin.get_or_insert_with(Default::default).xyz[k] = v,
            Field::Origin(k) => l.origin.get_or_insert_with(Default::default).rpy[k - 3] = v,
            Field::Axis(k) => l.axis.get_or_insert([0.0, 0.0, 1.0])[k] = v,
            Field::Offset => l.offset = v,
            Field::QlimLo => l.qlim[0] = v,
            Field::QlimHi => l.qlim[1] = v,
            Field::Home => l.home = v,
        }
    }

    /// Whether the cell is used for this joint type (θ is the variable of a revolute joint, d of
    /// a prismatic one).
    pub fn applies(self, joint: JointType) -> bool {
        !matches!(
            (self, joint),
            (Field::Theta, JointType::Revolute) | (Field::D, JointType::Prismatic)
        )
    }
}

impl Store {
    /// Sets one cell from typed text in display units. An unparsable or invalid value changes
    /// nothing and returns the message with its place (`links[2].alpha: …`).
    pub fn set_field(
        &mut self,
        link: usize,
        field: Field,
        text: &str,
        units: Units,
    ) -> Result<(), ValidationError> {
        let joint = self
            .robot()
            .links
            .get(link)
            .ok_or_else(|| no_link(link))?
            .joint;
        let v = units
            .parse(field.quantity(joint), text)
            .map_err(|m| ValidationError::single(field.path(link), m))?;
        self.edit(None, |r| field.set(&mut r.links[link], v))
    }

    pub fn set_name(&mut self, link: usize, name: &str) -> Result<(), ValidationError> {
        if link >= self.robot().links.len() {
            return Err(no_link(link));
        }
        self.edit(None, |r| r.links[link].name = name.to_string())
    }

    /// Changes a joint's type; its limits, home and offset reset to that type's defaults.
    pub fn set_joint_type(&mut self, link: usize, joint: JointType) -> Result<(), ValidationError> {
        if link >= self.robot().links.len() {
            return Err(no_link(link));
        }
        self.edit(None, |r| {
            let l = &mut r.links[link];
            if l.joint != joint {
                l.joint = joint;
                l.qlim = default_qlim(joint);
                l.home = 0.0;
                l.offset = 0.0;
            }
        })
    }

    pub fn set_convention(&mut self, c: Convention) -> Result<(), ValidationError> {
        self.edit(None, |r| r.convention = c)
    }

    /// Sets the viewport colours kept with the design (`#rrggbb`).
    pub fn set_view_colors(
        &mut self,
        background: Option<&str>,
        grid: Option<&str>,
    ) -> Result<(), ValidationError> {
        self.edit(None, |r| {
            let v = r.view.get_or_insert_with(Default::default);
            if let Some(b) = background {
                v.background = b.to_string();
            }
            if let Some(g) = grid {
                v.grid = g.to_string();
            }
        })
    }

    /// Replaces every link with `links` (a pasted table), joints at home; one undoable edit.
    pub fn replace_links(&mut self, links: Vec<Link>) -> Result<(), ValidationError> {
        self.edit(Some(0), |r| r.links = links)?;
        let home = self.robot().q_home();
        self.set_joints(&home);
        Ok(())
    }

    /// A fresh link named after its position, sized like the arm's last link.
    fn new_link(&self, index: usize) -> Link {
        let template = self.robot().links.last();
        let a = template
            .map(|l| l.a.abs().max(l.d.abs()))
            .filter(|&x| x > 0.0)
            .unwrap_or(0.3);
        let name = self.unique_name(index);
        let mut link = if self.robot().convention == Convention::General {
            // A general link a link-length along x from the one before, turning about z.
            let origin = linklab_kin::robot::Origin {
                xyz: [a, 0.0, 0.0],
                rpy: [0.0; 3],
            };
            Link::general(name, JointType::Revolute, origin, [0.0, 0.0, 1.0])
        } else {
            Link::new(name, JointType::Revolute, a, 0.0, 0.0, 0.0)
        };
        link.color = Some(
            linklab_kin::scene::PALETTE[index % linklab_kin::scene::PALETTE.len()].to_string(),
        );
        link
    }

    fn unique_name(&self, index: usize) -> String {
        let taken = |n: &str| self.robot().links.iter().any(|l| l.name == n);
        (index + 1..)
            .map(|k| format!("L{k}"))
            .find(|n| !taken(n))
            .unwrap_or_default()
    }

    /// Adds a link at the end and selects it.
    pub fn add_link(&mut self) -> Result<(), ValidationError> {
        let n = self.robot().links.len();
        self.insert_link(n)
    }

    /// Inserts a new link at `index` (0 = before the first) and selects it.
    pub fn insert_link(&mut self, index: usize) -> Result<(), ValidationError> {
        let index = index.min(self.robot().links.len());
        let link = self.new_link(index);
        let mut q = self.q().to_vec();
        q.insert(index, link.home);
        self.edit(Some(index), |r| r.links.insert(index, link))?;
        self.set_joints(&q);
        Ok(())
    }

    /// Deletes link `index`; the last link cannot be deleted (a robot needs one).
    pub fn delete_link(&mut self, index: usize) -> Result<(), ValidationError> {
        if self.robot().links.len() <= 1 {
            return Err(ValidationError::single(
                "links",
                "an arm needs at least one link",
            ));
        }
        if index >= self.robot().links.len() {
            return Err(no_link(index));
        }
        let mut q = self.q().to_vec();
        q.remove(index);
        self.edit(Some(index.saturating_sub(1)), |r| {
            r.links.remove(index);
        })?;
        self.set_joints(&q);
        Ok(())
    }

    /// Swaps link `index` with its neighbour `index + delta` (delta = ±1).
    pub fn move_link(&mut self, index: usize, delta: isize) -> Result<(), ValidationError> {
        let n = self.robot().links.len();
        let Some(other) = index
            .checked_add_signed(delta)
            .filter(|&o| o < n && index < n)
        else {
            return Ok(());
        };
        let mut q = self.q().to_vec();
        q.swap(index, other);
        self.edit(Some(other), |r| r.links.swap(index, other))?;
        self.set_joints(&q);
        Ok(())
    }

    /// Inserts a copy of link `index` after it and selects the copy.
    pub fn duplicate_link(&mut self, index: usize) -> Result<(), ValidationError> {
        let Some(mut link) = self.robot().links.get(index).cloned() else {
            return Err(no_link(index));
        };
        link.name = format!("{} copy", link.name);
        let mut q = self.q().to_vec();
        q.insert(index + 1, q[index]);
        self.edit(Some(index + 1), |r| r.links.insert(index + 1, link))?;
        self.set_joints(&q);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::state::testing::puma;
    use linklab_kin::presets;

    #[test]
    fn cell_edit_applies_in_display_units_and_undoes() {
        let mut s = puma();
        let before = s.robot().links[1].a;
        s.set_field(1, Field::A, "0.5", Units::default()).unwrap();
        assert_eq!(s.robot().links[1].a, 0.5);
        s.set_field(1, Field::Alpha, "90", Units::default())
            .unwrap();
        assert!((s.robot().links[1].alpha - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
        s.undo();
        s.undo();
        assert_eq!(s.robot().links[1].a, before);
        s.redo();
        assert_eq!(s.robot().links[1].a, 0.5);
    }

    #[test]
    fn invalid_cell_is_rejected_with_its_place_and_changes_nothing() {
        let mut s = puma();
        let robot = s.robot().clone();
        let e = s
            .set_field(2, Field::Alpha, "NaN", Units::default())
            .unwrap_err();
        assert!(e.to_string().starts_with("links[2].alpha"), "{e}");
        assert!(
            super::super::names_field(&e, "links[2].alpha"),
            "the cell keeps its place"
        );
        let e = s
            .set_field(0, Field::QlimLo, "500", Units::default())
            .unwrap_err();
        assert!(e.to_string().contains("links[0]"), "{e}");
        assert!(super::super::names_field(&e, "links[0].qlim[0]"), "{e:?}");
        assert_eq!(s.robot(), &robot);
        assert!(!s.can_undo());
    }

    #[test]
    fn add_insert_move_duplicate_delete_keep_joints_aligned() {
        let mut s = puma();
        s.set_joint(0, 0.3);
        s.insert_link(0).unwrap();
        assert_eq!(s.robot().links.len(), 7);
        assert_eq!(s.q().len(), 7);
        assert_eq!(s.q()[1], 0.3);
        assert_eq!(s.selected(), 0);
        s.move_link(0, 1).unwrap();
        assert_eq!(s.q()[0], 0.3);
        assert_eq!(s.selected(), 1);
        s.duplicate_link(0).unwrap();
        assert_eq!(s.robot().links[1].name, "L1 copy");
        assert_eq!(s.q()[1], 0.3);
        s.delete_link(1).unwrap();
        s.delete_link(1).unwrap();
        assert_eq!(s.robot().links.len(), 6);
        s.add_link().unwrap();
        assert_eq!(s.selected(), 6);
        assert_eq!(s.robot().links[6].name, "L7");
    }

    #[test]
    fn the_last_link_cannot_be_deleted() {
        let mut s = Store::new(presets::robot("planar3").unwrap()).unwrap();
        s.delete_link(0).unwrap();
        s.delete_link(0).unwrap();
        assert!(s
            .delete_link(0)
            .unwrap_err()
            .to_string()
            .contains("at least one link"));
        assert_eq!(s.robot().links.len(), 1);
    }

    #[test]
    fn names_are_kept_as_text() {
        let mut s = puma();
        s.set_name(0, "<img src=x onerror=alert(1)>").unwrap();
        assert_eq!(s.robot().links[0].name, "<img src=x onerror=alert(1)>");
    }

    #[test]
    fn view_colours_are_validated_and_kept_in_the_design() {
        let mut s = puma();
        s.set_view_colors(Some("#ffffff"), None).unwrap();
        assert_eq!(s.robot().view.as_ref().unwrap().background, "#ffffff");
        assert!(s
            .set_view_colors(None, Some("green"))
            .unwrap_err()
            .to_string()
            .contains("view.grid"));
    }

    #[test]
    fn joint_type_change_resets_limits() {
        let mut s = puma();
        s.set_joint_type(2, JointType::Prismatic).unwrap();
        assert_eq!(s.robot().links[2].qlim, [-1.0, 1.0]);
        assert!(Field::Theta.applies(JointType::Prismatic));
        assert!(!Field::D.applies(JointType::Prismatic));
    }
}
