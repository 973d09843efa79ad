//! Below the week explorer's table: where PSC-ANN's model comes from ([`ShippedUse::describe`]),
//! and why the trees are not shipped — a random forest of the paper's size is 7.5 MB of JSON
//! (1.1 MB gzip'd) per cluster, gradient boosting 0.3 MB — with links that set up the Train page
//! to train either on the same building and weeks (a couple of seconds in its worker).

use std::sync::Arc;

use leptos::prelude::*;
use psc_core::{Cluster, Method, ModelKind};

use crate::pages::train::state::TrainForm;
use crate::platform::shipped_models::{ShippedUse, fetched, model_url, run_shipped_model, shipped};
use crate::session::runs::WeekRun;
use crate::session::settings::Settings;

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

/// What an imported week's results say of PSC-ANN. A week file names no cluster's trained model,
/// and PSC-ANN needs one, so the file's week runs without it; the note says so and offers the
/// shipped model of the cluster chosen for the file's heat pump ([`with_shipped_model`]), then says
/// what that model was trained on (not on the file's week).
pub fn imported_model_note(run: &WeekRun, cluster: Cluster) -> String {
    let is_ann = |m: &Method| *m == Method::PSC_ANN;
    let model = format!("the app's model of the {cluster} kWh/(m²·a) cluster");
    if run.trajectories.iter().any(|t| is_ann(&t.method)) {
        let trained_on = shipped(cluster)
            .map(|m| {
                format!(
                    ", trained as in the paper on optimal control's schedules of building {} in \
                     {} weeks (2021 prices, average weather)",
                    m.training_building,
                    m.training_weeks.len()
                )
            })
            .unwrap_or_default();
        format!(
            "PSC-ANN runs {model}{trained_on}; it has not seen this file's prices, weather or \
             demand."
        )
    } else if run.failures.iter().any(|(m, _)| is_ann(m)) {
        format!("PSC-ANN could not run with {model} (see the message under the table).")
    } else {
        format!(
            "PSC-ANN is not in these results: the file names no cluster's trained model, and \
             PSC-ANN needs one. The app ships one per cluster; run PSC-ANN on this week with \
             {model}, whose heat pump the week ran with."
        )
    }
}

/// Whether the imported week's note offers the shipped model: PSC-ANN has neither run nor failed.
pub fn offers_model(run: &WeekRun) -> bool {
    let is_ann = |m: &Method| *m == Method::PSC_ANN;
    !run.trajectories.iter().any(|t| is_ann(&t.method))
        && !run.failures.iter().any(|(m, _)| is_ann(m))
}

/// The run with PSC-ANN added, running the shipped model of `cluster` (or its failure); `None`
/// while the model is being fetched. A run that has PSC-ANN already is returned as it is.
pub fn with_shipped_model(run: &WeekRun, cluster: Cluster) -> Option<WeekRun> {
    let mut run = run.clone();
    if !offers_model(&run) {
        return Some(run);
    }
    match run_shipped_model(&run.week, &run.params, cluster) {
        Ok(None) => return None,
        Ok(Some(t)) => run.trajectories.push(t),
        Err(failure) => run.failures.push(failure),
    }
    Some(run)
}

/// Beside an imported week's results: why PSC-ANN is missing and a button that runs it with the
/// shipped model of the run's `cluster` (fetched first if need be), then what it ran.
#[component]
pub fn ImportedModelNote(
    run: RwSignal<Option<Arc<WeekRun>>>,
    cluster: Signal<Cluster>,
) -> impl IntoView {
    let fetching = RwSignal::new(false);
    let add = move |_| {
        let (Some(before), c) = (run.get_untracked(), cluster.get_untracked()) else {
            return;
        };
        fetching.set(true);
        leptos::task::spawn_local(async move {
            // The failure, if any, is the run's (shown under the table).
            let _ = fetched(c).await;
            let same = run
                .try_get_untracked()
                .flatten()
                .is_some_and(|r| Arc::ptr_eq(&r, &before));
            if same && let Some(next) = with_shipped_model(&before, c) {
                run.try_set(Some(Arc::new(next)));
            }
            fetching.try_set(false);
        });
    };
    let offered = move || run.get().is_some_and(|r| offers_model(&r));
    view! {
        <p class="note" id="imported-model-note" role="status">
            {move || run.get().map(|r| imported_model_note(&r, cluster.get()))}
            <Show when=offered>
                " "
                <button id="run-imported-ann" class="btn secondary" type="button"
                    on:click=add disabled=move || fetching.get()>
                    {move || if fetching.get() {
                        format!("Fetching the {} kWh/(m²·a) model …", cluster.get())
                    } else {
                        format!("Run PSC-ANN with the {} kWh/(m²·a) model", cluster.get())
                    }}
                </button>
            </Show>
        </p>
    }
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
    use crate::session::runs::{run_methods, run_week};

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
    fn an_imported_week_says_why_psc_ann_is_missing_and_runs_it_when_asked() {
        // A week as the Data page runs an imported one: the methods without a model.
        let base = run_week(&Settings::default(), None).unwrap();
        let run = run_methods(
            "imported week w.csv".into(),
            base.week.clone(),
            base.params.clone(),
            Settings::default().profile,
        );
        assert_eq!(run.trajectories.len(), Method::MODEL_FREE.len());
        assert!(offers_model(&run));
        let note = imported_model_note(&run, Cluster::C80);
        assert!(
            note.starts_with(
                "PSC-ANN is not in these results: the file names no cluster's trained model, and \
                 PSC-ANN needs one."
            ),
            "{note}"
        );
        assert!(
            note.contains("the app's model of the 80 kWh/(m²·a) cluster"),
            "{note}"
        );
        // Asked for: the cluster's shipped model runs on the file's week, once.
        let with = with_shipped_model(&run, Cluster::C80).expect("natively the model is read");
        let methods: Vec<Method> = with.trajectories.iter().map(|t| t.method).collect();
        let mut expected = Method::MODEL_FREE.to_vec();
        expected.push(Method::PSC_ANN);
        assert_eq!(methods, expected);
        assert!(!offers_model(&with));
        let again = with_shipped_model(&with, Cluster::C80).unwrap();
        assert_eq!(again.trajectories.len(), with.trajectories.len());
        let note = imported_model_note(&with, Cluster::C80);
        assert!(
            note.starts_with("PSC-ANN runs the app's model of the 80 kWh/(m²·a) cluster"),
            "{note}"
        );
        assert!(note.contains("building 0 in 20 weeks"), "{note}");
        // A model that could not run is said so, and not offered again.
        let mut failed = run.clone();
        failed
            .failures
            .push((Method::PSC_ANN, "its model could not be fetched".into()));
        assert!(!offers_model(&failed));
        assert!(imported_model_note(&failed, Cluster::C25).starts_with("PSC-ANN could not run"),);
    }

    #[test]
    fn the_train_link_trains_a_tree_on_the_shipped_models_weeks() {
        let s = Settings::default();
        let used = run_week(&s, None).unwrap().shipped.unwrap();
        let entry = shipped(s.cluster).unwrap();
        for kind in [ModelKind::Forest, ModelKind::Boosting] {
            let link = train_link(&used, &s, kind);
            let (form, ignored) = TrainForm::from_query(&link, &s);
            assert_eq!(ignored, [], "{link}");
            assert_eq!(
                (form.cluster, form.building, form.kind),
                (s.cluster, entry.training_building, kind)
            );
            let weeks = crate::session::form::parse_weeks(&form.weeks).unwrap();
            assert_eq!(weeks, entry.training_weeks);
        }
    }
}
