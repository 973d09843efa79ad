//! The calendar of a scenario year: weekdays, months and the German national public holidays, for
//! the day types of the household profile and the occupancy schedule.
//!
//! Time convention of every scenario series: slot 0 starts on 1 January 00:00 CET (UTC+1) and slots
//! follow in elapsed time, without daylight-saving changes. The SMARD rows (chronological, the spring
//! gap and the autumn duplicate cancel) and the TRY (MEZ) are in this time base already; the BDEW
//! profile and the occupancy schedule are applied in it too, so in summer time they run one clock
//! hour early (this matches `core/tests/data/milp/fixtures`).
//!
//! Leap years: the scenario year has [`SCENARIO_DAYS`] = 365 days (8,760 hours, like the TRY). Of
//! the leap year 2024 it keeps the *first* 365 days, 1 January 00:00 CET to 30 December 24:00 CET,
//! and leaves out 31 December (the asset keeps all 8,784 hours). So slot s is still the half-hour
//! starting s × 30 min after 1 January 00:00 CET, every day keeps its real date, weekday and
//! holidays ([`scenario_day_types`]; 29 February is a Thursday, 1 March a Friday, and week 10 starts
//! on Monday 4 March), and weeks stay seven consecutive days. Week 52 is 23–29 December 2024 and its
//! look-ahead (30 December) is the last day of the scenario year. The weather is the TRY's typical
//! day of the same index, one calendar day behind from 1 March on, which a typical year allows.

/// Day type of the BDEW profiles: working day, Saturday, Sunday or public holiday.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DayType {
    /// Monday to Friday, unless a public holiday.
    Workday,
    /// Saturday, unless a public holiday.
    Saturday,
    /// Sunday or a national public holiday.
    SundayOrHoliday,
}

/// Days since 1970-01-01 of a Gregorian date (Howard Hinnant's `days_from_civil`).
fn days_from_civil(year: i32, month: u32, day: u32) -> i64 {
    let y = i64::from(year) - i64::from(month <= 2);
    let era = y.div_euclid(400);
    let yoe = y - era * 400;
    let m = i64::from(month);
    let doy = (153 * (if m > 2 { m - 3 } else { m + 9 }) + 2) / 5 + i64::from(day) - 1;
    let doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
    era * 146_097 + doe - 719_468
}

/// The inverse of [`days_from_civil`]: year, month (1–12) and day of a day since 1970-01-01.
fn civil_from_days(days: i64) -> (i32, u32, u32) {
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = (doy - (153 * mp + 2) / 5 + 1) as u32;
    let month = if mp < 10 { mp + 3 } else { mp - 9 } as u32;
    ((yoe + era * 400 + i64::from(month <= 2)) as i32, month, day)
}

/// A calendar date, for time axes and captions: shown as `Mon 4 Jan 2021`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub struct CalendarDate {
    days_since_1970: i64,
}

const WEEKDAY_NAMES: [&str; 7] = ["Mon", "Tue", "Wed", "Thu", "Fri", "Sat", "Sun"];
const MONTH_NAMES: [&str; 12] = [
    "Jan", "Feb", "Mar", "Apr", "May", "Jun", "Jul", "Aug", "Sep", "Oct", "Nov", "Dec",
];

impl CalendarDate {
    /// The date of year, month (1–12) and day; `None` when it does not exist.
    pub fn new(year: i32, month: u32, day: u32) -> Option<Self> {
        let lengths = month_lengths(year);
        let valid = (1..=12).contains(&month) && day >= 1 && day <= lengths[month as usize - 1];
        valid.then(|| Self {
            days_since_1970: days_from_civil(year, month, day),
        })
    }

    /// The day a scenario week (paper numbering, 1–52) of `year` starts on: week w is the days
    /// 7·(w − 1) .. 7·w of the year, so week 1 starts on 1 January whatever its weekday.
    pub fn scenario_week_start(year: i32, week: u32) -> Self {
        Self {
            days_since_1970: days_from_civil(year, 1, 1) + 7 * i64::from(week.saturating_sub(1)),
        }
    }

    /// The date an ISO 8601 time begins with (`2018-01-08`, `2018-01-08T00:00+01:00`).
    pub fn from_iso(text: &str) -> Option<Self> {
        let mut parts = text.get(..10)?.split('-');
        let year = parts.next()?.parse().ok()?;
        let month = parts.next()?.parse().ok()?;
        let day = parts.next()?.parse().ok()?;
        Self::new(year, month, day)
    }

    /// The date of a day count since 1970-01-01, the import's time base.
    pub(crate) fn from_days_since_1970(days_since_1970: i64) -> Self {
        Self { days_since_1970 }
    }

    /// Days since 1970-01-01, the import's time base.
    pub(crate) fn days_since_1970(self) -> i64 {
        self.days_since_1970
    }

    /// The date `days` later.
    pub fn plus_days(self, days: i64) -> Self {
        Self {
            days_since_1970: self.days_since_1970 + days,
        }
    }

    /// Year, month (1–12) and day of the month.
    pub fn ymd(self) -> (i32, u32, u32) {
        civil_from_days(self.days_since_1970)
    }

    /// 0 = Monday … 6 = Sunday.
    pub fn weekday(self) -> u32 {
        // 1970-01-01 was a Thursday (3).
        (self.days_since_1970 + 3).rem_euclid(7) as u32
    }

    /// `Mon 4 Jan`: the date without its year, for axis ticks.
    pub fn short(self) -> String {
        let (_, month, day) = self.ymd();
        format!(
            "{} {day} {}",
            WEEKDAY_NAMES[self.weekday() as usize],
            MONTH_NAMES[month as usize - 1]
        )
    }

    /// The days from `self` to `last`: `Wed 1 Oct – Tue 7 Oct 2025`, the year once when both days
    /// share it (`Mon 29 Dec 2025 – Sun 4 Jan 2026` otherwise).
    pub fn span_to(self, last: Self) -> String {
        let (first_year, _, _) = self.ymd();
        let (last_year, _, _) = last.ymd();
        if first_year == last_year {
            format!("{} – {last}", self.short())
        } else {
            format!("{self} – {last}")
        }
    }
}

impl std::fmt::Display for CalendarDate {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} {}", self.short(), self.ymd().0)
    }
}

/// Whether a Gregorian year has 29 February.
pub fn is_leap(year: i32) -> bool {
    (year % 4 == 0 && year % 100 != 0) || year % 400 == 0
}

/// 365, or 366 in a leap year.
pub fn days_in_year(year: i32) -> u32 {
    if is_leap(year) { 366 } else { 365 }
}

fn month_lengths(year: i32) -> [u32; 12] {
    let feb = if is_leap(year) { 29 } else { 28 };
    [31, feb, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31]
}

/// Month (1–12) and day of month of the 0-based day of the year.
pub fn month_day(year: i32, day_of_year: u32) -> (u32, u32) {
    let mut rest = day_of_year;
    for (i, len) in month_lengths(year).iter().enumerate() {
        if rest < *len {
            return (i as u32 + 1, rest + 1);
        }
        rest -= len;
    }
    (12, 31)
}

/// 0-based day of the year of a date.
pub fn day_of_year(year: i32, month: u32, day: u32) -> u32 {
    (days_from_civil(year, month, day) - days_from_civil(year, 1, 1)) as u32
}

/// Weekday of the 0-based day of the year: 0 = Monday … 6 = Sunday.
pub fn weekday(year: i32, day_of_year: u32) -> u32 {
    // 1970-01-01 was a Thursday (3).
    (days_from_civil(year, 1, 1) + i64::from(day_of_year) + 3).rem_euclid(7) as u32
}

/// 0-based day of the year of Easter Sunday (anonymous Gregorian algorithm).
pub fn easter_sunday(year: i32) -> u32 {
    let a = year % 19;
    let b = year / 100;
    let c = year % 100;
    let d = b / 4;
    let e = b % 4;
    let f = (b + 8) / 25;
    let g = (b - f + 1) / 3;
    let h = (19 * a + b - d - g + 15) % 30;
    let i = c / 4;
    let k = c % 4;
    let l = (32 + 2 * e + 2 * i - h - k) % 7;
    let m = (a + 11 * h + 22 * l) / 451;
    let month = (h + l - 7 * m + 114) / 31;
    let day = (h + l - 7 * m + 114) % 31 + 1;
    day_of_year(year, month as u32, day as u32)
}

/// The nine nationwide German public holidays: New Year, Good Friday, Easter Monday, Labour Day,
/// Ascension, Whit Monday, German Unity Day, Christmas Day and Boxing Day (0-based days of the year).
pub fn national_holidays(year: i32) -> [u32; 9] {
    let easter = easter_sunday(year);
    [
        day_of_year(year, 1, 1),
        easter - 2,
        easter + 1,
        day_of_year(year, 5, 1),
        easter + 39,
        easter + 50,
        day_of_year(year, 10, 3),
        day_of_year(year, 12, 25),
        day_of_year(year, 12, 26),
    ]
}

/// Days of the scenario year (see the module docs for leap years).
pub const SCENARIO_DAYS: usize = 365;

/// Day types of every day of the year: Sundays and national holidays are `SundayOrHoliday`.
pub fn day_types(year: i32) -> Vec<DayType> {
    let holidays = national_holidays(year);
    (0..days_in_year(year))
        .map(|d| match weekday(year, d) {
            _ if holidays.contains(&d) => DayType::SundayOrHoliday,
            6 => DayType::SundayOrHoliday,
            5 => DayType::Saturday,
            _ => DayType::Workday,
        })
        .collect()
}

/// Day types of the days of the scenario year: the first [`SCENARIO_DAYS`] of [`day_types`], so in
/// a leap year 1 January – 30 December with their real weekdays and holidays (31 December is left
/// out, 29 February is kept).
pub fn scenario_day_types(year: i32) -> Vec<DayType> {
    let mut types = day_types(year);
    types.truncate(SCENARIO_DAYS);
    types
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dates_name_their_weekday() {
        let d = CalendarDate::scenario_week_start(2021, 1);
        assert_eq!(d.to_string(), "Fri 1 Jan 2021");
        assert_eq!(d.plus_days(3).to_string(), "Mon 4 Jan 2021");
        assert_eq!(
            CalendarDate::scenario_week_start(2024, 10).to_string(),
            "Mon 4 Mar 2024"
        );
        assert_eq!(
            CalendarDate::scenario_week_start(2024, 52)
                .plus_days(6)
                .short(),
            "Sun 29 Dec"
        );
        let iso = CalendarDate::from_iso("2018-01-08T00:00+01:00").unwrap();
        assert_eq!(iso.to_string(), "Mon 8 Jan 2018");
        assert_eq!(iso.ymd(), (2018, 1, 8));
        assert_eq!(CalendarDate::from_iso("2018-02-30"), None);
        assert_eq!(CalendarDate::from_iso("slot 0"), None);
        assert_eq!(iso.span_to(iso.plus_days(6)), "Mon 8 Jan – Sun 14 Jan 2018");
        let new_year = CalendarDate::new(2025, 12, 29).unwrap();
        assert_eq!(
            new_year.span_to(new_year.plus_days(6)),
            "Mon 29 Dec 2025 – Sun 4 Jan 2026"
        );
        // 2025's week 2 starts on a Wednesday, 2021's on a Friday.
        assert_eq!(
            CalendarDate::scenario_week_start(2025, 2).to_string(),
            "Wed 8 Jan 2025"
        );
        assert_eq!(
            CalendarDate::from_days_since_1970(iso.days_since_1970()),
            iso
        );
        for (year, doy) in [(2021, 0), (2024, 59), (2023, 364)] {
            let (m, day) = month_day(year, doy);
            let date = CalendarDate::new(year, m, day).unwrap();
            assert_eq!(date.weekday(), weekday(year, doy));
            assert_eq!(date.ymd(), (year, m, day));
        }
    }

    #[test]
    fn weekdays_and_easter() {
        assert_eq!(weekday(2018, 0), 0, "1 Jan 2018 was a Monday");
        assert_eq!(weekday(2015, 0), 3, "1 Jan 2015 was a Thursday");
        assert_eq!(month_day(2018, easter_sunday(2018)), (4, 1));
        assert_eq!(month_day(2015, easter_sunday(2015)), (4, 5));
        assert_eq!(month_day(2018, 364), (12, 31));
        assert_eq!(day_of_year(2018, 3, 1), 59);
    }

    #[test]
    fn day_types_2018() {
        let t = day_types(2018);
        assert_eq!(t.len(), 365);
        assert_eq!(t[0], DayType::SundayOrHoliday, "New Year");
        assert_eq!(t[1], DayType::Workday);
        assert_eq!(t[5], DayType::Saturday);
        assert_eq!(t[6], DayType::SundayOrHoliday);
        // Good Friday 30 March, Whit Monday 21 May, Unity Day 3 October 2018.
        for (m, d) in [(3, 30), (5, 21), (10, 3)] {
            assert_eq!(
                t[day_of_year(2018, m, d) as usize],
                DayType::SundayOrHoliday
            );
        }
        assert_eq!(t[day_of_year(2018, 10, 4) as usize], DayType::Workday);
    }

    #[test]
    fn the_price_years_2021_to_2024() {
        assert_eq!(weekday(2021, 0), 4, "1 Jan 2021 was a Friday");
        assert_eq!(weekday(2022, 0), 5, "1 Jan 2022 was a Saturday");
        assert_eq!(weekday(2023, 0), 6, "1 Jan 2023 was a Sunday");
        assert_eq!(weekday(2024, 0), 0, "1 Jan 2024 was a Monday");
        let t = scenario_day_types(2021);
        assert_eq!(t.len(), SCENARIO_DAYS);
        assert_eq!(t[0], DayType::SundayOrHoliday, "New Year (Friday)");
        assert_eq!(
            (t[1], t[2], t[3]),
            (
                DayType::Saturday,
                DayType::SundayOrHoliday,
                DayType::Workday
            )
        );
        // Easter 2021 on 4 April: Good Friday 2 April, Easter Monday 5 April.
        assert_eq!(month_day(2021, easter_sunday(2021)), (4, 4));
        assert_eq!(
            t[day_of_year(2021, 4, 2) as usize],
            DayType::SundayOrHoliday
        );
        assert_eq!(t[day_of_year(2021, 4, 6) as usize], DayType::Workday);
    }

    #[test]
    fn leap_year_2024_keeps_its_dates_after_29_february() {
        assert!(is_leap(2024) && !is_leap(2021));
        assert_eq!(days_in_year(2024), 366);
        let t = scenario_day_types(2024);
        assert_eq!(t.len(), SCENARIO_DAYS, "1 January – 30 December");
        assert_eq!(t[..], day_types(2024)[..SCENARIO_DAYS]);
        assert_eq!(month_day(2024, 59), (2, 29));
        assert_eq!(weekday(2024, 59), 3, "29 February 2024 was a Thursday");
        // Week 10 (days 63–69) is Monday 4 to Sunday 10 March 2024.
        let start = 9 * 7;
        assert_eq!(month_day(2024, start), (3, 4));
        assert_eq!(weekday(2024, start), 0, "4 March 2024 was a Monday");
        let week: Vec<DayType> = t[start as usize..start as usize + 7].to_vec();
        assert_eq!(&week[..5], &[DayType::Workday; 5]);
        assert_eq!(
            (week[5], week[6]),
            (DayType::Saturday, DayType::SundayOrHoliday)
        );
        // Easter 31 March 2024: Good Friday 29 March and Easter Monday 1 April are holidays.
        assert_eq!(month_day(2024, easter_sunday(2024)), (3, 31));
        assert_eq!(
            t[day_of_year(2024, 3, 29) as usize],
            DayType::SundayOrHoliday
        );
        assert_eq!(
            t[day_of_year(2024, 4, 1) as usize],
            DayType::SundayOrHoliday
        );
        assert_eq!(t[day_of_year(2024, 4, 2) as usize], DayType::Workday);
        // The last scenario days: Christmas on Wednesday/Thursday, Monday 30 December a workday.
        assert_eq!(
            t[day_of_year(2024, 12, 25) as usize],
            DayType::SundayOrHoliday
        );
        assert_eq!(t[day_of_year(2024, 12, 27) as usize], DayType::Workday);
        assert_eq!(month_day(2024, SCENARIO_DAYS as u32 - 1), (12, 30));
        assert_eq!(t[SCENARIO_DAYS - 1], DayType::Workday);
    }
}
