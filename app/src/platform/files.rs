//! Files in and out of the page: downloads of text (through a Blob URL) and of a canvas (as PNG),
//! and reading the file chosen in an `<input type=file>`.

use wasm_bindgen::JsCast;
use wasm_bindgen::prelude::*;

use crate::error::AppError;

/// Offers `text` as a file download through a Blob URL (no size limit of `data:` URLs).
pub fn download_text(file_name: &str, mime: &str, text: &str) -> Result<(), AppError> {
    let parts = js_sys::Array::of1(&JsValue::from_str(text));
    let options = web_sys::BlobPropertyBag::new();
    options.set_type(mime);
    let blob = web_sys::Blob::new_with_str_sequence_and_options(&parts, &options)
        .map_err(|e| AppError::Browser(format!("cannot make the file: {e:?}")))?;
    let url = web_sys::Url::create_object_url_with_blob(&blob)
        .map_err(|e| AppError::Browser(format!("cannot make the file: {e:?}")))?;
    let outcome = click_link(&url, file_name);
    // The download has started from the click; the URL is no longer needed.
    let _ = web_sys::Url::revoke_object_url(&url);
    outcome
}

/// Clicks a temporary `<a download>` for `url`.
fn click_link(url: &str, file_name: &str) -> Result<(), AppError> {
    let a = web_sys::window()
        .and_then(|w| w.document())
        .and_then(|d| d.create_element("a").ok())
        .and_then(|e| e.dyn_into::<web_sys::HtmlAnchorElement>().ok())
        .ok_or_else(|| AppError::Browser("cannot create a link".into()))?;
    a.set_href(url);
    a.set_download(file_name);
    a.click();
    Ok(())
}

/// Saves the canvas `id` as a PNG file through a temporary download link.
pub fn download_canvas(id: &str, file_name: &str) -> Result<(), AppError> {
    let document = web_sys::window()
        .and_then(|w| w.document())
        .ok_or_else(|| AppError::Browser("no document".into()))?;
    let canvas = document
        .get_element_by_id(id)
        .and_then(|e| e.dyn_into::<web_sys::HtmlCanvasElement>().ok())
        .ok_or_else(|| AppError::Browser(format!("no canvas {id}")))?;
    let url = canvas
        .to_data_url()
        .map_err(|e| AppError::Browser(format!("cannot encode the figure: {e:?}")))?;
    click_link(&url, file_name)
}

/// Reads the file chosen in an `<input type=file>` and calls `done(name, text)`, with `None` when the
/// browser could not read it as text. The input is reset so that choosing the same file again fires.
pub fn read_chosen_file(
    ev: leptos::ev::Event,
    done: impl FnOnce(String, Option<String>) + 'static,
) {
    let Some(input) = ev
        .target()
        .and_then(|t| t.dyn_into::<web_sys::HtmlInputElement>().ok())
    else {
        return;
    };
    let Some(file) = input.files().and_then(|f| f.get(0)) else {
        return;
    };
    input.set_value("");
    let name = file.name();
    leptos::task::spawn_local(async move {
        let text = wasm_bindgen_futures::JsFuture::from(file.text()).await;
        done(name, text.ok().and_then(|t| t.as_string()));
    });
}
