//! The Data page's building and heat-pump parameter form as plain Rust: the fields as the form
//! labels them, the texts as typed, and the way back to [`BuildingParams`], with every problem
//! named by the field's label and the ids of the fields to highlight. The checks of the physics
//! are the core's ([`BuildingParams::validate`]); this module only says them in the form's words.

use psc_core::BuildingParams;
use psc_core::building::ParamError;

use crate::error::AppError;

/// One number of the form.
pub struct ParamField {
    /// The input's id.
    pub id: &'static str,
    /// The label the form shows (and every message names).
    pub label: &'static str,
    /// The parameter's name in the core's [`ParamError::OutOfRange`].
    core_name: &'static str,
    get: fn(&BuildingParams) -> f64,
    set: fn(&mut BuildingParams, f64),
    /// The value in a second unit, shown beside the field and in its messages (the capacity's
    /// J/K also in kWh/K).
    pub also: Option<fn(f64) -> String>,
}

/// Joules in a kWh.
const J_PER_KWH: f64 = 3.6e6;

/// A storage capacity given in J/K in kWh/K, the unit of the heat and cost figures: `42.0 kWh/K`
/// (one decimal, three significant digits below 1 kWh/K). The one conversion every page uses.
pub fn capacity_kwh_per_k(j_per_k: f64) -> String {
    let v = j_per_k / J_PER_KWH;
    let decimals = if v == 0.0 || !v.is_finite() || v.abs() >= 1.0 {
        1
    } else {
        (2.0 - v.abs().log10().floor()).clamp(1.0, 15.0) as usize
    };
    format!("{v:.decimals$} kWh/K")
}

/// The id of the starts field, whose value must be a whole number.
const STARTS: &str = "p-starts";

/// Every field, in the order of the form.
pub const PARAM_FIELDS: [ParamField; 11] = [
    ParamField {
        id: "p-hp",
        label: "Heat pump, max. electrical power (W)",
        core_name: "p_hp_max_w",
        get: |p| p.p_hp_max_w,
        set: |p, v| p.p_hp_max_w = v,
        also: None,
    },
    ParamField {
        id: "p-minmod",
        label: "Minimum modulation (0–1)",
        core_name: "min_modulation",
        get: |p| p.min_modulation,
        set: |p, v| p.min_modulation = v,
        also: None,
    },
    ParamField {
        id: "p-cap",
        label: "Storage capacity (J/K)",
        core_name: "storage_capacity_j_per_k",
        get: |p| p.storage_capacity_j_per_k,
        set: |p, v| p.storage_capacity_j_per_k = v,
        also: Some(capacity_kwh_per_k),
    },
    ParamField {
        id: "p-loss",
        label: "Storage losses (W)",
        core_name: "storage_loss_w",
        get: |p| p.storage_loss_w,
        set: |p, v| p.storage_loss_w = v,
        also: None,
    },
    ParamField {
        id: "p-tmin",
        label: "Comfort band, T min (°C)",
        core_name: "t_min_c",
        get: |p| p.t_min_c,
        set: |p, v| p.t_min_c = v,
        also: None,
    },
    ParamField {
        id: "p-tmax",
        label: "Comfort band, T max (°C)",
        core_name: "t_max_c",
        get: |p| p.t_max_c,
        set: |p, v| p.t_max_c = v,
        also: None,
    },
    ParamField {
        id: "p-tstart",
        label: "Start temperature (°C)",
        core_name: "t_start_c",
        get: |p| p.t_start_c,
        set: |p, v| p.t_start_c = v,
        also: None,
    },
    ParamField {
        id: STARTS,
        label: "Max. starts per week",
        core_name: "max_starts",
        get: |p| f64::from(p.max_starts),
        // Whole and at least 1: checked by `ParamsForm::to_params` before.
        set: |p, v| p.max_starts = v as u32,
        also: None,
    },
    ParamField {
        id: "p-cop-a",
        label: "COP intercept",
        core_name: "cop.intercept",
        get: |p| p.cop.intercept,
        set: |p, v| p.cop.intercept = v,
        also: None,
    },
    ParamField {
        id: "p-cop-b",
        label: "COP slope per K of T out",
        core_name: "cop.slope_per_k",
        get: |p| p.cop.slope_per_k,
        set: |p, v| p.cop.slope_per_k = v,
        also: None,
    },
    ParamField {
        id: "p-cop-min",
        label: "COP minimum",
        core_name: "cop.minimum",
        get: |p| p.cop.minimum,
        set: |p, v| p.cop.minimum = v,
        also: None,
    },
];

/// What the starts field means for each method, shown under the form: only two methods count
/// starts, so the budget is no setting of the others.
pub const STARTS_NOTE: &str = "Max. starts per week binds optimal control and PSC-ML (and mpc); \
     conventional control and PSC do not count starts.";

/// Where the building parameters come from, for every page that runs weeks (the week explorer,
/// Train, Experiments and the Data page's imported week).
pub fn params_in_use_note(custom: bool) -> &'static str {
    if custom {
        "Custom parameters are in use: those set on the Data page, on every page and for every \
         cluster (a link does not carry them; reset them on the Data page)."
    } else {
        "The cluster's defaults are in use (the heat pump's power follows the cluster); \
         parameters set on the Data page apply on every page."
    }
}

/// The field of an id.
fn field(id: &str) -> Option<&'static ParamField> {
    PARAM_FIELDS.iter().find(|f| f.id == id)
}

/// The label of an id (the id itself for an unknown one).
fn label(id: &str) -> &str {
    field(id).map_or(id, |f| f.label)
}

/// A problem of the form: the message names the fields by their labels, `fields` are their ids
/// (to highlight them).
#[derive(Clone, Debug, PartialEq)]
pub struct FieldError {
    pub fields: Vec<&'static str>,
    pub message: String,
}

/// A number for a form field without float noise (`151200000`, not `151200000.00000003`), and
/// without losing digits of a large one (`1000000000000` stays that).
pub fn short_number(v: f64) -> String {
    // 12 significant digits, then no trailing zeros after the decimal point.
    let magnitude = if v == 0.0 || !v.is_finite() {
        0.0
    } else {
        v.abs().log10().ceil()
    };
    let decimals = (12.0 - magnitude).clamp(0.0, 15.0) as usize;
    let text = format!("{v:.decimals$}");
    let text = if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.')
    } else {
        &text
    };
    if text == "-0" {
        "0".into()
    } else {
        text.to_string()
    }
}

/// The form as typed: one text per field of [`PARAM_FIELDS`], in its order.
#[derive(Clone, Debug, PartialEq)]
pub struct ParamsForm {
    texts: Vec<String>,
}

impl ParamsForm {
    /// The form showing `params`.
    pub fn from_params(params: &BuildingParams) -> Self {
        Self {
            texts: PARAM_FIELDS
                .iter()
                .map(|f| short_number((f.get)(params)))
                .collect(),
        }
    }

    /// The text of field `id` (empty for an unknown id).
    pub fn text(&self, id: &str) -> String {
        PARAM_FIELDS
            .iter()
            .position(|f| f.id == id)
            .map(|i| self.texts[i].clone())
            .unwrap_or_default()
    }

    /// The typed value of field `id` in its second unit (`= 42.0 kWh/K`), if it has one and the
    /// text is a number.
    pub fn also_text(&self, id: &str) -> Option<String> {
        let also = field(id)?.also?;
        let v: f64 = self.text(id).trim().parse().ok()?;
        v.is_finite().then(|| format!("= {}", also(v)))
    }

    /// Keeps what was typed into field `id`.
    pub fn set_text(&mut self, id: &str, text: String) {
        if let Some(i) = PARAM_FIELDS.iter().position(|f| f.id == id) {
            self.texts[i] = text;
        }
    }

    /// The parameters of the form (the other parameters, such as the end of the week, from
    /// `base`), or every field that is no number, or else the first rule of the core the values
    /// break, in the form's words.
    pub fn to_params(&self, base: &BuildingParams) -> Result<BuildingParams, Vec<FieldError>> {
        let mut params = base.clone();
        let mut errors = Vec::new();
        for (f, text) in PARAM_FIELDS.iter().zip(&self.texts) {
            // A field left as shown keeps its exact value (the text drops float noise).
            if text.trim() == short_number((f.get)(base)) {
                continue;
            }
            match read_number(f, text) {
                Ok(v) => (f.set)(&mut params, v),
                Err(e) => errors.push(FieldError {
                    fields: vec![f.id],
                    message: e.to_string(),
                }),
            }
        }
        if !errors.is_empty() {
            return Err(errors);
        }
        params.validate().map_err(|e| vec![explain(&e, &params)])?;
        Ok(params)
    }
}

/// The number in `text` for field `f`, or what is wrong with it.
fn read_number(f: &ParamField, text: &str) -> Result<f64, AppError> {
    let shown: String = text.trim().chars().take(30).collect();
    let v: f64 = text
        .trim()
        .parse()
        .map_err(|_| AppError::Input(format!("{}: `{shown}` is not a number.", f.label)))?;
    if !v.is_finite() {
        return Err(AppError::Input(format!(
            "{}: `{shown}` is not a finite number.",
            f.label
        )));
    }
    if f.id == STARTS && (v < 1.0 || v.fract() != 0.0 || v > f64::from(u32::MAX)) {
        return Err(AppError::Input(format!(
            "{}: a whole number of at least 1, not `{shown}`. Optimal control and PSC-ML keep to \
             it (0 would forbid them to heat), while conventional control and PSC do not count \
             starts.",
            f.label
        )));
    }
    Ok(v)
}

/// A rule of [`BuildingParams::validate`] in the form's words, with the fields it concerns: the
/// core's range (`between 0 and 100,000 W`) after the field's label, or the comfort band's order.
fn explain(error: &ParamError, p: &BuildingParams) -> FieldError {
    let ParamError::OutOfRange {
        name,
        value,
        expected,
        ..
    } = error
    else {
        return FieldError {
            fields: Vec::new(),
            message: error.to_string(),
        };
    };
    let id = PARAM_FIELDS
        .iter()
        .find(|f| f.core_name == *name)
        .map(|f| f.id);
    let n = short_number;
    let (fields, message) = match (*name, id) {
        ("t_max_c", _) if p.t_max_c <= p.t_min_c => (
            vec!["p-tmin", "p-tmax"],
            format!(
                "{} ({}) must be below {} ({}).",
                label("p-tmin"),
                n(p.t_min_c),
                label("p-tmax"),
                n(p.t_max_c)
            ),
        ),
        ("t_start_c", _) if !(p.t_min_c..=p.t_max_c).contains(&p.t_start_c) => (
            vec!["p-tstart"],
            format!(
                "{} ({}) must lie in the comfort band, {} to {} °C.",
                label("p-tstart"),
                n(p.t_start_c),
                n(p.t_min_c),
                n(p.t_max_c)
            ),
        ),
        (_, Some(id)) => (
            vec![id],
            format!(
                "{} ({}{}) must be {expected}.",
                label(id),
                n(*value),
                field(id)
                    .and_then(|f| f.also)
                    .map(|also| format!(" = {}", also(*value)))
                    .unwrap_or_default(),
            ),
        ),
        (_, None) => (Vec::new(), error.to_string()),
    };
    FieldError { fields, message }
}

#[cfg(test)]
mod tests {
    use super::*;
    use psc_core::Cluster;

    fn form_with(changes: &[(&str, &str)]) -> ParamsForm {
        let mut form = ParamsForm::from_params(&BuildingParams::default());
        for (id, text) in changes {
            form.set_text(id, text.to_string());
        }
        form
    }

    fn errors(changes: &[(&str, &str)]) -> Vec<FieldError> {
        form_with(changes)
            .to_params(&BuildingParams::default())
            .unwrap_err()
    }

    #[test]
    fn numbers_without_noise_or_lost_digits() {
        assert_eq!(short_number(0.07 * 900.0 * 2400.0 * 1000.0), "151200000");
        assert_eq!(short_number(0.18), "0.18");
        assert_eq!(short_number(20.5), "20.5");
        assert_eq!(short_number(28.0), "28");
        assert_eq!(short_number(1e12), "1000000000000");
        assert_eq!(short_number(100.0), "100");
        assert_eq!(short_number(-0.0), "0");
    }

    #[test]
    fn every_field_round_trips() {
        let mut p = BuildingParams::for_cluster(Cluster::C80);
        for (i, f) in PARAM_FIELDS.iter().enumerate() {
            let v = 1.0 + i as f64;
            (f.set)(&mut p, v);
            assert_eq!((f.get)(&p), v, "{}", f.id);
        }
        let d = BuildingParams::for_cluster(Cluster::C25);
        let form = ParamsForm::from_params(&d);
        assert_eq!(form.to_params(&d), Ok(d.clone()));
        // A large power keeps its value (it used to come back as `1`).
        let form = form_with(&[("p-hp", "1e6")]);
        let p = form.to_params(&d).unwrap();
        assert_eq!(p.p_hp_max_w, 1e6);
        assert_eq!(ParamsForm::from_params(&p).text("p-hp"), "1000000");
        // The end of the week comes from the base.
        let valued = BuildingParams {
            end_of_week: psc_core::EndOfWeek::Valued,
            ..d.clone()
        };
        assert_eq!(
            form.to_params(&valued).unwrap().end_of_week,
            valued.end_of_week
        );
    }

    #[test]
    fn messages_name_the_fields_as_the_form_labels_them() {
        let e = errors(&[("p-tmin", "24")]);
        assert_eq!(e.len(), 1);
        assert_eq!(e[0].fields, ["p-tmin", "p-tmax"]);
        assert_eq!(
            e[0].message,
            "Comfort band, T min (°C) (24) must be below Comfort band, T max (°C) (23.5)."
        );
        let e = errors(&[("p-tstart", "19")]);
        assert_eq!(e[0].fields, ["p-tstart"]);
        assert_eq!(
            e[0].message,
            "Start temperature (°C) (19) must lie in the comfort band, 20.5 to 23.5 °C."
        );
        let e = errors(&[("p-hp", "0")]);
        assert_eq!(
            (e[0].fields.clone(), e[0].message.as_str()),
            (
                vec!["p-hp"],
                "Heat pump, max. electrical power (W) (0) must be between 100 and 1,000,000 W."
            )
        );
        assert_eq!(
            errors(&[("p-minmod", "1.5")])[0].message,
            "Minimum modulation (0–1) (1.5) must be above 0 and at most 1."
        );
        assert_eq!(
            errors(&[("p-loss", "-1")])[0].message,
            "Storage losses (W) (-1) must be between 0 and 100,000 W."
        );
        assert_eq!(
            errors(&[("p-cop-min", "0")])[0].message,
            "COP minimum (0) must be between 1 and 20."
        );
        // An absurd value gets the core's plausible range, in the field's unit.
        assert_eq!(
            errors(&[("p-loss", "1e9")])[0].message,
            "Storage losses (W) (1000000000) must be between 0 and 100,000 W."
        );
        assert_eq!(
            errors(&[("p-tmax", "90")])[0].message,
            "Comfort band, T max (°C) (90) must be between 0 and 60 °C."
        );
        // No message uses the code's names.
        for changes in [
            [("p-tmin", "24")],
            [("p-hp", "-3")],
            [("p-cap", "0")],
            [("p-cop-min", "-1")],
        ] {
            for e in errors(&changes) {
                assert!(!e.message.contains('_'), "{}", e.message);
            }
        }
    }

    #[test]
    fn the_capacity_is_shown_in_kwh_per_k_too() {
        assert_eq!(capacity_kwh_per_k(3.6e7), "10.0 kWh/K");
        assert_eq!(
            capacity_kwh_per_k(BuildingParams::default().storage_capacity_j_per_k),
            "42.0 kWh/K"
        );
        assert_eq!(capacity_kwh_per_k(1000.0), "0.000278 kWh/K");
        assert_eq!(capacity_kwh_per_k(0.0), "0.0 kWh/K");
        let form = ParamsForm::from_params(&BuildingParams::default());
        assert_eq!(form.also_text("p-cap").as_deref(), Some("= 42.0 kWh/K"));
        assert_eq!(form.also_text("p-hp"), None, "watts need no second unit");
        assert_eq!(
            form_with(&[("p-cap", "3.6e7")])
                .also_text("p-cap")
                .as_deref(),
            Some("= 10.0 kWh/K")
        );
        assert_eq!(form_with(&[("p-cap", "lots")]).also_text("p-cap"), None);
        assert_eq!(
            errors(&[("p-cap", "-3600000")])[0].message,
            "Storage capacity (J/K) (-3600000 = -1.0 kWh/K) must be between 1,000,000 and 1e11 J/K."
        );
    }

    #[test]
    fn text_that_is_no_number_is_named_per_field() {
        let e = errors(&[("p-hp", "12 kW"), ("p-cop-b", "inf")]);
        assert_eq!(e.len(), 2);
        assert_eq!(
            e[0],
            FieldError {
                fields: vec!["p-hp"],
                message: "Heat pump, max. electrical power (W): `12 kW` is not a number.".into()
            }
        );
        assert_eq!(e[1].fields, ["p-cop-b"]);
        assert!(
            e[1].message.contains("not a finite number"),
            "{}",
            e[1].message
        );
    }

    #[test]
    fn the_start_budget_is_a_whole_number_of_at_least_one() {
        for bad in ["0", "-1", "2.5"] {
            let e = errors(&[("p-starts", bad)]);
            assert_eq!(e[0].fields, ["p-starts"], "{bad}");
            assert!(
                e[0].message
                    .starts_with("Max. starts per week: a whole number of at least 1"),
                "{}",
                e[0].message
            );
            assert!(
                e[0].message
                    .contains("conventional control and PSC do not count starts")
            );
        }
        let p = form_with(&[("p-starts", "3")])
            .to_params(&BuildingParams::default())
            .unwrap();
        assert_eq!(p.max_starts, 3);
    }
}
