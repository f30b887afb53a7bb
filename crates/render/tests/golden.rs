//! Golden-image tests: real wgpu rendering on Vulkan (lavapipe on CI, any Vulkan GPU
//! elsewhere), offscreen at 320×240 with 4× MSAA, read back and compared with the reference
//! PNGs in `tests/golden/` at the workspace root.
//!
//! `LINKLAB_BLESS=1 cargo test -p linklab-render --test golden` rewrites the references.
//! A mismatch writes the actual image next to the test binary's temp dir and says where.
//! No Vulkan adapter is a failure, not a skip: install mesa-vulkan-drivers.
//! Native only (the browser canvas is tested by `tests/web.rs`).
#![cfg(not(target_family = "wasm"))]

mod common;

use std::path::PathBuf;
use std::sync::OnceLock;

use common::image::{compare, decode_png, difference_image, foreground, write_png};

use linklab_kin::scene::{self, Scene, SceneOptions};
use linklab_kin::{fk, presets, JointType, Link, Model, Pose, Robot};
use linklab_render::{Camera, Layout, Pane, Renderer, StandardView};

const WIDTH: u32 = 320;
const HEIGHT: u32 = 240;
const FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;
/// A pixel differs when any channel differs by more than this…
const CHANNEL_TOLERANCE: u8 = 8;
/// …and an image differs when more than this fraction of its pixels do.
const PIXEL_FRACTION_TOLERANCE: f64 = 0.005;

struct Gpu {
    device: wgpu::Device,
    queue: wgpu::Queue,
    sample_count: u32,
}

fn gpu() -> &'static Gpu {
    static GPU: OnceLock<Result<Gpu, String>> = OnceLock::new();
    let gpu = GPU.get_or_init(|| {
        pollster::block_on(async {
            let instance = wgpu::Instance::new(wgpu::InstanceDescriptor {
                backends: wgpu::Backends::VULKAN,
                ..wgpu::InstanceDescriptor::new_without_display_handle()
            });
            let adapter = instance
                .request_adapter(&wgpu::RequestAdapterOptions::default())
                .await
                .map_err(|e| format!("{e}"))?;
            let info = adapter.get_info();
            eprintln!(
                "golden: adapter {} ({:?}, {:?})",
                info.name, info.backend, info.device_type
            );
            let sample_count = linklab_render::supported_sample_count(&adapter, FORMAT);
            let (device, queue) = adapter
                .request_device(&wgpu::DeviceDescriptor {
                    label: Some("golden"),
                    required_limits: wgpu::Limits::downlevel_webgl2_defaults()
                        .using_resolution(adapter.limits()),
                    ..Default::default()
                })
                .await
                .map_err(|e| format!("request_device: {e}"))?;
            Ok(Gpu {
                device,
                queue,
                sample_count,
            })
        })
    });
    match gpu {
        Ok(g) => g,
        Err(e) => panic!(
            "no Vulkan adapter for the golden-image tests ({e}). Install a Vulkan driver, e.g. \
             `apt-get install mesa-vulkan-drivers libvulkan1` (lavapipe, CPU); these tests never skip."
        ),
    }
}

/// Renders with a fresh or given renderer and reads back tightly packed RGBA8 rows.
fn render_with(renderer: &mut Renderer, scene: &Scene, camera: &Camera) -> Vec<u8> {
    render_panes(renderer, scene, &[Pane::whole(*camera, WIDTH, HEIGHT)])
}

/// [`render_with`] for several views.
fn render_panes(renderer: &mut Renderer, scene: &Scene, panes: &[Pane]) -> Vec<u8> {
    let g = gpu();
    let texture = g.device.create_texture(&wgpu::TextureDescriptor {
        label: Some("golden target"),
        size: wgpu::Extent3d {
            width: WIDTH,
            height: HEIGHT,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: FORMAT,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
        view_formats: &[],
    });
    let view = texture.create_view(&Default::default());
    let unpadded = WIDTH * 4;
    let align = wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
    let padded = unpadded.div_ceil(align) * align;
    let readback = g.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("golden readback"),
        size: (padded * HEIGHT) as u64,
        usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    let mut encoder = g.device.create_command_encoder(&Default::default());
    renderer.encode(&g.device, &g.queue, &mut encoder, &view, scene, panes);
    encoder.copy_texture_to_buffer(
        texture.as_image_copy(),
        wgpu::TexelCopyBufferInfo {
            buffer: &readback,
            layout: wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(padded),
                rows_per_image: Some(HEIGHT),
            },
        },
        wgpu::Extent3d {
            width: WIDTH,
            height: HEIGHT,
            depth_or_array_layers: 1,
        },
    );
    g.queue.submit(Some(encoder.finish()));
    readback.map_async(wgpu::MapMode::Read, .., |r| r.expect("map readback"));
    g.device
        .poll(wgpu::PollType::wait_indefinitely())
        .expect("poll");
    let data = readback.get_mapped_range(..).expect("mapped range");
    let mut out = Vec::with_capacity((unpadded * HEIGHT) as usize);
    for row in data.chunks(padded as usize) {
        out.extend_from_slice(&row[..unpadded as usize]);
    }
    out
}

fn render(scene: &Scene, camera: &Camera) -> Vec<u8> {
    let mut renderer = Renderer::new(&gpu().device, FORMAT, gpu().sample_count);
    render_with(&mut renderer, scene, camera)
}

fn golden_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/golden")
}

fn read_png(path: &std::path::Path) -> Result<Vec<u8>, String> {
    let bytes = std::fs::read(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let (rgba, w, h) = decode_png(&bytes).map_err(|e| format!("{}: {e}", path.display()))?;
    if (w, h) != (WIDTH, HEIGHT) {
        return Err(format!(
            "{}: expected {WIDTH}×{HEIGHT}, got {w}×{h}",
            path.display()
        ));
    }
    Ok(rgba)
}

fn matches(a: &[u8], b: &[u8]) -> Result<(), String> {
    let diff = compare(a, b, CHANNEL_TOLERANCE);
    if diff.fraction() > PIXEL_FRACTION_TOLERANCE {
        Err(format!(
            "{} of {} pixels ({:.2} %) differ by more than {CHANNEL_TOLERANCE} (max {}); allowed {:.2} %",
            diff.differing,
            diff.total,
            100.0 * diff.fraction(),
            diff.max_channel,
            100.0 * PIXEL_FRACTION_TOLERANCE
        ))
    } else {
        Ok(())
    }
}

/// Compares with (or, under LINKLAB_BLESS=1, writes) `tests/golden/NAME.png`.
fn check_golden(name: &str, rgba: &[u8]) {
    let path = golden_dir().join(format!("{name}.png"));
    if std::env::var("LINKLAB_BLESS").is_ok_and(|v| v == "1") {
        std::fs::create_dir_all(golden_dir()).expect("create tests/golden");
        write_png(&path, rgba, WIDTH, HEIGHT);
        eprintln!("golden: blessed {}", path.display());
        return;
    }
    let reference = read_png(&path).unwrap_or_else(|e| {
        panic!("missing or unreadable reference ({e}); run with LINKLAB_BLESS=1 to create it")
    });
    if let Err(e) = matches(rgba, &reference) {
        let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"));
        let actual = dir.join(format!("{name}.actual.png"));
        let difference = dir.join(format!("{name}.difference.png"));
        write_png(&actual, rgba, WIDTH, HEIGHT);
        write_png(
            &difference,
            &difference_image(rgba, &reference),
            WIDTH,
            HEIGHT,
        );
        panic!(
            "{name}: rendering differs from {}: {e}; actual image: {}, difference: {}",
            path.display(),
            actual.display(),
            difference.display()
        );
    }
}

fn scene_for(robot: Robot, q: Option<Vec<f64>>, opts: &SceneOptions) -> Scene {
    let q = q.unwrap_or_else(|| robot.q_home());
    let model = Model::new(robot).expect("valid robot");
    let (frames, t_tool) = fk::all_frames(&model, &q);
    scene::build(&model, &frames, &t_tool, opts)
}

fn frames_opts() -> SceneOptions {
    SceneOptions {
        show_frames: true,
        ..Default::default()
    }
}

fn preset(key: &str) -> Robot {
    presets::robot(key).unwrap_or_else(|| panic!("preset {key}"))
}

/// Twelve revolute links, a = 0.1 m, twists alternating ±π/2.
fn snake12() -> Robot {
    let links = (0..12)
        .map(|i| {
            let alpha = if i % 2 == 0 {
                std::f64::consts::FRAC_PI_2
            } else {
                -std::f64::consts::FRAC_PI_2
            };
            Link::new(
                format!("S{}", i + 1),
                JointType::Revolute,
                0.1,
                alpha,
                0.0,
                0.0,
            )
        })
        .collect();
    Robot::new("snake12", linklab_kin::Convention::Standard, links)
}

/// The snake, posed, with everything a scene can hold: frames, a selected link, a path with
/// way-points and an IK target ghost.
fn snake_scene() -> Scene {
    let q: Vec<f64> = (0..12).map(|i| 0.25 + 0.02 * i as f64).collect();
    let path: Vec<[f64; 3]> = (0..=40)
        .map(|k| {
            let s = k as f64 / 40.0;
            let a = s * std::f64::consts::PI;
            [0.3 + 0.35 * a.cos(), 0.35 * a.sin(), 0.15 + 0.3 * s]
        })
        .collect();
    let waypoints = vec![path[0], path[20], path[40]];
    let target = Pose::from_parts(
        nalgebra::Translation3::new(0.2, -0.3, 0.4),
        nalgebra::Rotation3::from_euler_angles(0.3, -0.4, 0.8),
    );
    let opts = SceneOptions {
        show_frames: true,
        selected: Some(5),
        path,
        waypoints,
        target: Some(target),
        ..SceneOptions::default()
    };
    scene_for(snake12(), Some(q), &opts)
}

fn camera(view: StandardView, scene: &Scene) -> Camera {
    let mut cam = Camera::standard(view);
    cam.fit_scene(scene, WIDTH as f32 / HEIGHT as f32);
    cam
}

fn golden_case(name: &str, scene: &Scene, view: StandardView) {
    let t = std::time::Instant::now();
    let img = render(scene, &camera(view, scene));
    eprintln!("golden: {name} rendered in {:?}", t.elapsed());
    check_golden(name, &img);
}

/// The four views of `Layout::Four`, each fitted to its own quarter.
fn four_views(scene: &Scene, views: [StandardView; 4]) -> Vec<u8> {
    let cameras = views.map(|v| camera(v, scene));
    let panes = Layout::Four.panes(&cameras, WIDTH, HEIGHT);
    let mut renderer = Renderer::new(&gpu().device, FORMAT, gpu().sample_count);
    render_panes(&mut renderer, scene, &panes)
}

/// Quarter `index` (row by row) of a WIDTH × HEIGHT image.
fn quarter(rgba: &[u8], index: usize) -> Vec<u8> {
    let (w, h) = ((WIDTH / 2) as usize, (HEIGHT / 2) as usize);
    let (x0, y0) = ((index % 2) * w, (index / 2) * h);
    (y0..y0 + h)
        .flat_map(|y| {
            let at = 4 * (y * WIDTH as usize + x0);
            rgba[at..at + 4 * w].iter().copied()
        })
        .collect()
}

#[test]
fn four_views_draw_each_camera_into_its_quarter() {
    use StandardView::{Front, Iso, Side, Top};
    let scene = scene_for(preset("puma560"), None, &frames_opts());
    let img = four_views(&scene, [Iso, Front, Side, Top]);
    check_golden("puma560_four_views", &img);
    // The same camera in every view draws the same picture four times …
    let same = four_views(&scene, [Iso; 4]);
    let first = quarter(&same, 0);
    for i in 1..4 {
        matches(&quarter(&same, i), &first)
            .unwrap_or_else(|e| panic!("quarter {i} of four Iso views: {e}"));
    }
    // … and each view of the layout is its own camera's: the arm shows in every quarter, and
    // no two quarters are alike.
    for i in 0..4 {
        let q = quarter(&img, i);
        let drawn = foreground(&q, CHANNEL_TOLERANCE);
        assert!(
            drawn.fraction() > 0.02,
            "quarter {i}: only {} pixels drawn",
            drawn.differing
        );
        for j in 0..i {
            assert!(
                matches(&q, &quarter(&img, j)).is_err(),
                "quarters {i} and {j} are alike"
            );
        }
    }
}

#[test]
fn puma560_iso() {
    golden_case(
        "puma560_iso",
        &scene_for(preset("puma560"), None, &frames_opts()),
        StandardView::Iso,
    );
}

#[test]
fn puma560_front() {
    golden_case(
        "puma560_front",
        &scene_for(preset("puma560"), None, &frames_opts()),
        StandardView::Front,
    );
}

#[test]
fn scara_iso() {
    golden_case(
        "scara_iso",
        &scene_for(preset("scara"), None, &frames_opts()),
        StandardView::Iso,
    );
}

#[test]
fn scara_front() {
    golden_case(
        "scara_front",
        &scene_for(preset("scara"), None, &frames_opts()),
        StandardView::Front,
    );
}

#[test]
fn snake12_iso() {
    golden_case("snake12_iso", &snake_scene(), StandardView::Iso);
}

#[test]
fn snake12_front() {
    golden_case("snake12_front", &snake_scene(), StandardView::Front);
}

/// The comparison has teeth: doubling link 2's length a must fail against the Puma reference
/// seen from the same camera.
#[test]
fn changed_geometry_fails_the_comparison() {
    if std::env::var("LINKLAB_BLESS").is_ok_and(|v| v == "1") {
        return;
    }
    let reference_scene = scene_for(preset("puma560"), None, &frames_opts());
    let cam = camera(StandardView::Iso, &reference_scene);
    let mut robot = preset("puma560");
    robot.links[1].a *= 2.0;
    let changed = render(&scene_for(robot, None, &frames_opts()), &cam);
    let reference = read_png(&golden_dir().join("puma560_iso.png")).expect("puma560_iso reference");
    let bad = compare(&changed, &reference, CHANNEL_TOLERANCE).differing;
    eprintln!("golden: doubled link 2 differs in {bad} pixels");
    assert!(
        matches(&changed, &reference).is_err(),
        "a doubled link 2 still matched the reference ({bad} pixels differ)"
    );
    // And the unchanged arm does match, from the same renderer code path.
    assert!(matches(&render(&reference_scene, &cam), &reference).is_ok());
}

/// One renderer across scenes of different sizes (its buffers grow and are reused) gives the
/// same images as fresh renderers, and the same frame twice is identical.
#[test]
fn renderer_reuse_is_stable() {
    let g = gpu();
    let mut renderer = Renderer::new(&g.device, FORMAT, g.sample_count);
    let puma = scene_for(preset("puma560"), None, &frames_opts());
    let snake = snake_scene();
    let a = render_with(&mut renderer, &puma, &camera(StandardView::Iso, &puma));
    let b = render_with(&mut renderer, &snake, &camera(StandardView::Iso, &snake));
    let c = render_with(&mut renderer, &puma, &camera(StandardView::Iso, &puma));
    assert_eq!(a, c, "the same frame rendered twice differs");
    assert!(matches(&b, &render(&snake, &camera(StandardView::Iso, &snake))).is_ok());
    // An empty scene draws only the background and the grid's thin lines.
    let empty = Scene {
        scale: 1.0,
        background: [0.1, 0.1, 0.12, 1.0],
        grid: [0.6; 4],
        ..Scene::default()
    };
    let img = render_with(&mut renderer, &empty, &Camera::default());
    let drawn = foreground(&img, CHANNEL_TOLERANCE);
    eprintln!("golden: empty scene, {} grid pixels", drawn.differing);
    assert!(
        drawn.differing > 100 && drawn.fraction() < 0.25,
        "an empty scene should show the grid and little else: {drawn:?}"
    );
}

/// Selecting a link changes only pixels of that link (brighter), and the arm is lit: the
/// rendering is not flat background.
#[test]
fn selection_brightens_and_scene_is_visible() {
    let robot = preset("puma560");
    let plain = scene_for(robot.clone(), None, &frames_opts());
    let cam = camera(StandardView::Iso, &plain);
    let selected = scene_for(
        robot,
        None,
        &SceneOptions {
            selected: Some(1),
            ..frames_opts()
        },
    );
    let a = render(&plain, &cam);
    let b = render(&selected, &cam);
    let brighter = a
        .chunks(4)
        .zip(b.chunks(4))
        .filter(|(p, q)| lum(q) > lum(p) + 10.0)
        .count();
    assert!(
        brighter > 200,
        "selection brightened only {brighter} pixels"
    );
    let non_bg = foreground(&a, CHANNEL_TOLERANCE).differing;
    assert!(
        non_bg > (WIDTH * HEIGHT / 20) as usize,
        "only {non_bg} non-background pixels"
    );
}

/// The SO-100 as published (its URDF and 13 STL meshes, tests/fixtures/urdf-meshes/so100.zip)
/// drawn with its meshes, bent so that every part shows; without the meshes loaded it is drawn
/// as LinkLab's solids, a different picture of the same size.
#[test]
fn so100_meshes_iso() {
    let zip = std::fs::read(
        PathBuf::from(env!("CARGO_MANIFEST_DIR"))
            .join("../../tests/fixtures/urdf-meshes/so100.zip"),
    )
    .expect("the so100.zip fixture");
    let package = linklab_package::read(vec![("so100.zip".into(), zip)], None).expect("reads");
    let robot = package.imported.robot;
    let loaded = |name: &str| {
        let id = package.meshes.iter().position(|(n, _)| n == name)?;
        let m = &package.meshes[id].1;
        Some(scene::LoadedMesh {
            id: id as u32,
            lo: m.lo,
            hi: m.hi,
        })
    };
    let opts = SceneOptions {
        meshes: scene::visual_meshes(&robot, loaded),
        ..SceneOptions::default()
    };
    let q = vec![0.6, -0.8, 1.0, 0.7, 0.3, 0.4];
    let with = scene_for(robot.clone(), Some(q.clone()), &opts);
    assert_eq!(with.meshes.len(), 13);
    let without = scene_for(robot, Some(q), &SceneOptions::default());
    let cam = camera(StandardView::Iso, &with);
    let mut renderer = Renderer::new(&gpu().device, FORMAT, gpu().sample_count);
    let meshes: Vec<&[f32]> = package
        .meshes
        .iter()
        .map(|(_, m)| m.vertices.as_slice())
        .collect();
    renderer.load_meshes(&gpu().device, &meshes);
    let img = render_with(&mut renderer, &with, &cam);
    let solids = render_with(&mut renderer, &without, &cam);
    let drawn = |img: &[u8]| foreground(img, CHANNEL_TOLERANCE).differing;
    assert!(
        drawn(&img) > (WIDTH * HEIGHT / 25) as usize,
        "the meshes cover only {} pixels",
        drawn(&img)
    );
    let changed = compare(&img, &solids, CHANNEL_TOLERANCE).differing;
    assert!(
        changed > (WIDTH * HEIGHT / 50) as usize,
        "meshes and solids differ in only {changed} pixels"
    );
    check_golden("so100_meshes_iso", &img);
}

fn lum(p: &[u8]) -> f32 {
    0.3 * p[0] as f32 + 0.59 * p[1] as f32 + 0.11 * p[2] as f32
}
