//! Keyboard focus, for screen readers: a new page or a finished run announces its heading.

/// Moves the keyboard focus to the element with that id (a heading with `tabindex="-1"`), if any.
pub fn focus_by_id(id: &str) {
    use wasm_bindgen::JsCast;
    if let Some(el) = web_sys::window()
        .and_then(|w| w.document())
        .and_then(|d| d.get_element_by_id(id))
        .and_then(|e| e.dyn_into::<web_sys::HtmlElement>().ok())
    {
        let _ = el.focus();
    }
}
