//! The load at the tool ("Payload"): mass, centre of mass and principal inertia, edited field by
//! field under the design's undo.

use linklab_kin::robot::Payload;
use linklab_kin::ValidationError;

use super::store::Store;
use crate::units::{Quantity, Units};

/// An editable payload field.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PayloadField {
    Mass,
    Com(usize),
    /// A diagonal inertia entry (the off-diagonal ones are kept as the file gives them).
    Inertia(usize),
}

impl PayloadField {
    pub const ALL: [PayloadField; 7] = [
        PayloadField::Mass,
        PayloadField::Com(0),
        PayloadField::Com(1),
        PayloadField::Com(2),
        PayloadField::Inertia(0),
        PayloadField::Inertia(1),
        PayloadField::Inertia(2),
    ];

    /// The input's label ("Payload mass"), without its unit.
    pub fn label(self) -> String {
        const AXES: [&str; 3] = ["x", "y", "z"];
        match self {
            PayloadField::Mass => "Payload mass".into(),
            PayloadField::Com(k) => format!("Payload COM {}", AXES[k]),
            PayloadField::Inertia(k) => format!("Payload I{0}{0}", AXES[k]),
        }
    }

    pub fn quantity(self) -> Quantity {
        match self {
            PayloadField::Com(_) => Quantity::Length,
            _ => Quantity::Plain,
        }
    }

    /// The unit of a plain quantity.
    pub fn si_unit(self) -> &'static str {
        match self {
            PayloadField::Mass => "kg",
            PayloadField::Com(_) => "m",
            PayloadField::Inertia(_) => "kg·m²",
        }
    }

    /// The field's place in the design file.
    pub fn path(self) -> String {
        match self {
            PayloadField::Mass => "payload.mass".into(),
            PayloadField::Com(k) => format!("payload.com[{k}]"),
            PayloadField::Inertia(k) => format!("payload.inertia[{k}][{k}]"),
        }
    }

    /// The value (SI) in `p`.
    pub fn get(self, p: &Payload) -> f64 {
        match self {
            PayloadField::Mass => p.mass,
            PayloadField::Com(k) => p.com[k],
            PayloadField::Inertia(k) => p.inertia[k][k],
        }
    }

    fn set(self, p: &mut Payload, v: f64) {
        match self {
            PayloadField::Mass => p.mass = v,
            PayloadField::Com(k) => p.com[k] = v,
            PayloadField::Inertia(k) => p.inertia[k][k] = v,
        }
    }
}

impl Store {
    /// Sets a payload field from typed text in display units. An empty mass takes the payload
    /// off the tool; other fields of a design without one start from a massless point load.
    pub fn set_payload_field(
        &mut self,
        field: PayloadField,
        text: &str,
        units: Units,
    ) -> Result<(), ValidationError> {
        if field == PayloadField::Mass && text.trim().is_empty() {
            return self.edit(None, |r| r.payload = None);
        }
        let v = units
            .parse(field.quantity(), text)
            .map_err(|m| ValidationError::single(field.path(), m))?;
        self.edit(None, |r| {
            let p = r.payload.get_or_insert(Payload::point(0.0, [0.0; 3]));
            field.set(p, v);
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use linklab_kin::presets;

    #[test]
    fn payload_edits_are_validated_undoable_and_change_the_model() {
        let mut s = Store::new(presets::robot("puma560").unwrap()).unwrap();
        let u = Units {
            degrees: true,
            millimetres: true,
        };
        let mass_before = s.model().links()[5].mass;
        s.set_payload_field(PayloadField::Mass, "2.5", u).unwrap();
        s.set_payload_field(PayloadField::Com(2), "100", u).unwrap();
        let p = s.robot().payload.clone().unwrap();
        assert_eq!((p.mass, p.com[2]), (2.5, 0.1));
        assert!((s.model().links()[5].mass - mass_before - 2.5).abs() < 1e-12);
        let e = s
            .set_payload_field(PayloadField::Inertia(0), "-1", u)
            .unwrap_err()
            .to_string();
        assert!(e.contains("payload.inertia"), "{e}");
        let e = s
            .set_payload_field(PayloadField::Mass, "heavy", u)
            .unwrap_err();
        assert_eq!(e.issues[0].path, "payload.mass");
        assert_eq!(s.robot().payload.as_ref().unwrap().mass, 2.5);
        s.set_payload_field(PayloadField::Mass, "", u).unwrap();
        assert_eq!(s.robot().payload, None);
        s.undo();
        assert_eq!(s.robot().payload.as_ref().unwrap().com[2], 0.1);
    }
}
