//! The browser canvas: a wgpu surface on an `HtmlCanvasElement`, WebGPU when the browser has a
//! working adapter, else WebGL2.

use std::sync::{Arc, Mutex};

use linklab_kin::scene::Scene;
use web_sys::HtmlCanvasElement;

use crate::camera::Camera;
use crate::renderer::{supported_sample_count, Renderer};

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
    /// The last error wgpu reported outside any error scope (validation, out of memory).
    error: Arc<Mutex<Option<String>>>,
}

fn instance_descriptor(backends: wgpu::Backends) -> wgpu::InstanceDescriptor {
    wgpu::InstanceDescriptor {
        backends,
        ..wgpu::InstanceDescriptor::new_without_display_handle()
    }
}

async fn request_device(adapter: &wgpu::Adapter) -> Result<(wgpu::Device, wgpu::Queue), String> {
    // The WebGL2 limits fit every browser adapter; take the adapter's texture size.
    let limits = wgpu::Limits::downlevel_webgl2_defaults().using_resolution(adapter.limits());
    adapter
        .request_device(&wgpu::DeviceDescriptor {
            label: Some("linklab"),
            required_features: wgpu::Features::empty(),
            required_limits: limits,
            ..Default::default()
        })
        .await
        .map_err(|e| format!("no device: {e}"))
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

impl CanvasView {
    /// Sets up drawing on `canvas`: WebGPU when `navigator.gpu` gives an adapter and a device
    /// (found before the canvas gets a context, so a failure can still fall back), else WebGL2;
    /// only WebGL2 when `force_webgl2`.
    pub async fn new(canvas: HtmlCanvasElement, force_webgl2: bool) -> Result<CanvasView, String> {
        let mut webgpu_error = String::from("not tried (WebGL2 forced)");
        if !force_webgl2 {
            let instance = wgpu::util::new_instance_with_webgpu_detection(instance_descriptor(
                wgpu::Backends::BROWSER_WEBGPU | wgpu::Backends::GL,
            ))
            .await;
            // Without a surface, only a WebGPU instance yields an adapter.
            match instance.request_adapter(&adapter_options(None)).await {
                Ok(adapter) if adapter.get_info().backend == wgpu::Backend::BrowserWebGpu => {
                    match request_device(&adapter).await {
                        Ok((device, queue)) => {
                            let surface = instance
                                .create_surface(wgpu::SurfaceTarget::Canvas(canvas.clone()))
                                .map_err(|e| format!("WebGPU canvas context failed: {e}"))?;
                            return Self::finish(
                                canvas, instance, surface, adapter, device, queue, "webgpu",
                            );
                        }
                        Err(e) => webgpu_error = e,
                    }
                }
                Ok(_) => webgpu_error = "no WebGPU adapter".into(),
                Err(e) => webgpu_error = format!("no adapter: {e}"),
            }
        }
        let webgl = async {
            let instance = wgpu::Instance::new(instance_descriptor(wgpu::Backends::GL));
            let surface = instance
                .create_surface(wgpu::SurfaceTarget::Canvas(canvas.clone()))
                .map_err(|e| format!("no WebGL2 context: {e}"))?;
            let adapter = instance
                .request_adapter(&adapter_options(Some(&surface)))
                .await
                .map_err(|e| format!("no adapter: {e}"))?;
            let (device, queue) = request_device(&adapter).await?;
            Ok::<_, String>((instance, surface, adapter, device, queue))
        };
        match webgl.await {
            Ok((instance, surface, adapter, device, queue)) => {
                Self::finish(canvas, instance, surface, adapter, device, queue, "webgl2")
            }
            Err(webgl_error) => {
                Err(format!("WebGPU and WebGL2 are both unavailable: WebGPU: {webgpu_error}; WebGL2: {webgl_error}"))
            }
        }
    }

    fn finish(
        canvas: HtmlCanvasElement,
        instance: wgpu::Instance,
        surface: wgpu::Surface<'static>,
        adapter: wgpu::Adapter,
        device: wgpu::Device,
        queue: wgpu::Queue,
        backend: &'static str,
    ) -> Result<CanvasView, String> {
        let caps = surface.get_capabilities(&adapter);
        let format = caps
            .formats
            .iter()
            .copied()
            .find(|f| f.is_srgb())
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
        let renderer = Renderer::new(&device, format, supported_sample_count(&adapter, format));
        Ok(CanvasView {
            canvas,
            instance,
            surface,
            device,
            queue,
            config,
            renderer,
            backend,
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

    /// Draws one frame. Outdated or lost surfaces are reconfigured (or recreated) and the
    /// frame retried once; a hidden or timed-out canvas skips the frame. Never panics.
    pub fn draw(&mut self, scene: &Scene, camera: &Camera) -> Result<(), String> {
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
            .render(&self.device, &self.queue, &view, scene, camera);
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
