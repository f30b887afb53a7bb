//! Entry point: mounts the app into the page body.

#[cfg(target_family = "wasm")]
fn main() {
    console_error_panic_hook::set_once();
    leptos::mount::mount_to_body(linklab_web::app::App);
}

#[cfg(not(target_family = "wasm"))]
fn main() {
    eprintln!("linklab-web is the browser app: build it with `trunk build` (see README.md).");
}
