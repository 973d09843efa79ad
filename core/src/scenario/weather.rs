//! Weather of a scenario: the hourly TRY interpolated to 30 min, and the solar irradiance on the
//! windows of each orientation from the horizontal direct and diffuse radiation.
//!
//! Hour convention (checked against `core/tests/data/milp/fixtures` and against the sun): TRY row k
//! (`HH = k mod 24 + 1`, MEZ) covers the hour from k h to k+1 h after 1 January 00:00 CET. The
//! temperature of row k is placed at the start of that hour (slot 2k) and the half-hour in between is
//! the mean of rows k and k+1 (the last half-hour of the year wraps to 1 January: a typical year is
//! cyclic). Radiation values are hourly means, so the irradiance of row k holds for both of its
//! half-hours, like the hourly prices.

/// Hamburg, TRY 2015 region 3 representative location (DWD grid point 535299100078).
pub const LATITUDE_DEG: f64 = 53.5299;
pub const LONGITUDE_DEG: f64 = 10.0078;
/// Ground reflectance for the reflected part of the irradiance on vertical windows.
pub const GROUND_ALBEDO: f64 = 0.2;
/// Upper bound of the direct normal irradiance derived from horizontal beam data; keeps the ratio
/// beam-on-surface / beam-on-horizontal finite for the sun just above the horizon.
pub const MAX_DIRECT_NORMAL_W_M2: f64 = 1000.0;

/// Linear interpolation of hourly point values to 30 min (see the module docs).
pub fn interpolate_half_hourly(hourly: &[f64]) -> Vec<f64> {
    let n = hourly.len();
    let mut out = Vec::with_capacity(2 * n);
    for k in 0..n {
        let next = hourly[(k + 1) % n];
        out.push(hourly[k]);
        out.push(0.5 * (hourly[k] + next));
    }
    out
}

/// Each hourly value for both of its half-hours.
pub fn repeat_half_hourly(hourly: &[f64]) -> Vec<f64> {
    hourly.iter().flat_map(|&v| [v, v]).collect()
}

/// The sun's declination and the equation of time for one day (NOAA's low-precision solar
/// position: Spencer's series, evaluated at noon UTC; within the day they change by < 0.4°).
#[derive(Clone, Copy, Debug)]
struct SolarDay {
    sin_decl: f64,
    cos_decl: f64,
    eq_time_min: f64,
}

impl SolarDay {
    /// `day`: 0-based day of a non-leap year.
    fn new(day: f64) -> Self {
        use std::f64::consts::PI;
        let gamma = 2.0 * PI / 365.0 * day;
        let eq_time_min = 229.18
            * (0.000075 + 0.001868 * gamma.cos()
                - 0.032077 * gamma.sin()
                - 0.014615 * (2.0 * gamma).cos()
                - 0.040849 * (2.0 * gamma).sin());
        let decl = 0.006918 - 0.399912 * gamma.cos() + 0.070257 * gamma.sin()
            - 0.006758 * (2.0 * gamma).cos()
            + 0.000907 * (2.0 * gamma).sin()
            - 0.002697 * (3.0 * gamma).cos()
            + 0.00148 * (3.0 * gamma).sin();
        Self {
            sin_decl: decl.sin(),
            cos_decl: decl.cos(),
            eq_time_min,
        }
    }

    /// Unit vector towards the sun (east, north, up) at `hour_utc` of this day.
    fn vector(&self, hour_utc: f64) -> [f64; 3] {
        let true_solar_min = hour_utc * 60.0 + self.eq_time_min + 4.0 * LONGITUDE_DEG;
        let (sin_h, cos_h) = (true_solar_min / 4.0 - 180.0).to_radians().sin_cos();
        let (sin_phi, cos_phi) = LATITUDE_DEG.to_radians().sin_cos();
        let up = sin_phi * self.sin_decl + cos_phi * self.cos_decl * cos_h;
        let east = -self.cos_decl * sin_h;
        let north = cos_phi * self.sin_decl - sin_phi * self.cos_decl * cos_h;
        [east, north, up]
    }
}

/// Outward normals (east, north, up) of the window orientations.
const NORMALS: [[f64; 3]; 5] = [
    [0.0, 0.0, 1.0],
    [1.0, 0.0, 0.0],
    [0.0, -1.0, 0.0],
    [-1.0, 0.0, 0.0],
    [0.0, 1.0, 0.0],
];

/// Sub-steps per hour for the hour-mean sun geometry.
const SUBSTEPS: usize = 6;

/// Hourly irradiance in W/m² on a horizontal window and on vertical windows facing east, south,
/// west and north: beam from the horizontal direct radiation with the hour-mean sun geometry, isotropic
/// sky diffuse, and ground reflection on the vertical ones.
pub fn window_irradiance(direct_h: &[f64], diffuse_h: &[f64]) -> [Vec<f64>; 5] {
    let n = direct_h.len().min(diffuse_h.len());
    let mut out: [Vec<f64>; 5] = std::array::from_fn(|_| Vec::with_capacity(n));
    let mut cached: (f64, SolarDay) = (-1.0, SolarDay::new(-1.0));
    for k in 0..n {
        let mut up_sum = 0.0;
        let mut cos_sum = [0.0; 5];
        for j in 0..SUBSTEPS {
            // Row k covers k..k+1 h CET = k-1..k h UTC.
            let t = k as f64 - 1.0 + (j as f64 + 0.5) / SUBSTEPS as f64;
            let day = (t / 24.0).floor();
            if day != cached.0 {
                cached = (day, SolarDay::new(day));
            }
            let s = cached.1.vector(t - 24.0 * day);
            if s[2] <= 0.0 {
                continue;
            }
            up_sum += s[2];
            for (o, normal) in NORMALS.iter().enumerate() {
                let c = s[0] * normal[0] + s[1] * normal[1] + s[2] * normal[2];
                cos_sum[o] += c.max(0.0);
            }
        }
        let b = direct_h[k];
        let d = diffuse_h[k];
        // Mean direct normal irradiance over the sunlit part of the hour.
        let dni = if up_sum > 0.0 {
            (b * SUBSTEPS as f64 / up_sum).min(MAX_DIRECT_NORMAL_W_M2)
        } else {
            0.0
        };
        for o in 0..5 {
            let beam = dni * cos_sum[o] / SUBSTEPS as f64;
            let value = if o == 0 {
                beam + d
            } else {
                beam + 0.5 * d + 0.5 * GROUND_ALBEDO * (b + d)
            };
            out[o].push(value);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolation_matches_fixture_convention() {
        let v = interpolate_half_hourly(&[3.7, 3.2, 3.0]);
        assert_eq!(v, vec![3.7, 3.45, 3.2, 3.1, 3.0, 3.35]);
        assert_eq!(repeat_half_hourly(&[1.0, 2.0]), vec![1.0, 1.0, 2.0, 2.0]);
    }

    /// Unit vector towards the sun (east, north, up) at a time given in hours after 1 January
    /// 00:00 UTC of a non-leap year.
    fn sun_vector(hours_utc: f64) -> [f64; 3] {
        let day = (hours_utc / 24.0).floor();
        SolarDay::new(day).vector(hours_utc - 24.0 * day)
    }

    #[test]
    fn sun_is_south_and_high_at_noon_in_june() {
        // 21 June (day 171), local solar noon ≈ 11:20 UTC at 10° E.
        let s = sun_vector(171.0 * 24.0 + 11.33);
        let altitude = s[2].asin().to_degrees();
        assert!(
            (altitude - (90.0 - LATITUDE_DEG + 23.44)).abs() < 0.5,
            "{altitude}"
        );
        assert!(s[0].abs() < 0.02 && s[1] < 0.0);
        // At midnight the sun is below the horizon; in the morning it is in the east.
        assert!(sun_vector(171.0 * 24.0 - 1.0)[2] < 0.0);
        assert!(sun_vector(171.0 * 24.0 + 5.0)[0] > 0.5);
    }

    /// The TRY hour convention: with row k covering k..k+1 h CET, the radiation-weighted mean time
    /// of day is at solar noon (12:20 CET at 10° E); the other labelling would put it 1 h off.
    #[test]
    fn try_radiation_is_centred_on_solar_noon() {
        use crate::scenario::assets::{AssetFile, asset, parse_weather};
        let w = parse_weather(asset(AssetFile::TryAverage).unwrap()).unwrap();
        let (mut num, mut den) = (0.0, 0.0);
        for (k, b) in w.direct_w_m2.iter().enumerate() {
            num += b * ((k % 24) as f64 + 0.5);
            den += b;
        }
        let solar_noon_cet = 12.0 + (15.0 - LONGITUDE_DEG) * 4.0 / 60.0;
        assert!((num / den - solar_noon_cet).abs() < 0.3, "{}", num / den);
    }

    #[test]
    fn irradiance_is_sane() {
        // A clear noon hour in June (row 171*24+12 covers 12–13 CET): south gets beam, north little.
        let k = 171 * 24 + 12;
        let mut b = vec![0.0; k + 1];
        let mut d = vec![0.0; k + 1];
        b[k] = 600.0;
        d[k] = 100.0;
        let i = window_irradiance(&b, &d);
        assert!((i[0][k] - 700.0).abs() < 1e-9);
        assert!(i[2][k] > i[4][k] + 100.0);
        assert!(i[1][k] < i[3][k], "early afternoon: west above east");
        // Night: no beam, and zero inputs give zero.
        assert_eq!(i[2][0], 0.0);
    }
}
