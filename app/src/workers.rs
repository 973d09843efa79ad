//! The page's side of the Web Workers: start one (its messages arrive as [`Response`]s), size the
//! pool by `navigator.hardwareConcurrency`, and the local storage of the last results.

use std::rc::Rc;

use wasm_bindgen::JsCast;
use wasm_bindgen::prelude::*;
use web_sys::{MessageEvent, Worker};

use crate::protocol::{Request, Response};

/// The loader trunk writes for the `psc-worker` bin (unhashed, next to index.html).
pub const WORKER_URL: &str = "./psc-worker_loader.js";

/// Workers to start: one per logical core the browser reports, 1–8.
pub fn pool_size() -> usize {
    web_sys::window()
        .map(|w| w.navigator().hardware_concurrency() as usize)
        .unwrap_or(1)
        .clamp(1, 8)
}

/// Milliseconds since the page loaded (for time-left estimates).
pub fn now_ms() -> f64 {
    web_sys::window()
        .and_then(|w| w.performance())
        .map(|p| p.now())
        .unwrap_or(0.0)
}

/// Starts a worker; `on_message` gets every response, a script error arrives as
/// [`Response::Failed`]. The closures live as long as the page (workers are few and short-lived).
pub fn spawn(on_message: impl Fn(Response) + 'static) -> Result<Worker, String> {
    let worker = Worker::new(WORKER_URL).map_err(|e| format!("cannot start a worker: {e:?}"))?;
    let on_message = Rc::new(on_message);
    let f = on_message.clone();
    let cb = Closure::<dyn Fn(MessageEvent)>::new(move |e: MessageEvent| {
        let text = e.data().as_string().unwrap_or_default();
        f(Response::from_json(&text).unwrap_or_else(|message| Response::Failed { message }));
    });
    worker.set_onmessage(Some(cb.as_ref().unchecked_ref()));
    cb.forget();
    let err = Closure::<dyn Fn(web_sys::Event)>::new(move |_e: web_sys::Event| {
        on_message(Response::Failed {
            message: "the worker stopped with an error (see the browser console)".into(),
        });
    });
    worker.set_onerror(Some(err.as_ref().unchecked_ref()));
    err.forget();
    Ok(worker)
}

/// Posts a request to a worker.
pub fn post(worker: &Worker, request: &Request) -> Result<(), String> {
    worker
        .post_message(&JsValue::from_str(&request.to_json()))
        .map_err(|e| format!("cannot reach the worker: {e:?}"))
}

fn storage() -> Option<web_sys::Storage> {
    web_sys::window().and_then(|w| w.local_storage().ok().flatten())
}

/// Saves text under `key`; `false` when the storage is full or disabled (only the convenience is
/// lost).
pub fn store(key: &str, value: &str) -> bool {
    storage().is_some_and(|s| s.set_item(key, value).is_ok())
}

pub fn load(key: &str) -> Option<String> {
    storage().and_then(|s| s.get_item(key).ok().flatten())
}

pub fn forget(key: &str) {
    if let Some(s) = storage() {
        let _ = s.remove_item(key);
    }
}

/// Offers `text` as a file download through a Blob URL (no size limit of `data:` URLs).
pub fn download_text(file_name: &str, mime: &str, text: &str) -> Result<(), String> {
    let parts = js_sys::Array::of1(&JsValue::from_str(text));
    let options = web_sys::BlobPropertyBag::new();
    options.set_type(mime);
    let blob = web_sys::Blob::new_with_str_sequence_and_options(&parts, &options)
        .map_err(|e| format!("cannot make the file: {e:?}"))?;
    let url = web_sys::Url::create_object_url_with_blob(&blob)
        .map_err(|e| format!("cannot make the file: {e:?}"))?;
    let outcome = click_link(&url, file_name);
    // The download has started from the click; the URL is no longer needed.
    let _ = web_sys::Url::revoke_object_url(&url);
    outcome
}

/// Clicks a temporary `<a download>` for `url`.
fn click_link(url: &str, file_name: &str) -> Result<(), String> {
    let a = web_sys::window()
        .and_then(|w| w.document())
        .and_then(|d| d.create_element("a").ok())
        .and_then(|e| e.dyn_into::<web_sys::HtmlAnchorElement>().ok())
        .ok_or("cannot create a link")?;
    a.set_href(url);
    a.set_download(file_name);
    a.click();
    Ok(())
}

/// Saves the canvas `id` as a PNG file through a temporary download link.
pub fn download_canvas(id: &str, file_name: &str) -> Result<(), String> {
    let document = web_sys::window()
        .and_then(|w| w.document())
        .ok_or("no document")?;
    let canvas = document
        .get_element_by_id(id)
        .and_then(|e| e.dyn_into::<web_sys::HtmlCanvasElement>().ok())
        .ok_or_else(|| format!("no canvas {id}"))?;
    let url = canvas
        .to_data_url()
        .map_err(|e| format!("cannot encode the figure: {e:?}"))?;
    click_link(&url, file_name)
}
