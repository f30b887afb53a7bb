//! Plot geometry for the time plots: the value range of a set of joint series and each joint's
//! polyline in a `width` × `height` box (SVG user units, y down), and the escaping of text put
//! into markup. Plain Rust.

/// The ranges a plot shows: values `lo..hi` (never empty) over times `0..t_max` (s).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlotScale {
    pub lo: f64,
    pub hi: f64,
    pub t_max: f64,
}

impl PlotScale {
    /// The range of every finite value in `series` (one row per sample), widened by ±1 when flat
    /// or empty, over the last time of `t`.
    pub fn of(t: &[f64], series: &[Vec<f64>]) -> PlotScale {
        let (lo, hi) = series
            .iter()
            .flatten()
            .filter(|v| v.is_finite())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
                (a.min(v), b.max(v))
            });
        // NaN-aware on purpose: an empty series leaves lo = ∞, hi = −∞.
        let (lo, hi) = if (hi - lo).is_nan() || hi - lo < 1e-12 {
            let mid = if lo.is_finite() { 0.5 * (lo + hi) } else { 0.0 };
            (mid - 1.0, mid + 1.0)
        } else {
            (lo, hi)
        };
        let t_max = t
            .last()
            .copied()
            .filter(|v| v.is_finite())
            .unwrap_or(1.0)
            .max(1e-9);
        PlotScale { lo, hi, t_max }
    }

    /// The SVG `points` of joint `j`'s line through `series`, scaled to `width` × `height`.
    pub fn polyline(
        &self,
        t: &[f64],
        series: &[Vec<f64>],
        j: usize,
        width: f64,
        height: f64,
    ) -> String {
        t.iter()
            .zip(series)
            .filter_map(|(tk, row)| row.get(j).map(|v| (tk, v)))
            .map(|(tk, v)| {
                format!(
                    "{:.1},{:.1}",
                    tk / self.t_max * width,
                    height - (v - self.lo) / (self.hi - self.lo) * height
                )
            })
            .collect::<Vec<_>>()
            .join(" ")
    }
}

/// `text` with `& < > " '` escaped, for markup.
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

/// Tick values for an axis over `lo..=hi`: a 1-2-5 step giving about `count` ticks, every tick
/// inside the range.
pub fn ticks(lo: f64, hi: f64, count: usize) -> Vec<f64> {
    if !lo.is_finite() || !hi.is_finite() || hi <= lo || count == 0 {
        return Vec::new();
    }
    let raw = (hi - lo) / count as f64;
    let e = 10f64.powf(raw.log10().floor());
    let step = e * match raw / e {
        m if m < 1.5 => 1.0,
        m if m < 3.5 => 2.0,
        m if m < 7.5 => 5.0,
        _ => 10.0,
    };
    let first = (lo / step).ceil() as i64;
    let last = (hi / step).floor() as i64;
    (first..=last).map(|k| k as f64 * step).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_span_the_box_from_the_lowest_to_the_highest_value() {
        let t = [0.0, 1.0, 2.0];
        let series = vec![vec![0.0, 10.0], vec![1.0, 10.0], vec![-1.0, 10.0]];
        let s = PlotScale::of(&t, &series);
        assert_eq!((s.lo, s.hi, s.t_max), (-1.0, 10.0, 2.0));
        assert_eq!(
            s.polyline(&t, &series, 1, 100.0, 50.0),
            "0.0,0.0 50.0,0.0 100.0,0.0"
        );
        assert_eq!(
            s.polyline(&t, &series, 0, 110.0, 110.0).split(' ').nth(2),
            Some("110.0,110.0")
        );
    }

    #[test]
    fn a_flat_or_empty_series_gets_a_unit_range_and_non_finite_values_are_ignored() {
        let s = PlotScale::of(&[0.0, 1.0], &[vec![3.0], vec![3.0]]);
        assert_eq!((s.lo, s.hi), (2.0, 4.0));
        let s = PlotScale::of(&[], &[]);
        assert_eq!((s.lo, s.hi, s.t_max), (-1.0, 1.0, 1.0));
        let s = PlotScale::of(&[0.0, 1.0], &[vec![f64::NAN], vec![2.0]]);
        assert_eq!((s.lo, s.hi), (1.0, 3.0));
    }

    #[test]
    fn ticks_are_round_steps_inside_the_range() {
        assert_eq!(
            ticks(0.0, 1.0, 5),
            vec![0.0, 0.2, 0.4, 0.6000000000000001, 0.8, 1.0]
        );
        let t = ticks(-3.7, 12.2, 4);
        assert_eq!(t, vec![0.0, 5.0, 10.0]);
        assert!(ticks(1.0, 1.0, 5).is_empty());
        assert!(ticks(0.0, f64::NAN, 5).is_empty());
    }
}
