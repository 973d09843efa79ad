//! The charts' colours: one per method, the same on every page, chart, legend and table swatch,
//! its shades, and the colours of the inputs, the comfort band, the pinned run and the rules.

use plotters::style::{Color, RGBAColor, RGBColor};
use psc_core::controller::Rule;
use psc_core::{Method, ModelKind};

/// The inputs' lines (price, outside temperature, demand): a dark grey no method has.
pub(super) const INPUT_COLOR: RGBColor = RGBColor(60, 60, 60);
/// The comfort band, drawn lightly shaded.
pub(super) const BAND_COLOR: RGBColor = RGBColor(0, 128, 0);

/// The colour of a method, the same on every page, chart, legend and table swatch
/// (colour-blind-safe Okabe–Ito set; its orange and sky blue darkened so every line has at least
/// 3:1 contrast on white, WCAG 1.4.11).
pub fn method_color(method: Method) -> RGBColor {
    match method {
        Method::Conventional => RGBColor(0, 114, 178),
        Method::Psc => RGBColor(213, 94, 0),
        Method::Optimal => RGBColor(0, 158, 115),
        Method::PscMl(ModelKind::Mlp) => RGBColor(204, 121, 167),
        Method::PscMl(ModelKind::Forest) => RGBColor(184, 120, 0),
        Method::PscMl(ModelKind::Boosting) => RGBColor(43, 140, 196),
        // DAgger: darker shades of the behaviour-cloning twin's hue.
        Method::Dagger(ModelKind::Mlp) => RGBColor(136, 34, 85),
        Method::Dagger(ModelKind::Forest) => RGBColor(120, 78, 0),
        Method::Dagger(ModelKind::Boosting) => RGBColor(0, 90, 140),
        // Okabe–Ito's black, lightened: the yellow would not reach 3:1 on white.
        Method::Mpc => RGBColor(68, 68, 68),
    }
}

/// The `k`-th of `n` shades of a method's colour, from the colour itself (`k = 0`) to about half
/// its brightness: lines and bars of one method that differ in something else (the clusters, the
/// runs, training and validation) keep the method's hue, and a darker shade keeps the contrast.
pub fn shade(color: RGBColor, k: usize, n: usize) -> RGBColor {
    let f = if n > 1 {
        1.0 - 0.55 * (k.min(n - 1) as f64) / ((n - 1) as f64)
    } else {
        1.0
    };
    let s = |c: u8| (f64::from(c) * f).round() as u8;
    RGBColor(s(color.0), s(color.1), s(color.2))
}

/// `#rrggbb` of a colour, for the legend swatches in HTML.
pub fn css_color(c: RGBColor) -> String {
    format!("#{:02x}{:02x}{:02x}", c.0, c.1, c.2)
}

/// How the pinned run's lines are drawn: lighter than the current run's (and dashed).
pub fn pinned_color(color: RGBColor) -> RGBAColor {
    color.mix(0.6)
}

/// The colour of a rule in the rule strip and its legend.
pub fn rule_color(rule: Rule) -> RGBColor {
    match rule {
        Rule::Proposal => RGBColor(140, 140, 140),
        Rule::Clipped => RGBColor(106, 61, 154),
        Rule::OffSmall => RGBColor(31, 120, 180),
        Rule::LiftedToMin => RGBColor(42, 127, 34),
        Rule::ComfortHeat => RGBColor(200, 16, 46),
        Rule::ComfortCool => RGBColor(11, 122, 117),
        Rule::StartBudget => RGBColor(177, 89, 40),
        Rule::StartBudgetOverridden => RGBColor(0, 0, 0),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn method_lines_contrast_with_white() {
        // WCAG relative luminance; graphics need 3:1 (1.4.11).
        let lin = |c: u8| {
            let v = f64::from(c) / 255.0;
            if v <= 0.03928 {
                v / 12.92
            } else {
                ((v + 0.055) / 1.055).powf(2.4)
            }
        };
        let shades = (0..6).map(|k| shade(method_color(Method::PSC_ANN), k, 6));
        for c in Method::ALL.map(method_color).into_iter().chain(shades) {
            let l = 0.2126 * lin(c.0) + 0.7152 * lin(c.1) + 0.0722 * lin(c.2);
            assert!(
                1.05 / (l + 0.05) >= 3.0,
                "{} has too little contrast",
                css_color(c)
            );
        }
    }
}
