//! The scene's objects ("Objects") and the robot program ("Program") under the design's undo:
//! objects added, edited field by field, dragged, deleted, gripped and released; the program
//! text set.

use linklab_kin::program::touched;
use linklab_kin::robot::{SceneObject, Shape};
use linklab_kin::{objects, Pose, ValidationError};

use super::store::{Grip, Store};
use crate::units::{Quantity, Units};

/// An editable object field.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ObjectField {
    /// Centre x, y, z (world).
    Position(usize),
    /// Roll, pitch, yaw.
    Rotation(usize),
    /// The shape's sizes in [`ObjectField::sizes`] order.
    Size(usize),
    Mass,
}

impl ObjectField {
    /// The fields an object of `shape` shows, in order.
    pub fn all(shape: Shape) -> Vec<ObjectField> {
        let sizes = Self::sizes(shape).len();
        (0..3)
            .map(ObjectField::Position)
            .chain((0..3).map(ObjectField::Rotation))
            .chain((0..sizes).map(ObjectField::Size))
            .chain([ObjectField::Mass])
            .collect()
    }

    /// The names of a shape's sizes.
    pub fn sizes(shape: Shape) -> &'static [&'static str] {
        match shape {
            Shape::Box { .. } => &["size x", "size y", "size z"],
            Shape::Cylinder { .. } => &["radius", "height"],
            Shape::Sphere { .. } => &["radius"],
        }
    }

    /// The input's label without the object's name or unit ("x", "roll", "radius", "mass").
    pub fn label(self, shape: Shape) -> &'static str {
        match self {
            ObjectField::Position(k) => ["x", "y", "z"][k],
            ObjectField::Rotation(k) => ["roll", "pitch", "yaw"][k],
            ObjectField::Size(k) => Self::sizes(shape)[k],
            ObjectField::Mass => "mass",
        }
    }

    pub fn quantity(self) -> Quantity {
        match self {
            ObjectField::Rotation(_) => Quantity::Angle,
            ObjectField::Mass => Quantity::Plain,
            _ => Quantity::Length,
        }
    }

    /// The field's place in the design file.
    pub fn path(self, i: usize, shape: Shape) -> String {
        let field = match (self, shape) {
            (ObjectField::Position(k), _) => format!("xyz[{k}]"),
            (ObjectField::Rotation(k), _) => format!("rpy[{k}]"),
            (ObjectField::Size(k), Shape::Box { .. }) => format!("size[{k}]"),
            (ObjectField::Size(0), _) => "radius".into(),
            (ObjectField::Size(_), _) => "height".into(),
            (ObjectField::Mass, _) => "mass".into(),
        };
        format!("objects[{i}].{field}")
    }

    /// The value (SI) in `o`.
    pub fn get(self, o: &SceneObject) -> f64 {
        match (self, o.shape) {
            (ObjectField::Position(k), _) => o.xyz[k],
            (ObjectField::Rotation(k), _) => o.rpy[k],
            (ObjectField::Size(k), Shape::Box { size }) => size[k],
            (ObjectField::Size(0), Shape::Cylinder { radius, .. } | Shape::Sphere { radius }) => {
                radius
            }
            (ObjectField::Size(_), Shape::Cylinder { height, .. }) => height,
            (ObjectField::Size(_), Shape::Sphere { radius }) => radius,
            (ObjectField::Mass, _) => o.mass,
        }
    }

    fn set(self, o: &mut SceneObject, v: f64) {
        match (self, &mut o.shape) {
            (ObjectField::Position(k), _) => o.xyz[k] = v,
            (ObjectField::Rotation(k), _) => o.rpy[k] = v,
            (ObjectField::Size(k), Shape::Box { size }) => size[k] = v,
            (ObjectField::Size(0), Shape::Cylinder { radius, .. } | Shape::Sphere { radius }) => {
                *radius = v
            }
            (ObjectField::Size(_), Shape::Cylinder { height, .. }) => *height = v,
            (ObjectField::Size(_), Shape::Sphere { radius }) => *radius = v,
            (ObjectField::Mass, _) => o.mass = v,
        }
    }
}

/// A new object of `shape` (`"box"`, `"cylinder"` or `"sphere"`): 5 cm across, 0.2 kg, at
/// `xyz` (world, m), named after its shape and number.
pub fn new_object(shape: &str, number: usize, xyz: [f64; 3]) -> Option<SceneObject> {
    let shape = match shape {
        "box" => Shape::Box { size: [0.05; 3] },
        "cylinder" => Shape::Cylinder {
            radius: 0.025,
            height: 0.05,
        },
        "sphere" => Shape::Sphere { radius: 0.025 },
        _ => return None,
    };
    Some(SceneObject {
        name: format!("{} {number}", shape.key()),
        shape,
        xyz,
        rpy: [0.0; 3],
        color: None,
        mass: 0.2,
    })
}

impl Store {
    /// Adds an object of `shape` at `xyz` (world, m).
    pub fn add_object(&mut self, shape: &str, xyz: [f64; 3]) -> Result<(), ValidationError> {
        let n = self.robot().objects.len() + 1;
        let o = new_object(shape, n, xyz).ok_or_else(|| {
            ValidationError::single(
                "objects",
                format!("unknown shape {}", linklab_kin::human::quoted(shape)),
            )
        })?;
        self.edit(None, |r| r.objects.push(o))
    }

    /// Deletes object `i`; the grip stays on the object it held (let go if it was `i`).
    pub fn delete_object(&mut self, i: usize) -> Result<(), ValidationError> {
        let grip = self.grip();
        self.edit(None, |r| {
            if i < r.objects.len() {
                r.objects.remove(i);
            }
        })?;
        self.set_grip(grip.and_then(|g| match g.object {
            held if held == i => None,
            held if held > i => Some(Grip {
                object: held - 1,
                ..g
            }),
            _ => Some(g),
        }));
        Ok(())
    }

    /// Where the objects are now (world), grips aside: a run's or a drag's poses, else the
    /// design's.
    pub fn placed_objects(&self) -> Vec<Pose> {
        self.object_poses()
            .map(<[Pose]>::to_vec)
            .unwrap_or_else(|| {
                self.robot()
                    .objects
                    .iter()
                    .map(objects::t_world_object)
                    .collect()
            })
    }

    /// Where the objects are drawn with the tool at `t_world_tool`: [`Store::placed_objects`],
    /// the gripped one at the tool. `None` when every object is where the design puts it.
    pub fn drawn_objects(&self, t_world_tool: &Pose) -> Option<Vec<Pose>> {
        let grip = self.grip();
        if grip.is_none() && self.object_poses().is_none() {
            return None;
        }
        let mut poses = self.placed_objects();
        if let Some(g) = grip {
            if let Some(p) = poses.get_mut(g.object) {
                *p = t_world_tool * g.t_tool_object;
            }
        }
        Some(poses)
    }

    /// "Grip": holds the object the tool at `t_world_tool` touches, where it is now, as one
    /// Undo step.
    pub fn grip_touched(&mut self, t_world_tool: &Pose) -> Result<(), ValidationError> {
        if self.grip().is_some() {
            return Err(ValidationError::single(
                "",
                "Grip: the tool already holds an object; Release it first.",
            ));
        }
        let placed = self.placed_objects();
        let object = touched(&self.robot().objects, &placed, t_world_tool)
            .map_err(|m| ValidationError::single("", m))?;
        self.push_undo();
        self.set_grip(Some(Grip {
            object,
            t_tool_object: t_world_tool.inverse() * placed[object],
        }));
        Ok(())
    }

    /// "Release": puts the held object down where it is with the tool at `t_world_tool`, as one
    /// edit of the design; the other objects go back to the design's places.
    pub fn release(&mut self, t_world_tool: &Pose) -> Result<(), ValidationError> {
        let Some(g) = self.grip() else {
            return Err(ValidationError::single(
                "",
                "Release: the tool holds nothing.",
            ));
        };
        let t = t_world_tool * g.t_tool_object;
        let (roll, pitch, yaw) = t.rotation.euler_angles();
        let place = |r: &mut linklab_kin::Robot| {
            if let Some(o) = r.objects.get_mut(g.object) {
                (o.xyz, o.rpy) = (t.translation.vector.into(), [roll, pitch, yaw]);
            }
        };
        self.edit(None, place)?;
        self.set_grip(None);
        self.set_object_poses(None);
        Ok(())
    }

    /// Sets field `field` of object `i` from typed text in display units.
    pub fn set_object_field(
        &mut self,
        i: usize,
        field: ObjectField,
        text: &str,
        units: Units,
    ) -> Result<(), ValidationError> {
        let Some(shape) = self.robot().objects.get(i).map(|o| o.shape) else {
            return Ok(());
        };
        let v = units
            .parse(field.quantity(), text)
            .map_err(|m| ValidationError::single(field.path(i, shape), m))?;
        self.edit(None, |r| field.set(&mut r.objects[i], v))
    }

    /// Renames object `i`, recolours it (`#rrggbb`, empty for the default) or moves it (world
    /// centre, m; roll, pitch, yaw, rad) as one edit each.
    pub fn set_object_name(&mut self, i: usize, name: &str) -> Result<(), ValidationError> {
        self.edit(None, |r| {
            if let Some(o) = r.objects.get_mut(i) {
                o.name = name.trim().to_string();
            }
        })
    }

    pub fn set_object_color(&mut self, i: usize, color: &str) -> Result<(), ValidationError> {
        self.edit(None, |r| {
            if let Some(o) = r.objects.get_mut(i) {
                o.color = (!color.is_empty()).then(|| color.to_string());
            }
        })
    }

    pub fn place_object(
        &mut self,
        i: usize,
        xyz: [f64; 3],
        rpy: [f64; 3],
    ) -> Result<(), ValidationError> {
        self.edit(None, |r| {
            if let Some(o) = r.objects.get_mut(i) {
                (o.xyz, o.rpy) = (xyz, rpy);
            }
        })
    }

    /// Sets the program text (empty removes it).
    pub fn set_program(&mut self, text: &str) -> Result<(), ValidationError> {
        self.edit(None, |r| {
            r.program = (!text.is_empty()).then(|| text.to_string());
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use linklab_kin::presets;

    #[test]
    fn objects_are_added_edited_placed_and_deleted_under_undo() {
        let mut s = Store::new(presets::robot("puma560").unwrap()).unwrap();
        let u = Units {
            degrees: true,
            millimetres: true,
        };
        s.add_object("box", [0.4, 0.0, 0.025]).unwrap();
        s.add_object("cylinder", [0.4, 0.2, 0.025]).unwrap();
        assert!(s.add_object("cone", [0.0; 3]).is_err());
        assert_eq!(s.robot().objects[1].name, "cylinder 2");
        s.set_object_field(0, ObjectField::Position(2), "100", u)
            .unwrap();
        s.set_object_field(0, ObjectField::Rotation(2), "90", u)
            .unwrap();
        s.set_object_field(1, ObjectField::Size(1), "120", u)
            .unwrap();
        let o = &s.robot().objects;
        assert_eq!(o[0].xyz[2], 0.1);
        assert!((o[0].rpy[2] - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
        assert_eq!(
            o[1].shape,
            Shape::Cylinder {
                radius: 0.025,
                height: 0.12
            }
        );
        let e = s
            .set_object_field(1, ObjectField::Size(0), "-5", u)
            .unwrap_err();
        assert_eq!(e.issues[0].path, "objects[1].radius");
        let e = s
            .set_object_field(0, ObjectField::Mass, "heavy", u)
            .unwrap_err();
        assert_eq!(e.issues[0].path, "objects[0].mass");
        assert!(s.set_object_color(0, "#123").is_err());
        s.set_object_color(0, "#112233").unwrap();
        s.place_object(0, [0.5, 0.1, 0.2], [0.0; 3]).unwrap();
        assert_eq!(s.robot().objects[0].xyz, [0.5, 0.1, 0.2]);
        s.undo();
        assert_eq!(s.robot().objects[0].xyz, [0.4, 0.0, 0.1]);
        s.delete_object(0).unwrap();
        assert_eq!(s.robot().objects.len(), 1);
        s.set_program("Home\n").unwrap();
        assert_eq!(s.robot().program.as_deref(), Some("Home\n"));
        s.set_program("").unwrap();
        assert_eq!(s.robot().program, None);
        for shape in [Shape::Box { size: [1.0; 3] }, Shape::Sphere { radius: 1.0 }] {
            for f in ObjectField::all(shape) {
                assert!(f.path(0, shape).starts_with("objects[0]."));
            }
        }
    }

    #[test]
    fn the_grip_stays_on_its_object_when_one_before_it_is_deleted_and_undo_restores_both() {
        let mut s = crate::state::testing::puma();
        let tool = linklab_kin::fk::end_effector(s.model(), s.q());
        let at_tool: [f64; 3] = tool.translation.vector.into();
        s.add_object("box", [0.9, 0.9, 0.025]).unwrap();
        s.add_object("sphere", [-0.9, 0.9, 0.025]).unwrap();
        s.add_object("cylinder", at_tool).unwrap();
        s.grip_touched(&tool).unwrap();
        assert_eq!(s.grip().map(|g| g.object), Some(2));
        assert!(s.grip_touched(&tool).is_err(), "a second grip is refused");
        // Moved with the tool: drawn at the tool, wherever it goes.
        let moved = linklab_kin::Pose::translation(0.0, 0.0, 0.1) * tool;
        let drawn = s.drawn_objects(&moved).unwrap();
        assert!((drawn[2].translation.vector - moved.translation.vector).norm() < 1e-12);

        s.delete_object(0).unwrap();
        assert_eq!(s.robot().objects.len(), 2);
        let held = s.grip().unwrap().object;
        assert_eq!(s.robot().objects[held].name, "cylinder 3");
        s.undo();
        assert_eq!(s.robot().objects.len(), 3);
        assert_eq!(s.grip().map(|g| g.object), Some(2));
        s.redo();
        assert_eq!(s.grip().map(|g| g.object), Some(1));

        // Deleting the held object lets go; Undo holds it again.
        s.delete_object(1).unwrap();
        assert_eq!(s.grip(), None);
        s.undo();
        assert_eq!(s.grip().map(|g| g.object), Some(1));

        // Release puts it down where the tool has it, one edit; Undo holds it again.
        s.release(&moved).unwrap();
        assert_eq!(s.grip(), None);
        let o = &s.robot().objects[1];
        assert!((o.xyz[2] - moved.translation.vector.z).abs() < 1e-12);
        assert!(s.release(&moved).is_err(), "nothing to release");
        s.undo();
        assert_eq!(s.grip().map(|g| g.object), Some(1));

        // A new arm lets go.
        s.replace(linklab_kin::presets::robot("stanford").unwrap(), None)
            .unwrap();
        assert_eq!(s.grip(), None);
        s.undo();
        assert_eq!(s.grip().map(|g| g.object), Some(1));
    }

    #[test]
    fn a_colour_change_keeps_the_plan_revision_and_the_objects_poses() {
        let mut s = crate::state::testing::puma();
        s.add_object("box", [0.5, 0.0, 0.025]).unwrap();
        let poses = vec![linklab_kin::Pose::translation(0.1, 0.2, 0.3)];
        s.set_object_poses(Some(poses.clone()));
        let (plan, any) = (s.plan_revision(), s.revision());
        s.set_object_color(0, "#ff0000").unwrap();
        assert_eq!(s.plan_revision(), plan);
        assert!(s.revision() > any);
        assert_eq!(s.object_poses(), Some(&poses[..]));
        // Moving an object is a plan input: the run's poses are stale.
        s.place_object(0, [0.6, 0.0, 0.025], [0.0; 3]).unwrap();
        assert!(s.plan_revision() > plan);
        assert_eq!(s.object_poses(), None);
        s.undo();
        assert_eq!(s.object_poses(), Some(&poses[..]));
        // Poses for another count of objects are not taken.
        s.set_object_poses(Some(vec![]));
        assert_eq!(s.object_poses(), None);
    }
}
