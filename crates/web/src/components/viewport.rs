//! The 3D viewport: a canvas drawn by linklab-render (WebGPU, else WebGL2), orbit / pan / zoom,
//! standard views, picking. Redraws only when something changed, at most once per frame.

use std::cell::RefCell;
use std::rc::Rc;

use leptos::prelude::*;
use leptos::task::spawn_local;
use linklab_kin::scene::{self, Scene, SceneOptions, LINE_VERTEX_FLOATS};
use linklab_render::camera::{wheel_zoom_factor, Camera, StandardView};
use linklab_render::pick;
use linklab_render::web::{CanvasView, HAS_WEBGL2};
use linklab_render::Grid;
use wasm_bindgen::prelude::Closure;
use wasm_bindgen::JsCast;
use web_sys::{HtmlCanvasElement, HtmlElement};

use crate::browser;
use crate::ctx::Ctx;
use crate::handle;
use crate::labels::{axis_label_at, grid_label};

/// Cloud vertices uploaded a frame (16,384 of 28 bytes: under 0.5 MB).
const CLOUD_SLICE_VERTICES: usize = 16_384;
/// Pointer travel (px) below which a press-release is a click (picking), not a drag.
const CLICK_SLOP_PX: f64 = 4.0;

#[derive(Default)]
struct ViewState {
    canvas: Option<HtmlCanvasElement>,
    view: Option<CanvasView>,
    camera: Camera,
    scene: Scene,
    /// Design revision the camera was last fitted to.
    fitted: Option<u64>,
    frames_drawn: u64,
    frame_pending: bool,
    /// Pointer down: start and last position, pan instead of orbit.
    drag: Option<(CssPoint, CssPoint, bool)>,
    /// Active touch pointers for pinch zoom: (id, x, y).
    touches: Vec<(i32, f64, f64)>,
    /// A drag of the tool handle: the tool pose and joint values when it began, and the press.
    handle: Option<(linklab_kin::Pose, Vec<f64>, CssPoint)>,
    /// The tool's origin (world, m): where the handle is.
    tool: [f32; 3],
    overlay: Option<Overlay>,
    /// Run once, after the first drawn frame (see `Ctx::first_frame_shown`).
    on_first_frame: Option<Box<dyn FnOnce()>>,
}

/// Labels over the canvas: the ends of the grid's x and y axes, and the grid's cell size.
struct Overlay {
    x_axis: HtmlElement,
    y_axis: HtmlElement,
    grid_scale: HtmlElement,
}

impl Overlay {
    /// Puts each axis label at the farthest point of its axis line that shows on the canvas
    /// (hidden when the origin does not) and writes the cell size.
    fn update(&self, camera: &Camera, scene: &Scene, canvas: &HtmlCanvasElement) {
        let grid = Grid::of(scene);
        let half = grid.half_m();
        let (w, h) = css_size(canvas);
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
/// A pointer position on the canvas (css px).
type CssPoint = (f64, f64);

/// The canvas's CSS size (px), the space pointer positions are in.
fn css_size(canvas: &HtmlCanvasElement) -> (f32, f32) {
    (canvas.client_width() as f32, canvas.client_height() as f32)
}

fn aspect(canvas: &HtmlCanvasElement) -> f32 {
    let (w, h) = (canvas.width().max(1), canvas.height().max(1));
    w as f32 / h as f32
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
    let ViewState {
        view,
        camera,
        scene,
        canvas,
        frames_drawn,
        overlay,
        tool,
        on_first_frame,
        ..
    } = &mut *st;
    let (Some(view), Some(canvas)) = (view.as_mut(), canvas.as_ref()) else {
        return;
    };
    let performance = web_sys::window().and_then(|w| w.performance());
    let t0 = performance.as_ref().map(|p| p.now());
    match view.draw(scene, camera) {
        Ok(()) => {
            if let Some(overlay) = overlay {
                overlay.update(camera, scene, canvas);
            }
            // Where the tool handle shows (css px), for assistive tools and the e2e specs.
            let (w, h) = css_size(canvas);
            if let Some((x, y)) = camera.project(*tool, w, h) {
                let _ = canvas.set_attribute("data-tool-x", &format!("{x:.1}"));
                let _ = canvas.set_attribute("data-tool-y", &format!("{y:.1}"));
            }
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
            // The eye's distance from the target (m), for the specs of zooming.
            let _ =
                canvas.set_attribute("data-camera-distance", &format!("{:.5}", camera.distance));
        }
        Err(e) => {
            let _ = canvas.set_attribute("data-error", &e);
        }
    }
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
            });
            let revision = ctx.store.with(|s| s.revision());
            ctx.kin.with(|(_, frames, tool)| {
                let mut st = shared.borrow_mut();
                st.tool = tool.translation.vector.map(|c| c as f32).into();
                st.scene = ctx
                    .store
                    .with_untracked(|s| scene::build(s.model(), frames, tool, &opts));
                if st.fitted != Some(revision) {
                    if let Some(a) = st.canvas.as_ref().map(aspect) {
                        let first = st.fitted.is_none();
                        let ViewState { camera, scene, .. } = &mut *st;
                        let (yaw, pitch) = (camera.yaw, camera.pitch);
                        camera.fit_scene(scene, a);
                        if !first {
                            // Keep the user's viewing direction across edits.
                            camera.yaw = yaw;
                            camera.pitch = pitch;
                            camera.fit_scene(scene, a);
                        }
                        st.fitted = Some(revision);
                    }
                }
            });
            schedule(&shared);
        }
    };
    Effect::new(rebuild.clone());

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
            if let (Some(x_axis), Some(y_axis), Some(grid_scale)) = (
                x_axis_ref.get_untracked(),
                y_axis_ref.get_untracked(),
                grid_scale_ref.get_untracked(),
            ) {
                shared.borrow_mut().overlay = Some(Overlay {
                    x_axis: x_axis.unchecked_into(),
                    y_axis: y_axis.unchecked_into(),
                    grid_scale: grid_scale.unchecked_into(),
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
            if ev.pointer_type() == "touch" {
                st.touches.push((ev.pointer_id(), p.0, p.1));
            }
            // A press on the tool grabs its handle: the drag moves the tool by IK.
            let tool = ctx.kin.with_untracked(|(_, _, t)| *t);
            let origin = tool.translation.vector.map(|c| c as f32);
            let grabbed = st.canvas.as_ref().is_some_and(|c| {
                let (w, h) = css_size(c);
                handle::grabs(&st.camera, origin.into(), p.0 as f32, p.1 as f32, w, h)
            });
            if grabbed && ev.button() == 0 {
                st.handle = Some((tool, ctx.store.with_untracked(|s| s.q().to_vec()), p));
                if let Some(c) = st.canvas.as_ref() {
                    let _ = c.set_pointer_capture(ev.pointer_id());
                }
                return;
            }
            st.drag = Some((p, p, ev.button() == 2 || ev.shift_key()));
            if let Some(c) = st.canvas.as_ref() {
                let _ = c.set_pointer_capture(ev.pointer_id());
            }
        }
    };
    let pointer_move = {
        let shared = shared.clone();
        move |ev: web_sys::PointerEvent| {
            let p = (ev.offset_x() as f64, ev.offset_y() as f64);
            let dragged = {
                let st = shared.borrow();
                st.handle
                    .clone()
                    .zip(st.canvas.as_ref().map(css_size))
                    .map(|(h, size)| (h, size, st.camera))
            };
            if let Some(((start, _, press), (w, h), camera)) = dragged {
                let performance = web_sys::window().and_then(|w| w.performance());
                let t0 = performance.as_ref().map(|p| p.now());
                // Position in the view plane; with Alt or Ctrl held, a turn about the view axis.
                let turn = ev.alt_key() || ev.ctrl_key();
                let anchor = start.translation.vector.map(|c| c as f32).into();
                let position = if turn {
                    None
                } else {
                    handle::drag_point(&camera, anchor, p.0 as f32, p.1 as f32, w, h)
                };
                let angle = if turn {
                    (p.0 - press.0) * handle::TURN_RAD_PER_PX
                } else {
                    0.0
                };
                let target = handle::dragged_pose(&start, position, camera.back(), angle);
                let r = ctx.store.with_untracked(|s| {
                    let opts = linklab_kin::ik::IkOptions {
                        max_restarts: 2,
                        ..Default::default()
                    };
                    linklab_kin::ik::solve(
                        s.model(),
                        &linklab_kin::ik::IkTarget::pose(target),
                        s.q(),
                        &opts,
                    )
                });
                ctx.store.update(|s| s.set_joints(&r.q));
                handle_status.set(if r.status.reached() {
                    String::new()
                } else {
                    "The target has left the arm's workspace: the arm stays at the closest pose it can reach.".into()
                });
                // Main-thread time of this drag step (IK and the page's update to it), for the
                // e2e measurement beside data-frame-ms.
                if let (Some(p), Some(t0), Some(c)) =
                    (performance, t0, shared.borrow().canvas.as_ref())
                {
                    let _ = c.set_attribute("data-drag-ms", &format!("{:.3}", p.now() - t0));
                }
                return;
            }
            {
                let mut st = shared.borrow_mut();
                if ev.pointer_type() == "touch" && st.touches.len() == 2 {
                    // Pinch: zoom by the change of finger spacing.
                    let spread = |t: &[(i32, f64, f64)]| {
                        ((t[0].1 - t[1].1).powi(2) + (t[0].2 - t[1].2).powi(2)).sqrt()
                    };
                    let before = spread(&st.touches);
                    if let Some(t) = st.touches.iter_mut().find(|t| t.0 == ev.pointer_id()) {
                        *t = (t.0, p.0, p.1);
                    }
                    let after = spread(&st.touches);
                    if before > 1.0 && after > 1.0 {
                        // Fingers apart: closer, towards the point between them.
                        let (mx, my) = (
                            0.5 * (st.touches[0].1 + st.touches[1].1) as f32,
                            0.5 * (st.touches[0].2 + st.touches[1].2) as f32,
                        );
                        let (w, h) = st.canvas.as_ref().map_or((1.0, 1.0), css_size);
                        st.camera.zoom_at((after / before) as f32, mx, my, w, h);
                    }
                    st.drag = None;
                } else if let Some((start, last, pan)) = st.drag {
                    let (dx, dy) = ((p.0 - last.0) as f32, (p.1 - last.1) as f32);
                    let h = st
                        .canvas
                        .as_ref()
                        .map(|c| c.client_height() as f32)
                        .unwrap_or(1.0);
                    if pan {
                        st.camera.pan(dx, dy, h);
                    } else {
                        st.camera.orbit(dx, dy);
                    }
                    st.drag = Some((start, p, pan));
                } else {
                    return;
                }
            }
            schedule(&shared);
        }
    };
    let pointer_up = {
        let shared = shared.clone();
        move |ev: web_sys::PointerEvent| {
            let mut st = shared.borrow_mut();
            st.touches.retain(|t| t.0 != ev.pointer_id());
            // Releasing the handle is one Undo step.
            if let Some((_, q_before, _)) = st.handle.take() {
                drop(st);
                ctx.store.update(|s| s.record_pose(q_before));
                return;
            }
            let Some((start, _, _)) = st.drag.take() else {
                return;
            };
            let p = (ev.offset_x() as f64, ev.offset_y() as f64);
            if ((p.0 - start.0).powi(2) + (p.1 - start.1).powi(2)).sqrt() < CLICK_SLOP_PX {
                if let Some(c) = st.canvas.as_ref() {
                    let (w, h) = css_size(c);
                    if let Some(link) =
                        pick::pick(&st.scene, &st.camera, p.0 as f32, p.1 as f32, w, h)
                    {
                        drop(st);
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
                let Some((w, h)) = st.canvas.as_ref().map(css_size) else {
                    return;
                };
                let factor = wheel_zoom_factor(ev.delta_y(), ev.delta_mode(), ev.ctrl_key(), h);
                let (x, y) = (ev.offset_x() as f32, ev.offset_y() as f32);
                st.camera.zoom_at(factor, x, y, w, h);
            }
            schedule(&shared);
        }
    };
    let set_view = {
        let shared = shared.clone();
        move |v: Option<StandardView>| {
            {
                let mut st = shared.borrow_mut();
                let a = st.canvas.as_ref().map(aspect).unwrap_or(1.0);
                if let Some(v) = v {
                    st.camera.set_view(v);
                }
                let ViewState { camera, scene, .. } = &mut *st;
                camera.fit_scene(scene, a);
            }
            schedule(&shared);
        }
    };
    let view_button = move |label: &'static str, v: Option<StandardView>| {
        let set_view = set_view.clone();
        view! { <button on:click=move |_| set_view(v)>{label}</button> }
    };

    view! {
        <div class="view-tools" role="toolbar" aria-label="View">
            {view_button("Fit arm", None)}
            {view_button("Front", Some(StandardView::Front))}
            {view_button("Side", Some(StandardView::Side))}
            {view_button("Top", Some(StandardView::Top))}
            {view_button("Iso", Some(StandardView::Iso))}
            <label>
                "Background "
                <input type="color" aria-label="Background colour"
                    prop:value=move || ctx.with_robot(|r| r.view.clone().unwrap_or_default().background)
                    on:change=move |ev| { let c = event_target_value(&ev); ctx.act(|s| s.set_view_colors(Some(&c), None)); } />
            </label>
            <label>
                "Grid "
                <input type="color" aria-label="Grid colour"
                    prop:value=move || ctx.with_robot(|r| r.view.clone().unwrap_or_default().grid)
                    on:change=move |ev| { let c = event_target_value(&ev); ctx.act(|s| s.set_view_colors(None, Some(&c))); } />
            </label>
            <label>
                <input type="checkbox" prop:checked=move || show_frames.get()
                    on:change=move |ev| show_frames.set(event_target_checked(&ev)) />
                " Show frames"
            </label>
            <label>
                <input type="checkbox" prop:checked=move || show_ellipsoid.get()
                    on:change=move |ev| show_ellipsoid.set(event_target_checked(&ev)) />
                " Manipulability ellipsoid"
            </label>
        </div>
        <div class="canvas-wrap">
            <canvas node_ref=canvas_ref data-testid="viewport" data-backend="pending" data-frames="0"
                aria-label="3D view of the arm (drag to orbit, shift-drag to pan, wheel to zoom, click a link to select it, drag the tool to move it by IK, with Alt or Ctrl to turn it)"
                role="img" tabindex="0"
                on:pointerdown=pointer_down on:pointermove=pointer_move on:pointerup=pointer_up
                on:wheel=wheel on:contextmenu=|ev| ev.prevent_default()></canvas>
            <span class="axis-label" data-testid="x-axis-label" node_ref=x_axis_ref hidden=true>"x"</span>
            <span class="axis-label" data-testid="y-axis-label" node_ref=y_axis_ref hidden=true>"y"</span>
            <p class="grid-scale" data-testid="grid-scale" node_ref=grid_scale_ref></p>
            <p class="canvas-status" hidden=move || status.with(String::is_empty)>{move || status.get()}</p>
            <p class="canvas-status" data-testid="handle-status" hidden=move || handle_status.with(String::is_empty)>{move || handle_status.get()}</p>
        </div>
    }
}
