//! What the About page states that comes from the core rather than from its text: the default
//! storage capacity in the units a reader compares (kWh/K). The paper's reference comes from
//! `psc_core::paper`, as in every download.

use psc_core::BuildingParams;

use crate::widgets::params_form::capacity_kwh_per_k;

/// The default building's storage capacity, as the building section quotes it: `(… kWh/K)`.
pub fn default_capacity_text() -> String {
    format!(
        "({})",
        capacity_kwh_per_k(BuildingParams::default().storage_capacity_j_per_k)
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_capacity_is_the_default_buildings_in_kwh_per_kelvin() {
        let text = default_capacity_text();
        assert!(text.starts_with('(') && text.ends_with("kWh/K)"), "{text}");
        let c = BuildingParams::default().storage_capacity_j_per_k / 3.6e6;
        assert!(text.contains(&format!("{c:.1}")), "{text} vs {c}");
    }
}
