//! Reading a DH table pasted from a spreadsheet: tab- or comma-separated rows, one per link.
//! Without a header the columns are `a, α, d, θ[, joint]`; with one, columns are found by name
//! (`a`, `alpha`/`α`, `d`, `theta`/`θ`, `offset`, `joint`/`type` (R/P), `min`, `max`, `name`).

use linklab_kin::robot::{default_qlim, JointType, Link};

use crate::units::{Quantity, Units};

#[derive(Clone, Copy, PartialEq)]
enum Col {
    Name,
    A,
    Alpha,
    D,
    Theta,
    Offset,
    Joint,
    Min,
    Max,
}

fn column(header: &str) -> Option<Col> {
    let h = header.trim().to_lowercase();
    let h = h.split(['(', '[', ' ']).next().unwrap_or("");
    Some(match h {
        "name" | "link" => Col::Name,
        "a" | "a_i" | "a_{i-1}" => Col::A,
        "alpha" | "α" | "alpha_i" | "twist" => Col::Alpha,
        "d" | "d_i" => Col::D,
        "theta" | "θ" | "theta_i" => Col::Theta,
        "offset" => Col::Offset,
        "joint" | "type" | "sigma" => Col::Joint,
        "min" | "qmin" | "lo" | "lower" => Col::Min,
        "max" | "qmax" | "hi" | "upper" => Col::Max,
        _ => return None,
    })
}

fn split(line: &str) -> Vec<&str> {
    if line.contains('\t') {
        line.split('\t').collect()
    } else {
        line.split([',', ';']).collect()
    }
}

/// Parses pasted rows into links (values in the display `units`). Every bad cell is reported
/// with its row and column; nothing is returned unless the whole table reads.
pub fn parse_dh_table(text: &str, units: Units) -> Result<Vec<Link>, String> {
    let rows: Vec<&str> = text.lines().filter(|l| !l.trim().is_empty()).collect();
    let first = rows.first().ok_or("paste at least one row: a, α, d, θ")?;
    let first_cells = split(first);
    let is_header = first_cells.iter().any(|c| {
        !c.trim().is_empty() && units.parse(Quantity::Plain, c).is_err() && column(c).is_some()
    });
    let (cols, data) = if is_header {
        let cols: Vec<Option<Col>> = first_cells.iter().map(|c| column(c)).collect();
        (cols, &rows[1..])
    } else {
        (
            vec![
                Some(Col::A),
                Some(Col::Alpha),
                Some(Col::D),
                Some(Col::Theta),
                Some(Col::Joint),
            ],
            &rows[..],
        )
    };
    if data.is_empty() {
        return Err("the table has a header but no rows".into());
    }
    if data.len() > 1000 {
        return Err(format!(
            "{} rows is more than a pasted table may have (1000)",
            data.len()
        ));
    }
    let mut errors = Vec::new();
    let mut links = Vec::new();
    for (r, row) in data.iter().enumerate() {
        let cells = split(row);
        let get = |c: Col| {
            cols.iter()
                .position(|&k| k == Some(c))
                .and_then(|i| cells.get(i))
                .map(|s| s.trim())
                .filter(|s| !s.is_empty())
        };
        let joint = match get(Col::Joint).map(|s| s.to_ascii_lowercase()) {
            None => JointType::Revolute,
            Some(s) if s.starts_with('r') || s == "0" => JointType::Revolute,
            Some(s) if s.starts_with('p') || s == "1" => JointType::Prismatic,
            Some(s) => {
                errors.push(format!(
                    "row {}: joint {} is not R or P",
                    r + 1,
                    linklab_kin::human::quoted(&s)
                ));
                JointType::Revolute
            }
        };
        let joint_q = if joint == JointType::Revolute {
            Quantity::Angle
        } else {
            Quantity::Length
        };
        let mut num = |c: Col, q: Quantity, label: &str| -> Option<f64> {
            let cell = get(c)?;
            match units.parse(q, cell) {
                Ok(v) => Some(v),
                Err(e) => {
                    errors.push(format!("row {}, {label}: {e}", r + 1));
                    None
                }
            }
        };
        let a = num(Col::A, Quantity::Length, "a").unwrap_or(0.0);
        let alpha = num(Col::Alpha, Quantity::Angle, "α").unwrap_or(0.0);
        let d = num(Col::D, Quantity::Length, "d").unwrap_or(0.0);
        let theta = num(Col::Theta, Quantity::Angle, "θ").unwrap_or(0.0);
        let offset = num(Col::Offset, joint_q, "offset").unwrap_or(0.0);
        let [lo, hi] = default_qlim(joint);
        let qlim = [
            num(Col::Min, joint_q, "min").unwrap_or(lo),
            num(Col::Max, joint_q, "max").unwrap_or(hi),
        ];
        let name = get(Col::Name)
            .map(str::to_string)
            .unwrap_or_else(|| format!("L{}", r + 1));
        let mut link = Link::new(name, joint, a, alpha, d, theta);
        link.offset = offset;
        link.qlim = qlim;
        link.home = 0.0f64.clamp(qlim[0].min(qlim[1]), qlim[1].max(qlim[0]));
        link.color =
            Some(linklab_kin::scene::PALETTE[r % linklab_kin::scene::PALETTE.len()].to_string());
        links.push(link);
    }
    if errors.is_empty() {
        Ok(links)
    } else {
        Err(errors.join("\n"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plain_rows_in_display_units() {
        let links =
            parse_dh_table("0\t90\t0.6718\t0\n0.4318\t0\t0\t0\n", Units::default()).unwrap();
        assert_eq!(links.len(), 2);
        assert!((links[0].alpha - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
        assert_eq!(links[0].d, 0.6718);
        assert_eq!(links[1].a, 0.4318);
    }

    #[test]
    fn header_picks_columns_and_joint_types() {
        let links = parse_dh_table(
            "name,theta,d,a,alpha,type\nbase,0,0.3,0,-90,R\nslide,0,0,0.1,0,P",
            Units::default(),
        )
        .unwrap();
        assert_eq!(links[0].name, "base");
        assert_eq!(links[0].d, 0.3);
        assert_eq!(links[1].joint, JointType::Prismatic);
        assert_eq!(links[1].a, 0.1);
        assert_eq!(links[1].qlim, [-1.0, 1.0]);
    }

    #[test]
    fn every_bad_cell_is_reported() {
        let e = parse_dh_table("0,x,0,0\n1,0,y,0,Q", Units::default()).unwrap_err();
        assert!(e.contains("row 1, α"), "{e}");
        assert!(e.contains("row 2, d"), "{e}");
        assert!(e.contains("row 2: joint \"q\""), "{e}");
        assert!(parse_dh_table("  \n", Units::default()).is_err());
    }
}
