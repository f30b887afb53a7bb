//! The scene's objects ("Objects") and the robot program ("Program") under the design's undo:
//! objects added, edited field by field, dragged, deleted; the program text set.

use linklab_kin::robot::{SceneObject, Shape};
use linklab_kin::ValidationError;

use super::store::Store;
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

    pub fn delete_object(&mut self, i: usize) -> Result<(), ValidationError> {
        self.edit(None, |r| {
            if i < r.objects.len() {
                r.objects.remove(i);
            }
        })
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
}
