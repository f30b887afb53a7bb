//! Entry point of the WebGPU-only build: mounts the app into the page body.

#[cfg(target_family = "wasm")]
fn main() {
    linklab_web::app::start();
}

#[cfg(not(target_family = "wasm"))]
fn main() {
    eprintln!("linklab-web is the browser app: build it with `trunk build` (see README.md).");
}
