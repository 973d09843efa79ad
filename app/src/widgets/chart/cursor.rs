//! One panel's canvas on the page: it redraws when the panel or the page's width changes, and
//! with the figure's shared cursor, pointer, finger and keys over the plot move it; below the
//! canvas, its PNG download and its error line.

use leptos::html;
use leptos::prelude::*;

use super::describe::describe_with;
use super::draw::draw_with;
use super::layout::PlotArea;
use super::panels::{Extras, Panel};

/// A cursor shared by the panels of one figure: the slot it is on, and how many slots there are.
#[derive(Clone, Copy)]
pub struct Cursor {
    pub slot: RwSignal<Option<usize>>,
    pub slots: Signal<usize>,
    /// Says the slot's time in words (for the slider's `aria-valuetext`).
    pub time: Callback<usize, String>,
    /// The point the cursor explains, in viewport (client) CSS px: where the pointer or finger
    /// is, or the cursor line's middle when the keys moved it. The readout keeps clear of it.
    pub point: RwSignal<Option<(f64, f64)>>,
}

impl Cursor {
    /// The slot a key moves the cursor to (arrows: a half-hour, page keys: a day, Home/End).
    pub fn after_key(&self, key: &str, now: Option<usize>) -> Option<usize> {
        let n = self.slots.get_untracked();
        let last = n.checked_sub(1)?;
        let at = now.unwrap_or(0).min(last);
        Some(match key {
            "ArrowRight" | "ArrowUp" => (at + 1).min(last),
            "ArrowLeft" | "ArrowDown" => at.saturating_sub(1),
            "PageUp" => (at + 48).min(last),
            "PageDown" => at.saturating_sub(48),
            "Home" => 0,
            "End" => last,
            _ => return None,
        })
    }
}

/// Redraws whenever the page's width changes (a rotated phone, a resized window).
fn page_width() -> ReadSignal<i32> {
    let width =
        |w: &web_sys::Window| w.inner_width().ok().and_then(|v| v.as_f64()).unwrap_or(0.0) as i32;
    let (get, set) = signal(web_sys::window().map(|w| width(&w)).unwrap_or(0));
    let handle = window_event_listener(leptos::ev::resize, move |_| {
        if let Some(w) = web_sys::window() {
            set.set(width(&w));
        }
    });
    on_cleanup(move || handle.remove());
    get
}

/// One panel's canvas; redraws whenever the panel or the page's width changes. With a `cursor`,
/// pointer and keys over the plot move the figure's shared cursor, drawn as a vertical line.
#[component]
pub fn PanelCanvas(
    panel: Signal<Option<Panel>>,
    id: &'static str,
    label: String,
    /// A line above the chart that says what it shows.
    #[prop(optional)]
    lead: Option<String>,
    #[prop(optional)] cursor: Option<Cursor>,
    /// Dates and rule strips (the week's panels).
    #[prop(optional, into)]
    extras: Option<Signal<Extras>>,
) -> impl IntoView {
    let extras = extras.unwrap_or_else(|| Signal::stored(Extras::default()));
    let canvas_ref = NodeRef::<html::Canvas>::new();
    let (error, set_error) = signal(None::<String>);
    let area = RwSignal::new(None::<PlotArea>);
    let width = page_width();
    Effect::new(move |_| {
        width.track();
        let (Some(canvas), Some(p)) = (canvas_ref.get(), panel.get()) else {
            return;
        };
        match draw_with(canvas, &p, &extras.get()) {
            Ok(a) => {
                area.set(Some(a));
                set_error.set(None);
            }
            Err(e) => set_error.set(Some(e)),
        }
    });
    let desc_id = format!("{id}-desc");
    let overlay = cursor.map(|cursor| {
        let slot_at = move |client_x: f64| -> Option<usize> {
            let (canvas, a, p) = (
                canvas_ref.get_untracked()?,
                area.get_untracked()?,
                panel.get_untracked()?,
            );
            let rect = canvas.get_bounding_client_rect();
            if rect.width() <= 0.0 {
                return None;
            }
            let px = (client_x - rect.left()) / rect.width() * a.width;
            let day = a.days_at(px);
            let n = cursor.slots.get_untracked();
            (day >= 0.0 && n > 0).then(|| ((day / p.x_step_days).floor() as usize).min(n - 1))
        };
        let point = move |ev: leptos::ev::PointerEvent| {
            if let Some(slot) = slot_at(f64::from(ev.client_x())) {
                cursor
                    .point
                    .set(Some((f64::from(ev.client_x()), f64::from(ev.client_y()))));
                cursor.slot.set(Some(slot));
            }
        };
        // Where the cursor line of `slot` is on the page, its middle (keys and focus).
        let line_point = move |slot: usize| -> Option<(f64, f64)> {
            let (canvas, a, p) = (
                canvas_ref.get_untracked()?,
                area.get_untracked()?,
                panel.get_untracked()?,
            );
            let rect = canvas.get_bounding_client_rect();
            let x = a.px_at((slot as f64 + 0.5) * p.x_step_days) / a.width;
            let y = (a.y0 + a.y1) / 2.0 / a.height;
            Some((
                rect.left() + x * rect.width(),
                rect.top() + y * rect.height(),
            ))
        };
        let move_to = move |slot: usize| {
            cursor.point.set(line_point(slot));
            cursor.slot.set(Some(slot));
        };
        // A press focuses the layer too (a tap only after the finger is lifted): that focus
        // keeps the finger's point.
        let pressed = StoredValue::new(false);
        let line_style = move || {
            let (Some(a), Some(p), Some(slot)) = (area.get(), panel.get(), cursor.slot.get())
            else {
                return "display: none".to_string();
            };
            let x = a.px_at((slot as f64 + 0.5) * p.x_step_days);
            format!(
                "left: {:.3}%; top: {:.3}%; height: {:.3}%",
                100.0 * x / a.width,
                100.0 * a.y0 / a.height,
                100.0 * (a.y1 - a.y0) / a.height
            )
        };
        let value_text = move || {
            cursor
                .slot
                .get()
                .map(|s| cursor.time.run(s))
                .unwrap_or_else(|| "no slot chosen".to_string())
        };
        view! {
            <div class="cursor-layer" role="slider" tabindex="0"
                aria-label=format!("Cursor on the chart: {label}")
                aria-valuemin="0"
                aria-valuemax=move || cursor.slots.get().saturating_sub(1).to_string()
                aria-valuenow=move || cursor.slot.get().map(|s| s.to_string())
                aria-valuetext=value_text
                aria-describedby=desc_id.clone()
                on:pointermove=point
                on:pointerdown=move |ev| {
                    pressed.set_value(true);
                    set_timeout(
                        move || {
                            pressed.try_set_value(false);
                        },
                        std::time::Duration::from_millis(800),
                    );
                    point(ev);
                }
                on:focus=move |_| {
                    if !pressed.get_value() && cursor.slots.get_untracked() > 0 {
                        move_to(cursor.slot.get_untracked().unwrap_or(0));
                    }
                }
                on:keydown=move |ev: leptos::ev::KeyboardEvent| {
                    if ev.key() == "Escape" {
                        cursor.slot.set(None);
                    } else if let Some(slot) =
                        cursor.after_key(&ev.key(), cursor.slot.get_untracked())
                    {
                        ev.prevent_default();
                        move_to(slot);
                    }
                }>
                <div class="cursor-line" style=line_style></div>
            </div>
        }
    });
    view! {
        <figure class="panel">
            {lead.map(|l| view! { <p class="chart-lead">{l}</p> })}
            <div class="canvas-wrap">
                <canvas id=id node_ref=canvas_ref width="960" height="260" role="img" aria-label=label.clone()
                    aria-describedby=desc_id.clone()>
                    {label.clone()}
                </canvas>
                {overlay}
            </div>
            <figcaption id=desc_id.clone() class="sr-only">
                {move || panel.get().map(|p| describe_with(&p, &extras.get())).unwrap_or_else(|| "No data yet.".to_string())}
            </figcaption>
            <ChartFooter canvas_id=id.to_string() file=format!("{id}.png")
                label=format!("Download {label} as PNG") error set_error/>
        </figure>
    }
}

/// A chart's PNG download button and its error line (from drawing or from the download).
#[component]
pub fn ChartFooter(
    canvas_id: String,
    file: String,
    label: String,
    error: ReadSignal<Option<String>>,
    set_error: WriteSignal<Option<String>>,
) -> impl IntoView {
    let button_id = format!("{canvas_id}-png");
    view! {
        <button type="button" class="png" id=button_id aria-label=label
            on:click=move |_| set_error.set(crate::platform::files::download_canvas(&canvas_id, &file).err())>
            "PNG"
        </button>
        <Show when=move || error.get().is_some()>
            <p class="error" role="alert">{move || error.get()}</p>
        </Show>
    }
}
