//! The week's figure (the paper's appendix figure): price, outside temperature, storage temperature
//! with the comfort band, the modulation of each method and the heat demand, one canvas per panel,
//! drawn with plotters-canvas. The same panels draw the Data page's year series.
//!
//! Here are the figures the pages show; the parts they are made of import one way:
//! `palette` ← `panels` ← `describe`, `layout` ← `draw` ← `cursor`, `readout` ← this module,
//! which re-exports what the pages use.

use leptos::html;
use leptos::prelude::*;

use crate::session::runs::WeekRun;

mod cursor;
mod describe;
mod draw;
mod layout;
mod palette;
mod panels;
mod readout;

pub use cursor::{ChartFooter, Cursor, PanelCanvas};
pub use describe::{day_label, describe, describe_with, fixed, label_decimals, x_description};
pub use draw::{
    BarAxes, MultipleRow, PINNED_LEGEND, PercentChart, draw, draw_with, grouped_bars, multiple_rows,
};
pub use layout::{
    CARD_BESIDE_FROM, CARD_MARGIN, CardPlacement, DrawnText, Layout, PlotArea, card_placement,
    drawn_texts_json, tick_fits, wrap_text,
};
pub use palette::{css_color, method_color, pinned_color, rule_color, shade};
pub use panels::{
    Extras, Panel, SLOT_DAYS, Series, Strip, panels, rule_strips, rules_used, storage_line_name,
    week_extras, week_extras_with,
};
pub use readout::{
    Readout, ReadoutRow, pinned_inputs, readout_rows, run_slot_time, slot_inputs, slot_time, why,
};

/// A column of panels: the `i`-th canvas gets `slots[i]` (id and accessible description) and draws
/// the `i`-th panel of `panels`.
#[component]
pub fn Figure(
    panels: Signal<Option<Vec<Panel>>>,
    slots: Vec<(&'static str, String)>,
) -> impl IntoView {
    slots
        .into_iter()
        .enumerate()
        .map(|(i, (id, label))| {
            let panel = Signal::derive(move || panels.get().and_then(|p| p.get(i).cloned()));
            view! { <PanelCanvas panel id label/> }
        })
        .collect_view()
}

/// What each chart of the week shows, in one line above it.
const LEADS: [&str; 5] = [
    "What the heat pump's electricity costs in each half-hour: cheap hours are when shifting pays.",
    "The outside temperature: colder means more heat demand and a lower COP.",
    "The storage temperature of each method inside the comfort band (green): heat kept for later.",
    "How hard each method runs the heat pump (0 = off, else between the minimum and 100 %); the strips below say which rule decided each half-hour.",
    "The heat the building needs each half-hour, the same for every method.",
];

/// The whole figure of a run: the readout, the five panels with a shared cursor, and the legend
/// of the rule strips.
#[component]
pub fn WeekChart(
    run: Signal<Option<std::sync::Arc<WeekRun>>>,
    /// A pinned run to draw beside this one, dashed and lighter ([`crate::session::pin`]).
    #[prop(optional)]
    pinned: Option<Signal<Option<std::sync::Arc<WeekRun>>>>,
) -> impl IntoView {
    let pinned = pinned.unwrap_or_else(|| Signal::stored(None));
    let all = Memo::new(move |_| run.get().map(|r| panels(&r)));
    let pinned_all = Memo::new(move |_| pinned.get().map(|r| panels(&r)));
    let slot = RwSignal::new(None::<usize>);
    let slots = Signal::derive(move || run.get().map(|r| r.week.slots()).unwrap_or(0));
    // A new run keeps the cursor where it is (if the week is as long).
    Effect::new(move |_| {
        let n = slots.get();
        if slot.get_untracked().is_some_and(|s| s >= n) {
            slot.set(None);
        }
    });
    // Tracked: the slider's text follows the week shown when the run changes under the cursor.
    let time = Callback::new(move |s: usize| slot_time(run.get().and_then(|r| r.start), s));
    let point = RwSignal::new(None::<(f64, f64)>);
    let cursor = Cursor {
        slot,
        slots,
        time,
        point,
    };
    let anchor = NodeRef::<html::Div>::new();
    let slots_ids = [
        ("chart-price", "Electricity price of the week in ct/kWh"),
        ("chart-outside", "Outside temperature of the week in °C"),
        (
            "chart-storage",
            "Storage temperature of each method with the comfort band",
        ),
        (
            "chart-modulation",
            "Modulation of the heat pump of each method in percent, with the rule strips",
        ),
        ("chart-demand", "Space-heating demand of the building in kW"),
    ];
    let charts = slots_ids
        .into_iter()
        .zip(LEADS)
        .enumerate()
        .map(|(i, ((id, label), lead))| {
            let panel = Signal::derive(move || all.get().and_then(|p| p.get(i).cloned()));
            // Each run's panels are built once (the memos); a panel takes its pinned lines.
            let extras = Signal::derive(move || {
                let r = run.get();
                all.with(|ours| {
                    pinned_all.with(|theirs| {
                        let ours = ours.as_ref().and_then(|p| p.get(i));
                        let theirs = theirs.as_ref().and_then(|p| p.get(i));
                        r.zip(ours)
                            .map(|(r, ours)| week_extras_with(&r, i, ours, theirs))
                            .unwrap_or_default()
                    })
                })
            });
            let legend = (id == "chart-modulation").then(|| view! { <RuleLegend run/> });
            view! {
                <PanelCanvas panel id label=label.to_string() lead=lead.to_string() cursor extras/>
                {legend}
            }
        })
        .collect_view();
    view! {
        <div class="week-chart" node_ref=anchor>
            <Readout run at_slot=slot point anchor pinned/>
            {charts}
        </div>
    }
}

/// The legend of the rule strips: the rules that decided a slot of this run, with their colours.
#[component]
pub fn RuleLegend(run: Signal<Option<std::sync::Arc<WeekRun>>>) -> impl IntoView {
    let used = move || run.get().map(|r| rules_used(&r)).unwrap_or_default();
    view! {
        <Show when=move || !used().is_empty()>
            <ul id="rule-legend" class="rule-legend" aria-label="Colours of the rule strips">
                {move || used().into_iter().map(|rule| view! {
                    <li data-rule=format!("{rule:?}")>
                        <span class="swatch" style:background-color=css_color(rule_color(rule)) aria-hidden="true"></span>
                        {rule.label()}
                    </li>
                }).collect_view()}
            </ul>
        </Show>
    }
}
