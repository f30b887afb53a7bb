//! The playback clock of a planned trajectory: wall time × speed, stopping or looping at the end,
//! and which sample to show at a time. Plain Rust.

/// The speeds the "Speed" select offers.
pub const SPEEDS: [f64; 6] = [0.1, 0.25, 0.5, 1.0, 2.0, 4.0];

/// Where playback is (s) and how it runs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Playhead {
    pub t: f64,
    pub playing: bool,
    pub speed: f64,
    pub looping: bool,
}

impl Playhead {
    pub fn new(t0: f64) -> Playhead {
        Playhead {
            t: t0,
            playing: false,
            speed: 1.0,
            looping: false,
        }
    }

    /// Advances by `dt_wall_s` seconds of wall time on a trajectory spanning `t0..=t1` (s): at the
    /// end it stops there, or wraps to the start when looping.
    pub fn advance(&mut self, dt_wall_s: f64, t0: f64, t1: f64) {
        // NaN-aware: a NaN step does not move playback either.
        if !self.playing || dt_wall_s.is_nan() || dt_wall_s <= 0.0 {
            return;
        }
        let span = t1 - t0;
        let t = self.t + dt_wall_s * self.speed;
        if t <= t1 {
            self.t = t;
        } else if self.looping && span > 0.0 {
            self.t = t0 + (t - t0) % span;
        } else {
            self.t = t1;
            self.playing = false;
        }
    }
}

/// The last sample at or before `t` (the first when `t` is earlier); `times` increasing.
pub fn sample_index(times: &[f64], t: f64) -> usize {
    times.partition_point(|&x| x <= t).saturating_sub(1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn playback_follows_wall_time_at_its_speed_and_stops_or_loops_at_the_end() {
        let mut p = Playhead::new(0.0);
        p.advance(0.5, 0.0, 2.0);
        assert_eq!(p.t, 0.0, "paused playback does not move");
        p.playing = true;
        p.speed = 4.0;
        // 60 frames of 1/60 s at 4×: 4 s of trajectory, no drift.
        let mut q = Playhead {
            t: 0.0,
            looping: true,
            ..p
        };
        for _ in 0..60 {
            q.advance(1.0 / 60.0, 0.0, 10.0);
        }
        assert!((q.t - 4.0).abs() < 1e-12, "{}", q.t);
        p.advance(1.0, 0.0, 2.0);
        assert_eq!((p.t, p.playing), (2.0, false), "stops at the end");
        let mut l = Playhead {
            t: 1.5,
            playing: true,
            speed: 1.0,
            looping: true,
        };
        l.advance(1.0, 0.0, 2.0);
        assert!((l.t - 0.5).abs() < 1e-12 && l.playing, "wraps when looping");
    }

    #[test]
    fn the_sample_shown_is_the_last_one_not_after_the_time() {
        let t = [0.0, 0.1, 0.2, 0.3];
        assert_eq!(sample_index(&t, -1.0), 0);
        assert_eq!(sample_index(&t, 0.0), 0);
        assert_eq!(sample_index(&t, 0.15), 1);
        assert_eq!(sample_index(&t, 0.3), 3);
        assert_eq!(sample_index(&t, 9.0), 3);
        assert_eq!(sample_index(&[], 1.0), 0);
    }
}
