//! Inverse kinematics and moves: a target pose, IK that says how it ended (the solution shown as
//! the ghost arm), and a timed quintic move to it with playback and its path in the view. Its
//! joint and torque plots are the trajectory panel's: "Add to way-points", then "Compute".

use leptos::prelude::*;
use linklab_kin::trajectory::JointTrajectory;

use crate::components::player;
use crate::ctx::{Ctx, Overlay};
use crate::plan;
use crate::playback::Playhead;
use crate::units::Quantity;
use linklab_kin::pose::pose_from_xyz_rpy;

/// Samples in a planned move.
const MOVE_SAMPLES: usize = 121;

#[component]
pub fn Motion() -> impl IntoView {
    let ctx = expect_context::<Ctx>();
    let fields: [RwSignal<String>; 6] = std::array::from_fn(|_| RwSignal::new(String::new()));
    let position_only = RwSignal::new(false);
    let duration = RwSignal::new("2".to_string());
    let status = RwSignal::new(String::new());
    let planned = RwSignal::new(None::<JointTrajectory>);
    let head = RwSignal::new(Playhead::new(0.0));
    let token = StoredValue::new(0u32);

    let fill_from_current = move || {
        let units = ctx.units.get_untracked();
        ctx.kin.with_untracked(|(r, _, _)| {
            for k in 0..3 {
                fields[k].set(units.show(Quantity::Length, r.position_m[k]));
                fields[k + 3].set(units.show(Quantity::Angle, r.rpy_rad[k]));
            }
        });
    };
    fill_from_current();

    let read_target = move || -> Result<linklab_kin::Pose, String> {
        let units = ctx.units.get_untracked();
        let names = ["x", "y", "z", "roll", "pitch", "yaw"];
        let mut v = [0.0; 6];
        for k in 0..6 {
            let q = if k < 3 {
                Quantity::Length
            } else {
                Quantity::Angle
            };
            v[k] = units
                .parse(q, &fields[k].get_untracked())
                .map_err(|e| format!("target {}: {e}", names[k]))?;
        }
        Ok(pose_from_xyz_rpy([v[0], v[1], v[2]], [v[3], v[4], v[5]]))
    };

    // Solve; on success optionally plan the move there. Returns the solution when reached.
    let solve = move || -> Option<Vec<f64>> {
        let target = match read_target() {
            Ok(t) => t,
            Err(e) => {
                ctx.fail(e);
                return None;
            }
        };
        ctx.error.set(None);
        let q0 = ctx.store.with_untracked(|s| s.q().to_vec());
        let r = ctx
            .store
            .with_untracked(|s| plan::solve(s.model(), target, position_only.get_untracked(), &q0));
        let units = ctx.units.get_untracked();
        status.set(plan::describe(
            &r,
            units.symbol(Quantity::Length),
            units.factor(Quantity::Length),
        ));
        ctx.overlay.update(|o| o.target = Some(target));
        r.status.reached().then_some(r.q)
    };

    let stop = move || head.update(|h| h.playing = false);
    let play = move |traj: JointTrajectory| {
        let t_end = traj.t.last().copied().unwrap_or(0.0);
        head.set(Playhead::new(0.0));
        player::play(head, token, (0.0, t_end), move |t| {
            player::show_joints(ctx, &traj.t, &traj.q, t)
        });
    };

    // Solving previews the solution as the ghost arm; "Move there" moves the arm.
    let solve_click = move |_| {
        let q = solve();
        if q.is_some() {
            status.update(|s| {
                s.push_str(" Shown as the ghost arm: Move there to go, or Add to way-points.")
            });
        }
        ctx.overlay.update(|o| o.ghost_q = q);
    };
    let add_to_waypoints = move |_| match read_target() {
        Ok(t) => ctx.act(|s| s.add_pose_waypoint(&t)),
        Err(e) => ctx.fail(e),
    };
    let move_click = move |_| {
        let Some(qf) = solve() else { return };
        let secs = match plan::parse_duration(&duration.get_untracked()) {
            Ok(d) => d,
            Err(e) => {
                ctx.fail(e);
                return;
            }
        };
        let (traj, path) = ctx
            .store
            .with_untracked(|s| plan::joint_move(s.model(), s.q(), &qf, secs, MOVE_SAMPLES));
        let waypoints = vec![path[0], path[path.len() - 1]];
        ctx.overlay.update(|o| {
            o.path = path;
            o.waypoints = waypoints;
            o.ghost_q = None;
        });
        planned.set(Some(traj.clone()));
        play(traj);
    };
    let replay = move |_| {
        if let Some(traj) = planned.get_untracked() {
            play(traj);
        }
    };
    let clear = move |_| {
        stop();
        planned.set(None);
        ctx.overlay.set(Overlay::default());
        status.set(String::new());
    };

    let field = move |k: usize, label: &'static str| {
        let q = if k < 3 {
            Quantity::Length
        } else {
            Quantity::Angle
        };
        view! {
            <label class="field">
                {label}
                <input type="text" inputmode="decimal" aria-label=move || format!("Target {label} ({})", ctx.units.get().symbol(q))
                    prop:value=move || fields[k].get() on:input=move |ev| fields[k].set(event_target_value(&ev)) />
            </label>
        }
    };

    view! {
        <h2>"Inverse kinematics and moves"</h2>
        <div class="target-grid">
            {field(0, "x")} {field(1, "y")} {field(2, "z")}
            {field(3, "roll")} {field(4, "pitch")} {field(5, "yaw")}
        </div>
        <div class="file-actions">
            <label><input type="checkbox" prop:checked=move || position_only.get()
                on:change=move |ev| position_only.set(event_target_checked(&ev)) />" position only"</label>
            <button on:click=move |_| fill_from_current()>"Use current pose"</button>
            <button on:click=solve_click>"Solve IK"</button>
            <label>"in " <input type="text" class="short" aria-label="Move duration (s)" prop:value=move || duration.get()
                on:input=move |ev| duration.set(event_target_value(&ev)) /> " s"</label>
            <button on:click=move_click>"Move there"</button>
            <button on:click=add_to_waypoints>"Add to way-points"</button>
            <button on:click=replay disabled=move || planned.with(Option::is_none)>"Replay"</button>
            <button on:click=move |_| stop()>"Stop"</button>
            <button on:click=clear>"Clear"</button>
        </div>
        <p aria-live="polite" data-testid="ik-status" class="ik-status">{move || status.get()}</p>
    }
}
