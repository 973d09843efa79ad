//! `psclab scenario`: one week of a scenario as the project's week CSV, dated by the scenario's
//! calendar, for other tools or for `psclab run --csv` to read back.

use crate::args::{DataArgs, scenarios};
use crate::output;
use anyhow::Result;
use clap::Args;
use psc_core::Cluster;
use std::path::PathBuf;

#[derive(Args)]
pub struct ScenarioArgs {
    #[command(flatten)]
    pub pick: WeekPick,
    /// Output file (default: standard output).
    #[arg(long)]
    pub out: Option<PathBuf>,
    #[command(flatten)]
    pub data: DataArgs,
}

#[derive(Args, Clone)]
pub struct WeekPick {
    /// Cluster by specific demand: 25, 50 or 80 kWh/(m²·a).
    #[arg(long)]
    pub cluster: Cluster,
    /// 0 = training building, 1–20 = evaluation buildings.
    #[arg(long, default_value_t = 0)]
    pub building: usize,
    /// Heating week in the paper's numbering: 1–12, 39–52.
    #[arg(long)]
    pub week: u32,
}

pub fn run(args: ScenarioArgs) -> Result<()> {
    let ScenarioArgs { pick, out, data } = args;
    let set = scenarios(&data)?;
    let cluster = pick.cluster;
    let week = set.week(cluster, pick.building, pick.week)?;
    let start = week_start_iso(set.config().price_year.year(), pick.week);
    output::write_text(
        out.as_deref(),
        &psc_core::import::week_to_csv(&week, Some(&start)),
    )
}

/// Local start of a week of the scenario year (week 1 starts on 1 January).
fn week_start_iso(year: i32, week: u32) -> String {
    let (month, day) = psc_core::scenario::calendar::month_day(year, (week - 1) * 7);
    format!("{year}-{month:02}-{day:02}T00:00")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn week_starts_follow_the_calendar() {
        assert_eq!(week_start_iso(2018, 1), "2018-01-01T00:00");
        assert_eq!(week_start_iso(2018, 2), "2018-01-08T00:00");
        assert_eq!(week_start_iso(2018, 9), "2018-02-26T00:00");
        assert_eq!(week_start_iso(2018, 52), "2018-12-24T00:00");
        assert_eq!(week_start_iso(2021, 1), "2021-01-01T00:00");
        // 2024 is a leap year: week 10 starts on Monday 4 March, week 52 on 23 December.
        assert_eq!(week_start_iso(2024, 10), "2024-03-04T00:00");
        assert_eq!(week_start_iso(2024, 52), "2024-12-23T00:00");
    }
}
