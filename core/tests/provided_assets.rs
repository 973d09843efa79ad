//! Assets handed to a process at run time (what the browser's Web Worker, built without the
//! embedded ones, is given by the page): all files or none, once, and then used by the scenarios.
//! One test, because the provided assets are the process's and this file is its own process.

use psc_core::scenario::{AssetFile, AssetTexts, PriceYear};

#[test]
fn provided_assets_are_complete_once_and_used() {
    let embedded = AssetTexts::of_this_build().unwrap();
    assert_eq!(embedded.0.len(), AssetFile::ALL.len());
    let prices_2021 = PriceYear::Y2021.day_ahead_eur_mwh().unwrap();

    // An incomplete set is refused and changes nothing.
    let mut incomplete = embedded.clone();
    incomplete.0.remove(&AssetFile::H25);
    let err = incomplete.provide().unwrap_err();
    assert_eq!(err.file, "bdew_h25.txt");
    assert_eq!(PriceYear::Y2021.day_ahead_eur_mwh().unwrap(), prices_2021);

    // A complete set with 2021 at 10 EUR/MWh every hour: now the scenarios read it.
    let mut flat = embedded.clone();
    flat.0.insert(
        AssetFile::Smard2021,
        format!("# flat test prices\n{}", "10.00\n".repeat(8760)),
    );
    flat.clone().provide().unwrap();
    let provided = PriceYear::Y2021.day_ahead_eur_mwh().unwrap();
    assert!(
        provided.iter().all(|p| *p == Some(10.0)),
        "{:?}",
        &provided[..3]
    );
    assert_eq!(AssetTexts::of_this_build().unwrap(), flat);

    // The same texts again are accepted, other ones are not.
    flat.provide().unwrap();
    let err = embedded.provide().unwrap_err();
    assert_eq!(err.file, "smard_da_2021.txt");
    assert!(err.message.contains("provided already"), "{err}");
    assert_eq!(PriceYear::Y2021.day_ahead_eur_mwh().unwrap(), provided);
}
