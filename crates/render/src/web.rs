//! The browser canvas: a wgpu surface on an `HtmlCanvasElement`, WebGPU when the browser has a
//! working adapter, else WebGL2.

use std::sync::{Arc, Mutex};

use linklab_kin::scene::Scene;
use web_sys::HtmlCanvasElement;

use crate::layout::Pane;
use crate::renderer::{preferred_sample_count, Renderer};

/// A canvas with its device and renderer.
pub struct CanvasView {
    canvas: HtmlCanvasElement,
    instance: wgpu::Instance,
    surface: wgpu::Surface<'static>,
    device: wgpu::Device,
    queue: wgpu::Queue,
    config: wgpu::SurfaceConfiguration,
    renderer: Renderer,
    backend: &'static str,
    /// The adapter is a software renderer (SwiftShader, llvmpipe).
    software: bool,
    /// The last error wgpu reported outside any error scope (validation, out of memory).
    error: Arc<Mutex<Option<String>>>,
}

fn instance_descriptor(backends: wgpu::Backends) -> wgpu::InstanceDescriptor {
    wgpu::InstanceDescriptor {
        backends,
        ..wgpu::InstanceDescriptor::new_without_display_handle()
    }
}

/// Asks `adapter` for a device now (wgpu sends the request before the future is polled).
fn request_device(
    adapter: &wgpu::Adapter,
) -> impl std::future::Future<Output = Result<(wgpu::Device, wgpu::Queue), String>> {
    // The WebGL2 limits fit every browser adapter; take the adapter's texture size.
    let limits = wgpu::Limits::downlevel_webgl2_defaults().using_resolution(adapter.limits());
    let device = adapter.request_device(&wgpu::DeviceDescriptor {
        label: Some("linklab"),
        required_features: crate::shader::REQUIRED_FEATURES,
        required_limits: limits,
        ..Default::default()
    });
    async move { device.await.map_err(|e| format!("no device: {e}")) }
}

fn adapter_options<'a, 'w>(
    surface: Option<&'a wgpu::Surface<'w>>,
) -> wgpu::RequestAdapterOptions<'a, 'w> {
    wgpu::RequestAdapterOptions {
        power_preference: wgpu::PowerPreference::HighPerformance,
        compatible_surface: surface,
        ..Default::default()
    }
}

/// Whether this build carries wgpu's WebGL2 backend (the `webgl` feature). The lean build
/// without it is WebGPU-only; the page then loads the WebGL2 build where WebGPU is missing.
pub const HAS_WEBGL2: bool = cfg!(feature = "webgl");

type Gpu = (
    wgpu::Instance,
    wgpu::Surface<'static>,
    wgpu::Adapter,
    wgpu::Device,
    wgpu::Queue,
);

/// A WebGPU instance, adapter, device and queue (all of [`Gpu`] but the surface), on its way.
#[cfg(feature = "webgpu")]
type WebGpuRequest = std::pin::Pin<
    Box<
        dyn std::future::Future<
            Output = Result<(wgpu::Instance, wgpu::Adapter, wgpu::Device, wgpu::Queue), String>,
        >,
    >,
>;

#[cfg(feature = "webgpu")]
std::thread_local! {
    /// [`prefetch_webgpu`]'s request, until a [`CanvasView`] takes it.
    static PREFETCHED: std::cell::RefCell<Option<WebGpuRequest>> = const { std::cell::RefCell::new(None) };
}

/// Asks for the WebGPU adapter and then the device before there is a canvas, and resolves
/// once the device is asked for; the next [`CanvasView::new`] takes the answer. The app starts
/// with this, so that the device (some 100 ms on a software adapter) is on its way while the
/// page is built. Does nothing in the WebGL2 build.
pub async fn prefetch_webgpu() {
    #[cfg(feature = "webgpu")]
    {
        let request = webgpu_request().await;
        PREFETCHED.with(|p| *p.borrow_mut() = Some(request));
    }
}

/// The adapter (awaited), then the device's request (sent, not awaited).
#[cfg(feature = "webgpu")]
async fn webgpu_request() -> WebGpuRequest {
    // Without detection (which asks for an adapter of its own): the page's loader has found one.
    let instance = wgpu::Instance::new(instance_descriptor(wgpu::Backends::BROWSER_WEBGPU));
    // Without a surface, only a WebGPU instance yields an adapter; the canvas gets its context
    // only once a device exists, so a failure here leaves it free for WebGL2.
    let adapter = match instance.request_adapter(&adapter_options(None)).await {
        Ok(adapter) if adapter.get_info().backend == wgpu::Backend::BrowserWebGpu => adapter,
        Ok(_) => return Box::pin(std::future::ready(Err("no WebGPU adapter".into()))),
        Err(e) => return Box::pin(std::future::ready(Err(format!("no adapter: {e}")))),
    };
    let device = request_device(&adapter);
    Box::pin(async move {
        let (device, queue) = device.await?;
        Ok((instance, adapter, device, queue))
    })
}

/// A WebGPU device on `canvas` (the prefetched one, if [`prefetch_webgpu`] ran), when
/// `navigator.gpu` gives an adapter and a device.
#[cfg(feature = "webgpu")]
async fn webgpu(canvas: &HtmlCanvasElement) -> Result<Gpu, String> {
    let request = match PREFETCHED.with(|p| p.borrow_mut().take()) {
        Some(request) => request,
        None => webgpu_request().await,
    };
    let (instance, adapter, device, queue) = request.await?;
    let surface = instance
        .create_surface(wgpu::SurfaceTarget::Canvas(canvas.clone()))
        .map_err(|e| format!("WebGPU canvas context failed: {e}"))?;
    Ok((instance, surface, adapter, device, queue))
}

/// This build has no WebGPU backend (the `webgpu` feature, on by default, is off: the site's
/// WebGL2 build, which the page loads only where WebGPU is missing).
#[cfg(not(feature = "webgpu"))]
async fn webgpu(_canvas: &HtmlCanvasElement) -> Result<Gpu, String> {
    Err("not in this build (the WebGL2 one)".into())
}

/// See [`CanvasView::cloud_limit`].
pub const SOFTWARE_GL_CLOUD_VERTICES: usize = 10_000;

/// A WebGL2 context on `canvas` through wgpu's GL backend.
#[cfg(feature = "webgl")]
async fn webgl2(canvas: &HtmlCanvasElement) -> Result<Gpu, String> {
    let instance = wgpu::Instance::new(instance_descriptor(wgpu::Backends::GL));
    let surface = instance
        .create_surface(wgpu::SurfaceTarget::Canvas(canvas.clone()))
        .map_err(|e| format!("no WebGL2 context: {e}"))?;
    let adapter = instance
        .request_adapter(&adapter_options(Some(&surface)))
        .await
        .map_err(|e| format!("no adapter: {e}"))?;
    let (device, queue) = request_device(&adapter).await?;
    Ok((instance, surface, adapter, device, queue))
}

/// This build has no GL backend (see [`HAS_WEBGL2`]).
#[cfg(not(feature = "webgl"))]
async fn webgl2(_canvas: &HtmlCanvasElement) -> Result<Gpu, String> {
    Err("not in this build (the WebGPU-only one)".into())
}

impl CanvasView {
    /// Sets up drawing on `canvas`: WebGPU when `navigator.gpu` gives an adapter and a device
    /// (found before the canvas gets a context, so a failure can still fall back), else WebGL2;
    /// only WebGL2 when `force_webgl2`. A backend this build lacks (the `webgpu` and `webgl`
    /// features) counts as unavailable.
    pub async fn new(canvas: HtmlCanvasElement, force_webgl2: bool) -> Result<CanvasView, String> {
        let webgpu_error = if force_webgl2 {
            String::from("not tried (WebGL2 forced)")
        } else {
            match webgpu(&canvas).await {
                Ok(gpu) => return Self::finish(canvas, gpu, "webgpu"),
                Err(e) => e,
            }
        };
        match webgl2(&canvas).await {
            Ok(gpu) => Self::finish(canvas, gpu, "webgl2"),
            Err(webgl_error) => {
                Err(format!("WebGPU and WebGL2 are both unavailable: WebGPU: {webgpu_error}; WebGL2: {webgl_error}"))
            }
        }
    }

    fn finish(
        canvas: HtmlCanvasElement,
        (instance, surface, adapter, device, queue): Gpu,
        backend: &'static str,
    ) -> Result<CanvasView, String> {
        let caps = surface.get_capabilities(&adapter);
        // WebGPU: an sRGB format where offered. WebGL2: a plain one (the shaders encode sRGB),
        // since wgpu presents an sRGB surface through one more program and full-screen pass.
        let want_srgb = backend == "webgpu";
        let format = caps
            .formats
            .iter()
            .copied()
            .find(|f| f.is_srgb() == want_srgb)
            .or_else(|| caps.formats.first().copied())
            .ok_or_else(|| format!("the canvas offers no {backend} format"))?;
        let alpha_mode = if caps.alpha_modes.contains(&wgpu::CompositeAlphaMode::Opaque) {
            wgpu::CompositeAlphaMode::Opaque
        } else {
            caps.alpha_modes
                .first()
                .copied()
                .unwrap_or(wgpu::CompositeAlphaMode::Auto)
        };
        let error = Arc::new(Mutex::new(None));
        let slot = error.clone();
        device.on_uncaptured_error(Arc::new(move |e: wgpu::Error| {
            if let Ok(mut s) = slot.lock() {
                *s = Some(e.to_string());
            }
        }));
        let max = device.limits().max_texture_dimension_2d.max(1);
        let config = wgpu::SurfaceConfiguration {
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
            format,
            color_space: Default::default(),
            width: canvas.width().clamp(1, max),
            height: canvas.height().clamp(1, max),
            present_mode: wgpu::PresentMode::Fifo,
            desired_maximum_frame_latency: 2,
            alpha_mode,
            view_formats: vec![],
        };
        surface.configure(&device, &config);
        let renderer = Renderer::new(&device, format, preferred_sample_count(&adapter, format));
        let software = adapter.get_info().device_type == wgpu::DeviceType::Cpu;
        Ok(CanvasView {
            canvas,
            instance,
            surface,
            device,
            queue,
            config,
            renderer,
            backend,
            software,
            error,
        })
    }

    /// "webgpu" or "webgl2".
    pub fn backend(&self) -> &'static str {
        self.backend
    }

    /// MSAA samples in use (1 or 4).
    pub fn sample_count(&self) -> u32 {
        self.renderer.sample_count()
    }

    /// The drawing-buffer size (device pixels).
    pub fn size(&self) -> (u32, u32) {
        (self.config.width, self.config.height)
    }

    /// Sets the drawing buffer to `width_px` × `height_px` device pixels (at least 1, at most
    /// the device's texture limit) and reconfigures the surface when it changed.
    pub fn resize(&mut self, width_px: u32, height_px: u32) {
        let max = self.device.limits().max_texture_dimension_2d.max(1);
        let (w, h) = (width_px.clamp(1, max), height_px.clamp(1, max));
        if self.canvas.width() != w {
            self.canvas.set_width(w);
        }
        if self.canvas.height() != h {
            self.canvas.set_height(h);
        }
        if (w, h) != (self.config.width, self.config.height) {
            self.config.width = w;
            self.config.height = h;
            self.surface.configure(&self.device, &self.config);
        }
    }

    /// The most point-cloud vertices this view draws, where it must draw fewer than it is given:
    /// WebGL2 on a software renderer spends main-thread time on every vertex of every frame
    /// (SwiftShader: 100,000 points held the page 60–90 ms a frame; 10,000 draw within a frame),
    /// so there a cloud is drawn thinned to 10,000 vertices (the compute worker thins it).
    pub fn cloud_limit(&self) -> Option<usize> {
        (self.backend == "webgl2" && self.software).then_some(SOFTWARE_GL_CLOUD_VERTICES)
    }

    /// Replaces the loaded meshes ([`Renderer::load_meshes`]).
    pub fn load_meshes(&mut self, meshes: &[&[f32]]) {
        self.renderer.load_meshes(&self.device, meshes);
    }

    /// Empties the point cloud, with room for `n_vertices` ([`Renderer::clear_cloud`]).
    pub fn clear_cloud(&mut self, n_vertices: usize) {
        self.renderer.clear_cloud(&self.device, n_vertices);
    }

    /// Appends to the point cloud ([`Renderer::append_cloud`]).
    pub fn append_cloud(&mut self, vertices: &[f32]) {
        self.renderer.append_cloud(&self.queue, vertices);
    }

    /// Draws one frame. Outdated or lost surfaces are reconfigured (or recreated) and the
    /// frame retried once; a hidden or timed-out canvas skips the frame. Never panics.
    pub fn draw(&mut self, scene: &Scene, panes: &[Pane]) -> Result<(), String> {
        let mut frame = None;
        for attempt in 0..2 {
            match self.surface.get_current_texture() {
                wgpu::CurrentSurfaceTexture::Success(f) => frame = Some((f, false)),
                wgpu::CurrentSurfaceTexture::Suboptimal(f) => frame = Some((f, true)),
                wgpu::CurrentSurfaceTexture::Timeout | wgpu::CurrentSurfaceTexture::Occluded => {
                    return Ok(())
                }
                wgpu::CurrentSurfaceTexture::Outdated => {
                    self.surface.configure(&self.device, &self.config)
                }
                wgpu::CurrentSurfaceTexture::Lost => self.recreate_surface()?,
                wgpu::CurrentSurfaceTexture::Validation => {
                    return Err(self
                        .take_error()
                        .unwrap_or_else(|| "surface validation error".into()))
                }
            }
            if frame.is_some() || attempt == 1 {
                break;
            }
        }
        let Some((frame, suboptimal)) = frame else {
            return Err("the canvas surface is unavailable".into());
        };
        let view = frame
            .texture
            .create_view(&wgpu::TextureViewDescriptor::default());
        self.renderer
            .render(&self.device, &self.queue, &view, scene, panes);
        self.queue.present(frame);
        if suboptimal {
            self.surface.configure(&self.device, &self.config);
        }
        match self.take_error() {
            Some(e) => Err(format!("{} error: {e}", self.backend)),
            None => Ok(()),
        }
    }

    fn recreate_surface(&mut self) -> Result<(), String> {
        self.surface = self
            .instance
            .create_surface(wgpu::SurfaceTarget::Canvas(self.canvas.clone()))
            .map_err(|e| format!("the canvas surface was lost and cannot be recreated: {e}"))?;
        self.surface.configure(&self.device, &self.config);
        Ok(())
    }

    fn take_error(&self) -> Option<String> {
        self.error.lock().ok().and_then(|mut s| s.take())
    }
}
