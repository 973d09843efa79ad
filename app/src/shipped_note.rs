//! Below the week explorer's table: where PSC-ANN's model comes from ([`ShippedUse::describe`]),
//! and why the trees are not shipped — a random forest of the paper's size is 7.5 MB of JSON
//! (1.1 MB gzip'd) per cluster, gradient boosting 0.3 MB — with links that set up the Train page
//! to train either on the same building and weeks (a couple of seconds in its worker).

use std::sync::Arc;

use leptos::prelude::*;
use psc_core::{Method, ModelKind};

use crate::data::WeekRun;
use crate::settings::Settings;
use crate::shipped_models::{ShippedUse, model_url, shipped};
use crate::train::TrainForm;

/// A Train page link set up to train `kind` on the shipped model's building and weeks.
pub fn train_link(used: &ShippedUse, settings: &Settings, kind: ModelKind) -> String {
    let (mut form, _) = TrainForm::from_query("#page=train", settings);
    form.cluster = used.cluster;
    form.kind = kind;
    if let Some(m) = shipped(used.cluster) {
        form.building = m.training_building;
        form.weeks = m
            .training_weeks
            .iter()
            .map(u32::to_string)
            .collect::<Vec<_>>()
            .join(", ");
    }
    format!("#page=train&{}", form.to_query())
}

/// What the note says of PSC-ANN's row: where its model comes from ([`ShippedUse::describe`]), that
/// the model is still being fetched (the other methods are shown meanwhile), or that it could not
/// be (the message is under the table). `None` when the run used no shipped model.
pub fn model_note(run: &WeekRun) -> Option<String> {
    let used = run.shipped?;
    Some(if run.fetching_model() {
        let from = model_url(used.cluster)
            .map(|url| format!(" ({url})"))
            .unwrap_or_default();
        format!(
            "Fetching PSC-ANN's model of the {} kWh/(m²·a) cluster{from}; the other methods are \
             shown meanwhile, and the week runs again when it arrives.",
            used.cluster
        )
    } else if run.trajectories.iter().any(|t| t.method == Method::PSC_ANN) {
        used.describe()
    } else {
        format!(
            "PSC-ANN's row is missing: the app's model of the {} kWh/(m²·a) cluster could not be \
             loaded (see the message under the table).",
            used.cluster
        )
    })
}

/// The note, shown when the run used a shipped model.
#[component]
pub fn ShippedModelNote(
    run: Signal<Option<Arc<WeekRun>>>,
    settings: Signal<Settings>,
) -> impl IntoView {
    let used = move || run.get().and_then(|r| r.shipped);
    let link = move |kind| used().map(|u| train_link(&u, &settings.get(), kind));
    view! {
        <Show when=move || used().is_some()>
            <p class="hint" id="shipped-model-note">
                {move || run.get().and_then(|r| model_note(&r))}
                " The trees are not shipped (a random forest is over a megabyte per cluster): train "
                <a id="train-forest-link" href=move || link(ModelKind::Forest)>"a random forest"</a>
                " or "
                <a id="train-boosting-link" href=move || link(ModelKind::Boosting)>"gradient boosting"</a>
                " on the same weeks on the Train page."
            </p>
        </Show>
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::data::run_week;

    #[test]
    fn the_note_says_whether_the_model_ran_is_on_its_way_or_failed() {
        let run = run_week(&Settings::default(), None).unwrap();
        let used = run.shipped.unwrap();
        assert_eq!(model_note(&run), Some(used.describe()));
        // Before the model has arrived the run has no PSC-ANN row and no failure.
        let mut fetching = run.clone();
        fetching
            .trajectories
            .retain(|t| t.method != Method::PSC_ANN);
        assert_eq!(fetching.trajectories.len(), Method::MODEL_FREE.len());
        let note = model_note(&fetching).unwrap();
        assert!(
            note.starts_with(
                "Fetching PSC-ANN's model of the 50 kWh/(m²·a) cluster (models/psc-ann-c50.json)"
            ),
            "{note}"
        );
        let mut failed = fetching.clone();
        failed
            .failures
            .push((Method::PSC_ANN, "its model could not be fetched".into()));
        let note = model_note(&failed).unwrap();
        assert!(
            note.contains("could not be loaded (see the message under the table)"),
            "{note}"
        );
        let mut none = run;
        none.shipped = None;
        assert_eq!(model_note(&none), None);
    }

    #[test]
    fn the_train_link_trains_a_tree_on_the_shipped_models_weeks() {
        let s = Settings::default();
        let used = run_week(&s, None).unwrap().shipped.unwrap();
        let entry = shipped(s.cluster).unwrap();
        for kind in [ModelKind::Forest, ModelKind::Boosting] {
            let link = train_link(&used, &s, kind);
            let (form, ignored) = TrainForm::from_query(&link, &s);
            assert_eq!(ignored, Vec::<String>::new(), "{link}");
            assert_eq!(
                (form.cluster, form.building, form.kind),
                (s.cluster, entry.training_building, kind)
            );
            let weeks = crate::form::parse_weeks(&form.weeks).unwrap();
            assert_eq!(weeks, entry.training_weeks);
        }
    }
}
