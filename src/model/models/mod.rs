//! The model adapters, one file per FMU, and the registry of the product models.

use super::adapter::{DefaultExperiment, ModelEntry};
use crate::core::scenario::{CONTROL_STEP, PAPER_DURATION};

pub mod apid;
pub mod asmc;
pub mod controller;
pub mod monitor;
pub mod plant;
pub mod ppasmc;
pub mod reference;

pub use apid::{ApidFmu, ApidPaperFmu};
pub use asmc::{AsmcFmu, AsmcPaperFmu};
pub use plant::PlantFmu;
pub use ppasmc::{PpasmcFmu, PpasmcPaperFmu};
pub use reference::HelixFmu;

/// The default experiment of the paper's FMUs: the metrics window of Tables 1–2 at the control
/// step of the native run.
pub(crate) const PAPER_EXPERIMENT: DefaultExperiment = DefaultExperiment {
    start: 0.0,
    stop: PAPER_DURATION,
    step: CONTROL_STEP,
};

pub static PLANT: ModelEntry = ModelEntry::of::<PlantFmu>();
pub static PPASMC: ModelEntry = ModelEntry::of::<PpasmcFmu>();
pub static ASMC: ModelEntry = ModelEntry::of::<AsmcFmu>();
pub static APID: ModelEntry = ModelEntry::of::<ApidFmu>();
pub static HELIX: ModelEntry = ModelEntry::of::<HelixFmu>();
pub static PPASMC_PAPER: ModelEntry = ModelEntry::of::<PpasmcPaperFmu>();
pub static ASMC_PAPER: ModelEntry = ModelEntry::of::<AsmcPaperFmu>();
pub static APID_PAPER: ModelEntry = ModelEntry::of::<ApidPaperFmu>();

/// Every product model: each ships as its own FMU (whose binary serves only it), the C API
/// serves them all, the generator writes `modelDescription/` for them. The controllers come
/// in two variants (`super::models::controller`): sampled (the default) and `_paper`.
pub static PRODUCTS: [&ModelEntry; 8] = [
    &PLANT,
    &PPASMC,
    &ASMC,
    &APID,
    &HELIX,
    &PPASMC_PAPER,
    &ASMC_PAPER,
    &APID_PAPER,
];

/// The controller FMUs among the products: every one but the plant and the reference.
pub fn controllers() -> impl Iterator<Item = &'static ModelEntry> {
    PRODUCTS
        .iter()
        .copied()
        .filter(|m| !std::ptr::eq(*m, &PLANT) && !std::ptr::eq(*m, &HELIX))
}

/// The product model named `identifier`.
pub fn by_identifier(identifier: &str) -> Option<&'static ModelEntry> {
    PRODUCTS
        .iter()
        .copied()
        .find(|m| m.identifier == identifier)
}

/// Every value finite, or a message naming the first that is not.
pub(crate) fn finite(what: &str, values: &[f64]) -> Result<(), String> {
    match values.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(i) => Err(format!("{what}[{i}] = {} is not finite", values[i])),
    }
}
