//! The guided start: on the first visit, three steps a teacher can follow — look at a week, train a
//! model, reproduce Table 2 — each one link, each with what the paper found there (the numbers are
//! those of Table 2 in docs/results.md). Dismissed, it stays hidden across visits (local storage)
//! until About shows it again ([`Guide::show`]). It starts folded to one line of links, so that the
//! week's result is on the first screen; unfolded, each step says what the paper found there
//! (remembered too).

use leptos::prelude::*;

use crate::platform::route::Page;
use crate::platform::storage;

/// Local-storage key: present once the guide was dismissed.
const DISMISSED_KEY: &str = "psc-guide-dismissed";

/// Local-storage key: present while the guide is unfolded (what the paper found at each step).
const UNFOLDED_KEY: &str = "psc-guide-unfolded";

/// One step of the guide.
pub struct Step {
    /// The page the step's link opens (its step is marked current there).
    pub page: Page,
    /// The link, with the settings the text is about.
    pub href: &'static str,
    /// The link's text.
    pub action: &'static str,
    /// Two sentences: what the paper found there, and what this app shows of it.
    pub found: &'static str,
}

/// The three steps. The week link is the week explorer's default week (cluster 50, week 2); the
/// Table 2 link selects the `table2` preset.
pub const STEPS: [Step; 3] = [
    Step {
        page: Page::Week,
        href: "#page=week",
        action: "Look at a week",
        found: "In the paper's week 2 of the 50 kWh cluster, optimal control, which knows the whole \
                week's prices, costs 155.79 €, PSC 189.73 € and conventional control 205.12 €: heat \
                stored in the screed while power is cheap pays. The charts show when each method runs \
                the heat pump on the same cold January week (here on average 153.27, 164.71 and \
                171.71 € over the 20 buildings).",
    },
    Step {
        page: Page::Train,
        href: "#page=train",
        action: "Train a model",
        found: "The paper's PSC-ANN is a neural network that imitates optimal control from five \
                features a controller can observe (outside temperature, starts so far, running or \
                not, price factor, storage factor), inside PSC's comfort and start rules. Its best \
                network, 5 hidden layers of 50 neurons trained for 20 epochs, took about 9 minutes \
                per week on the paper's GPU; here it trains in seconds, in your browser.",
    },
    Step {
        page: Page::Experiments,
        href: "#page=experiments&preset=table2",
        action: "Reproduce Table 2",
        found: "In the paper PSC-ANN is cheaper than PSC in 17 of the 20 test weeks of the 50 kWh \
                cluster, 220.05 € against 225.30 € a week on average (optimal 202.44 €, \
                conventional 234.90 €). This reproduction finds it cheaper in 18 of 20 weeks, \
                224.11 € against 228.05 €; the full preset (20 buildings × 20 weeks × 3 runs) \
                takes a few minutes.",
    },
];

/// Whether the guide is shown, and which step was followed last; provided by the app to the
/// guide, the About page and the pages a step sets up.
#[derive(Clone, Copy)]
pub struct Guide {
    shown: RwSignal<bool>,
    /// Whether each step's text is shown, not only its link.
    unfolded: RwSignal<bool>,
    /// How many steps were followed so far and the link of the last one.
    followed: RwSignal<(u32, &'static str)>,
}

impl Guide {
    /// Shown unless it was dismissed on an earlier visit.
    pub fn restored() -> Self {
        Self {
            shown: RwSignal::new(storage::load(DISMISSED_KEY).is_none()),
            unfolded: RwSignal::new(storage::load(UNFOLDED_KEY).is_some()),
            followed: RwSignal::new((0, "")),
        }
    }

    /// Notes that the step with link `href` was clicked. Its page may be open already (the hash
    /// then changes only the settings, or not at all when the link is the page's own), so the
    /// page applies what the link names itself ([`Guide::followed`]).
    pub fn follow(self, href: &'static str) {
        self.followed.update(|(n, last)| {
            *n += 1;
            *last = href;
        });
    }

    /// The count of steps followed and the last one's link (tracked): a page compares the count
    /// with the one it saw first, so that only clicks while it is open count.
    pub fn followed(self) -> (u32, &'static str) {
        self.followed.get()
    }

    /// Hides it, also on later visits.
    pub fn dismiss(self) {
        storage::store(DISMISSED_KEY, "1");
        self.shown.set(false);
    }

    /// Shows it again (About), also on later visits.
    pub fn show(self) {
        storage::forget(DISMISSED_KEY);
        self.shown.set(true);
    }

    /// Whether it is shown (tracked).
    pub fn is_shown(self) -> bool {
        self.shown.get()
    }

    /// Whether each step's text is shown (tracked).
    pub fn is_unfolded(self) -> bool {
        self.unfolded.get()
    }

    /// Folds or unfolds the steps' texts, also on later visits.
    pub fn toggle_unfolded(self) {
        let unfolded = !self.unfolded.get_untracked();
        if unfolded {
            storage::store(UNFOLDED_KEY, "1");
        } else {
            storage::forget(UNFOLDED_KEY);
        }
        self.unfolded.set(unfolded);
    }
}

/// The panel: an ordered list of the steps, the one of the current page marked, a button that
/// unfolds what each step found and one that dismisses it. Renders nothing without a [`Guide`] in the context or once dismissed.
#[component]
pub fn GuidedStart(
    /// The page shown, whose step is marked current.
    page: Signal<Page>,
) -> impl IntoView {
    let guide = use_context::<Guide>();
    move || {
        let guide = guide.filter(|g| g.is_shown())?;
        let steps = STEPS
            .iter()
            .map(|step| {
                let (here, href) = (step.page, step.href);
                view! {
                    <li aria-current=move || (page.get() == here).then_some("step")>
                        <a class="guide-step" id=format!("guide-step-{}", here.key()) href=href
                            on:click=move |_| guide.follow(href)>
                            {step.action}
                        </a>
                        <p hidden=move || !guide.is_unfolded()>{step.found}</p>
                    </li>
                }
            })
            .collect_view();
        Some(view! {
            <section class="card guide" id="guide" aria-labelledby="guide-title"
                class:unfolded=move || guide.is_unfolded()>
                <div class="guide-head">
                    <h2 id="guide-title" tabindex="-1">"Start here: three steps through the paper"</h2>
                    <button class="btn secondary" id="guide-unfold" type="button"
                        aria-expanded=move || guide.is_unfolded().to_string()
                        aria-controls="guide-steps"
                        on:click=move |_| guide.toggle_unfolded()>
                        {move || if guide.is_unfolded() { "Show less" } else { "What the paper found" }}
                    </button>
                    <button class="btn secondary" id="guide-dismiss" type="button"
                        title="You can show it again from About." on:click=move |_| {
                        guide.dismiss();
                        crate::platform::focus::focus_by_id("page-title");
                    }>"Hide the guide"</button>
                </div>
                <ol class="guide-steps" id="guide-steps">{steps}</ol>
                <Show when=move || guide.is_unfolded()>
                    <span class="hint">"You can show the guide again from About."</span>
                </Show>
            </section>
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::session::settings::Settings;
    use psc_core::Cluster;

    #[test]
    fn each_step_opens_its_page_with_what_its_text_describes() {
        for step in &STEPS {
            assert_eq!(Page::from_hash(step.href), step.page, "{}", step.href);
            assert_eq!(
                step.found.matches(". ").count() + 1,
                2,
                "two sentences: {}",
                step.found
            );
        }
        // The week the first step talks about: the 50 kWh cluster's week 2.
        let week = Settings::from_query(STEPS[0].href);
        assert_eq!(week, Settings::default());
        assert_eq!((week.cluster, week.week), (Cluster::C50, 2));
    }
}
