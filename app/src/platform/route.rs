//! Hash routing: `#page=data&…`. The page is one more key of the URL hash, beside the page's own
//! settings, so every link names a page and what it shows; a hash without `page` is the week
//! explorer (old links keep working).

use leptos::prelude::*;
use psc_core::EndOfWeek;
use psc_core::scenario::PriceYear;

/// The pages of the app, one component each.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Page {
    Week,
    Train,
    Experiments,
    Data,
    About,
}

impl Page {
    pub const ALL: [Page; 5] = [
        Page::Week,
        Page::Train,
        Page::Experiments,
        Page::Data,
        Page::About,
    ];

    /// The value of `page=` in the hash.
    pub fn key(self) -> &'static str {
        match self {
            Page::Week => "week",
            Page::Train => "train",
            Page::Experiments => "experiments",
            Page::Data => "data",
            Page::About => "about",
        }
    }

    /// The name in the navigation and the document title.
    pub fn title(self) -> &'static str {
        match self {
            Page::Week => "Week explorer",
            Page::Train => "Train",
            Page::Experiments => "Experiments",
            Page::Data => "Data",
            Page::About => "About",
        }
    }

    /// The page a hash names; unknown or missing `page` is the week explorer.
    pub fn from_hash(hash: &str) -> Page {
        hash.trim_start_matches(['#', '?'])
            .split('&')
            .filter_map(|pair| pair.strip_prefix("page="))
            .find_map(|v| Page::ALL.into_iter().find(|p| p.key() == v))
            .unwrap_or(Page::Week)
    }
}

/// Every `key=value` part of a hash or query, in order, the value unescaped; a part without `=`
/// has an empty value, empty parts are skipped.
pub fn hash_pairs(hash: &str) -> Vec<(String, String)> {
    hash.trim_start_matches(['#', '?'])
        .split('&')
        .filter(|pair| !pair.is_empty())
        .map(|pair| {
            let (key, value) = pair.split_once('=').unwrap_or((pair, ""));
            (unescape(key), unescape(value))
        })
        .collect()
}

/// The value of `key` in a hash or query (`#page=train&epochs=4`), if given.
pub fn hash_value(hash: &str, key: &str) -> Option<String> {
    hash.trim_start_matches(['#', '?'])
        .split('&')
        .filter_map(|pair| pair.split_once('='))
        .find(|(k, _)| *k == key)
        .map(|(_, v)| unescape(v))
}

/// A URL value with its `%XX` escapes decoded: a browser, or a reader editing a link, may escape
/// any character (`%20` for a space, `%3A` for `:`). An escape that is not one stays as it is.
fn unescape(value: &str) -> String {
    let bytes = value.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        let hex = |j: usize| bytes.get(j).is_some_and(u8::is_ascii_hexdigit);
        if bytes[i] == b'%' && hex(i + 1) && hex(i + 2) {
            let digits = &value[i + 1..i + 3];
            out.push(u8::from_str_radix(digits, 16).unwrap_or(b'%'));
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    String::from_utf8(out).unwrap_or_else(|_| value.to_string())
}

/// The price year a hash names (`prices=2021`), if it is one of [`PriceYear::ALL`].
pub fn price_year_in(hash: &str) -> Option<PriceYear> {
    hash_value(hash, "prices")?.parse().ok()
}

/// The end-of-week mode a hash names (`end=valued`, the core's [`EndOfWeek::name`]), if valid.
pub fn end_of_week_in(hash: &str) -> Option<EndOfWeek> {
    hash_value(hash, "end")?.parse().ok()
}

/// The inverse of [`price_year_in`] and [`end_of_week_in`]: `prices=2021&end=free`.
pub fn scenario_query(price_year: PriceYear, end_of_week: EndOfWeek) -> String {
    format!("prices={price_year}&end={}", end_of_week.name())
}

/// A list for the URL: `1, 2, 40` → `1,2,40`.
pub fn compact_list(text: &str) -> String {
    text.split([',', ' ', ';'])
        .filter(|p| !p.trim().is_empty())
        .collect::<Vec<_>>()
        .join(",")
}

/// The URL hash of the page, empty outside a browser.
pub fn location_hash() -> String {
    web_sys::window()
        .and_then(|w| w.location().hash().ok())
        .unwrap_or_default()
}

/// Replaces the URL hash without a history entry and without a `hashchange` (the page already shows
/// what the hash says), so the link reproduces the run.
pub fn replace_hash(hash: &str) {
    if let Some(w) = web_sys::window()
        && let Ok(history) = w.history()
    {
        // Failing to update the address bar must not stop the page.
        let _ = history.replace_state_with_url(&wasm_bindgen::JsValue::NULL, "", Some(hash));
    }
}

/// The site navigation: a list of links, the current one marked with `aria-current="page"`.
#[component]
pub fn Nav(
    page: Signal<Page>,
    /// The link of each page (the week explorer's carries its settings).
    href: Callback<Page, String>,
) -> impl IntoView {
    let items = Page::ALL
        .into_iter()
        .map(|p| {
            view! {
                <li>
                    <a id=format!("nav-{}", p.key()) href=move || href.run(p)
                        aria-current=move || (page.get() == p).then_some("page")>
                        {p.title()}
                    </a>
                </li>
            }
        })
        .collect_view();
    view! {
        <nav aria-label="Pages"><ul class="nav">{items}</ul></nav>
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_from_hash() {
        assert_eq!(
            hash_value("#page=train&epochs=4", "epochs").as_deref(),
            Some("4")
        );
        assert_eq!(hash_value("#page=train", "epochs"), None);
        // Escapes are decoded; what only looks like one stays.
        assert_eq!(
            hash_value("#pin=cluster%3A25%2Cweek%3a40&w=1%202", "pin").as_deref(),
            Some("cluster:25,week:40")
        );
        assert_eq!(hash_value("#w=1%202", "w").as_deref(), Some("1 2"));
        assert_eq!(hash_value("#w=5%25", "w").as_deref(), Some("5%"));
        assert_eq!(hash_value("#w=100%", "w").as_deref(), Some("100%"));
        assert_eq!(hash_value("#w=%zz%4", "w").as_deref(), Some("%zz%4"));
        assert_eq!(hash_value("#w=%C3%A9", "w").as_deref(), Some("é"));
        assert_eq!(
            hash_value("#w=%FF", "w").as_deref(),
            Some("%FF"),
            "not UTF-8"
        );
        assert_eq!(compact_list("1, 2 ;40"), "1,2,40");
        assert_eq!(
            hash_pairs("#page=week&&w=1%202&junk&cluster="),
            [
                ("page".to_string(), "week".to_string()),
                ("w".to_string(), "1 2".to_string()),
                ("junk".to_string(), String::new()),
                ("cluster".to_string(), String::new()),
            ]
        );
    }

    #[test]
    fn price_year_and_end_of_week_round_trip() {
        for y in PriceYear::ALL {
            for e in EndOfWeek::ALL {
                let hash = format!("#page=experiments&preset=smoke&{}", scenario_query(y, e));
                assert_eq!(price_year_in(&hash), Some(y), "{hash}");
                assert_eq!(end_of_week_in(&hash), Some(e), "{hash}");
            }
        }
        assert_eq!(
            scenario_query(PriceYear::Y2021, EndOfWeek::AsStarted),
            "prices=2021&end=as-started"
        );
        assert_eq!(price_year_in("#page=train&prices=1999"), None);
        assert_eq!(end_of_week_in("#page=train&end=paid"), None);
        assert_eq!(end_of_week_in("#page=train"), None);
    }

    #[test]
    fn page_from_hash() {
        assert_eq!(Page::from_hash(""), Page::Week);
        assert_eq!(Page::from_hash("#cluster=25&week=1"), Page::Week);
        assert_eq!(Page::from_hash("#page=data"), Page::Data);
        assert_eq!(Page::from_hash("#cluster=25&page=about"), Page::About);
        assert_eq!(Page::from_hash("#page=nope"), Page::Week);
        for p in Page::ALL {
            assert_eq!(Page::from_hash(&format!("page={}", p.key())), p);
        }
    }
}
