//! What the pages share in reading a link and their forms: what of a link (a URL hash) a page did
//! not use, in words ([`NotUsed`], [`Link`]), and the parsing of the text fields (lists of weeks and
//! buildings, whole numbers).

use std::fmt::Display;
use std::str::FromStr;

use crate::error::AppError;
use crate::platform::route::{hash_pairs, hash_value};
use psc_core::scenario::HEATING_WEEKS;

/// Why a page did not use a value of its link.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Unused {
    /// The page reads no such key; `page` names the page in words ("the Train page").
    UnknownKey { page: &'static str },
    /// The value is not one the key takes: `expected` says what it takes ("a cluster (25, 50 or
    /// 80)"), `instead` what the page does ("showing cluster 50").
    Invalid { expected: String, instead: String },
}

/// A value of a link that a page did not use, and why: every page says these in the same words
/// (`The link's cluster=33 is not a cluster (25, 50 or 80): showing cluster 50.`), so a reader
/// who edited a link knows what of it the page shows.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct NotUsed {
    pub key: String,
    /// As given (unescaped); empty for a part without `=`.
    pub value: String,
    pub why: Unused,
}

impl NotUsed {
    /// The part of the link as given: `cluster=33`.
    pub fn pair(&self) -> String {
        if self.value.is_empty() {
            self.key.clone()
        } else {
            format!("{}={}", self.key, self.value)
        }
    }
}

impl Display for NotUsed {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let pair = self.pair();
        match &self.why {
            Unused::UnknownKey { page } => {
                write!(
                    f,
                    "The link's {pair} is not a setting of {page}: it was left out."
                )
            }
            Unused::Invalid { expected, instead } => {
                write!(f, "The link's {pair} is not {expected}: {instead}.")
            }
        }
    }
}

/// The choices of a key in words: `25, 50 or 80`.
pub fn one_of<T: Display>(items: &[T]) -> String {
    match items {
        [] => String::new(),
        [only] => only.to_string(),
        [rest @ .., last] => format!("{} or {last}", join_list(rest)),
    }
}

/// What of a link was not used, for a page's status line (one sentence each); `None` when all of
/// it was.
pub fn ignored_note(notes: &[NotUsed]) -> Option<String> {
    (!notes.is_empty()).then(|| {
        notes
            .iter()
            .map(NotUsed::to_string)
            .collect::<Vec<_>>()
            .join(" ")
    })
}

/// A count with its noun in the right number (`1 method`, `5 methods`), for every count the app
/// prints.
pub fn count(n: usize, one: &str, many: &str) -> String {
    format!("{n} {}", if n == 1 { one } else { many })
}

/// The values of a link (a URL hash) as a form reads them: each value given but not valid is noted
/// with what the form uses instead, and [`Link::finish`] adds the keys the form did not read.
pub struct Link<'a> {
    hash: &'a str,
    read: Vec<&'static str>,
    notes: Vec<NotUsed>,
}

impl<'a> Link<'a> {
    pub fn new(hash: &'a str) -> Self {
        Self {
            hash,
            read: vec!["page"],
            notes: Vec::new(),
        }
    }

    /// The text of `key`, if given (a text field: checked when the form is used).
    pub fn text(&mut self, key: &'static str) -> Option<String> {
        self.read.push(key);
        hash_value(self.hash, key)
    }

    fn refuse(&mut self, key: &str, value: String, expected: &str, instead: String) {
        self.notes.push(NotUsed {
            key: key.to_string(),
            value,
            why: Unused::Invalid {
                expected: expected.to_string(),
                instead,
            },
        });
    }

    /// The value of `key` if given and valid (as `accept` says), else `default`; a value that is
    /// not valid is noted (`expected`: what the key takes, "a whole number of epochs").
    pub fn value_if<T: FromStr + Display>(
        &mut self,
        key: &'static str,
        expected: &str,
        accept: impl Fn(&T) -> bool,
        default: T,
    ) -> T {
        let Some(text) = self.text(key) else {
            return default;
        };
        match text.trim().parse().ok().filter(|v| accept(v)) {
            Some(v) => v,
            None => {
                self.refuse(key, text, expected, format!("showing {key} {default}"));
                default
            }
        }
    }

    /// The value of `key` if given and valid, else `default`.
    pub fn value<T: FromStr + Display>(
        &mut self,
        key: &'static str,
        expected: &str,
        default: T,
    ) -> T {
        self.value_if(key, expected, |_| true, default)
    }

    /// The valid items of the comma-separated list `key`, if given; the others are noted.
    pub fn list<T: FromStr>(&mut self, key: &'static str, expected: &str) -> Option<Vec<T>> {
        let text = self.text(key)?;
        let mut items = Vec::new();
        for part in text.split(',').filter(|p| !p.trim().is_empty()) {
            match part.trim().parse() {
                Ok(v) => items.push(v),
                Err(_) => self.refuse(
                    key,
                    part.to_string(),
                    expected,
                    format!("left out of {key}"),
                ),
            }
        }
        Some(items)
    }

    /// What of the link was not used: the values noted, then every key the form did not read
    /// (`page`: the form's page in words, "the Train page").
    pub fn finish(mut self, page: &'static str) -> Vec<NotUsed> {
        for (key, value) in hash_pairs(self.hash) {
            if !self.read.iter().any(|k| *k == key) {
                self.notes.push(NotUsed {
                    key,
                    value,
                    why: Unused::UnknownKey { page },
                });
            }
        }
        self.notes
    }
}

/// Parses a list of weeks such as `1, 2, 40`; every one must be a heating week.
pub fn parse_weeks(text: &str) -> Result<Vec<u32>, AppError> {
    let mut weeks = Vec::new();
    for part in text.split([',', ' ', ';']).filter(|p| !p.trim().is_empty()) {
        let w: u32 = part
            .trim()
            .parse()
            .map_err(|_| AppError::Input(format!("`{}` is not a week number", part.trim())))?;
        if !HEATING_WEEKS.contains(&w) {
            return Err(AppError::Input(format!(
                "week {w} is not a heating week (1–12, 39–52)"
            )));
        }
        if !weeks.contains(&w) {
            weeks.push(w);
        }
    }
    if weeks.is_empty() {
        return Err(AppError::Input("give at least one training week".into()));
    }
    Ok(weeks)
}

/// Parses a list of buildings such as `1, 2 3`.
pub fn parse_buildings(text: &str) -> Result<Vec<usize>, AppError> {
    text.split([',', ' '])
        .filter(|s| !s.trim().is_empty())
        .map(|s| {
            s.trim()
                .parse()
                .map_err(|_| AppError::Input(format!("`{s}` is not a building")))
        })
        .collect()
}

/// Parses the whole number of a field; the error names it (`runs: a whole number`).
pub fn parse_whole<T: FromStr>(text: &str, what: &str) -> Result<T, AppError> {
    text.trim()
        .parse()
        .map_err(|_| AppError::Input(format!("{what}: a whole number")))
}

/// A problem of a form at one field: the input's id (to highlight and focus it) and a message
/// that names the field by its label.
#[derive(Clone, Debug, PartialEq)]
pub struct FieldProblem {
    pub field: &'static str,
    pub message: String,
}

impl std::fmt::Display for FieldProblem {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.message)
    }
}

/// A whole number of at least `min`; the error says what was expected (`a whole number of at least
/// 1, not `-1`.`), and the field it belongs to puts its label in front.
pub fn parse_at_least<T: FromStr + PartialOrd + Display>(
    text: &str,
    min: T,
) -> Result<T, AppError> {
    text.trim()
        .parse()
        .ok()
        .filter(|v| *v >= min)
        .ok_or_else(|| {
            let shown: String = text.trim().chars().take(30).collect();
            AppError::Input(format!("a whole number of at least {min}, not `{shown}`."))
        })
}

/// A positive, finite number; the error says what was expected.
pub fn parse_positive(text: &str) -> Result<f64, AppError> {
    text.trim()
        .parse::<f64>()
        .ok()
        .filter(|v| v.is_finite() && *v > 0.0)
        .ok_or_else(|| {
            let shown: String = text.trim().chars().take(30).collect();
            AppError::Input(format!("a number above 0, not `{shown}`."))
        })
}

/// A list for a text field: `1, 2, 40`.
pub fn join_list<T: Display>(items: &[T]) -> String {
    items
        .iter()
        .map(T::to_string)
        .collect::<Vec<_>>()
        .join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;
    use psc_core::Cluster;

    #[test]
    fn week_lists() {
        assert_eq!(parse_weeks("1, 2 40;2").unwrap(), vec![1, 2, 40]);
        assert!(
            parse_weeks("20")
                .unwrap_err()
                .to_string()
                .contains("not a heating week")
        );
        assert!(parse_weeks("x").is_err());
        assert!(parse_weeks(" ").is_err());
    }

    #[test]
    fn buildings_and_whole_numbers() {
        assert_eq!(parse_buildings("1, 2 3").unwrap(), vec![1, 2, 3]);
        assert_eq!(parse_buildings("").unwrap(), Vec::<usize>::new());
        assert_eq!(
            parse_buildings("1,x").unwrap_err().to_string(),
            "`x` is not a building"
        );
        assert_eq!(parse_whole::<usize>(" 4 ", "runs"), Ok(4));
        assert_eq!(
            parse_whole::<usize>("4.5", "runs").unwrap_err().to_string(),
            "runs: a whole number"
        );
        assert_eq!(join_list(&[1, 2, 40]), "1, 2, 40");
    }

    #[test]
    fn numbers_of_a_field_are_refused_in_its_words() {
        assert_eq!(parse_at_least(" 7 ", 1usize), Ok(7));
        for bad in ["-1", "0", "1.5", "many", ""] {
            let e = parse_at_least(bad, 1usize).unwrap_err();
            assert_eq!(
                e,
                AppError::Input(format!("a whole number of at least 1, not `{bad}`."))
            );
        }
        assert_eq!(parse_positive("0.01"), Ok(0.01));
        for bad in ["0", "-0.1", "inf", "NaN", "x"] {
            assert!(parse_positive(bad).is_err(), "{bad}");
        }
        let p = FieldProblem {
            field: "train-epochs",
            message: "Epochs: …".into(),
        };
        assert_eq!(p.to_string(), "Epochs: …");
    }

    #[test]
    fn a_link_notes_what_it_does_not_use() {
        let mut link = Link::new("#page=x&cluster=33&runs=2&clusters=25,99,80&seed=7&colour=red");
        let what = "a cluster (25, 50 or 80)";
        assert_eq!(link.value("cluster", what, Cluster::C50), Cluster::C50);
        assert_eq!(link.value("runs", "a whole number", 1usize), 2);
        assert_eq!(link.value_if("seed", "below 5", |s: &u64| *s < 5, 1), 1);
        assert_eq!(link.value("missing", "anything", 4usize), 4);
        assert_eq!(
            link.list::<Cluster>("clusters", what),
            Some(vec![Cluster::C25, Cluster::C80])
        );
        let notes = link.finish("the Experiments page");
        let pairs: Vec<String> = notes.iter().map(NotUsed::pair).collect();
        assert_eq!(pairs, ["cluster=33", "seed=7", "clusters=99", "colour=red"]);
        assert_eq!(
            notes[0].to_string(),
            "The link's cluster=33 is not a cluster (25, 50 or 80): showing cluster 50."
        );
        assert_eq!(
            notes[2].to_string(),
            "The link's clusters=99 is not a cluster (25, 50 or 80): left out of clusters."
        );
        assert_eq!(
            notes[3].why,
            Unused::UnknownKey {
                page: "the Experiments page"
            }
        );
        assert_eq!(
            ignored_note(&notes[1..2]).as_deref(),
            Some("The link's seed=7 is not below 5: showing seed 1.")
        );
        assert_eq!(
            ignored_note(&notes[3..]).as_deref(),
            Some(
                "The link's colour=red is not a setting of the Experiments page: it was left out."
            )
        );
        assert_eq!(ignored_note(&[]), None);
        // A part without `=` is named as given; `page` is every page's.
        let notes = Link::new("#page=train&junk").finish("the Train page");
        assert_eq!(notes.len(), 1);
        assert!(
            notes[0].to_string().starts_with("The link's junk is not"),
            "{}",
            notes[0]
        );
    }

    #[test]
    fn counts_say_their_noun_in_the_right_number() {
        assert_eq!(count(1, "method", "methods"), "1 method");
        assert_eq!(count(5, "method", "methods"), "5 methods");
        assert_eq!(count(0, "worker", "workers"), "0 workers");
    }

    #[test]
    fn choices_read_as_words() {
        assert_eq!(one_of(&[25, 50, 80]), "25, 50 or 80");
        assert_eq!(one_of(&["a", "b"]), "a or b");
        assert_eq!(one_of(&["only"]), "only");
        assert_eq!(one_of::<u32>(&[]), "");
    }
}
