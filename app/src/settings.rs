//! What the page shows: cluster, building and week. Kept in the URL hash (`#cluster=50&building=3&week=2`)
//! so that a link reproduces a run on any static host.

use psc_core::Cluster;

use crate::data;

/// The user's choice of scenario.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Settings {
    pub cluster: Cluster,
    /// 0 is the training building, 1..=EVALUATION_BUILDINGS the evaluation buildings.
    pub building: usize,
    /// One of the paper's heating weeks (1–12, 39–52).
    pub week: u32,
}

impl Default for Settings {
    /// A cold January week of the paper's reference cluster, first evaluation building.
    fn default() -> Self {
        Self {
            cluster: Cluster::C50,
            building: 1,
            week: 2,
        }
    }
}

impl Settings {
    /// Reads `key=value` pairs from a URL hash or query (leading `#` or `?` allowed). Unknown keys are
    /// ignored and invalid values fall back to the default, so an edited link never breaks the page.
    pub fn from_query(text: &str) -> Self {
        let mut settings = Self::default();
        let text = text.trim_start_matches(['#', '?']);
        for pair in text.split('&') {
            let Some((key, value)) = pair.split_once('=') else {
                continue;
            };
            match key {
                "cluster" => {
                    if let Some(c) = value
                        .parse()
                        .ok()
                        .and_then(|v| Cluster::from_kwh_per_m2a(v).ok())
                    {
                        settings.cluster = c;
                    }
                }
                "building" => {
                    if let Some(b) = value
                        .parse()
                        .ok()
                        .filter(|b| *b <= data::evaluation_buildings())
                    {
                        settings.building = b;
                    }
                }
                "week" => {
                    if let Some(w) = value
                        .parse()
                        .ok()
                        .filter(|w| data::heating_weeks().contains(w))
                    {
                        settings.week = w;
                    }
                }
                _ => {}
            }
        }
        settings
    }

    /// The inverse of [`Self::from_query`], without the leading `#`.
    pub fn to_query(self) -> String {
        format!(
            "cluster={}&building={}&week={}",
            self.cluster, self.building, self.week
        )
    }

    /// A one-line description for headings and the status line.
    pub fn describe(self) -> String {
        format!(
            "cluster {} kWh/(m²·a), {}, week {}",
            self.cluster,
            building_label(self.building),
            self.week
        )
    }
}

/// "training building" or "building 3".
pub fn building_label(building: usize) -> String {
    if building == 0 {
        "training building".to_string()
    } else {
        format!("building {building}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn query_round_trip() {
        let s = Settings {
            cluster: Cluster::C80,
            building: 0,
            week: 40,
        };
        assert_eq!(Settings::from_query(&format!("#{}", s.to_query())), s);
        assert_eq!(Settings::from_query(&s.to_query()), s);
    }

    #[test]
    fn bad_values_fall_back_per_field() {
        let d = Settings::default();
        let s = Settings::from_query("?cluster=33&building=3&week=20&x=1&junk");
        assert_eq!(s.cluster, d.cluster, "33 is no cluster");
        assert_eq!(s.building, 3);
        assert_eq!(s.week, d.week, "week 20 is not a heating week");
        assert_eq!(Settings::from_query("building=999").building, d.building);
        assert_eq!(Settings::from_query(""), d);
    }
}
