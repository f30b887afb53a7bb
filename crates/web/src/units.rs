//! Display units. The design file is always SI and radians; the UI converts for display.

/// What a number measures.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Quantity {
    Angle,
    Length,
    /// No unit (mass, ratios…): shown as stored.
    Plain,
}

/// The user's display units.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Units {
    pub degrees: bool,
    pub millimetres: bool,
}

impl Default for Units {
    fn default() -> Self {
        Units {
            degrees: true,
            millimetres: false,
        }
    }
}

impl Units {
    /// Display value per SI value.
    pub fn factor(&self, q: Quantity) -> f64 {
        match q {
            Quantity::Angle if self.degrees => 180.0 / std::f64::consts::PI,
            Quantity::Length if self.millimetres => 1000.0,
            _ => 1.0,
        }
    }

    pub fn symbol(&self, q: Quantity) -> &'static str {
        match q {
            Quantity::Angle if self.degrees => "°",
            Quantity::Angle => "rad",
            Quantity::Length if self.millimetres => "mm",
            Quantity::Length => "m",
            Quantity::Plain => "",
        }
    }

    /// An SI value formatted for display (up to 6 significant decimals, no trailing zeros).
    pub fn show(&self, q: Quantity, si: f64) -> String {
        format_number(si * self.factor(q))
    }

    /// Parses a typed display value back to SI. Accepts `pi`, `-pi/2` style angles.
    pub fn parse(&self, q: Quantity, text: &str) -> Result<f64, String> {
        let t = text.trim();
        if t.is_empty() {
            return Err("enter a number".into());
        }
        if let Some(rad) = parse_pi(t) {
            // "pi" always means radians, whatever the display unit.
            return if q == Quantity::Angle {
                Ok(rad)
            } else {
                Err(format!(
                    "{} is an angle, not a {}",
                    linklab_kin::human::quoted(t),
                    self.symbol(q)
                ))
            };
        }
        let v: f64 = t
            .parse()
            .map_err(|_| format!("{} is not a number", linklab_kin::human::quoted(t)))?;
        if !v.is_finite() {
            return Err(format!(
                "{} is not a finite number",
                linklab_kin::human::quoted(t)
            ));
        }
        Ok(v / self.factor(q))
    }
}

/// `pi`, `-pi`, `pi/2`, `2pi`, `-3*pi/4` → radians.
fn parse_pi(t: &str) -> Option<f64> {
    let t = t.to_ascii_lowercase().replace(' ', "").replace('π', "pi");
    let (num, den) = match t.split_once('/') {
        Some((a, b)) => (a.to_string(), b.parse::<f64>().ok()?),
        None => (t.clone(), 1.0),
    };
    let coef = num.strip_suffix("pi")?.trim_end_matches('*');
    let k = match coef {
        "" | "+" => 1.0,
        "-" => -1.0,
        c => c.parse::<f64>().ok()?,
    };
    Some(k * std::f64::consts::PI / den)
}

/// A compact display string: 6 decimals at most, trailing zeros dropped, `-0` shown as `0`.
pub fn format_number(v: f64) -> String {
    if !v.is_finite() {
        return format!("{v}");
    }
    let s = format!("{v:.6}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".into()
    } else {
        s.into()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn degrees_round_trip_and_pi_forms() {
        let u = Units::default();
        assert_eq!(u.show(Quantity::Angle, std::f64::consts::FRAC_PI_2), "90");
        assert!(
            (u.parse(Quantity::Angle, "90").unwrap() - std::f64::consts::FRAC_PI_2).abs() < 1e-15
        );
        assert_eq!(
            u.parse(Quantity::Angle, "-pi/2").unwrap(),
            -std::f64::consts::FRAC_PI_2
        );
        assert_eq!(
            u.parse(Quantity::Angle, "2pi").unwrap(),
            2.0 * std::f64::consts::PI
        );
        assert!(u.parse(Quantity::Length, "pi").is_err());
        assert!(u
            .parse(Quantity::Angle, "abc")
            .unwrap_err()
            .contains("not a number"));
        assert!(u.parse(Quantity::Angle, "inf").is_err());
        let mm = Units {
            degrees: false,
            millimetres: true,
        };
        assert_eq!(mm.parse(Quantity::Length, "431.8").unwrap(), 0.4318);
        assert_eq!(mm.show(Quantity::Length, 0.4318), "431.8");
        assert_eq!(format_number(-0.0000001), "0");
    }
}
