//! Browser tests of the canvas path (headless Chromium through wasm-bindgen-test-runner):
//! WebGL2 forced, and automatic detection (WebGPU where the browser gives an adapter).
//! Each draws the Puma 560 and checks, through a 2-D canvas copy, that the arm is there and
//! that the image matches the native golden `tests/golden/puma560_iso.png` within 2 % of
//! pixels (6 % without MSAA; colour handling on sRGB and non-sRGB canvases included).
#![cfg(target_family = "wasm")]

mod common;

use common::image::{compare, decode_png, foreground};
use linklab_kin::scene::{self, Scene, SceneOptions};
use linklab_kin::{fk, presets, Model};
use linklab_render::web::CanvasView;
use linklab_render::{Camera, StandardView};
use wasm_bindgen::JsCast;
use wasm_bindgen_test::*;
use web_sys::{CanvasRenderingContext2d, HtmlCanvasElement};

wasm_bindgen_test_configure!(run_in_browser);

const W: u32 = 320;
const H: u32 = 240;

fn puma_scene() -> Scene {
    let robot = presets::robot("puma560").expect("puma560");
    let q = robot.q_home();
    let model = Model::new(robot).expect("model");
    let (frames, tool) = fk::all_frames(&model, &q);
    scene::build(
        &model,
        &frames,
        &tool,
        &SceneOptions {
            show_frames: true,
            ..Default::default()
        },
    )
}

fn new_canvas() -> HtmlCanvasElement {
    let doc = web_sys::window()
        .and_then(|w| w.document())
        .expect("document");
    let canvas: HtmlCanvasElement = doc
        .create_element("canvas")
        .expect("canvas")
        .dyn_into()
        .expect("HtmlCanvasElement");
    canvas.set_width(W);
    canvas.set_height(H);
    doc.body()
        .expect("body")
        .append_child(&canvas)
        .expect("append");
    canvas
}

/// The RGBA8 pixels of `canvas` (through a 2-D canvas copy).
fn pixels(canvas: &HtmlCanvasElement) -> Vec<u8> {
    let copy = new_canvas();
    let ctx: CanvasRenderingContext2d = copy
        .get_context("2d")
        .expect("2d")
        .expect("2d context")
        .dyn_into()
        .expect("CanvasRenderingContext2d");
    ctx.draw_image_with_html_canvas_element(canvas, 0.0, 0.0)
        .expect("drawImage");
    ctx.get_image_data(0.0, 0.0, W as f64, H as f64)
        .expect("getImageData")
        .data()
        .0
}

/// Pixels that differ clearly from the top-left (background) pixel.
fn foreground_pixels(data: &[u8]) -> usize {
    foreground(data, 30).differing
}

/// Share of pixels differing by more than 24 in some channel from the native golden image of
/// the same scene and camera (rasterisers differ a little at edges; colours must not).
fn share_differing_from_golden(data: &[u8]) -> f64 {
    let (golden, _, _) =
        decode_png(include_bytes!("../../../tests/golden/puma560_iso.png")).expect("golden png");
    compare(data, &golden, 24).fraction()
}

/// The share of pixels [`share_differing_from_golden`] allows: 2 % when the canvas draws with
/// 4× MSAA like the golden, 6 % without it (a software renderer's aliased edges: the grid's
/// lines, a tenth of the reach apart, are most of them; the arm alone covers some 14 %).
fn golden_tolerance(sample_count: u32) -> f64 {
    if sample_count == 4 {
        0.02
    } else {
        0.06
    }
}

/// The backend, its sample count and the canvas pixels of the Puma drawn on a fresh canvas.
async fn draw_puma(force_webgl2: bool) -> (&'static str, u32, Vec<u8>) {
    let canvas = new_canvas();
    let mut view = CanvasView::new(canvas.clone(), force_webgl2)
        .await
        .expect("CanvasView::new");
    view.resize(W, H);
    assert_eq!(view.size(), (W, H));
    let scene = puma_scene();
    let mut cam = Camera::standard(StandardView::Iso);
    cam.fit_scene(&scene, W as f32 / H as f32);
    let panes = [linklab_render::Pane::whole(cam, W, H)];
    view.draw(&scene, &panes).expect("draw");
    // A second frame after a resize round trip exercises reconfiguration.
    view.resize(W / 2, H / 2);
    view.resize(W, H);
    view.draw(&scene, &panes).expect("draw after resize");
    (view.backend(), view.sample_count(), pixels(&canvas))
}

// Needs wgpu's GL backend: `cargo test --target wasm32-unknown-unknown -p linklab-render --no-default-features --features webgl`.
#[cfg(feature = "webgl")]
#[wasm_bindgen_test]
async fn webgl2_draws_the_arm() {
    let (backend, samples, data) = draw_puma(true).await;
    let (n, off) = (foreground_pixels(&data), share_differing_from_golden(&data));
    console_log!(
        "forced: backend {backend} ({samples}× MSAA), {n} foreground pixels, {:.2} % off the golden",
        off * 100.0
    );
    assert_eq!(backend, "webgl2");
    assert!(n > 2000, "only {n} foreground pixels");
    assert!(
        off < golden_tolerance(samples),
        "{:.2} % of pixels differ from the native golden",
        off * 100.0
    );
}

#[wasm_bindgen_test]
async fn detected_backend_draws_the_arm() {
    let (backend, samples, data) = draw_puma(false).await;
    let (n, off) = (foreground_pixels(&data), share_differing_from_golden(&data));
    console_log!(
        "detected: backend {backend} ({samples}× MSAA), {n} foreground pixels, {:.2} % off the golden",
        off * 100.0
    );
    assert!(backend == "webgpu" || backend == "webgl2");
    assert!(n > 2000, "only {n} foreground pixels on {backend}");
    assert!(
        off < golden_tolerance(samples),
        "{backend}: {:.2} % of pixels differ from the native golden",
        off * 100.0
    );
}
