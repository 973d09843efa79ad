//! The values at the cursor: when a slot is, its inputs, every method's state, cost so far and
//! reason (and the pinned run's), and the card that shows them beside the point they explain.

use leptos::html;
use leptos::prelude::*;

use psc_core::Method;
use psc_core::controller::Explanation;
use psc_core::scenario::CalendarDate;

use crate::session::runs::WeekRun;

use super::layout::{CardPlacement, card_placement};
use super::palette::{css_color, method_color};

/// When a slot of a run is: `Fri 1 Jan 2021, 13:30–14:00` (or `day 2, 13:30–14:00` without a
/// calendar).
pub fn slot_time(start: Option<CalendarDate>, slot: usize) -> String {
    let day = slot / 48;
    let minutes = (slot % 48) * 30;
    let clock = |m: usize| format!("{:02}:{:02}", m / 60 % 24, m % 60);
    let date = match start {
        Some(d) => d.plus_days(day as i64).to_string(),
        None => format!("day {day}"),
    };
    format!("{date}, {}–{}", clock(minutes), clock(minutes + 30))
}

/// When a slot of a run is, for the readout: [`slot_time`] on the run's own dates (its prices'),
/// and with imported prices the scenario day whose weather and demand the slot has.
pub fn run_slot_time(run: &WeekRun, slot: usize) -> String {
    let time = slot_time(run.start, slot);
    match run.scenario_days {
        Some(days) => format!("{time} (imported prices; {})", days.slot_note(slot)),
        None => time,
    }
}

/// One method's row of the readout: its values at the slot and why it decided so.
#[derive(Clone, Debug, PartialEq)]
pub struct ReadoutRow {
    pub method: Method,
    pub storage_c: f64,
    pub modulation_pct: f64,
    pub cost_so_far_eur: f64,
    pub why: String,
}

/// Why a method decided what it did, from its explanation, in words.
pub fn why(e: Option<&Explanation>) -> String {
    let Some(e) = e else {
        return String::new();
    };
    let mut parts = Vec::new();
    if let (Some(pf), Some(sf)) = (e.price_factor, e.storage_factor) {
        parts.push(format!("price factor {pf:.2}, storage factor {sf:.2}"));
    }
    if let Some(p) = e.proposal {
        parts.push(format!("proposal {:.0} %", 100.0 * p));
    }
    if let Some(rule) = e.rule {
        parts.push(format!("rule: {}", rule.label()));
    }
    if let (Some(value), Some(cost)) = (e.heat_value_eur_per_kwh, e.heat_cost_eur_per_kwh) {
        let mut s = format!(
            "stored heat worth {:.2} ct/kWh, heat now costs {:.2} ct/kWh",
            100.0 * value,
            100.0 * cost
        );
        if e.heat_threshold == Some(true) {
            s.push_str(" (at a threshold: less heat would cost a start, a minimum run or comfort)");
        }
        parts.push(s);
    }
    parts.join("; ")
}

/// The readout of every method at `slot`.
pub fn readout_rows(run: &WeekRun, slot: usize) -> Vec<ReadoutRow> {
    run.trajectories
        .iter()
        .filter(|t| slot < t.modulation.len())
        .map(|t| ReadoutRow {
            method: t.method,
            storage_c: t.temperature_c[slot],
            modulation_pct: 100.0 * t.modulation[slot],
            cost_so_far_eur: t.cost_eur[..=slot].iter().sum(),
            why: why(t.explanations.get(slot)),
        })
        .collect()
}

/// The inputs of a run at `slot`, in one line: price, outside temperature, heat demand and what
/// heat costs then.
pub fn slot_inputs(run: &WeekRun, slot: usize) -> String {
    let w = &run.week;
    let cop = run.params.cop(w.t_out_c[slot]);
    format!(
        "price {:.2} ct/kWh · outside {:.1} °C · heat demand {:.2} kW · heat costs {:.2} ct/kWh (price ÷ COP {:.2})",
        w.price_ct_kwh[slot],
        w.t_out_c[slot],
        w.q_heat_w[slot] / 1000.0,
        w.price_ct_kwh[slot] / cop,
        cop
    )
}

/// The pinned run at the same slot of its own week, in one line for the readout: when that is
/// and, if they differ from the current run's, its inputs.
pub fn pinned_inputs(pinned: &WeekRun, current: &WeekRun, slot: usize) -> Option<String> {
    (slot < pinned.week.slots()).then(|| {
        let inputs = slot_inputs(pinned, slot);
        let same = slot < current.week.slots() && slot_inputs(current, slot) == inputs;
        format!(
            "Pinned run (dashed) at {}: {}",
            run_slot_time(pinned, slot),
            if same {
                "the same inputs".to_string()
            } else {
                inputs
            }
        )
    })
}

/// The viewport's size without scroll bars, CSS px.
fn viewport_size() -> Option<(f64, f64)> {
    let root = web_sys::window()?.document()?.document_element()?;
    Some((
        f64::from(root.client_width()),
        f64::from(root.client_height()),
    ))
}

/// The card's style for its `place` in the viewport, in the box it is positioned in, whose
/// top-left corner is at `origin` in the viewport (client px).
fn card_style_at(place: CardPlacement, origin: (f64, f64)) -> String {
    format!(
        "left: {:.1}px; top: {:.1}px; width: {:.1}px; max-height: {:.1}px",
        place.left - origin.0,
        place.top - origin.1,
        place.width,
        place.max_height
    )
}

/// One method's row of the readout's table: its values at the slot, each with the pinned run's
/// (`pin`, the same method's row of the pinned run) under it, and why it decided so.
#[component]
fn MethodRow(row: ReadoutRow, pin: Option<ReadoutRow>) -> impl IntoView {
    let color = css_color(method_color(row.method));
    let pinned_value = move |text: Option<String>| {
        text.map(|t| view! { <span class="pinned-value">{format!("pinned {t}")}</span> })
    };
    let storage = pinned_value(pin.as_ref().map(|p| format!("{:.2} °C", p.storage_c)));
    let modulation = pinned_value(pin.as_ref().map(|p| format!("{:.0} %", p.modulation_pct)));
    let cost = pinned_value(pin.as_ref().map(|p| format!("{:.2} €", p.cost_so_far_eur)));
    view! {
        <tr role="row" data-method=row.method.name()>
            <th role="rowheader" scope="row">
                <span class="swatch" style:background-color=color aria-hidden="true"></span>
                {row.method.label()}
            </th>
            <td role="cell" class="storage"><span class="current-value">{format!("{:.2} °C", row.storage_c)}</span>{storage}</td>
            <td role="cell" class="modulation"><span class="current-value">{format!("{:.0} %", row.modulation_pct)}</span>{modulation}</td>
            <td role="cell" class="cost-so-far"><span class="current-value">{format!("{:.2} €", row.cost_so_far_eur)}</span>{cost}</td>
            <td role="cell" class="why">{row.why}</td>
        </tr>
    }
}

/// The values at the cursor: the slot's inputs and every method's state, cost so far and reason;
/// with a pinned run, its values too. A card beside the point the cursor explains (on a phone
/// above or below the finger), inside the viewport; a line of text where the figure starts says
/// how to get it.
#[component]
pub fn Readout(
    run: Signal<Option<std::sync::Arc<WeekRun>>>,
    /// The cursor's slot (not named `slot`: that word marks a slot in `view!`).
    at_slot: RwSignal<Option<usize>>,
    /// Where the point the cursor explains is on the screen (the cursor's `point`).
    point: RwSignal<Option<(f64, f64)>>,
    /// The positioned box the card is placed in.
    anchor: NodeRef<html::Div>,
    /// The pinned run, if any ([`crate::session::pin`]).
    #[prop(optional)]
    pinned: Option<Signal<Option<std::sync::Arc<WeekRun>>>>,
) -> impl IntoView {
    let slot = at_slot;
    let pinned = move || pinned.and_then(|p| p.get());
    let at = move || {
        let r = run.get()?;
        let s = slot.get()?;
        (s < r.week.slots()).then_some((r, s))
    };
    let pinned_line = move || {
        let (r, s) = at()?;
        let p = pinned()?;
        pinned_inputs(&p, &r, s)
    };
    let heading = move || at().map(|(r, s)| format!("At {}", run_slot_time(&r, s)));
    let inputs = move || at().map(|(r, s)| slot_inputs(&r, s));
    let placed = StoredValue::new(None::<CardPlacement>);
    // Without a point (not pointed at yet), the card stays where the figure starts. The hint
    // above it stays too: the charts do not move under the finger when the card shows.
    let card_style = move || {
        slot.track();
        let (Some(p), Some(anchor), Some(viewport)) = (point.get(), anchor.get(), viewport_size())
        else {
            return "position: static".to_string();
        };
        let place = card_placement(viewport, p, placed.get_value());
        placed.set_value(Some(place));
        let origin = anchor.get_bounding_client_rect();
        card_style_at(place, (origin.left(), origin.top()))
    };
    let rows = move || {
        let theirs = at()
            .zip(pinned())
            .map(|((_, s), p)| readout_rows(&p, s))
            .unwrap_or_default();
        at().map(|(r, s)| readout_rows(&r, s))
            .unwrap_or_default()
            .into_iter()
            .map(|row| {
                let pin = theirs.iter().find(|p| p.method == row.method).cloned();
                view! { <MethodRow row pin/> }
            })
            .collect_view()
    };
    view! {
        <section id="readout" class="readout" aria-label="Values at the cursor">
            <p id="readout-hint" class="hint">
                "Point at a chart or tap it (or focus one and use the arrow keys) to read every \
                 method's values at that half-hour."
            </p>
            <div id="readout-card" class="readout-card" hidden=move || at().is_none() style=card_style>
                <button type="button" class="readout-close" aria-label="Close the values at the cursor"
                    on:click=move |_| slot.set(None)>"×"</button>
                <p id="readout-time" aria-live="polite"><strong>{heading}</strong></p>
                <p id="readout-inputs">{inputs}</p>
                <Show when=move || pinned_line().is_some()>
                    <p id="readout-pinned" class="pinned-line">{pinned_line}</p>
                </Show>
                <table id="readout-table" role="table" class="results readout-table"
                    aria-label="Every method at the cursor">
                    <thead role="rowgroup"><tr role="row">
                        <th role="columnheader" scope="col">"Method"</th>
                        <th role="columnheader" scope="col">"Storage"</th>
                        <th role="columnheader" scope="col">"Modulation"</th>
                        <th role="columnheader" scope="col">"Cost so far"</th>
                        <th role="columnheader" scope="col" class="why">"Why"</th>
                    </tr></thead>
                    <tbody role="rowgroup">{rows}</tbody>
                </table>
            </div>
        </section>
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::session::runs::run_week;
    use crate::session::settings::Settings;
    use crate::widgets::chart::describe::{day_label, describe_with};
    use crate::widgets::chart::panels::{panels, week_extras};

    #[test]
    fn the_card_is_placed_in_its_box() {
        let place = CardPlacement {
            left: 812.0,
            top: 8.0,
            width: 460.0,
            max_height: 784.0,
        };
        assert_eq!(
            card_style_at(place, (12.0, -340.5)),
            "left: 800.0px; top: 348.5px; width: 460.0px; max-height: 784.0px"
        );
    }

    #[test]
    fn the_readout_comes_from_the_explanations() {
        let run = run_week(&Settings::default(), None).unwrap();
        let start = run.start.expect("a scenario week has a date");
        assert_eq!(slot_time(Some(start), 0), format!("{start}, 00:00–00:30"));
        assert_eq!(slot_time(None, 49), "day 1, 00:30–01:00");
        assert_eq!(
            slot_time(Some(start), 47).split(", ").nth(1),
            Some("23:30–00:00")
        );
        let rows = readout_rows(&run, 100);
        assert_eq!(rows.len(), run.trajectories.len());
        for (row, t) in rows.iter().zip(&run.trajectories) {
            assert_eq!(row.storage_c, t.temperature_c[100]);
            let so_far: f64 = t.cost_eur[..=100].iter().sum();
            assert!((row.cost_so_far_eur - so_far).abs() < 1e-12);
        }
        let why_of = |m: Method| rows.iter().find(|r| r.method == m).unwrap().why.clone();
        assert!(
            why_of(Method::Psc).starts_with("price factor"),
            "{}",
            why_of(Method::Psc)
        );
        assert!(why_of(Method::Optimal).contains("stored heat worth"));
        assert!(why_of(Method::Mpc).contains("rule: "));
        assert_eq!(why_of(Method::Conventional), "");
    }

    /// A run on imported 2025 prices is dated by them: the ticks, the readout and the
    /// descriptions name 2025's days and weekdays (week 2 from Wednesday 8 January), and say that
    /// weather and demand are the scenario's week 2 on its 2021 calendar (from Friday 8 January).
    #[test]
    fn imported_prices_date_ticks_readout_and_descriptions() {
        use crate::session::runs::{ImportedPrices, run_week_with};
        use psc_core::import::PriceSeries;
        let prices = ImportedPrices {
            file: "smard-2025.csv".into(),
            series: PriceSeries {
                start: "2025-01-01T00:00+01:00".into(),
                step_minutes: 60,
                eur_per_mwh: (0..24 * 24).map(|h| 40.0 + (h % 24) as f64).collect(),
            },
        };
        let settings = Settings::default();
        let run = run_week_with(&settings, None, Some(&prices)).unwrap();
        assert_eq!(slot_time(run.start, 49), "Thu 9 Jan 2025, 00:30–01:00");
        assert_eq!(
            run_slot_time(&run, 49),
            "Thu 9 Jan 2025, 00:30–01:00 (imported prices; weather and demand of Sat 9 Jan 2021, \
             week 2 of the scenario)"
        );
        let extras = week_extras(&run, 0);
        assert_eq!(extras.start, run.start);
        let ticks: Vec<String> = (0..7).map(|d| day_label(extras.start, d, false)).collect();
        assert_eq!(ticks[0], "Wed 8 Jan");
        assert_eq!(ticks[6], "Tue 14 Jan");
        assert_eq!(day_label(extras.start, 1, true), "Thu 9");
        for (i, panel) in panels(&run).iter().enumerate() {
            let d = describe_with(panel, &week_extras(&run, i));
            assert!(
                d.contains(
                    "along the week Wed 8 Jan 2025 – Tue 14 Jan 2025: prices of these days \
                     (imported), weather and demand of week 2 of the scenario (2021 calendar)."
                ),
                "{d}"
            );
        }
        // Pinned beside the scenario's own week, each is dated by its own calendar.
        let embedded = run_week(&settings, None).unwrap();
        let line = pinned_inputs(&run, &embedded, 49).unwrap();
        assert!(
            line.starts_with("Pinned run (dashed) at Thu 9 Jan 2025, 00:30–01:00 (imported"),
            "{line}"
        );
        let line = pinned_inputs(&embedded, &run, 49).unwrap();
        assert!(
            line.starts_with("Pinned run (dashed) at Sat 9 Jan 2021, 00:30–01:00: "),
            "{line}"
        );
    }

    #[test]
    fn the_readout_says_when_the_pinned_slot_is() {
        let current = run_week(&Settings::default(), None).unwrap();
        // Another week: the readout says when the pinned slot is, and its inputs.
        let other_week = Settings {
            week: 40,
            ..Settings::default()
        };
        let pinned = run_week(&other_week, None).unwrap();
        let line = pinned_inputs(&pinned, &current, 10).unwrap();
        let expected = format!(
            "Pinned run (dashed) at {}: {}",
            slot_time(pinned.start, 10),
            slot_inputs(&pinned, 10)
        );
        assert_eq!(line, expected);
        assert!(
            pinned_inputs(&current, &current, 10)
                .unwrap()
                .ends_with(": the same inputs")
        );
        assert_eq!(pinned_inputs(&pinned, &current, 100_000), None);
    }
}
