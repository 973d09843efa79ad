//! The Web Worker trunk builds (`data-type="worker"`, started by public/psc-worker_loader.js):
//! passes each message to [`psc_app::platform::protocol::handle`] and posts the responses back as JSON strings.

use psc_app::platform::protocol::{Response, handle};
use wasm_bindgen::JsCast;
use wasm_bindgen::prelude::*;
use web_sys::{DedicatedWorkerGlobalScope, MessageEvent};

fn main() {
    console_error_panic_hook::set_once();
    let scope: DedicatedWorkerGlobalScope = js_sys::global().unchecked_into();
    let reply = scope.clone();
    let post = move |r: Response| {
        // A closed page cannot be told anything; nothing to do then.
        let _ = reply.post_message(&JsValue::from_str(&r.to_json()));
    };
    let on_message = {
        let post = post.clone();
        Closure::<dyn Fn(MessageEvent)>::new(move |e: MessageEvent| {
            let text = e.data().as_string().unwrap_or_default();
            handle(&text, &mut |r| post(r));
        })
    };
    scope.set_onmessage(Some(on_message.as_ref().unchecked_ref()));
    on_message.forget();
    post(Response::Ready);
}
