//! The generic rank of the masked Jacobian rows: how many task directions the arm can move in
//! at all (a planar arm has three), so that conditioning ignores the ones it never can.

use super::linalg::{masked_gram, numerical_rank};
use crate::data::Data;
use crate::fk::frames_into;
use crate::jacobian::fill_from_frames;
use crate::model::Model;
use crate::rng::SplitMix64;

/// The arm's generic rank for the masked rows (row weights `w`): the largest numerical rank at
/// two fixed pseudo-random configurations within the limits. Allocates a [`Data`].
pub(crate) fn generic_rank(model: &Model, w: &[f64; 6]) -> usize {
    generic_rank_with(model, &mut Data::new(model), w)
}

/// [`generic_rank`], cached in `data` per mask (computing it overwrites the frames, the
/// Jacobian and the trial configuration).
pub(crate) fn cached_rank(model: &Model, data: &mut Data, w: &[f64; 6]) -> usize {
    let key = w.iter().enumerate().fold(
        0usize,
        |k, (r, &wr)| if wr != 0.0 { k | (1 << r) } else { k },
    );
    if data.ik.rank_cache[key] == 0xFF {
        let r = generic_rank_with(model, data, w);
        data.ik.rank_cache[key] = r as u8;
    }
    data.ik.rank_cache[key] as usize
}

fn generic_rank_with(model: &Model, data: &mut Data, w: &[f64; 6]) -> usize {
    /// Seed of the two sample configurations (fixed: the rank is a property of the arm).
    const SAMPLE_SEED: u64 = 0x1234_5678_9ABC_DEF0;
    let mut rng = SplitMix64::new(SAMPLE_SEED);
    let mut rank = 0;
    let q = &mut data.ik.q_trial;
    for _ in 0..2 {
        rng.config_within_limits(model, q);
        let t = frames_into(model, q, &mut data.t_world_frames);
        fill_from_frames(model, &data.t_world_frames, &t, &mut data.jacob0);
        rank = rank.max(numerical_rank(&masked_gram(&data.jacob0, w)));
    }
    rank
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::presets;

    #[test]
    fn planar_arms_move_in_three_directions_and_six_axis_arms_in_six() {
        let full = [1.0; 6];
        let position = [1.0, 1.0, 1.0, 0.0, 0.0, 0.0];
        let planar = Model::new(presets::robot("planar3").unwrap()).unwrap();
        // x, y and rotation about z.
        assert_eq!(generic_rank(&planar, &full), 3);
        assert_eq!(generic_rank(&planar, &position), 2);
        let puma = Model::new(presets::robot("puma560").unwrap()).unwrap();
        let mut data = Data::new(&puma);
        assert_eq!(cached_rank(&puma, &mut data, &full), 6);
        assert_eq!(cached_rank(&puma, &mut data, &position), 3);
        assert_eq!(data.ik.rank_cache[0b11_1111], 6);
    }
}
