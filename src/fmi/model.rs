//! The adapter trait every FMU implements, and the object-safe wrapper the C layer dispatches
//! through.

use serde::{de::DeserializeOwned, Serialize};

use super::variable::{ValueReference, Variable};

/// `DefaultExperiment` of the model description, in seconds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DefaultExperiment {
    pub start: f64,
    pub stop: f64,
    pub step: f64,
}

/// One FMU: the adapter between the FMI layer and the core objects. See the module docs of
/// [`crate::fmi`] for an example.
///
/// The generic layer has already checked, before calling `get_*`/`set_*`, that the value
/// reference exists in [`FmuModel::VARIABLES`] with that base type, that it may be set in the
/// current state, and (for Real) that the value is finite. The adapter only stores and
/// returns values. Returning `None`/`false` means the adapter does not handle a variable
/// of its own table: a bug, reported as `fmi2Error` (and caught by the conformance unit test).
///
/// `Clone` is used for `fmi2GetFMUstate`/`fmi2SetFMUstate`; `Serialize + DeserializeOwned`
/// (serde_json with `float_roundtrip`, so every finite `f64` round-trips to the bit) for
/// `fmi2SerializeFMUstate`. The clone and the serialized form must hold every internal state.
pub trait FmuModel: Clone + Send + Serialize + DeserializeOwned + 'static {
    /// `modelIdentifier`: the name of the FMU, the binary and the XML file.
    const IDENTIFIER: &'static str;
    /// One-line description for the model description and the documentation.
    const DESCRIPTION: &'static str;
    /// The single declaration of the interface.
    const VARIABLES: &'static [Variable];
    const DEFAULT_EXPERIMENT: DefaultExperiment;

    /// A model holding the start values of [`FmuModel::VARIABLES`] (also used by `fmi2Reset`).
    fn new() -> Self;

    fn get_real(&self, vr: ValueReference) -> Option<f64>;
    fn set_real(&mut self, vr: ValueReference, value: f64) -> bool;
    fn get_integer(&self, _vr: ValueReference) -> Option<i32> {
        None
    }
    fn set_integer(&mut self, _vr: ValueReference, _value: i32) -> bool {
        false
    }
    fn get_boolean(&self, _vr: ValueReference) -> Option<bool> {
        None
    }
    fn set_boolean(&mut self, _vr: ValueReference, _value: bool) -> bool {
        false
    }

    /// `fmi2SetupExperiment`: the time of the first communication point, s. Models whose
    /// outputs depend on time take it here (default: nothing to do).
    fn set_start_time(&mut self, _start: f64) {}

    /// `fmi2ExitInitializationMode`: validate the parameters and build the core objects.
    /// An `Err` becomes a logged `fmi2Error` and the instance goes to the error state.
    fn exit_initialization(&mut self) -> Result<(), String>;

    /// Called after the host set tunable parameters during stepping. On `Err` the whole
    /// `fmi2Set*` call is rolled back and returns `fmi2Error`.
    fn update_parameters(&mut self) -> Result<(), String> {
        Ok(())
    }

    /// Advance from `t` to `t + h` (`h > 0`, finite, checked by the caller).
    fn do_step(&mut self, t: f64, h: f64) -> Result<(), String>;
}

/// Object-safe view of an [`FmuModel`], implemented for every one.
pub trait DynModel: Send {
    fn get_real(&self, vr: ValueReference) -> Option<f64>;
    fn set_real(&mut self, vr: ValueReference, value: f64) -> bool;
    fn get_integer(&self, vr: ValueReference) -> Option<i32>;
    fn set_integer(&mut self, vr: ValueReference, value: i32) -> bool;
    fn get_boolean(&self, vr: ValueReference) -> Option<bool>;
    fn set_boolean(&mut self, vr: ValueReference, value: bool) -> bool;
    fn set_start_time(&mut self, start: f64);
    fn exit_initialization(&mut self) -> Result<(), String>;
    fn update_parameters(&mut self) -> Result<(), String>;
    fn do_step(&mut self, t: f64, h: f64) -> Result<(), String>;
    fn clone_box(&self) -> Box<dyn DynModel>;
    fn to_bytes(&self) -> Result<Vec<u8>, String>;
    /// A new model of the same type from [`DynModel::to_bytes`] output.
    fn load_bytes(&self, bytes: &[u8]) -> Result<Box<dyn DynModel>, String>;
}

impl<M: FmuModel> DynModel for M {
    fn get_real(&self, vr: ValueReference) -> Option<f64> {
        FmuModel::get_real(self, vr)
    }
    fn set_real(&mut self, vr: ValueReference, value: f64) -> bool {
        FmuModel::set_real(self, vr, value)
    }
    fn get_integer(&self, vr: ValueReference) -> Option<i32> {
        FmuModel::get_integer(self, vr)
    }
    fn set_integer(&mut self, vr: ValueReference, value: i32) -> bool {
        FmuModel::set_integer(self, vr, value)
    }
    fn get_boolean(&self, vr: ValueReference) -> Option<bool> {
        FmuModel::get_boolean(self, vr)
    }
    fn set_boolean(&mut self, vr: ValueReference, value: bool) -> bool {
        FmuModel::set_boolean(self, vr, value)
    }
    fn set_start_time(&mut self, start: f64) {
        FmuModel::set_start_time(self, start)
    }
    fn exit_initialization(&mut self) -> Result<(), String> {
        FmuModel::exit_initialization(self)
    }
    fn update_parameters(&mut self) -> Result<(), String> {
        FmuModel::update_parameters(self)
    }
    fn do_step(&mut self, t: f64, h: f64) -> Result<(), String> {
        FmuModel::do_step(self, t, h)
    }
    fn clone_box(&self) -> Box<dyn DynModel> {
        Box::new(self.clone())
    }
    fn to_bytes(&self) -> Result<Vec<u8>, String> {
        let bytes = serde_json::to_vec(self).map_err(|e| e.to_string())?;
        // serde_json writes a non-finite f64 as `null`, which would not come back: refuse
        // here rather than produce a state that cannot be restored.
        serde_json::from_slice::<M>(&bytes).map_err(|e| {
            format!(
                "state cannot be serialized exactly (non-finite value?): {}",
                e
            )
        })?;
        Ok(bytes)
    }
    fn load_bytes(&self, bytes: &[u8]) -> Result<Box<dyn DynModel>, String> {
        let m: M = serde_json::from_slice(bytes).map_err(|e| e.to_string())?;
        Ok(Box::new(m))
    }
}

/// A registry entry: everything the generic layer needs about one model type.
#[derive(Clone, Copy)]
pub struct ModelEntry {
    pub identifier: &'static str,
    pub description: &'static str,
    pub variables: &'static [Variable],
    pub default_experiment: DefaultExperiment,
    pub create: fn() -> Box<dyn DynModel>,
}

fn create<M: FmuModel>() -> Box<dyn DynModel> {
    Box::new(M::new())
}

impl ModelEntry {
    pub const fn of<M: FmuModel>() -> ModelEntry {
        ModelEntry {
            identifier: M::IDENTIFIER,
            description: M::DESCRIPTION,
            variables: M::VARIABLES,
            default_experiment: M::DEFAULT_EXPERIMENT,
            create: create::<M>,
        }
    }

    /// The GUID derived from the interface (see [`crate::fmi::xml::guid`]).
    pub fn guid(&self) -> String {
        super::xml::guid(self)
    }
}
