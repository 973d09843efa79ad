//! The page's side of the Web Workers: start one (its messages arrive as [`Response`]s), post it a
//! [`Request`], size the pool by `navigator.hardwareConcurrency`, and the clock of time-left
//! estimates.

use std::cell::OnceCell;
use std::rc::Rc;

use wasm_bindgen::JsCast;
use wasm_bindgen::prelude::*;
use web_sys::{MessageEvent, Worker};

use psc_core::scenario::AssetTexts;

use crate::error::AppError;
use crate::platform::protocol::{Request, Response};

/// The worker's entry script, public/psc-worker_loader.js (copied next to index.html): it loads the
/// `psc-worker` bin that trunk builds unhashed and initialises it with the options object.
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
/// [`Response::Failed`]. When the worker is ready it is first given the scenario data
/// ([`Request::Assets`]), so a job posted on [`Response::Ready`] arrives after it. The closures
/// live as long as the page (workers are few and short-lived).
pub fn spawn(on_message: impl Fn(Response) + 'static) -> Result<Worker, AppError> {
    let assets = assets_message()?;
    let worker = Worker::new(WORKER_URL)
        .map_err(|e| AppError::Worker(format!("cannot start a worker: {e:?}")))?;
    let on_message = Rc::new(on_message);
    let f = on_message.clone();
    let to_worker = worker.clone();
    let cb = Closure::<dyn Fn(MessageEvent)>::new(move |e: MessageEvent| {
        let text = e.data().as_string().unwrap_or_default();
        let response = Response::from_json(&text).unwrap_or_else(|e| Response::Failed {
            message: e.to_string(),
        });
        if response == Response::Ready
            && let Err(e) = to_worker.post_message(&assets)
        {
            f(Response::Failed {
                message: format!("cannot reach the worker: {e:?}"),
            });
            return;
        }
        f(response);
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

/// The [`Request::Assets`] message, written once per page: every worker gets the same 0.5 MB.
fn assets_message() -> Result<JsValue, AppError> {
    thread_local! {
        static MESSAGE: OnceCell<Result<JsValue, AppError>> = const { OnceCell::new() };
    }
    MESSAGE.with(|m| {
        m.get_or_init(|| {
            let files = AssetTexts::of_this_build().map_err(AppError::run)?;
            Ok(JsValue::from_str(&Request::Assets { files }.to_json()))
        })
        .clone()
    })
}

/// Posts a request to a worker.
pub fn post(worker: &Worker, request: &Request) -> Result<(), AppError> {
    worker
        .post_message(&JsValue::from_str(&request.to_json()))
        .map_err(|e| AppError::Worker(format!("cannot reach the worker: {e:?}")))
}
