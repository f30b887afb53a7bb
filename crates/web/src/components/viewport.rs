//! The 3D viewport: a canvas drawn by linklab-render (WebGPU, else WebGL2) as one, two or four
//! views (`linklab_render::Layout`), each with its own orbit / pan / zoom and standard view;
//! picking. Redraws only when something changed, at most once per frame.

use std::cell::RefCell;
use std::fmt::Write;
use std::rc::Rc;

use leptos::prelude::*;
use leptos::task::spawn_local;
use linklab_kin::scene::{self, Scene, SceneOptions, LINE_VERTEX_FLOATS};
use linklab_render::camera::{wheel_zoom_factor, Camera, StandardView};
use linklab_render::pick;
use linklab_render::web::{CanvasView, HAS_WEBGL2};
use linklab_render::{Grid, Layout, MAX_VIEWS};
use wasm_bindgen::prelude::Closure;
use wasm_bindgen::JsCast;
use web_sys::{HtmlCanvasElement, HtmlElement};

use crate::browser;
use crate::components::objects::drawn_poses_untracked;
use crate::ctx::Ctx;
use crate::gesture::{CssPoint, Gestures, HeldObject, Motion, Press, Release, Target};
use crate::grab;
use crate::handle;
use crate::labels::{axis_label_at, grid_label};
use crate::markup::viewport::{outline_class, outline_html, Outlines, VIEW_TOOLS_HTML};

/// Cloud vertices uploaded a frame (16,384 of 28 bytes: under 0.5 MB).
const CLOUD_SLICE_VERTICES: usize = 16_384;

#[derive(Default)]
struct ViewState {
    canvas: Option<HtmlCanvasElement>,
    view: Option<CanvasView>,
    layout: Layout,
    /// Each view's camera (the first [`Layout::count`] are drawn).
    cameras: [Camera; MAX_VIEWS],
    /// The view the last press or wheel was over: the one the view buttons turn.
    active: usize,
    /// The standard view each view looks from, until it is orbited (its label).
    looks: [Option<StandardView>; MAX_VIEWS],
    scene: Scene,
    /// What the camera was last fitted to ([`FitKey`]).
    fitted: Option<FitKey>,
    frames_drawn: u64,
    frame_pending: bool,
    /// The pointer gesture in progress ([`gesture`]).
    gestures: Gestures,
    /// The tool's origin (world, m): where the handle is.
    tool: [f32; 3],
    /// The objects' centres as drawn (world, m).
    object_centers: Vec<[f32; 3]>,
    overlay: Option<Overlay>,
    /// What the outlines over the views were last written for.
    outlines: Option<Outlines>,
    /// Run once, after the first drawn frame (see `Ctx::first_frame_shown`).
    on_first_frame: Option<Box<dyn FnOnce()>>,
}

/// Labels over the canvas: the ends of the grid's x and y axes, and the grid's cell size.
struct Overlay {
    x_axis: HtmlElement,
    y_axis: HtmlElement,
    grid_scale: HtmlElement,
    outlines: HtmlElement,
}

impl Overlay {
    /// Puts each axis label at the farthest point of its axis line that shows on the canvas
    /// (hidden when the origin does not) and writes the cell size.
    /// The labels are those of the first view, `w` × `h` css px at the canvas's top left.
    fn update(&self, camera: &Camera, scene: &Scene, (w, h): (f32, f32)) {
        let grid = Grid::of(scene);
        let half = grid.half_m();
        let origin = [0.0, 0.0, grid.z_m];
        for (label, end) in [
            (&self.x_axis, [half, 0.0, grid.z_m]),
            (&self.y_axis, [0.0, half, grid.z_m]),
        ] {
            match axis_label_at(camera, origin, end, w, h) {
                Some((x, y)) => {
                    let style = label.style();
                    let _ = style.set_property("left", &format!("{x:.0}px"));
                    let _ = style.set_property("top", &format!("{y:.0}px"));
                    label.set_hidden(false);
                }
                None => label.set_hidden(true),
            }
        }
        let text = grid_label(grid.spacing_m);
        if self.grid_scale.text_content().as_deref() != Some(text.as_str()) {
            self.grid_scale.set_text_content(Some(&text));
        }
    }
}

type Shared = Rc<RefCell<ViewState>>;

/// What makes the view fit the arm again: another arm (its name, its number of links, its
/// reach to the millimetre) or other meshes. Moving an object, a colour or a mass keeps the
/// user's camera.
#[derive(Clone, Debug, PartialEq)]
struct FitKey {
    name: String,
    links: usize,
    reach_mm: i64,
    meshes: usize,
}

impl FitKey {
    fn of(model: &linklab_kin::Model, meshes: usize) -> FitKey {
        FitKey {
            name: model.robot().name.clone(),
            links: model.dof(),
            reach_mm: (scene::arm_reach(model) * 1000.0).round() as i64,
            meshes,
        }
    }
}

/// The canvas's CSS size (px), the space pointer positions are in.
fn css_size(canvas: &HtmlCanvasElement) -> (f32, f32) {
    (canvas.client_width() as f32, canvas.client_height() as f32)
}

impl ViewState {
    /// View `index`'s rectangle on the canvas, `[x, y, width, height]` css px.
    fn rect(&self, index: usize) -> [f32; 4] {
        let (w, h) = self.canvas.as_ref().map_or((1.0, 1.0), css_size);
        self.layout.rect(index, w, h)
    }

    /// The view under `p` (css px on the canvas).
    fn view_at(&self, p: CssPoint) -> usize {
        let (w, h) = self.canvas.as_ref().map_or((1.0, 1.0), css_size);
        self.layout.hit(p.0 as f32, p.1 as f32, w, h).0
    }

    /// `p` in view `index`'s own coordinates, and that view's size (css px).
    fn local(&self, index: usize, p: CssPoint) -> (f32, f32, f32, f32) {
        let [x0, y0, w, h] = self.rect(index);
        (p.0 as f32 - x0, p.1 as f32 - y0, w.max(1.0), h.max(1.0))
    }

    /// View `index`'s width / height.
    fn aspect(&self, index: usize) -> f32 {
        let [.., w, h] = self.rect(index);
        w.max(1.0) / h.max(1.0)
    }

    /// Fits view `index` to the scene, keeping its viewing direction.
    fn fit(&mut self, index: usize) {
        let a = self.aspect(index);
        let ViewState { cameras, scene, .. } = self;
        cameras[index].fit_scene(scene, a);
    }
}

/// Matches the canvas's pixel size to its CSS size × devicePixelRatio.
fn sync_size(st: &mut ViewState) {
    let Some(canvas) = st.canvas.clone() else {
        return;
    };
    let dpr = web_sys::window()
        .map(|w| w.device_pixel_ratio())
        .unwrap_or(1.0);
    let w = ((canvas.client_width().max(1) as f64) * dpr).round() as u32;
    let h = ((canvas.client_height().max(1) as f64) * dpr).round() as u32;
    if canvas.width() != w || canvas.height() != h {
        canvas.set_width(w);
        canvas.set_height(h);
        if let Some(v) = st.view.as_mut() {
            v.resize(w, h);
        }
    }
}

fn draw_now(shared: &Shared) {
    let mut st = shared.borrow_mut();
    st.frame_pending = false;
    sync_size(&mut st);
    let first_view = st.rect(0);
    let outlines = outline_key(&st);
    let ViewState {
        view,
        layout,
        cameras,
        active,
        scene,
        canvas,
        frames_drawn,
        overlay,
        tool,
        object_centers,
        on_first_frame,
        outlines: outlines_shown,
        ..
    } = &mut *st;
    let (Some(view), Some(canvas)) = (view.as_mut(), canvas.as_ref()) else {
        return;
    };
    let performance = web_sys::window().and_then(|w| w.performance());
    let t0 = performance.as_ref().map(|p| p.now());
    let (width_px, height_px) = view.size();
    let panes = layout.panes(cameras, width_px, height_px);
    match view.draw(scene, &panes[..layout.count()]) {
        Ok(()) => {
            let camera = &cameras[0];
            let (w, h) = (first_view[2], first_view[3]);
            if let Some(overlay) = overlay {
                overlay.update(camera, scene, (w, h));
                if *outlines_shown != Some(outlines) {
                    overlay.outlines.set_class_name(outlines.class);
                    overlay.outlines.set_inner_html(&outline_html(&outlines));
                    *outlines_shown = Some(outlines);
                }
            }
            // Where the tool handle shows in the first view (css px), for assistive tools and
            // the e2e specs.
            if let Some((x, y)) = camera.project(*tool, w, h) {
                let _ = canvas.set_attribute("data-tool-x", &format!("{x:.1}"));
                let _ = canvas.set_attribute("data-tool-y", &format!("{y:.1}"));
            }
            // And where each object's centre shows, `x,y` separated by `;` (empty when behind).
            let mut centers = String::new();
            for (k, c) in object_centers.iter().enumerate() {
                if k > 0 {
                    centers.push(';');
                }
                if let Some((x, y)) = camera.project(*c, w, h) {
                    let _ = write!(centers, "{x:.1},{y:.1}");
                }
            }
            let _ = canvas.set_attribute("data-objects", &centers);
            *frames_drawn += 1;
            // Main-thread time of this frame (scene upload, encoding, submit, labels), for the
            // e2e frame-time measurement, and a mark at the first frame for time-to-first-draw.
            if let (Some(p), Some(t0)) = (performance.as_ref(), t0) {
                let _ = canvas.set_attribute("data-frame-ms", &format!("{:.3}", p.now() - t0));
                if *frames_drawn == 1 {
                    let _ = p.mark("linklab-first-frame");
                }
            }
            if let Some(f) = on_first_frame.take() {
                f();
            }
            let _ = canvas.set_attribute("data-frames", &frames_drawn.to_string());
            // The active view's eye distance from its target (m), for the specs of zooming.
            let _ = canvas.set_attribute(
                "data-camera-distance",
                &format!("{:.5}", cameras[*active].distance),
            );
        }
        Err(e) => {
            let _ = canvas.set_attribute("data-error", &e);
        }
    }
}

fn outline_key(st: &ViewState) -> Outlines {
    let (w, h) = st.canvas.as_ref().map_or((1.0, 1.0), css_size);
    Outlines {
        layout: st.layout,
        class: outline_class(st.layout, w, h),
        active: st.active,
        looks: st.looks,
    }
}

/// Puts `meshes` on the GPU, in place of those there.
fn load_meshes(view: &mut CanvasView, meshes: &crate::meshes::Meshes) {
    let all: Vec<&[f32]> = meshes.0.iter().map(|m| m.vertices.as_slice()).collect();
    view.load_meshes(&all);
}

/// Asks for a redraw on the next animation frame (coalescing repeated requests).
fn schedule(shared: &Shared) {
    {
        let mut st = shared.borrow_mut();
        if st.frame_pending || st.view.is_none() {
            return;
        }
        st.frame_pending = true;
    }
    let s = shared.clone();
    request_animation_frame(move || {
        // Unless a frame was drawn since (the first one is drawn at once).
        if s.borrow().frame_pending {
            draw_now(&s)
        }
    });
}

#[component]
pub fn Viewport() -> impl IntoView {
    let ctx = expect_context::<Ctx>();
    let canvas_ref = NodeRef::<leptos::html::Canvas>::new();
    let x_axis_ref = NodeRef::<leptos::html::Span>::new();
    let y_axis_ref = NodeRef::<leptos::html::Span>::new();
    let grid_scale_ref = NodeRef::<leptos::html::P>::new();
    let outlines_ref = NodeRef::<leptos::html::Div>::new();
    let shared: Shared = Rc::new(RefCell::new(ViewState::default()));
    // After the first frame, the rest of the page is built: from a task after the next animation
    // frame, so that the drawn frame reaches the screen first.
    let shown = ctx.first_frame_shown;
    shared.borrow_mut().on_first_frame = Some(Box::new(move || {
        request_animation_frame(move || {
            set_timeout(move || shown.set(true), std::time::Duration::ZERO)
        })
    }));
    let show_frames = RwSignal::new(true);
    let show_ellipsoid = RwSignal::new(false);
    let status = RwSignal::new(String::from("Starting the 3D view…"));
    // What a drag of the tool handle says (empty while the target is reachable).
    let handle_status = RwSignal::new(String::new());

    // Which loaded mesh each visual draws: again when the design or the meshes change, not on
    // every slider move.
    let visual_meshes = Memo::new(move |_| {
        ctx.meshes
            .with(|m| ctx.with_robot(|r| scene::visual_meshes(r, |name| m.loaded(name))))
    });
    // Rebuild the scene whenever the pose, design, selection or options change.
    let rebuild = {
        let shared = shared.clone();
        move || {
            let opts = ctx.overlay.with(|o| SceneOptions {
                show_frames: show_frames.get(),
                selected: Some(ctx.store.with(|s| s.selected())),
                path: o.path.clone(),
                waypoints: o.waypoints.clone(),
                target: o.target,
                ghost: o.ghost_q.as_ref().and_then(|q| {
                    ctx.store.with_untracked(|s| {
                        (q.len() == s.model().dof())
                            .then(|| linklab_kin::fk::all_frames(s.model(), q).0)
                    })
                }),
                ellipsoid: show_ellipsoid.get().then(|| {
                    ctx.kin
                        .with(|(r, ..)| r.ellipsoid.map(nalgebra::Vector3::from))
                }),
                object_poses: crate::components::objects::drawn_poses(ctx),
                meshes: visual_meshes.get(),
                skeleton: ctx.skeleton.get(),
            });
            let fit_key = ctx
                .store
                .with(|s| FitKey::of(s.model(), ctx.meshes.with(|m| m.0.len())));
            ctx.kin.with(|(_, frames, tool)| {
                let mut st = shared.borrow_mut();
                st.tool = tool.translation.vector.map(|c| c as f32).into();
                // Where they are drawn: a gripped one at the tool.
                st.object_centers = (opts.object_poses.clone())
                    .unwrap_or_else(|| drawn_poses_untracked(ctx))
                    .iter()
                    .map(|p| p.translation.vector.map(|c| c as f32).into())
                    .collect();
                st.scene = ctx
                    .store
                    .with_untracked(|s| scene::build(s.model(), frames, tool, &opts));
                if st.fitted.as_ref() != Some(&fit_key) && st.canvas.is_some() {
                    // Every view shown, keeping its viewing direction across edits (a new layout
                    // fits its views when it is chosen).
                    for i in 0..st.layout.count() {
                        st.fit(i);
                    }
                    st.fitted = Some(fit_key);
                }
            });
            schedule(&shared);
        }
    };
    Effect::new(rebuild.clone());

    // The meshes go to the GPU when they change, and when the view starts.
    {
        let shared = shared.clone();
        Effect::new(move |_| {
            let meshes = ctx.meshes.get();
            let mut st = shared.borrow_mut();
            if let Some(view) = st.view.as_mut() {
                load_meshes(view, &meshes);
            }
            drop(st);
            schedule(&shared);
        });
    }

    // The workspace cloud goes to the GPU when it changes, not with every frame, and a slice a
    // frame, so that no upload blocks the page (WebGL2 copies buffers through the GPU process
    // at the frame's submit: 100,000 points at once held the page for 170 ms); where the view
    // must draw fewer (`CanvasView::cloud_limit`), the worker has thinned it. When all is
    // uploaded the canvas says how many vertices it draws of how many
    // (`data-cloud="10000/200000"`).
    {
        let shared = shared.clone();
        let generation = StoredValue::new(0u32);
        Effect::new(move |_| {
            let cloud = ctx.cloud.get();
            let mine = generation.get_value().wrapping_add(1);
            generation.set_value(mine);
            let shared = shared.clone();
            spawn_local(async move {
                let vertices = cloud.as_ref().map_or(&[][..], |c| c.vertices.as_slice());
                let set = |f: &dyn Fn(&mut CanvasView)| {
                    let mut st = shared.borrow_mut();
                    if let Some(view) = st.view.as_mut() {
                        f(view);
                    }
                };
                set(&|v| v.clear_cloud(vertices.len() / LINE_VERTEX_FLOATS));
                schedule(&shared);
                let mut uploaded = 0;
                for chunk in vertices.chunks(CLOUD_SLICE_VERTICES * LINE_VERTEX_FLOATS) {
                    browser::next_frame().await;
                    if generation.get_value() != mine {
                        return;
                    }
                    set(&|v| v.append_cloud(chunk));
                    uploaded += chunk.len() / LINE_VERTEX_FLOATS;
                    schedule(&shared);
                }
                if let Some(c) = shared.borrow().canvas.as_ref() {
                    let total = cloud.as_ref().map_or(0, |c| c.total_vertices);
                    let _ = c.set_attribute("data-cloud", &format!("{uploaded}/{total}"));
                }
            });
        });
    }

    // Start the GPU once the canvas is in the page.
    {
        let shared = shared.clone();
        let rebuild = rebuild.clone();
        Effect::new(move |_| {
            let Some(canvas) = canvas_ref.get() else {
                return;
            };
            let canvas: HtmlCanvasElement = canvas.unchecked_into();
            shared.borrow_mut().canvas = Some(canvas.clone());
            if let (Some(x_axis), Some(y_axis), Some(grid_scale), Some(outlines)) = (
                x_axis_ref.get_untracked(),
                y_axis_ref.get_untracked(),
                grid_scale_ref.get_untracked(),
                outlines_ref.get_untracked(),
            ) {
                shared.borrow_mut().overlay = Some(Overlay {
                    x_axis: x_axis.unchecked_into(),
                    y_axis: y_axis.unchecked_into(),
                    grid_scale: grid_scale.unchecked_into(),
                    outlines: outlines.unchecked_into(),
                });
            }
            // Redraw (at the new size) whenever the canvas's box changes, not only the window.
            let observer_cb = {
                let shared = shared.clone();
                Closure::<dyn FnMut(js_sys::Array)>::new(move |_entries| schedule(&shared))
            };
            if let Ok(observer) = web_sys::ResizeObserver::new(observer_cb.as_ref().unchecked_ref())
            {
                observer.observe(&canvas);
            }
            // The observer lives as long as the page.
            observer_cb.forget();
            let force_gl = browser::webgl2_requested();
            let shared = shared.clone();
            let rebuild = rebuild.clone();
            spawn_local(async move {
                {
                    let mut st = shared.borrow_mut();
                    sync_size(&mut st);
                }
                browser::mark("linklab-gpu-start");
                match CanvasView::new(canvas.clone(), force_gl).await {
                    Ok(mut view) => {
                        browser::mark("linklab-gpu-ready");
                        let _ = canvas.set_attribute("data-backend", view.backend());
                        view.resize(canvas.width().max(1), canvas.height().max(1));
                        ctx.cloud_limit.set(view.cloud_limit());
                        status.set(String::new());
                        ctx.meshes.with_untracked(|m| load_meshes(&mut view, m));
                        shared.borrow_mut().view = Some(view);
                        shared.borrow_mut().fitted = None;
                        rebuild();
                        // The first frame at once, not at the next animation frame: it then
                        // shows with the next one.
                        draw_now(&shared);
                    }
                    // The WebGPU-only build hands over to the WebGL2 build (nothing is lost:
                    // this happens as the page opens, and the design is in the link or the
                    // autosaved working copy).
                    Err(e) if !HAS_WEBGL2 && !force_gl && browser::reopen_with_webgl2() => {
                        status.set(format!("WebGPU is unavailable ({e}); loading WebGL2…"));
                    }
                    Err(e) => {
                        shown.set(true);
                        let _ = canvas.set_attribute("data-backend", "none");
                        status.set(format!(
                            "The 3D view is unavailable: {e}. Everything else keeps working."
                        ));
                    }
                }
            });
        });
    }

    let on_resize = {
        let shared = shared.clone();
        window_event_listener(leptos::ev::resize, move |_| schedule(&shared))
    };
    on_cleanup(move || on_resize.remove());

    let pointer_down = {
        let shared = shared.clone();
        move |ev: web_sys::PointerEvent| {
            let mut st = shared.borrow_mut();
            let p = (ev.offset_x() as f64, ev.offset_y() as f64);
            let view = st.view_at(p);
            if st.active != view {
                st.active = view;
                drop(st);
                schedule(&shared);
                st = shared.borrow_mut();
            }
            let press = Press {
                at: p,
                view,
                button: ev.button(),
                shift: ev.shift_key(),
            };
            let target = under_press(ctx, &st, press);
            let touch = (ev.pointer_type() == "touch").then(|| ev.pointer_id());
            st.gestures.press(press, touch, target);
            if let Some(c) = st.canvas.as_ref() {
                let _ = c.set_pointer_capture(ev.pointer_id());
            }
        }
    };
    let pointer_move = {
        let shared = shared.clone();
        move |ev: web_sys::PointerEvent| {
            let p = (ev.offset_x() as f64, ev.offset_y() as f64);
            let touch = (ev.pointer_type() == "touch").then(|| ev.pointer_id());
            let motion = shared.borrow_mut().gestures.moved(p, touch);
            match motion {
                Motion::None => return,
                Motion::Handle {
                    t_world_tool,
                    press,
                    at,
                    view,
                } => {
                    let performance = web_sys::window().and_then(|w| w.performance());
                    let t0 = performance.as_ref().map(|p| p.now());
                    let (local, camera) = {
                        let st = shared.borrow();
                        (st.local(view, at), st.cameras[view])
                    };
                    // Position in the view plane; with Alt or Ctrl held, a turn about the view
                    // axis.
                    let turn = ev.alt_key() || ev.ctrl_key();
                    let target =
                        handle::drag_target(&camera, &t_world_tool, press, at, local, turn);
                    let reached = ctx.store.try_update(|s| {
                        let r = handle::solve_drag(s.model(), s.q(), &target);
                        s.set_joints(&r.q);
                        r.status.reached()
                    });
                    handle_status.set(if reached.unwrap_or(true) {
                        String::new()
                    } else {
                        "The target has left the arm's workspace: the arm stays at the closest pose it can reach.".into()
                    });
                    // Main-thread time of this drag step (IK and the page's update to it), for
                    // the e2e measurement beside data-frame-ms.
                    if let (Some(p), Some(t0), Some(c)) =
                        (performance, t0, shared.borrow().canvas.as_ref())
                    {
                        let _ = c.set_attribute("data-drag-ms", &format!("{:.3}", p.now() - t0));
                    }
                    return;
                }
                Motion::Object {
                    object,
                    anchor,
                    start,
                    at,
                    view,
                } => {
                    let center = {
                        let mut st = shared.borrow_mut();
                        let from = start.translation.vector.into();
                        let local = st.local(view, at);
                        let center = grab::dragged_center(&st.cameras[view], anchor, from, local);
                        if let Some(c) = center {
                            st.gestures.object_at(c);
                        }
                        center
                    };
                    if let Some(c) = center {
                        let mut poses = drawn_poses_untracked(ctx);
                        if let Some(pose) = poses.get_mut(object) {
                            pose.translation.vector = c.into();
                        }
                        ctx.store.update(|s| s.set_object_poses(Some(poses)));
                    }
                    return;
                }
                Motion::Orbit { dx, dy, view } => {
                    let mut st = shared.borrow_mut();
                    st.cameras[view].orbit(dx, dy);
                    st.looks[view] = None;
                }
                Motion::Pan { dx, dy, view } => {
                    let mut st = shared.borrow_mut();
                    let h = st.local(view, p).3;
                    st.cameras[view].pan(dx, dy, h);
                }
                Motion::Pinch { factor, center } => {
                    let mut st = shared.borrow_mut();
                    let view = st.view_at(center);
                    let (mx, my, w, h) = st.local(view, center);
                    st.active = view;
                    st.cameras[view].zoom_at(factor, mx, my, w, h);
                }
            }
            schedule(&shared);
        }
    };
    let pointer_up = {
        let shared = shared.clone();
        move |ev: web_sys::PointerEvent| {
            let p = (ev.offset_x() as f64, ev.offset_y() as f64);
            let touch = (ev.pointer_type() == "touch").then(|| ev.pointer_id());
            let release = shared.borrow_mut().gestures.release(p, touch);
            match release {
                Release::Nothing => {}
                // Putting an object down is one Undo step; a click on it changes nothing.
                Release::Placed {
                    object,
                    center,
                    start,
                } => {
                    let (roll, pitch, yaw) = start.rotation.euler_angles();
                    ctx.act(|s| s.place_object(object, center, [roll, pitch, yaw]));
                }
                Release::Unmoved { poses_before } => {
                    ctx.store.update(|s| s.set_object_poses(poses_before))
                }
                // Releasing the handle is one Undo step.
                Release::Handle { q_before } => ctx.store.update(|s| s.record_pose(q_before)),
                Release::Click { at, view } => {
                    let picked = {
                        let st = shared.borrow();
                        let (x, y, w, h) = st.local(view, at);
                        pick::pick(&st.scene, &st.cameras[view], x, y, w, h)
                    };
                    if let Some(link) = picked {
                        ctx.store.update(|s| s.select(link as usize));
                    }
                }
            }
        }
    };
    let wheel = {
        let shared = shared.clone();
        move |ev: web_sys::WheelEvent| {
            ev.prevent_default();
            {
                let mut st = shared.borrow_mut();
                let Some(page_h) = st.canvas.as_ref().map(|c| css_size(c).1) else {
                    return;
                };
                let factor =
                    wheel_zoom_factor(ev.delta_y(), ev.delta_mode(), ev.ctrl_key(), page_h);
                let p = (ev.offset_x() as f64, ev.offset_y() as f64);
                let view = st.view_at(p);
                let (x, y, w, h) = st.local(view, p);
                st.active = view;
                st.cameras[view].zoom_at(factor, x, y, w, h);
            }
            schedule(&shared);
        }
    };
    let set_view = {
        let shared = shared.clone();
        move |v: Option<StandardView>| {
            {
                let mut st = shared.borrow_mut();
                let view = st.active;
                if let Some(v) = v {
                    st.cameras[view].set_view(v);
                    st.looks[view] = Some(v);
                }
                st.fit(view);
            }
            schedule(&shared);
        }
    };
    // A layout of several views opens each in its standard view; one view keeps its camera.
    let set_layout = {
        let shared = shared.clone();
        move |layout: Layout| {
            {
                let mut st = shared.borrow_mut();
                st.layout = layout;
                st.active = 0;
                for (i, v) in layout.standard_views().iter().enumerate() {
                    st.cameras[i].set_view(*v);
                    st.looks[i] = Some(*v);
                }
                for i in 0..layout.count() {
                    st.fit(i);
                }
                if let Some(c) = st.canvas.as_ref() {
                    let _ = c.set_attribute("data-views", &layout.count().to_string());
                }
            }
            schedule(&shared);
        }
    };
    // The toolbar's events, told apart by their data-view and data-field.
    let on_click = move |ev: web_sys::MouseEvent| {
        let view = match browser::target_with(&ev, "data-view").map(|(_, v)| v) {
            Some(v) if v == "fit" => None,
            Some(v) => StandardView::ALL.into_iter().find(|s| s.key() == v),
            None => return,
        };
        set_view(view);
    };
    let on_change = move |ev: web_sys::Event| {
        let Some((el, field)) = browser::target_with(&ev, "data-field") else {
            return;
        };
        let prop = |key: &str| browser::property(&el, key);
        let value = prop("value").as_string().unwrap_or_default();
        let checked = prop("checked").as_bool().unwrap_or(false);
        match field.as_str() {
            "views" => {
                if let Some(l) = value.parse().ok().and_then(Layout::of_count) {
                    set_layout(l);
                }
            }
            "background" => ctx.act(|s| s.set_view_colors(Some(&value), None)),
            "grid" => ctx.act(|s| s.set_view_colors(None, Some(&value))),
            "frames" => show_frames.set(checked),
            "ellipsoid" => show_ellipsoid.set(checked),
            "skeleton" => ctx.skeleton.set(checked),
            _ => {}
        }
    };
    // The colour inputs show the design's colours (after undo, import, a shared link).
    let tools_ref = NodeRef::<leptos::html::Div>::new();
    Effect::new(move |_| {
        let colors = ctx.with_robot(|r| r.view.clone().unwrap_or_default());
        let Some(tools) = tools_ref.get() else {
            return;
        };
        for (field, value) in [("background", &colors.background), ("grid", &colors.grid)] {
            for el in browser::select_all(&tools, &format!("[data-field={field}]")) {
                let _ = js_sys::Reflect::set(&el, &"value".into(), &value.into());
            }
        }
    });

    view! {
        <div class="view-tools" role="toolbar" aria-label="View" node_ref=tools_ref
            on:click=on_click on:change=on_change inner_html=VIEW_TOOLS_HTML></div>
        <div class="canvas-wrap">
            <canvas node_ref=canvas_ref data-testid="viewport" data-backend="pending" data-frames="0" data-views="1"
                aria-label="3D view of the arm (drag to orbit, shift-drag to pan, wheel to zoom, click a link to select it, drag the tool to move it by IK, with Alt or Ctrl to turn it)"
                role="img" tabindex="0"
                on:pointerdown=pointer_down on:pointermove=pointer_move on:pointerup=pointer_up
                on:wheel=wheel on:contextmenu=|ev| ev.prevent_default()></canvas>
            <span class="axis-label" data-testid="x-axis-label" node_ref=x_axis_ref hidden=true>"x"</span>
            <span class="axis-label" data-testid="y-axis-label" node_ref=y_axis_ref hidden=true>"y"</span>
            <p class="grid-scale" data-testid="grid-scale" node_ref=grid_scale_ref></p>
            <div class="view-outlines" node_ref=outlines_ref></div>
            <p class="canvas-status" hidden=move || status.with(String::is_empty)>{move || status.get()}</p>
            <p class="canvas-status" data-testid="handle-status" hidden=move || handle_status.with(String::is_empty)>{move || handle_status.get()}</p>
        </div>
    }
}

/// What a press at `p` takes: the tool handle (main button), else an object with nothing in
/// front of it (main button, no Shift), else nothing (the camera moves).
fn under_press(ctx: Ctx, st: &ViewState, p: Press) -> Target {
    let (x, y, w, h) = st.local(p.view, p.at);
    let camera = &st.cameras[p.view];
    let t_world_tool = ctx.kin.with_untracked(|(_, _, t)| *t);
    let origin = t_world_tool.translation.vector.map(|c| c as f32);
    if p.button == 0 && handle::grabs(camera, origin.into(), x, y, w, h) {
        let q = ctx.store.with_untracked(|s| s.q().to_vec());
        return Target::Handle { t_world_tool, q };
    }
    if p.button != 0 || p.shift {
        return Target::Nothing;
    }
    let ray = camera.ray(x, y, w, h);
    let (poses, found, poses_before) = ctx.store.with_untracked(|s| {
        let poses = s.placed_objects();
        let held = s.grip().map(|g| g.object);
        let found = grab::object_under(&s.robot().objects, &poses, &ray, held);
        (
            poses,
            found,
            s.object_poses().map(<[linklab_kin::Pose]>::to_vec),
        )
    });
    match found {
        Some((object, t))
            if !pick::nearest_hit(&st.scene, &ray).is_some_and(|h| h.t < t - 1e-4) =>
        {
            Target::Object(HeldObject {
                object,
                anchor: (ray.origin + ray.dir * t).into(),
                start: poses[object],
                poses_before,
                center: None,
            })
        }
        _ => Target::Nothing,
    }
}
