//! One panel's canvas on the page: it redraws when the panel or the page's width changes, and
//! with the figure's shared cursor, pointer, finger and keys over the plot move it; below the
//! canvas, its PNG download and its error line.

use leptos::html;
use leptos::prelude::*;

use crate::error::AppError;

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

/// The canvas pixel column of the cursor line on `slot`: the slot's middle.
fn line_px(area: &PlotArea, x_step_days: f64, slot: usize) -> f64 {
    area.px_at((slot as f64 + 0.5) * x_step_days)
}

/// The slot under a pointer at `client_x`, on a canvas whose left edge and width on the page are
/// `left` and `width` (client px), of `slots` slots: none left of the plot or on an empty run.
fn slot_under(
    area: &PlotArea,
    x_step_days: f64,
    slots: usize,
    client_x: f64,
    (left, width): (f64, f64),
) -> Option<usize> {
    if width <= 0.0 {
        return None;
    }
    let px = (client_x - left) / width * area.width;
    let day = area.days_at(px);
    (day >= 0.0 && slots > 0).then(|| ((day / x_step_days).floor() as usize).min(slots - 1))
}

/// Where the cursor line on `slot` is drawn over the canvas, in percent of the canvas (it scales
/// with the canvas on the page).
fn cursor_line_style(area: &PlotArea, x_step_days: f64, slot: usize) -> String {
    format!(
        "left: {:.3}%; top: {:.3}%; height: {:.3}%",
        100.0 * line_px(area, x_step_days, slot) / area.width,
        100.0 * area.y0 / area.height,
        100.0 * (area.y1 - area.y0) / area.height
    )
}

/// Draws `panel` on the canvas whenever it, its extras or the page's width change, and keeps
/// where the plot went (for the cursor) or why it could not be drawn.
fn redraw_on_change(
    canvas_ref: NodeRef<html::Canvas>,
    panel: Signal<Option<Panel>>,
    extras: Signal<Extras>,
    area: RwSignal<Option<PlotArea>>,
    set_error: WriteSignal<Option<AppError>>,
) {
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
    let (error, set_error) = signal(None::<AppError>);
    let area = RwSignal::new(None::<PlotArea>);
    redraw_on_change(canvas_ref, panel, extras, area, set_error);
    let desc_id = format!("{id}-desc");
    let overlay = cursor.map(|cursor| {
        view! {
            <CursorLayer cursor canvas_ref area=area.read_only() panel label=label.clone()
                desc_id=desc_id.clone()/>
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

/// The layer over a panel's canvas that moves the figure's shared cursor: a slider for the keys
/// and screen readers, following the pointer and the finger, with the cursor line in it.
#[component]
fn CursorLayer(
    cursor: Cursor,
    canvas_ref: NodeRef<html::Canvas>,
    /// Where the plot is on the canvas, once drawn.
    area: ReadSignal<Option<PlotArea>>,
    panel: Signal<Option<Panel>>,
    /// The chart's accessible name.
    label: String,
    /// The id of the chart's description.
    desc_id: String,
) -> impl IntoView {
    let slot_at = move |client_x: f64| -> Option<usize> {
        let (canvas, a, p) = (
            canvas_ref.get_untracked()?,
            area.get_untracked()?,
            panel.get_untracked()?,
        );
        let rect = canvas.get_bounding_client_rect();
        let slots = cursor.slots.get_untracked();
        slot_under(
            &a,
            p.x_step_days,
            slots,
            client_x,
            (rect.left(), rect.width()),
        )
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
        let x = line_px(&a, p.x_step_days, slot) / a.width;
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
    let line_style = move || match (area.get(), panel.get(), cursor.slot.get()) {
        (Some(a), Some(p), Some(slot)) => cursor_line_style(&a, p.x_step_days, slot),
        _ => "display: none".to_string(),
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
            aria-describedby=desc_id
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
}

/// A chart's PNG download button and its error line (from drawing or from the download).
#[component]
pub fn ChartFooter(
    canvas_id: String,
    file: String,
    label: String,
    error: ReadSignal<Option<AppError>>,
    set_error: WriteSignal<Option<AppError>>,
) -> impl IntoView {
    let button_id = format!("{canvas_id}-png");
    view! {
        <button type="button" class="png" id=button_id aria-label=label
            on:click=move |_| set_error.set(crate::platform::files::download_canvas(&canvas_id, &file).err())>
            "PNG"
        </button>
        <Show when=move || error.get().is_some()>
            <p class="error" role="alert">{move || error.get().map(|e| e.to_string())}</p>
        </Show>
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::widgets::chart::panels::SLOT_DAYS;

    /// A week's plot from canvas px 100 to 900 of 1000, shown on the page at half its size.
    const AREA: PlotArea = PlotArea {
        x0: 100.0,
        x1: 900.0,
        y0: 10.0,
        y1: 210.0,
        width: 1000.0,
        height: 300.0,
        x_max_days: 7.0,
    };
    const SHOWN: (f64, f64) = (50.0, 500.0);

    #[test]
    fn the_pointer_on_a_cursor_line_picks_its_slot() {
        let client_x = |px: f64| SHOWN.0 + px / AREA.width * SHOWN.1;
        for slot in [0, 1, 47, 48, 200, 335] {
            let x = client_x(line_px(&AREA, SLOT_DAYS, slot));
            assert_eq!(slot_under(&AREA, SLOT_DAYS, 336, x, SHOWN), Some(slot));
        }
        // Left of the plot nothing, right of it the last slot.
        assert_eq!(
            slot_under(&AREA, SLOT_DAYS, 336, client_x(90.0), SHOWN),
            None
        );
        assert_eq!(
            slot_under(&AREA, SLOT_DAYS, 336, client_x(990.0), SHOWN),
            Some(335)
        );
        // Not laid out yet, or nothing to point at.
        assert_eq!(slot_under(&AREA, SLOT_DAYS, 336, 300.0, (50.0, 0.0)), None);
        assert_eq!(slot_under(&AREA, SLOT_DAYS, 0, 300.0, SHOWN), None);
    }

    #[test]
    fn the_cursor_line_spans_the_plot_in_percent_of_the_canvas() {
        // Slot 3 of daily values: its middle, day 3.5 of 7, half-way across the plot.
        assert_eq!(
            cursor_line_style(&AREA, 1.0, 3),
            "left: 50.000%; top: 3.333%; height: 66.667%"
        );
    }
}
