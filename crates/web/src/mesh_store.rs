//! The meshes of the working design, and of each design saved in the library, kept in the
//! browser's IndexedDB (they are far too big for localStorage), so that a reload or "Open"
//! draws the imported arm as it was; and their JS form, which
//! the compute worker sends them in and IndexedDB stores them in:
//! `{mesh_names: [..], mesh_bounds: Float32Array (lo, hi a mesh), mesh_floats: Uint32Array
//! (floats a mesh), mesh_vertices: Float32Array (all, one after another)}`.

use js_sys::{Array, Float32Array, Object, Promise, Reflect, Uint32Array};
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;
use wasm_bindgen_futures::JsFuture;

use crate::meshes::{Mesh, Meshes};

const DATABASE: &str = "linklab";
const STORE: &str = "meshes";
/// The record of the working design's meshes (a saved design's is its library id).
pub const WORKING: &str = "working";

/// The meshes of a stored record (none where it has none).
pub fn from_js(obj: &JsValue) -> Meshes {
    let get = |k: &str| Reflect::get(obj, &k.into()).unwrap_or(JsValue::UNDEFINED);
    let names = Array::from(&get("mesh_names"))
        .iter()
        .filter_map(|n| n.as_string())
        .collect();
    let (bounds, floats, vertices) = (get("mesh_bounds"), get("mesh_floats"), get("mesh_vertices"));
    let (Some(bounds), Some(floats), Some(vertices)) = (
        bounds.dyn_ref::<Float32Array>().map(Float32Array::to_vec),
        floats.dyn_ref::<Uint32Array>().map(Uint32Array::to_vec),
        vertices.dyn_ref::<Float32Array>().map(Float32Array::to_vec),
    ) else {
        return Meshes::default();
    };
    meshes_of(names, &bounds, &floats, &vertices)
}

/// Meshes from their parts: names, bounds (lo then hi, 6 a mesh), each one's count of floats
/// and all their vertices one after another; as many as the parts hold whole.
pub fn meshes_of(names: Vec<String>, bounds: &[f32], floats: &[u32], vertices: &[f32]) -> Meshes {
    let mut out = Vec::with_capacity(names.len());
    let mut at = 0usize;
    for (k, name) in names.into_iter().enumerate() {
        let (Some(&n), Some(b)) = (floats.get(k), bounds.get(6 * k..6 * k + 6)) else {
            break;
        };
        let Some(v) = vertices.get(at..at + n as usize) else {
            break;
        };
        out.push(Mesh {
            name,
            lo: [b[0], b[1], b[2]],
            hi: [b[3], b[4], b[5]],
            vertices: v.to_vec(),
        });
        at += n as usize;
    }
    Meshes(out)
}

/// `meshes` in their JS form.
fn to_js(meshes: &Meshes) -> Object {
    let out = Object::new();
    let set = |k: &str, v: &JsValue| {
        let _ = Reflect::set(&out, &k.into(), v);
    };
    let names: Array = meshes
        .0
        .iter()
        .map(|m| JsValue::from_str(&m.name))
        .collect();
    set("mesh_names", &names);
    let bounds: Vec<f32> = meshes
        .0
        .iter()
        .flat_map(|m| m.lo.into_iter().chain(m.hi))
        .collect();
    set("mesh_bounds", &Float32Array::from(&bounds[..]));
    let floats: Vec<u32> = meshes.0.iter().map(|m| m.vertices.len() as u32).collect();
    set("mesh_floats", &Uint32Array::from(&floats[..]));
    let all = Float32Array::new_with_length(floats.iter().sum());
    let mut at = 0;
    for m in &meshes.0 {
        all.subarray(at, at + m.vertices.len() as u32)
            .copy_from(&m.vertices);
        at += m.vertices.len() as u32;
    }
    set("mesh_vertices", &all);
    out
}

/// Why a storage call failed, as a DOMException's name (`QuotaExceededError`) or its text.
fn reason(e: &JsValue) -> String {
    e.dyn_ref::<web_sys::DomException>()
        .map(|d| d.name())
        .or_else(|| e.as_string())
        .unwrap_or_else(|| "the browser refused".into())
}

/// Resolves with `target`'s `result` (when `result`) on its `ok` event, rejects with its
/// `error` on its `bad` one: an IndexedDB request (`success`, `error`) or transaction
/// (`complete`, `abort`: a failed request aborts it, and it fires once).
async fn settled(
    target: &web_sys::EventTarget,
    (ok, bad): (&str, &str),
    result: bool,
) -> Result<JsValue, String> {
    let target = target.clone();
    let promise = Promise::new(&mut |resolve, reject| {
        let t = target.clone();
        let on_ok = Closure::once_into_js(move |_: web_sys::Event| {
            let value = if result {
                Reflect::get(&t, &"result".into()).unwrap_or(JsValue::UNDEFINED)
            } else {
                JsValue::UNDEFINED
            };
            let _ = resolve.call1(&JsValue::NULL, &value);
        });
        let t = target.clone();
        let on_bad: JsValue = Closure::once_into_js(move |_: web_sys::Event| {
            let error = Reflect::get(&t, &"error".into()).unwrap_or(JsValue::UNDEFINED);
            let _ = reject.call1(&JsValue::NULL, &error);
        });
        let _ = target.add_event_listener_with_callback(ok, on_ok.unchecked_ref());
        let _ = target.add_event_listener_with_callback(bad, on_bad.unchecked_ref());
    });
    JsFuture::from(promise).await.map_err(|e| reason(&e))
}

/// The database, its store made on first use.
async fn open() -> Result<web_sys::IdbDatabase, String> {
    let factory = web_sys::window()
        .and_then(|w| w.indexed_db().ok().flatten())
        .ok_or("IndexedDB is not available in this browser or mode")?;
    let request = factory.open_with_u32(DATABASE, 1).map_err(|e| reason(&e))?;
    let upgrade = Closure::<dyn FnMut(web_sys::Event)>::new(move |ev: web_sys::Event| {
        let db = ev
            .target()
            .and_then(|t| Reflect::get(&t, &"result".into()).ok())
            .and_then(|r| r.dyn_into::<web_sys::IdbDatabase>().ok());
        if let Some(db) = db {
            if !db.object_store_names().contains(STORE) {
                let _ = db.create_object_store(STORE);
            }
        }
    });
    request.set_onupgradeneeded(Some(upgrade.as_ref().unchecked_ref()));
    let db = settled(&request, ("success", "error"), true).await;
    drop(upgrade);
    db?.dyn_into()
        .map_err(|_| "IndexedDB gave no database".into())
}

/// Keeps `meshes` under `key` ([`WORKING`], or a saved design's id); none: forgets them. A full
/// store says so.
pub async fn save(key: &str, meshes: &Meshes) -> Result<(), String> {
    let db = open().await?;
    let tx = db
        .transaction_with_str_and_mode(STORE, web_sys::IdbTransactionMode::Readwrite)
        .map_err(|e| reason(&e))?;
    let store = tx.object_store(STORE).map_err(|e| reason(&e))?;
    let request = if meshes.0.is_empty() {
        store.delete(&key.into())
    } else {
        store.put_with_key(&to_js(meshes), &key.into())
    };
    request.map_err(|e| reason(&e))?;
    let done = settled(&tx, ("complete", "abort"), false).await;
    db.close();
    done.map(|_| ()).map_err(|e| {
        if e == "QuotaExceededError" {
            format!(
                "the browser's storage is full: the meshes ({:.1} MB) show until this page is closed; import them again to see them next time",
                meshes.bytes() as f64 / 1e6
            )
        } else {
            format!("the meshes could not be kept in this browser ({e}): they show until this page is closed")
        }
    })
}

/// The meshes last kept under `key` (none when none were).
pub async fn load(key: &str) -> Result<Meshes, String> {
    let db = open().await?;
    let tx = db.transaction_with_str(STORE).map_err(|e| reason(&e))?;
    let store = tx.object_store(STORE).map_err(|e| reason(&e))?;
    let request = store.get(&key.into()).map_err(|e| reason(&e))?;
    let value = settled(&request, ("success", "error"), true).await;
    db.close();
    Ok(from_js(&value?))
}
