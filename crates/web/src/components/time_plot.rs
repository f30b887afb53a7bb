//! A time plot of one quantity for every joint: lines, ticks, legend, a cursor at the playback
//! time (on a layer of its own), scrubbing, hover values, shaded spans (where a torque limit was
//! reached) and PNG / SVG export. The trajectory and simulation panels draw theirs with it.

use std::sync::Arc;

use leptos::prelude::*;
use linklab_kin::robot::{JointType, Link};
use linklab_kin::trajectory::plan::PlannedTrajectory;
use wasm_bindgen::JsCast;

use crate::browser;
use crate::ctx::Ctx;
use crate::markup::time_plot::{legend_html, svg_body, LegendKey, PlotData, H, MB, ML, MR, MT, W};
use crate::playback::{sample_index, Playhead};
use crate::plot::{ticks, PlotScale};
use crate::units::{format_number, Quantity, Units};

/// Samples a plot can draw: times (s) and, per [`Series`], one row of joint values per sample.
pub trait Sampled: Send + Sync {
    fn times(&self) -> &[f64];
    /// The rows of `series` (SI units); empty when this source has none.
    fn rows(&self, series: Series) -> &[Vec<f64>];
    /// Time spans (s) to shade in the plot of `series`.
    fn spans(&self, _series: Series) -> &[(f64, f64)] {
        &[]
    }
}

/// The first and last sample times (s); (0, 0) when there is none.
pub fn span(p: &dyn Sampled) -> (f64, f64) {
    let t = p.times();
    (
        t.first().copied().unwrap_or(0.0),
        t.last().copied().unwrap_or(0.0),
    )
}

impl Sampled for PlannedTrajectory {
    fn times(&self) -> &[f64] {
        &self.samples.t
    }
    fn rows(&self, series: Series) -> &[Vec<f64>] {
        match series {
            Series::Position => &self.samples.q,
            Series::Velocity => &self.samples.qd,
            Series::Acceleration => &self.samples.qdd,
            Series::Torque => &self.tau,
            _ => &[],
        }
    }
}

/// One quantity plotted against time.
#[derive(Clone, Copy, PartialEq)]
pub enum Series {
    Position,
    Velocity,
    Acceleration,
    Torque,
    /// A simulation's joint values.
    Simulated,
    /// Reference minus simulated joint values.
    TrackingError,
    /// The torque a simulation applied (after the torque limits).
    Command,
}

impl Series {
    /// The trajectory panel's plots.
    pub const PLANNED: [Series; 4] = [
        Series::Position,
        Series::Velocity,
        Series::Acceleration,
        Series::Torque,
    ];
    /// The simulation panel's plots.
    pub const SIMULATED: [Series; 3] = [Series::Simulated, Series::TrackingError, Series::Command];

    pub fn title(self) -> &'static str {
        match self {
            Series::Position => "Joint position",
            Series::Velocity => "Joint velocity",
            Series::Acceleration => "Joint acceleration",
            Series::Torque => "Joint torque",
            Series::Simulated => "Simulated joint values",
            Series::TrackingError => "Tracking error",
            Series::Command => "Commanded torque",
        }
    }

    fn file(self) -> &'static str {
        match self {
            Series::Position => "joint-position",
            Series::Velocity => "joint-velocity",
            Series::Acceleration => "joint-acceleration",
            Series::Torque => "joint-torque",
            Series::Simulated => "simulated-position",
            Series::TrackingError => "tracking-error",
            Series::Command => "commanded-torque",
        }
    }

    fn is_torque(self) -> bool {
        matches!(self, Series::Torque | Series::Command)
    }

    /// Display factor for joint `l` (angles or lengths in display units; torques as they are).
    fn factor(self, l: &Link, units: Units) -> f64 {
        match (self.is_torque(), l.joint) {
            (true, _) => 1.0,
            (_, JointType::Revolute) => units.factor(Quantity::Angle),
            (_, JointType::Prismatic) => units.factor(Quantity::Length),
        }
    }

    /// The unit of joint `l`'s values (the hover read-out's).
    fn joint_unit(self, l: &Link, units: Units) -> String {
        if self.is_torque() {
            return match l.joint {
                JointType::Revolute => "N·m",
                JointType::Prismatic => "N",
            }
            .into();
        }
        let symbol = units.symbol(match l.joint {
            JointType::Revolute => Quantity::Angle,
            JointType::Prismatic => Quantity::Length,
        });
        match self {
            Series::Velocity => format!("{symbol}/s"),
            Series::Acceleration => format!("{symbol}/s²"),
            _ => symbol.into(),
        }
    }

    fn unit(self, units: Units) -> String {
        let (a, l) = (
            units.symbol(Quantity::Angle),
            units.symbol(Quantity::Length),
        );
        match self {
            Series::Velocity => format!("{a}/s | {l}/s"),
            Series::Acceleration => format!("{a}/s² | {l}/s²"),
            _ if self.is_torque() => "N·m | N".into(),
            _ => format!("{a} | {l}"),
        }
    }
}

/// At most this many points per drawn line (the source may hold many more samples).
pub const MAX_POINTS: usize = 500;

/// A plot of `series` from `current`, its title after `prefix` (redrawn when it or the units
/// change; playback only moves the cursor at `head`). Type-erased arguments, so that every plot shares one copy of
/// this code.
pub fn time_plot(
    ctx: Ctx,
    prefix: &'static str,
    series: Series,
    current: Signal<Option<Arc<dyn Sampled>>>,
    head: RwSignal<Playhead>,
    hover: RwSignal<String>,
    scrub_to: Callback<f64>,
) -> impl IntoView {
    let current = move || current.get();
    let svg_ref = NodeRef::<leptos::svg::Svg>::new();
    // The joints whose curves the legend has hidden (by index).
    let hidden = RwSignal::new(Vec::<usize>::new());
    let drawing = Memo::new(move |_| {
        let hidden = hidden.get();
        let p = current()?;
        let units = ctx.units.get();
        let links = ctx.with_robot(|r| r.links.clone());
        let factors: Vec<f64> = links.iter().map(|l| series.factor(l, units)).collect();
        let t = p.times();
        let (t0, t1) = (t.first().copied()?, t.last().copied()?);
        let step = (t.len() / MAX_POINTS).max(1);
        // Decimated first: only the drawn points are scaled (the range still covers every sample).
        let all = p.rows(series);
        let scale_of =
            |row: &Vec<f64>| -> Vec<f64> { row.iter().zip(&factors).map(|(v, k)| v * k).collect() };
        let (lo, hi) = all
            .iter()
            .flat_map(|r| r.iter().zip(&factors).map(|(v, k)| v * k))
            .filter(|v| v.is_finite())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                (a.min(v), b.max(v))
            });
        let range = PlotScale::of(&[t1 - t0], &[vec![lo, hi]]);
        let ts: Vec<f64> = t.iter().step_by(step).map(|x| x - t0).collect();
        let rs: Vec<Vec<f64>> = all.iter().step_by(step).map(scale_of).collect();
        let (pw, ph) = (W - ML - MR, H - MT - MB);
        let y = |v: f64| MT + ph - (v - range.lo) / (range.hi - range.lo) * ph;
        let x = |tt: f64| ML + (tt - t0) / (t1 - t0).max(1e-9) * pw;
        let color = |j: usize| linklab_kin::scene::PALETTE[j % linklab_kin::scene::PALETTE.len()];
        Some(PlotData {
            lines: (0..links.len())
                .filter(|j| !hidden.contains(j))
                .map(|j| (range.polyline(&ts, &rs, j, pw, ph), color(j)))
                .collect(),
            y_ticks: ticks(range.lo, range.hi, 4)
                .into_iter()
                .map(|v| (y(v), format_number(v)))
                .collect(),
            x_ticks: ticks(t0, t1, 5)
                .into_iter()
                .map(|v| (x(v), format_number(v)))
                .collect(),
            spans: p
                .spans(series)
                .iter()
                .map(|&(a, b)| (x(a), (x(b) - x(a)).max(1.0)))
                .collect(),
            legend: links
                .iter()
                .enumerate()
                .map(|(j, l)| LegendKey {
                    name: l.name.clone(),
                    color: color(j),
                    shown: !hidden.contains(&j),
                })
                .collect(),
            unit: series.unit(units),
        })
    });
    let cursor_x = move || {
        let p = current().filter(|p| !p.times().is_empty())?;
        let (t0, t1) = span(&*p);
        Some(ML + (head.get().t - t0) / (t1 - t0).max(1e-9) * (W - ML - MR))
    };
    let time_at = move |ev: &web_sys::MouseEvent| -> Option<f64> {
        let svg = svg_ref.get()?;
        let el: &web_sys::Element = svg.unchecked_ref();
        let rect = el.get_bounding_client_rect();
        let frac = ((ev.client_x() as f64 - rect.left()) / rect.width() * W - ML) / (W - ML - MR);
        let p = current().filter(|p| !p.times().is_empty())?;
        let (t0, t1) = span(&*p);
        Some(t0 + frac.clamp(0.0, 1.0) * (t1 - t0))
    };
    let describe = move |t: f64| -> String {
        let Some(p) = current() else {
            return String::new();
        };
        let k = sample_index(p.times(), t);
        let units = ctx.units.get_untracked();
        let links = ctx.store.with_untracked(|s| s.robot().links.clone());
        let row = p.rows(series).get(k).cloned().unwrap_or_default();
        let values: Vec<String> = links
            .iter()
            .zip(&row)
            .map(|(l, v)| {
                let value = format_number(v * series.factor(l, units));
                format!("{} {value} {}", l.name, series.joint_unit(l, units))
            })
            .collect();
        format!(
            "{} at t = {} s: {}",
            series.title(),
            format_number(p.times()[k]),
            values.join(", ")
        )
    };
    // The plot's SVG markup, as exported.
    let markup = move || {
        svg_ref
            .get()
            .map(|svg| svg.unchecked_ref::<web_sys::Element>().outer_html())
    };
    let export_svg = move |_| {
        if let Some(svg) = markup() {
            let file = format!("{}.svg", series.file());
            if let Err(e) = browser::download(&file, &svg, "image/svg+xml") {
                ctx.fail(e);
            }
        }
    };
    let export_png = move |_| {
        if let Some(svg) = markup() {
            let file = format!("{}.png", series.file());
            if let Err(e) = browser::download_svg_as_png(&file, &svg, W as u32, H as u32) {
                ctx.fail(e);
            }
        }
    };
    view! {
        <figure class="tplot" aria-label=format!("{prefix}{}", series.title())>
            <figcaption>
                {prefix}{series.title()} <span class="unit">{move || drawing.with(|d| d.as_ref().map(|d| format!(" ({})", d.unit)).unwrap_or_default())}</span>
                <button on:click=export_png>"Export PNG"</button>
                <button on:click=export_svg>"Export SVG"</button>
            </figcaption>
            <div class="tplot-area">
            <svg node_ref=svg_ref xmlns="http://www.w3.org/2000/svg" viewBox=format!("0 0 {W} {H}") width=W height=H role="img"
                aria-label=format!("{prefix}{} against time", series.title())
                on:pointerdown=move |ev| { if let Some(t) = time_at(&ev) { scrub_to.run(t); } }
                on:pointermove=move |ev| {
                    if let Some(t) = time_at(&ev) {
                        hover.set(describe(t));
                        if ev.buttons() & 1 == 1 { scrub_to.run(t); }
                    }
                }>
                <rect x="0" y="0" width=W height=H fill="#151922" />
                <g inner_html=move || drawing.with(|d| d.as_ref().map(svg_body).unwrap_or_default())></g>
            </svg>
            // The cursor on a layer of its own, so that playback moves it without repainting
            // the plot's lines.
            <svg class="tplot-cursor" viewBox=format!("0 0 {W} {H}") aria-hidden="true">
                {move || cursor_x().map(|x| view! { <line class="cursor" x1=x x2=x y1=MT y2=H - MB stroke="#ffffff" stroke-width="1" /> })}
            </svg>
            </div>
            <p class="legend" inner_html=move || drawing.with(|d| d.as_ref().map(legend_html).unwrap_or_default())
                on:click=move |ev| {
                    if let Some((_, j)) = browser::indexed_target(&ev, "data-joint") {
                        hidden.update(|h| match h.iter().position(|&k| k == j) {
                            Some(at) => { h.remove(at); }
                            None => h.push(j),
                        });
                    }
                }></p>
        </figure>
    }
}
