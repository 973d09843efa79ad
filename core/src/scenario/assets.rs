//! The compact source data embedded in the build (`core/assets/`, written by `cargo xtask data`) and
//! their parsers. Parsing never panics: a malformed asset is a typed error naming file and line.

use std::collections::BTreeMap;
use std::sync::OnceLock;

use serde::{Deserialize, Serialize};
use thiserror::Error;

/// The source files of the scenarios, one value each.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum AssetFile {
    /// SMARD day-ahead prices 2015 (`-` for the 96 hours without a German price).
    Smard2015,
    /// SMARD day-ahead prices 2018.
    Smard2018,
    /// SMARD day-ahead prices 2021, the paper's year.
    Smard2021,
    /// SMARD day-ahead prices 2022.
    Smard2022,
    /// SMARD day-ahead prices 2023.
    Smard2023,
    /// A leap year: 8,784 hours in the file, of which the scenario year uses the first 8,760
    /// ([`super::PriceYear::day_ahead_eur_mwh`]).
    Smard2024,
    /// DWD test reference year 2015, Hamburg, average year.
    TryAverage,
    /// DWD test reference year 2015, Hamburg, extreme winter.
    TryExtremeWinter,
    /// BDEW household load profile H25.
    H25,
    /// TABULA's German multi-family variants.
    TabulaMfh,
}

impl AssetFile {
    /// Every asset file.
    pub const ALL: [AssetFile; 10] = [
        AssetFile::Smard2015,
        AssetFile::Smard2018,
        AssetFile::Smard2021,
        AssetFile::Smard2022,
        AssetFile::Smard2023,
        AssetFile::Smard2024,
        AssetFile::TryAverage,
        AssetFile::TryExtremeWinter,
        AssetFile::H25,
        AssetFile::TabulaMfh,
    ];

    /// The file's name in `core/assets/` (and in error messages).
    pub fn name(self) -> &'static str {
        match self {
            AssetFile::Smard2015 => "smard_da_2015.txt",
            AssetFile::Smard2018 => "smard_da_2018.txt",
            AssetFile::Smard2021 => "smard_da_2021.txt",
            AssetFile::Smard2022 => "smard_da_2022.txt",
            AssetFile::Smard2023 => "smard_da_2023.txt",
            AssetFile::Smard2024 => "smard_da_2024.txt",
            AssetFile::TryAverage => "try2015_hamburg_jahr.txt",
            AssetFile::TryExtremeWinter => "try2015_hamburg_wint.txt",
            AssetFile::H25 => "bdew_h25.txt",
            AssetFile::TabulaMfh => "tabula_de_mfh.csv",
        }
    }

    fn error(self, line: usize, message: impl Into<String>) -> AssetError {
        AssetError {
            file: self.name(),
            line,
            message: message.into(),
        }
    }

    #[cfg(feature = "embedded-assets")]
    fn embedded(self) -> Option<&'static str> {
        Some(match self {
            AssetFile::Smard2015 => include_str!("../../assets/smard_da_2015.txt"),
            AssetFile::Smard2018 => include_str!("../../assets/smard_da_2018.txt"),
            AssetFile::Smard2021 => include_str!("../../assets/smard_da_2021.txt"),
            AssetFile::Smard2022 => include_str!("../../assets/smard_da_2022.txt"),
            AssetFile::Smard2023 => include_str!("../../assets/smard_da_2023.txt"),
            AssetFile::Smard2024 => include_str!("../../assets/smard_da_2024.txt"),
            AssetFile::TryAverage => include_str!("../../assets/try2015_hamburg_jahr.txt"),
            AssetFile::TryExtremeWinter => include_str!("../../assets/try2015_hamburg_wint.txt"),
            AssetFile::H25 => include_str!("../../assets/bdew_h25.txt"),
            AssetFile::TabulaMfh => include_str!("../../assets/tabula_de_mfh.csv"),
        })
    }

    #[cfg(not(feature = "embedded-assets"))]
    fn embedded(self) -> Option<&'static str> {
        None
    }
}

/// The texts of every asset file. A build without the embedded assets (crate feature
/// `embedded-assets` off: the browser's Web Worker, which would otherwise download the same
/// 190 KB a second time) is given them once by one that has them ([`AssetTexts::provide`]).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct AssetTexts(pub BTreeMap<AssetFile, String>);

/// The assets given to this process; they live as long as it does, like embedded ones.
static PROVIDED: OnceLock<AssetTexts> = OnceLock::new();

impl AssetTexts {
    /// Every asset this build can read (embedded or provided), to hand to a build without them.
    pub fn of_this_build() -> Result<Self, AssetError> {
        AssetFile::ALL
            .iter()
            .map(|&f| Ok((f, asset(f)?.text.to_owned())))
            .collect::<Result<_, _>>()
            .map(Self)
    }

    /// Makes these the assets of this process: all files or none, once (the same texts again are
    /// accepted). Provided texts take precedence over embedded ones.
    pub fn provide(self) -> Result<(), AssetError> {
        if let Some(&missing) = AssetFile::ALL.iter().find(|f| !self.0.contains_key(f)) {
            return Err(missing.error(0, "missing from the provided assets"));
        }
        if let Some(current) = PROVIDED.get() {
            return match AssetFile::ALL
                .iter()
                .find(|f| current.0.get(f) != self.0.get(f))
            {
                None => Ok(()),
                Some(&differs) => Err(differs.error(0, "another text was provided already")),
            };
        }
        // Single-threaded callers (the worker) cannot race here; a lost race leaves the first.
        let _ = PROVIDED.set(self);
        Ok(())
    }
}

/// The text of an asset file: the provided one, else the embedded one.
pub(crate) fn asset(file: AssetFile) -> Result<Asset, AssetError> {
    PROVIDED
        .get()
        .and_then(|p| p.0.get(&file))
        .map(String::as_str)
        .or_else(|| file.embedded())
        .map(|text| Asset {
            name: file.name(),
            text,
        })
        .ok_or_else(|| {
            file.error(
                0,
                "not in this build (crate feature `embedded-assets` off) and not provided",
            )
        })
}

/// Hours of the scenario year: 365 days, like the TRY and the non-leap price years. Of the leap
/// year 2024 (8,784 hours in its asset) the scenario uses the first 8,760, see
/// [`super::calendar`].
pub const HOURS_PER_YEAR: usize = 8760;
/// Hours of a leap year's price asset.
pub const HOURS_PER_LEAP_YEAR: usize = 8784;

/// A malformed embedded asset (or text handed to one of the parsers).
#[derive(Clone, Debug, Error, PartialEq)]
#[error("asset {file}, line {line}: {message}")]
pub struct AssetError {
    /// Name of the asset file, e.g. `smard_da_2021.txt`.
    pub file: &'static str,
    /// 1-based line of the file where parsing failed.
    pub line: usize,
    /// What is wrong there, in words.
    pub message: String,
}

/// An embedded text file: its name (for error messages) and content.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Asset {
    pub name: &'static str,
    pub text: &'static str,
}

impl Asset {
    fn error(&self, line: usize, message: impl Into<String>) -> AssetError {
        AssetError {
            file: self.name,
            line,
            message: message.into(),
        }
    }

    /// Data lines with their 1-based line numbers: comments (`#`) and blank lines are skipped.
    fn data_lines(&self) -> impl Iterator<Item = (usize, &'static str)> {
        self.text
            .lines()
            .enumerate()
            .map(|(i, l)| (i + 1, l.trim()))
            .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'))
    }

    fn number(&self, line: usize, field: &str, what: &str) -> Result<f64, AssetError> {
        field
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| self.error(line, format!("{what}: expected a number, found {field:?}")))
    }

    fn check_count(&self, found: usize, expected: usize, what: &str) -> Result<(), AssetError> {
        if found == expected {
            Ok(())
        } else {
            let last = self.text.lines().count();
            Err(self.error(last, format!("{found} {what}, expected {expected}")))
        }
    }
}

/// Hourly day-ahead prices in EUR/MWh; `None` where the source has no value. The file must hold
/// exactly `hours` values (8,760, or 8,784 for a leap year).
pub(crate) fn parse_prices(asset: Asset, hours: usize) -> Result<Vec<Option<f64>>, AssetError> {
    let mut out = Vec::with_capacity(hours);
    for (line, text) in asset.data_lines() {
        if text == "-" {
            out.push(None);
        } else {
            out.push(Some(asset.number(line, text, "price")?));
        }
    }
    asset.check_count(out.len(), hours, "hourly prices")?;
    Ok(out)
}

/// Hourly test-reference-year weather: air temperature and horizontal irradiance.
#[derive(Clone, Debug, PartialEq)]
pub struct HourlyWeather {
    pub t_air_c: Vec<f64>,
    pub direct_w_m2: Vec<f64>,
    pub diffuse_w_m2: Vec<f64>,
}

pub(crate) fn parse_weather(asset: Asset) -> Result<HourlyWeather, AssetError> {
    let mut w = HourlyWeather {
        t_air_c: Vec::with_capacity(HOURS_PER_YEAR),
        direct_w_m2: Vec::with_capacity(HOURS_PER_YEAR),
        diffuse_w_m2: Vec::with_capacity(HOURS_PER_YEAR),
    };
    for (line, text) in asset.data_lines() {
        let fields: Vec<&str> = text.split_whitespace().collect();
        let [t, b, d] = fields[..] else {
            return Err(asset.error(
                line,
                format!("expected 3 fields (t B D), found {}", fields.len()),
            ));
        };
        w.t_air_c.push(asset.number(line, t, "temperature")?);
        let b = asset.number(line, b, "direct irradiance")?;
        let d = asset.number(line, d, "diffuse irradiance")?;
        if b < 0.0 || d < 0.0 {
            return Err(asset.error(line, "negative irradiance"));
        }
        w.direct_w_m2.push(b);
        w.diffuse_w_m2.push(d);
    }
    asset.check_count(w.t_air_c.len(), HOURS_PER_YEAR, "hourly weather rows")?;
    Ok(w)
}

/// The BDEW H25 table: `values[month 0..12][day type][quarter hour 0..96]` in kWh per quarter hour
/// for 1 GWh/a; day types in the file's order SA, FT, WT.
#[derive(Clone, Debug, PartialEq)]
pub struct H25Table {
    pub values: Vec<[[f64; 96]; 3]>,
}

pub(crate) fn parse_h25(asset: Asset) -> Result<H25Table, AssetError> {
    let mut values = vec![[[0.0; 96]; 3]; 12];
    let mut rows = 0usize;
    for (line, text) in asset.data_lines() {
        if rows >= 96 {
            return Err(asset.error(line, "more than 96 quarter-hour rows"));
        }
        let fields: Vec<&str> = text.split_whitespace().collect();
        if fields.len() != 36 {
            return Err(asset.error(
                line,
                format!(
                    "expected 36 values (12 months × SA FT WT), found {}",
                    fields.len()
                ),
            ));
        }
        for (j, field) in fields.iter().enumerate() {
            let v = asset.number(line, field, "load")?;
            if v < 0.0 {
                return Err(asset.error(line, "negative load"));
            }
            values[j / 3][j % 3][rows] = v;
        }
        rows += 1;
    }
    asset.check_count(rows, 96, "quarter-hour rows")?;
    Ok(H25Table { values })
}

/// One TABULA building variant: the raw columns a 5R1C parameterisation needs (names as in TABULA).
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TabulaVariant {
    /// TABULA code of the variant, e.g. `DE.N.MFH.09.Gen.ReEx.001.001`.
    pub code: String,
    /// First construction year of the variant's age class.
    pub year_from: f64,
    /// Last construction year of the age class.
    pub year_to: f64,
    /// Reference floor area in m².
    pub a_c_ref_m2: f64,
    /// Flats of the TABULA example building.
    pub apartments: f64,
    /// Room height in m, for the ventilated air volume.
    pub room_height_m: f64,
    /// Transmission conductance of the opaque elements (roof, walls, floors, thermal bridges) in W/K,
    /// including TABULA's b-factors for elements towards unheated spaces or soil.
    pub h_tr_opaque_w_k: f64,
    /// Transmission conductance of windows and doors in W/K.
    pub h_tr_windows_w_k: f64,
    /// Air change rate by infiltration, 1/h.
    pub n_air_infiltration_per_h: f64,
    /// Air change rate by use (window ventilation), 1/h.
    pub n_air_use_per_h: f64,
    /// Internal heat capacity in Wh/(m²·K) of reference floor area.
    pub c_m_wh_m2k: f64,
    /// Window areas in m²: horizontal, east, south, west, north.
    pub window_area_m2: [f64; 5],
    /// Total solar energy transmittance of the glazing at normal incidence (g-value).
    pub g_gl_n: f64,
    /// Shading reduction factor of horizontal windows.
    pub f_sh_hor: f64,
    /// Shading reduction factor of vertical windows.
    pub f_sh_vert: f64,
    /// Frame share of the window area.
    pub f_frame: f64,
    /// Correction of the g-value for non-perpendicular incidence.
    pub f_w: f64,
    /// TABULA's constant internal gains in W/m² (for reference; the scenario uses a schedule).
    pub phi_int_w_m2: f64,
    /// TABULA's internal set temperature, °C (for reference; the scenario uses its own set point).
    pub theta_i_c: f64,
    /// TABULA's own space-heating need (monthly method, Potsdam climate) in kWh/(m²·a).
    pub q_h_nd_kwh_m2a: f64,
}

pub(crate) fn parse_tabula(asset: Asset) -> Result<Vec<TabulaVariant>, AssetError> {
    let mut lines = asset.data_lines();
    let (header_line, header) = lines
        .next()
        .ok_or_else(|| asset.error(1, "no header line"))?;
    let names: Vec<&str> = header.split(',').collect();
    let col = |name: &str| {
        names
            .iter()
            .position(|n| *n == name)
            .ok_or_else(|| asset.error(header_line, format!("no column {name}")))
    };
    let c = |name: &str| col(name);
    let cols = TabulaColumns {
        code: c("Code_BuildingVariant")?,
        year1: c("Year1_Building")?,
        year2: c("Year2_Building")?,
        area: c("A_C_Ref")?,
        apartments: c("n_Apartment")?,
        h_room: c("h_room")?,
        opaque: [
            "H_Transmission_Roof_1",
            "H_Transmission_Roof_2",
            "H_Transmission_Wall_1",
            "H_Transmission_Wall_2",
            "H_Transmission_Wall_3",
            "H_Transmission_Floor_1",
            "H_Transmission_Floor_2",
            "H_Transmission_ThermalBridging",
        ]
        .iter()
        .map(|n| c(n))
        .collect::<Result<_, _>>()?,
        windows: [
            "H_Transmission_Window_1",
            "H_Transmission_Window_2",
            "H_Transmission_Door_1",
        ]
        .iter()
        .map(|n| c(n))
        .collect::<Result<_, _>>()?,
        n_inf: c("n_air_infiltration")?,
        n_use: c("n_air_use")?,
        c_m: c("c_m")?,
        window_areas: [
            c("A_Window_Horizontal")?,
            c("A_Window_East")?,
            c("A_Window_South")?,
            c("A_Window_West")?,
            c("A_Window_North")?,
        ],
        g_gl: c("g_gl_n_Window_1")?,
        f_sh_hor: c("F_sh_hor")?,
        f_sh_vert: c("F_sh_vert")?,
        f_f: c("F_f")?,
        f_w: c("F_w")?,
        phi_int: c("phi_int")?,
        theta_i: c("theta_i")?,
        q_h_nd: c("q_h_nd")?,
    };
    let mut out = Vec::new();
    for (line, text) in lines {
        let fields: Vec<&str> = text.split(',').map(str::trim).collect();
        if fields.len() != names.len() {
            return Err(asset.error(
                line,
                format!("{} fields, expected {}", fields.len(), names.len()),
            ));
        }
        let num = |i: usize| asset.number(line, fields[i], names[i]);
        let sum = |idx: &[usize]| -> Result<f64, AssetError> {
            idx.iter().map(|&i| num(i)).sum::<Result<f64, AssetError>>()
        };
        out.push(TabulaVariant {
            code: fields[cols.code].to_owned(),
            year_from: num(cols.year1)?,
            year_to: num(cols.year2)?,
            a_c_ref_m2: num(cols.area)?,
            apartments: num(cols.apartments)?,
            room_height_m: num(cols.h_room)?,
            h_tr_opaque_w_k: sum(&cols.opaque)?,
            h_tr_windows_w_k: sum(&cols.windows)?,
            n_air_infiltration_per_h: num(cols.n_inf)?,
            n_air_use_per_h: num(cols.n_use)?,
            c_m_wh_m2k: num(cols.c_m)?,
            window_area_m2: [
                num(cols.window_areas[0])?,
                num(cols.window_areas[1])?,
                num(cols.window_areas[2])?,
                num(cols.window_areas[3])?,
                num(cols.window_areas[4])?,
            ],
            g_gl_n: num(cols.g_gl)?,
            f_sh_hor: num(cols.f_sh_hor)?,
            f_sh_vert: num(cols.f_sh_vert)?,
            f_frame: num(cols.f_f)?,
            f_w: num(cols.f_w)?,
            phi_int_w_m2: num(cols.phi_int)?,
            theta_i_c: num(cols.theta_i)?,
            q_h_nd_kwh_m2a: num(cols.q_h_nd)?,
        });
    }
    if out.is_empty() {
        return Err(asset.error(header_line, "no building variants"));
    }
    Ok(out)
}

struct TabulaColumns {
    code: usize,
    year1: usize,
    year2: usize,
    area: usize,
    apartments: usize,
    h_room: usize,
    opaque: Vec<usize>,
    windows: Vec<usize>,
    n_inf: usize,
    n_use: usize,
    c_m: usize,
    window_areas: [usize; 5],
    g_gl: usize,
    f_sh_hor: usize,
    f_sh_vert: usize,
    f_f: usize,
    f_w: usize,
    phi_int: usize,
    theta_i: usize,
    q_h_nd: usize,
}

/// Every multi-family TABULA variant of the asset.
pub fn tabula_variants() -> Result<Vec<TabulaVariant>, AssetError> {
    parse_tabula(asset(AssetFile::TabulaMfh)?)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn embedded_assets_parse() {
        let [
            smard_2015,
            smard_2018,
            smard_2021,
            smard_2022,
            smard_2023,
            smard_2024,
            try_average,
            _,
            h25_file,
            _,
        ] = AssetFile::ALL.map(|f| asset(f).unwrap());
        assert_eq!(
            parse_prices(smard_2018, HOURS_PER_YEAR).unwrap().len(),
            HOURS_PER_YEAR
        );
        let p15 = parse_prices(smard_2015, HOURS_PER_YEAR).unwrap();
        assert_eq!(p15.iter().filter(|v| v.is_none()).count(), 96);
        // 2021–2024 have a DE-LU price in every hour; 2024 keeps its 8,784 in the file.
        for (asset, hours) in [
            (smard_2021, HOURS_PER_YEAR),
            (smard_2022, HOURS_PER_YEAR),
            (smard_2023, HOURS_PER_YEAR),
            (smard_2024, HOURS_PER_LEAP_YEAR),
        ] {
            let p = parse_prices(asset, hours).unwrap();
            assert_eq!(p.len(), hours, "{}", asset.name);
            assert!(p.iter().all(Option::is_some), "{}", asset.name);
        }
        assert!(parse_prices(smard_2024, HOURS_PER_YEAR).is_err());
        let w = parse_weather(try_average).unwrap();
        assert_eq!(w.t_air_c.len(), HOURS_PER_YEAR);
        assert_eq!(w.t_air_c[0], -3.5);
        let h25 = parse_h25(h25_file).unwrap();
        assert_eq!(h25.values[0][0][0], 22.152);
        let t = tabula_variants().unwrap();
        assert_eq!(t.len(), 16);
        let v = t
            .iter()
            .find(|v| v.code.starts_with("DE.N.MFH.09"))
            .unwrap();
        assert!((v.h_tr_windows_w_k - 313.32).abs() < 1e-9);
        assert_eq!(v.window_area_m2, [0.0, 22.7, 77.5, 22.7, 39.9]);
    }

    #[test]
    fn malformed_assets_are_typed_errors() {
        let bad = Asset {
            name: "bad.txt",
            text: "# header\n1.0\nx\n",
        };
        let err = parse_prices(bad, HOURS_PER_YEAR).unwrap_err();
        assert_eq!(err.file, "bad.txt");
        assert_eq!(err.line, 3);
        let short = Asset {
            name: "short.txt",
            text: "1.0\n2.0\n",
        };
        assert!(
            parse_prices(short, HOURS_PER_YEAR)
                .unwrap_err()
                .message
                .contains("expected 8760")
        );
        let weather = Asset {
            name: "w.txt",
            text: "1.0 2\n",
        };
        assert_eq!(parse_weather(weather).unwrap_err().line, 1);
        let tab = Asset {
            name: "t.csv",
            text: "Code_BuildingVariant,A_C_Ref\nX,1\n",
        };
        assert!(parse_tabula(tab).unwrap_err().message.contains("no column"));
    }
}
