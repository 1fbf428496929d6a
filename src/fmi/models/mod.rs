//! The model adapters and the registry. Adding an FMU: one adapter file here (a type
//! implementing [`FmuModel`](super::model::FmuModel)), its `mod` line and one line in
//! [`MODELS`].

use super::model::{DefaultExperiment, ModelEntry};
use crate::core::scenario::{CONTROL_STEP, PAPER_DURATION};

/// The default experiment of the paper's FMUs: the metrics window of Tables 1–2 at the control
/// step of the native run.
pub(crate) const PAPER_EXPERIMENT: DefaultExperiment = DefaultExperiment {
    start: 0.0,
    stop: PAPER_DURATION,
    step: CONTROL_STEP,
};

pub mod controllers;
pub mod passthrough;
pub mod plant;
pub mod reference;
pub(crate) mod table;

/// Every FMU this library serves; `fmi2Instantiate` picks one by GUID, the generator and the
/// packager iterate over it.
pub static MODELS: &[ModelEntry] = &[
    ModelEntry::of::<plant::PlantFmu>(),
    ModelEntry::of::<controllers::PpasmcFmu>(),
    ModelEntry::of::<controllers::AsmcFmu>(),
    ModelEntry::of::<controllers::ApidFmu>(),
    ModelEntry::of::<reference::HelixFmu>(),
    ModelEntry::of::<passthrough::Passthrough>(),
];

/// The entry whose GUID is `guid`.
pub fn by_guid(guid: &str) -> Option<&'static ModelEntry> {
    MODELS.iter().find(|m| m.guid() == guid)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fmi::variable::{Causality, Value, VarType};

    /// Every adapter handles every variable of its table, and `new()` holds the start values.
    #[test]
    fn adapters_conform_to_their_tables() {
        for m in MODELS {
            let mut model = (m.create)();
            for v in m.variables {
                let id = format!("{}.{} (vr {})", m.identifier, v.name, v.vr);
                match v.ty {
                    VarType::Real => {
                        let got = model.get_real(v.vr);
                        assert!(got.is_some(), "{}: get_real not handled", id);
                        if let Some(Value::Real(s)) = v.start {
                            assert_eq!(got.map(f64::to_bits), Some(s.to_bits()), "{}", id);
                        }
                    }
                    VarType::Integer => {
                        let got = model.get_integer(v.vr);
                        assert!(got.is_some(), "{}: get_integer not handled", id);
                        if let Some(Value::Integer(s)) = v.start {
                            assert_eq!(got, Some(s), "{}", id);
                        }
                    }
                    VarType::Boolean => {
                        let got = model.get_boolean(v.vr);
                        assert!(got.is_some(), "{}: get_boolean not handled", id);
                        if let Some(Value::Boolean(s)) = v.start {
                            assert_eq!(got, Some(s), "{}", id);
                        }
                    }
                }
                if matches!(v.causality, Causality::Input | Causality::Parameter) {
                    let ok = match v.start {
                        Some(Value::Real(s)) => model.set_real(v.vr, s),
                        Some(Value::Integer(s)) => model.set_integer(v.vr, s),
                        Some(Value::Boolean(s)) => model.set_boolean(v.vr, s),
                        None => false,
                    };
                    assert!(ok, "{}: set not handled", id);
                }
            }
        }
    }

    #[test]
    fn guids_are_distinct_and_found() {
        for (i, m) in MODELS.iter().enumerate() {
            assert!(MODELS[..i].iter().all(|o| o.guid() != m.guid()));
            assert!(MODELS[..i].iter().all(|o| o.identifier != m.identifier));
            assert_eq!(by_guid(&m.guid()).map(|e| e.identifier), Some(m.identifier));
        }
        assert!(by_guid("{00000000-0000-0000-0000-000000000000}").is_none());
    }
}
