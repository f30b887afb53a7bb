//! What the components share, provided through Leptos context: the store and the signals
//! derived from it. `app` provides it; every component reads it; it depends on no component.

use std::sync::Arc;

use leptos::prelude::*;
use linklab_kin::trajectory::plan::PlannedTrajectory;
use linklab_kin::{Pose, Robot, ValidationError};

use crate::meshes::Meshes;
use crate::readout::Readout;
use crate::state::{names_field, Store};
use crate::tabs::Tab;
use crate::units::Units;

/// What the viewport draws on top of the arm: the IK target and a planned move.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Overlay {
    pub target: Option<Pose>,
    /// End-effector path of the planned move (world, m).
    pub path: Vec<[f64; 3]>,
    /// Way-points of the planned move (world, m).
    pub waypoints: Vec<[f64; 3]>,
    /// Joint values previewed as the ghost arm (an IK solution the arm has not moved to).
    pub ghost_q: Option<Vec<f64>>,
}

/// A planned trajectory and the plan revision ([`Store::plan_revision`]) it was computed for.
#[derive(Clone)]
pub struct Computed {
    pub plan: Arc<PlannedTrajectory>,
    pub revision: u64,
}

/// Everything the components share.
#[derive(Clone, Copy)]
pub struct Ctx {
    pub store: RwSignal<Store>,
    pub units: RwSignal<Units>,
    /// The last error, each problem with its place in the design (`None` when all is well).
    pub error: RwSignal<Option<ValidationError>>,
    /// The last piece of good news or advice (saved, copied, opened a shared link…).
    pub notice: RwSignal<Option<String>>,
    /// The design's revision: changes on edits, not on slider moves.
    pub revision: Memo<u64>,
    /// What plans are computed from, [`Store::plan_revision`]: not changed by a colour.
    pub plan_revision: Memo<u64>,
    pub overlay: RwSignal<Overlay>,
    /// Frames, tool pose and matrices for the current joint values.
    pub kin: Memo<(Readout, Vec<Pose>, Pose)>,
    /// The 3D view's first frame is on the screen (or the view could not start): the panels
    /// around it are built after it, so that it shows sooner.
    pub first_frame_shown: RwSignal<bool>,
    /// The trajectory panel's last plan (the simulation tracks it while it is current).
    pub plan: RwSignal<Option<Computed>>,
    /// The most workspace-cloud vertices the 3D view draws (`CanvasView::cloud_limit`).
    pub cloud_limit: RwSignal<Option<usize>>,
    /// The sampled workspace the viewport draws (`None`: none).
    pub cloud: RwSignal<Option<Arc<Cloud>>>,
    /// The meshes of an arm imported with its mesh files (empty: none loaded).
    pub meshes: RwSignal<Arc<Meshes>>,
    /// Draw LinkLab's own solids even where the design has visuals.
    pub skeleton: RwSignal<bool>,
    /// The work area's open tab ([`Store::tab`]; opened with [`Ctx::open_tab`]).
    pub tab: Memo<Tab>,
}

/// The workspace cloud the viewport draws (components::workspace).
#[derive(Debug, Default, PartialEq)]
pub struct Cloud {
    /// Line-list vertices for the renderer (`Renderer::set_cloud`).
    pub vertices: Vec<f32>,
    /// Samples taken (drawn or not).
    pub samples: usize,
    /// The whole cloud's vertices before the worker thinned it for this view.
    pub total_vertices: usize,
    /// The colour ramp's legend (HTML).
    pub legend: String,
}

impl Ctx {
    /// Runs a fallible store action, showing its error (or clearing the last one).
    pub fn act(&self, f: impl FnOnce(&mut Store) -> Result<(), ValidationError>) {
        let mut result = Ok(());
        self.store.update(|s| result = f(s));
        self.error.set(result.err());
    }

    /// Shows an error that has no place in the design (storage, files, the browser).
    pub fn fail(&self, message: impl Into<String>) {
        self.error
            .set(Some(ValidationError::single("", message.into())));
    }

    /// Reads the design, re-running the caller when it is edited (not when a joint moves).
    pub fn with_robot<T>(&self, f: impl FnOnce(&Robot) -> T) -> T {
        // Read, not only track: a memo that was never read has not subscribed to the store.
        let _ = self.revision.get();
        self.store.with_untracked(|s| f(s.robot()))
    }

    /// Opens a tab of the work area.
    pub fn open_tab(&self, tab: Tab) {
        if self.tab.get_untracked() != tab {
            self.store.update(|s| s.set_tab(tab));
        }
    }

    /// The last plan, if it was computed for the design as it is now (its plan inputs).
    pub fn current_plan(&self) -> Option<Arc<PlannedTrajectory>> {
        let revision = self.plan_revision.get();
        self.plan.with(|c| {
            c.as_ref()
                .filter(|c| c.revision == revision)
                .map(|c| c.plan.clone())
        })
    }

    /// Whether the current error names the field at `path` (`links[2].alpha`), for marking it.
    pub fn marks(&self, path: &str) -> bool {
        self.error
            .with(|e| e.as_ref().is_some_and(|e| names_field(e, path)))
    }

    /// Marks the inputs under `root` (a template's) whose `data-path` the current error names:
    /// class `invalid` and `aria-invalid`.
    pub fn mark_fields(&self, root: &web_sys::Element) {
        for input in crate::browser::select_all(root, "[data-path]") {
            let bad = input
                .get_attribute("data-path")
                .is_some_and(|p| self.marks(&p));
            let _ = input.class_list().toggle_with_force("invalid", bad);
            let _ = input.set_attribute("aria-invalid", if bad { "true" } else { "false" });
        }
    }
}
