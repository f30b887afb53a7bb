//! The app mounted in headless Chromium: the link table, a cell edit that changes the matrices,
//! a slider that moves the tool, undo, and a name that stays text.
#![cfg(target_family = "wasm")]

use linklab_web::app::App;
use wasm_bindgen::JsCast;
use wasm_bindgen_test::*;
use web_sys::{Element, Event, HtmlInputElement};

wasm_bindgen_test_configure!(run_in_browser);

/// Lets effects and the renderer's microtasks run.
async fn settle() {
    let promise = js_sys::Promise::new(&mut |resolve, _| {
        web_sys::window()
            .unwrap()
            .set_timeout_with_callback_and_timeout_and_arguments_0(&resolve, 30)
            .unwrap();
    });
    wasm_bindgen_futures::JsFuture::from(promise).await.unwrap();
}

/// Mounts the app and waits for its panels, which it builds after the 3D view's first frame
/// (at most 2 s after start without one).
async fn mount() -> Element {
    let document = web_sys::window().unwrap().document().unwrap();
    let root = document.create_element("div").unwrap();
    document.body().unwrap().append_child(&root).unwrap();
    let handle = leptos::mount::mount_to(root.clone().unchecked_into(), App);
    handle.forget();
    for _ in 0..200 {
        if root
            .query_selector("table[aria-label=Links]")
            .unwrap()
            .is_some()
        {
            break;
        }
        settle().await;
    }
    root
}

fn q(root: &Element, selector: &str) -> Element {
    root.query_selector(selector)
        .unwrap()
        .unwrap_or_else(|| panic!("no element matches {selector}"))
}

fn text(root: &Element, selector: &str) -> String {
    q(root, selector).text_content().unwrap_or_default()
}

/// Types `value` into the input and fires `event` as a browser does: bubbling, so that the
/// handlers delegated to a table see it.
fn set_input(el: &Element, value: &str, event: &str) {
    let input: HtmlInputElement = el.clone().unchecked_into();
    input.set_value(value);
    let init = web_sys::EventInit::new();
    init.set_bubbles(true);
    let ev = Event::new_with_event_init_dict(event, &init).unwrap();
    input.dispatch_event(&ev).unwrap();
}

#[wasm_bindgen_test]
async fn mounts_with_the_links_table_and_edits_change_the_matrices() {
    let root = mount().await;
    settle().await;
    let table = q(&root, "table[aria-label=Links]");
    assert_eq!(
        table.query_selector_all("tbody tr").unwrap().length(),
        6,
        "Puma 560 has six links"
    );
    let z_before = text(&root, "[data-testid=ee-z]");

    // Link 1's d is the shoulder height: raising it raises the tool by the same amount.
    set_input(&q(&root, "input[aria-label='L1 d (m)']"), "1.0", "change");
    settle().await;
    let z_after = text(&root, "[data-testid=ee-z]");
    let dz: f64 = z_after.parse::<f64>().unwrap() - z_before.parse::<f64>().unwrap();
    assert!(
        (dz - (1.0 - 0.67183)).abs() < 1e-4,
        "z went from {z_before} to {z_after}"
    );

    // An invalid value is refused with its place, and nothing changes.
    set_input(
        &q(&root, "input[aria-label='L2 a (m)']"),
        "banana",
        "change",
    );
    settle().await;
    let alert = text(&root, "[role=alert]");
    assert!(alert.contains("links[1].a"), "alert was {alert:?}");
    assert_eq!(text(&root, "[data-testid=ee-z]"), z_after);

    // Undo restores the shoulder height.
    let undo = root.query_selector_all("button").unwrap();
    let undo: web_sys::HtmlElement = (0..undo.length())
        .filter_map(|i| undo.item(i))
        .find(|b| b.text_content().as_deref() == Some("Undo"))
        .unwrap()
        .unchecked_into();
    undo.click();
    settle().await;
    assert_eq!(text(&root, "[data-testid=ee-z]"), z_before);
}

#[wasm_bindgen_test]
async fn a_joint_slider_moves_the_tool_and_names_stay_text() {
    let root = mount().await;
    settle().await;
    let x_before = text(&root, "[data-testid=ee-x]");
    set_input(&q(&root, "input[type=range][aria-label=L1]"), "90", "input");
    settle().await;
    assert_ne!(
        text(&root, "[data-testid=ee-x]"),
        x_before,
        "turning joint 1 by 90° moves the tool in x"
    );

    set_input(
        &q(&root, "input[aria-label='Link 1 name']"),
        "<img src=x onerror=alert(1)>",
        "change",
    );
    settle().await;
    assert!(
        root.query_selector("img").unwrap().is_none(),
        "a typed name must never become HTML"
    );
    let label = q(&root, "label[for=joint-0]").text_content().unwrap();
    assert_eq!(label, "<img src=x onerror=alert(1)>");
}
