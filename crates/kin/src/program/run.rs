//! A program run end to end, the same for the app (whose worker plans in slices) and
//! `linklab program`: read and timed ([`prepare`]), planned, then its grips resolved and the
//! carried loads added to the torques ([`finish`]).

use super::compile::{compile, Compiled};
use super::error::ProgramError;
use super::grip::{add_carried_loads, carries, Carry};
use super::parse::parse;
use crate::model::Model;
use crate::trajectory::plan::{plan, PlannedTrajectory};

/// A planned program: its way-points (with their lines), the samples and torques, and what it
/// carries when.
#[derive(Clone, Debug, PartialEq)]
pub struct ProgramRun {
    pub compiled: Compiled,
    pub plan: PlannedTrajectory,
    pub carries: Vec<Carry>,
}

/// The program `text` read for `model` and timed from `q_start` (rad or m).
pub fn prepare(model: &Model, text: &str, q_start: &[f64]) -> Result<Compiled, ProgramError> {
    compile(model, &parse(text, model)?, q_start)
}

/// The planned program's grips and releases on the design's objects, and the torques with what
/// it carries.
pub fn finish(
    model: &Model,
    compiled: Compiled,
    mut plan: PlannedTrajectory,
) -> Result<ProgramRun, ProgramError> {
    let objects = &model.robot().objects;
    let carries = carries(model, objects, &plan, &compiled.events)?;
    add_carried_loads(model, objects, &mut plan, &carries);
    Ok(ProgramRun {
        compiled,
        plan,
        carries,
    })
}

/// [`prepare`], plan and [`finish`] in one go.
pub fn run(model: &Model, text: &str, q_start: &[f64]) -> Result<ProgramRun, ProgramError> {
    let compiled = prepare(model, text, q_start)?;
    let planned = plan(model, &compiled.spec, q_start);
    finish(model, compiled, planned)
}
