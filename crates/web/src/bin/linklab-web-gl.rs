//! Entry point of the build with wgpu's WebGL2 backend (feature `webgl`), which the page loads
//! where the browser has no WebGPU: the same app as `linklab-web`.

#[cfg(target_family = "wasm")]
fn main() {
    linklab_web::app::start();
}

#[cfg(not(target_family = "wasm"))]
fn main() {
    eprintln!("linklab-web-gl is the browser app: build it with `trunk build` (see README.md).");
}
