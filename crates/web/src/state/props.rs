//! Link properties beyond the DH table: dynamics (mass, centre of mass, inertia, motor, friction)
//! and display (colour, radius), edited for the selected link.

use linklab_kin::robot::{Link, LinkField};
use linklab_kin::ValidationError;

use super::errors::no_link;
use super::store::Store;
use crate::units::{Quantity, Units};

/// An editable link property.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Prop {
    Mass,
    Com(usize),
    /// Inertia entry (row, col); off-diagonal edits keep the matrix symmetric.
    Inertia(usize, usize),
    MotorInertia,
    GearRatio,
    Viscous,
    CoulombPlus,
    CoulombMinus,
    Radius,
    /// The drive's torque (force) limit; empty is no limit.
    TauMax,
}

impl Prop {
    /// Every property, in panel order.
    pub const ALL: [Prop; 17] = [
        Prop::Mass,
        Prop::Com(0),
        Prop::Com(1),
        Prop::Com(2),
        Prop::Inertia(0, 0),
        Prop::Inertia(1, 1),
        Prop::Inertia(2, 2),
        Prop::Inertia(0, 1),
        Prop::Inertia(0, 2),
        Prop::Inertia(1, 2),
        Prop::MotorInertia,
        Prop::GearRatio,
        Prop::Viscous,
        Prop::CoulombPlus,
        Prop::CoulombMinus,
        Prop::TauMax,
        Prop::Radius,
    ];

    pub fn label(self) -> String {
        const AXES: [&str; 3] = ["x", "y", "z"];
        match self {
            Prop::Mass => "mass".into(),
            Prop::Com(k) => format!("COM {}", AXES[k]),
            Prop::Inertia(r, c) => format!("I{}{}", AXES[r], AXES[c]),
            Prop::MotorInertia => "motor inertia Jm".into(),
            Prop::GearRatio => "gear ratio G".into(),
            Prop::Viscous => "viscous friction B".into(),
            Prop::CoulombPlus => "Coulomb Tc+".into(),
            Prop::CoulombMinus => "Coulomb Tc−".into(),
            Prop::Radius => "display radius".into(),
            Prop::TauMax => "torque limit tau_max".into(),
        }
    }

    pub fn quantity(self) -> Quantity {
        match self {
            Prop::Com(_) | Prop::Radius => Quantity::Length,
            _ => Quantity::Plain,
        }
    }

    /// The SI unit shown for plain quantities.
    pub fn si_unit(self) -> &'static str {
        match self {
            Prop::Mass => "kg",
            Prop::Inertia(..) | Prop::MotorInertia => "kg·m²",
            Prop::GearRatio => "",
            Prop::Viscous => "N·m·s/rad",
            Prop::CoulombPlus | Prop::CoulombMinus => "N·m",
            Prop::TauMax => "N·m | N",
            Prop::Com(_) | Prop::Radius => "m",
        }
    }

    /// The property's place in the design, `links[2].inertia[0][1]` (for messages and marking
    /// the field).
    pub fn path(self, link: usize) -> String {
        let (field, index): (LinkField, &[usize]) = match self {
            Prop::Mass => (LinkField::Mass, &[]),
            Prop::Com(k) => return LinkField::Com.path(link, &[k]),
            Prop::Inertia(r, c) => return LinkField::Inertia.path(link, &[r, c]),
            Prop::MotorInertia => (LinkField::MotorInertia, &[]),
            Prop::GearRatio => (LinkField::GearRatio, &[]),
            Prop::Viscous => (LinkField::Viscous, &[]),
            Prop::CoulombPlus => (LinkField::Coulomb, &[0]),
            Prop::CoulombMinus => (LinkField::Coulomb, &[1]),
            Prop::Radius => (LinkField::Radius, &[]),
            Prop::TauMax => (LinkField::TauMax, &[]),
        };
        field.path(link, index)
    }

    /// The value (SI); the radius reads 0 when automatic.
    pub fn get(self, l: &Link) -> f64 {
        match self {
            Prop::Mass => l.mass,
            Prop::Com(k) => l.com[k],
            Prop::Inertia(r, c) => l.inertia[r][c],
            Prop::MotorInertia => l.motor_inertia,
            Prop::GearRatio => l.gear_ratio,
            Prop::Viscous => l.viscous,
            Prop::CoulombPlus => l.coulomb[0],
            Prop::CoulombMinus => l.coulomb[1],
            Prop::Radius => l.radius.unwrap_or(0.0),
            Prop::TauMax => l.tau_max.unwrap_or(f64::INFINITY),
        }
    }

    /// Whether the field is empty (automatic radius, no torque limit), and what it then says.
    pub fn unset(self, l: &Link) -> Option<&'static str> {
        match self {
            Prop::Radius => l.radius.is_none().then_some("auto"),
            Prop::TauMax => l.tau_max.is_none().then_some("none"),
            _ => None,
        }
    }

    fn set(self, l: &mut Link, v: f64) {
        match self {
            Prop::Mass => l.mass = v,
            Prop::Com(k) => l.com[k] = v,
            Prop::Inertia(r, c) => {
                l.inertia[r][c] = v;
                l.inertia[c][r] = v;
            }
            Prop::MotorInertia => l.motor_inertia = v,
            Prop::GearRatio => l.gear_ratio = v,
            Prop::Viscous => l.viscous = v,
            Prop::CoulombPlus => l.coulomb[0] = v,
            Prop::CoulombMinus => l.coulomb[1] = v,
            // 0 (or empty) means "size it from the arm".
            Prop::Radius => l.radius = (v > 0.0).then_some(v),
            // ∞ (or empty) means no limit.
            Prop::TauMax => l.tau_max = v.is_finite().then_some(v),
        }
    }
}

impl Store {
    /// Sets a link property from typed text in display units; an empty radius means automatic.
    pub fn set_property(
        &mut self,
        link: usize,
        prop: Prop,
        text: &str,
        units: Units,
    ) -> Result<(), ValidationError> {
        if link >= self.robot().links.len() {
            return Err(no_link(link));
        }
        let v = if text.trim().is_empty() && matches!(prop, Prop::Radius | Prop::TauMax) {
            if prop == Prop::Radius {
                0.0
            } else {
                f64::INFINITY
            }
        } else {
            units
                .parse(prop.quantity(), text)
                .map_err(|m| ValidationError::single(prop.path(link), m))?
        };
        self.edit(None, |r| prop.set(&mut r.links[link], v))
    }

    /// Sets a link's display colour (`#rrggbb`).
    pub fn set_color(&mut self, link: usize, color: &str) -> Result<(), ValidationError> {
        if link >= self.robot().links.len() {
            return Err(no_link(link));
        }
        self.edit(None, |r| r.links[link].color = Some(color.to_string()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use linklab_kin::presets;

    #[test]
    fn dynamics_edits_are_validated_and_keep_inertia_symmetric() {
        let mut s = Store::new(presets::robot("puma560").unwrap()).unwrap();
        let u = Units::default();
        s.set_property(1, Prop::Mass, "20", u).unwrap();
        assert_eq!(s.robot().links[1].mass, 20.0);
        s.set_property(1, Prop::Inertia(0, 1), "0.01", u).unwrap();
        assert_eq!(s.robot().links[1].inertia[1][0], 0.01);
        let e = s
            .set_property(1, Prop::Mass, "-1", u)
            .unwrap_err()
            .to_string();
        assert!(e.contains("links[1].mass"), "{e}");
        assert_eq!(s.robot().links[1].mass, 20.0);
        let e = s
            .set_property(1, Prop::Inertia(0, 0), "-5", u)
            .unwrap_err()
            .to_string();
        assert!(e.contains("positive semi-definite"), "{e}");
        s.set_property(
            2,
            Prop::Com(0),
            "100",
            Units {
                degrees: true,
                millimetres: true,
            },
        )
        .unwrap();
        assert_eq!(s.robot().links[2].com[0], 0.1);
        s.set_property(2, Prop::Radius, "", u).unwrap();
        assert_eq!(s.robot().links[2].radius, None);
        s.set_property(2, Prop::TauMax, "40", u).unwrap();
        assert_eq!(s.robot().links[2].tau_max, Some(40.0));
        let e = s
            .set_property(2, Prop::TauMax, "-4", u)
            .unwrap_err()
            .to_string();
        assert!(e.contains("links[2].tau_max"), "{e}");
        s.set_property(2, Prop::TauMax, " ", u).unwrap();
        assert_eq!(s.robot().links[2].tau_max, None);
        assert_eq!(Prop::TauMax.unset(&s.robot().links[2]), Some("none"));
        s.set_color(0, "#123456").unwrap();
        assert!(s
            .set_color(0, "blue")
            .unwrap_err()
            .to_string()
            .contains("links[0].color"));
    }
}
