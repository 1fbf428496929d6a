//! The trait every model adapter implements, its object-safe view, and the registry entry the
//! session and the C interfaces work from.

use std::sync::OnceLock;

use serde::{de::DeserializeOwned, Serialize};

use super::table::{resolve, Access, Field};
use super::variable::{ValueReference, VarType, Variable};
use crate::core::ControlOutput;

/// `DefaultExperiment` of the model description, in seconds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DefaultExperiment {
    pub start: f64,
    pub stop: f64,
    pub step: f64,
}

/// Why a step did not simply succeed.
#[derive(Debug, Clone, PartialEq)]
pub enum StepFailure {
    /// The step cannot be taken (or went wrong): the instance goes to the error state.
    Error(String),
    /// The step was taken, but the model asks the master to stop here (FMI 2.0 `fmi2Discard`
    /// with `fmi2Terminated`): e.g. the vehicle lost control and the user asked to stop then.
    Terminate(String),
}

/// What a successful step reports: warnings for the host's logger (each becomes one
/// `fmi2Warning` message), empty when all is well.
pub type Warnings = Vec<String>;

/// One model: the adapter between a core object and the two C interfaces (FMI 2.0 and the C
/// API). The generic layer ([`super::session::Session`]) reads and writes the variables
/// through [`Model::FIELDS`] after checking value reference, type, phase and value; the
/// adapter stores values, validates parameters and steps the core.
///
/// `Clone` gives `fmi2GetFMUstate`; `Serialize + DeserializeOwned` (serde_json with
/// `float_roundtrip`, so every finite `f64` round-trips to the bit) gives
/// `fmi2SerializeFMUstate`. The clone and the serialized form hold every internal state.
pub trait Model: Clone + Send + Serialize + DeserializeOwned + 'static {
    /// `modelIdentifier`: the name of the FMU, the binary and the XML file.
    const IDENTIFIER: &'static str;
    /// One-line description for the model description and the documentation.
    const DESCRIPTION: &'static str;
    const DEFAULT_EXPERIMENT: DefaultExperiment;
    /// The single declaration of the interface.
    const FIELDS: &'static [Field<Self>];
    /// The meaning of a serialized state: bump it whenever a state saved by an earlier build
    /// would be read differently, even if the interface (and so the GUID) did not change. A
    /// saved state of another version is refused; `tests/saved_states.rs` fails until the
    /// golden states are regenerated for the new version.
    const STATE_VERSION: u32;

    /// A model holding the start values of [`Model::FIELDS`] (also used by `fmi2Reset`).
    fn new() -> Self;

    /// The time of the current communication point, s: at `fmi2SetupExperiment`, after every
    /// step and after a restore. Models whose outputs depend on time keep it.
    fn set_time(&mut self, _t: f64) {}

    /// Called after every value the host set (for example to drop a cached evaluation).
    fn inputs_changed(&mut self) {}

    /// Called after the host read outputs.
    fn outputs_read(&mut self) {}

    /// Writes a controller's outputs to `out`, exactly what its output variables give (the
    /// native master's read of a sample: one call instead of one per variable); false, and
    /// nothing written, for a model that is not a controller.
    fn control_output(&self, _out: &mut ControlOutput) -> bool {
        false
    }

    /// `fmi2ExitInitializationMode`: validate the parameters and build the core objects.
    fn exit_initialization(&mut self) -> Result<(), String>;

    /// Called after the host set tunable parameters after initialization; on `Err` the whole
    /// set is rolled back.
    fn update_parameters(&mut self) -> Result<(), String> {
        Ok(())
    }

    /// Whether a step of length `h` from `t` can be taken with bounded work; checked before
    /// [`Model::do_step`], and a refusal changes nothing.
    fn check_step(&self, _t: f64, _h: f64) -> Result<(), String> {
        Ok(())
    }

    /// Advance from `t` to `t + h` (`h > 0`, `t + h` finite, checked by the caller).
    fn do_step(&mut self, t: f64, h: f64) -> Result<Warnings, StepFailure>;

    /// A state restored from a snapshot is untrusted: check it as strictly as initialization
    /// does (parameters, finiteness and bounds of every state). `initialized` says whether the
    /// restored phase is after `fmi2ExitInitializationMode`.
    fn validate_restored(&self, initialized: bool) -> Result<(), String>;
}

/// A getter's refusal: the value reference, and its value if the model provides it but it is
/// not finite.
pub type Refused<T> = (ValueReference, Option<T>);

/// Object-safe view of a [`Model`], implemented for every one. Getters and setters take
/// value references the caller has already checked, and move a whole slice per call (one
/// dynamic call per exchange, not per value). A getter stops at the first value reference the
/// model does not provide, `Err((vr, None))`, or whose Real is not finite, `Err((vr,
/// Some(value)))`, and writes nothing of it; a setter stops at the first it does not accept,
/// `Err(vr)`, having set the ones before it.
pub trait DynModel: Send {
    fn get_reals(&self, vrs: &[ValueReference], out: &mut [f64]) -> Result<(), Refused<f64>>;
    fn set_reals(&mut self, vrs: &[ValueReference], values: &[f64]) -> Result<(), ValueReference>;
    fn get_integers(&self, vrs: &[ValueReference], out: &mut [i32]) -> Result<(), Refused<i32>>;
    fn set_integers(
        &mut self,
        vrs: &[ValueReference],
        values: &[i32],
    ) -> Result<(), ValueReference>;
    fn get_booleans(&self, vrs: &[ValueReference], out: &mut [bool]) -> Result<(), Refused<bool>>;
    fn set_booleans(
        &mut self,
        vrs: &[ValueReference],
        values: &[bool],
    ) -> Result<(), ValueReference>;
    /// The value of `vr`, finite or not (`None`: not provided).
    fn get_real(&self, vr: ValueReference) -> Option<f64> {
        let mut v = [0.0];
        match self.get_reals(&[vr], &mut v) {
            Ok(()) => Some(v[0]),
            Err((_, refused)) => refused,
        }
    }
    fn set_real(&mut self, vr: ValueReference, value: f64) -> bool {
        self.set_reals(&[vr], &[value]).is_ok()
    }
    fn get_integer(&self, vr: ValueReference) -> Option<i32> {
        let mut v = [0];
        self.get_integers(&[vr], &mut v).ok().map(|()| v[0])
    }
    fn set_integer(&mut self, vr: ValueReference, value: i32) -> bool {
        self.set_integers(&[vr], &[value]).is_ok()
    }
    fn get_boolean(&self, vr: ValueReference) -> Option<bool> {
        let mut v = [false];
        self.get_booleans(&[vr], &mut v).ok().map(|()| v[0])
    }
    fn set_boolean(&mut self, vr: ValueReference, value: bool) -> bool {
        self.set_booleans(&[vr], &[value]).is_ok()
    }
    fn set_time(&mut self, t: f64);
    fn outputs_read(&mut self);
    fn control_output(&self, out: &mut ControlOutput) -> bool;
    fn exit_initialization(&mut self) -> Result<(), String>;
    fn update_parameters(&mut self) -> Result<(), String>;
    fn check_step(&self, t: f64, h: f64) -> Result<(), String>;
    fn do_step(&mut self, t: f64, h: f64) -> Result<Warnings, StepFailure>;
    fn validate_restored(&self, initialized: bool) -> Result<(), String>;
    fn clone_box(&self) -> Box<dyn DynModel>;
    /// The model as JSON; an error if a value would not come back (a non-finite `f64`).
    fn to_json(&self) -> Result<Vec<u8>, String>;
}

fn field<M: Model>(vr: ValueReference) -> Option<&'static Field<M>> {
    M::FIELDS.get(usize::try_from(vr).ok()?)
}

/// The getter of a field's access, if it has one of this type.
type Getter<M, T> = fn(&Access<M>) -> Option<fn(&M) -> T>;
/// The setter of a field's access, if it has one of this type.
type Setter<M, T> = fn(&Access<M>) -> Option<fn(&mut M, T)>;

/// `out[i]` = the value of `vrs[i]`, through the accessor `getter` finds in its field, up to
/// the first that is missing or not `sane`.
fn read_fields<M: Model, T: Copy>(
    model: &M,
    vrs: &[ValueReference],
    out: &mut [T],
    getter: Getter<M, T>,
    sane: fn(T) -> bool,
) -> Result<(), Refused<T>> {
    for (o, &vr) in out.iter_mut().zip(vrs) {
        let get = field::<M>(vr)
            .and_then(|f| getter(&f.access))
            .ok_or((vr, None))?;
        let v = get(model);
        if !sane(v) {
            return Err((vr, Some(v)));
        }
        *o = v;
    }
    Ok(())
}

/// Sets `vrs[i]` to `values[i]` through the accessor `setter` finds, up to the first it does
/// not find; then [`Model::inputs_changed`], once, if any was set.
fn write_fields<M: Model, T: Copy>(
    model: &mut M,
    vrs: &[ValueReference],
    values: &[T],
    setter: Setter<M, T>,
) -> Result<(), ValueReference> {
    let mut result = Ok(());
    let mut written = 0;
    for (&v, &vr) in values.iter().zip(vrs) {
        match field::<M>(vr).and_then(|f| setter(&f.access)) {
            Some(set) => set(model, v),
            None => {
                result = Err(vr);
                break;
            }
        }
        written += 1;
    }
    if written > 0 {
        model.inputs_changed();
    }
    result
}

impl<M: Model> DynModel for M {
    fn get_reals(&self, vrs: &[ValueReference], out: &mut [f64]) -> Result<(), Refused<f64>> {
        read_fields(
            self,
            vrs,
            out,
            |a| match a {
                Access::Real(get, _) => Some(*get),
                _ => None,
            },
            f64::is_finite,
        )
    }
    fn set_reals(&mut self, vrs: &[ValueReference], values: &[f64]) -> Result<(), ValueReference> {
        write_fields(self, vrs, values, |a| match a {
            Access::Real(_, set) => *set,
            _ => None,
        })
    }
    fn get_integers(&self, vrs: &[ValueReference], out: &mut [i32]) -> Result<(), Refused<i32>> {
        read_fields(
            self,
            vrs,
            out,
            |a| match a {
                Access::Integer(get, _) => Some(*get),
                _ => None,
            },
            |_| true,
        )
    }
    fn set_integers(
        &mut self,
        vrs: &[ValueReference],
        values: &[i32],
    ) -> Result<(), ValueReference> {
        write_fields(self, vrs, values, |a| match a {
            Access::Integer(_, set) => *set,
            _ => None,
        })
    }
    fn get_booleans(&self, vrs: &[ValueReference], out: &mut [bool]) -> Result<(), Refused<bool>> {
        read_fields(
            self,
            vrs,
            out,
            |a| match a {
                Access::Boolean(get, _) => Some(*get),
                _ => None,
            },
            |_| true,
        )
    }
    fn set_booleans(
        &mut self,
        vrs: &[ValueReference],
        values: &[bool],
    ) -> Result<(), ValueReference> {
        write_fields(self, vrs, values, |a| match a {
            Access::Boolean(_, set) => *set,
            _ => None,
        })
    }
    fn set_time(&mut self, t: f64) {
        Model::set_time(self, t)
    }
    fn outputs_read(&mut self) {
        Model::outputs_read(self)
    }
    fn control_output(&self, out: &mut ControlOutput) -> bool {
        Model::control_output(self, out)
    }
    fn exit_initialization(&mut self) -> Result<(), String> {
        Model::exit_initialization(self)
    }
    fn update_parameters(&mut self) -> Result<(), String> {
        Model::update_parameters(self)
    }
    fn check_step(&self, t: f64, h: f64) -> Result<(), String> {
        Model::check_step(self, t, h)
    }
    fn do_step(&mut self, t: f64, h: f64) -> Result<Warnings, StepFailure> {
        Model::do_step(self, t, h)
    }
    fn validate_restored(&self, initialized: bool) -> Result<(), String> {
        Model::validate_restored(self, initialized)
    }
    fn clone_box(&self) -> Box<dyn DynModel> {
        Box::new(self.clone())
    }
    fn to_json(&self) -> Result<Vec<u8>, String> {
        let bytes = serde_json::to_vec(self).map_err(|e| e.to_string())?;
        // serde_json writes a non-finite f64 as `null`, which would not come back: refuse
        // here rather than produce a state that cannot be restored.
        serde_json::from_slice::<M>(&bytes)
            .map_err(|e| format!("state cannot be serialized exactly (non-finite value?): {e}"))?;
        Ok(bytes)
    }
}

/// Reads a model from its JSON form.
pub type FromJson = fn(&[u8]) -> Result<Box<dyn DynModel>, String>;

/// A registry entry: everything the generic layer needs about one model type. Lives in a
/// `static` (it caches the resolved table and the GUID).
pub struct ModelEntry {
    pub identifier: &'static str,
    pub description: &'static str,
    pub default_experiment: DefaultExperiment,
    pub state_version: u32,
    /// A fresh model holding the start values.
    pub create: fn() -> Box<dyn DynModel>,
    /// A model from its JSON form (not yet validated: see [`DynModel::validate_restored`]).
    pub from_json: FromJson,
    resolve: fn() -> Result<Vec<Variable>, String>,
    variables: OnceLock<Vec<Variable>>,
    guid: OnceLock<String>,
}

fn create<M: Model>() -> Box<dyn DynModel> {
    Box::new(M::new())
}

fn from_json<M: Model>(bytes: &[u8]) -> Result<Box<dyn DynModel>, String> {
    let m: M = serde_json::from_slice(bytes).map_err(|e| e.to_string())?;
    Ok(Box::new(m))
}

fn resolve_fields<M: Model>() -> Result<Vec<Variable>, String> {
    resolve(M::FIELDS).map_err(|e| format!("{}: {e}", M::IDENTIFIER))
}

impl ModelEntry {
    pub const fn of<M: Model>() -> ModelEntry {
        ModelEntry {
            identifier: M::IDENTIFIER,
            description: M::DESCRIPTION,
            default_experiment: M::DEFAULT_EXPERIMENT,
            state_version: M::STATE_VERSION,
            create: create::<M>,
            from_json: from_json::<M>,
            resolve: resolve_fields::<M>,
            variables: OnceLock::new(),
            guid: OnceLock::new(),
        }
    }

    /// The table resolved into variables (built once). A table that does not resolve is a bug
    /// that the registry's unit test catches; it would panic here, inside the caller's
    /// `catch_unwind`.
    pub fn variables(&self) -> &[Variable] {
        self.variables
            .get_or_init(|| (self.resolve)().unwrap_or_else(|e| panic!("{e}")))
    }

    /// Whether the table resolves (for the registry test).
    pub fn try_resolve(&self) -> Result<Vec<Variable>, String> {
        (self.resolve)()
    }

    /// The GUID derived from the interface (see [`super::guid`]).
    pub fn guid(&self) -> &str {
        self.guid
            .get_or_init(|| super::guid::guid(self.identifier, self.variables()))
    }

    /// The variable named `name`.
    pub fn find(&self, name: &str) -> Option<&Variable> {
        self.variables().iter().find(|v| v.name == name)
    }

    /// The variable with value reference `vr` and base type `ty`, or a message naming it.
    pub fn lookup(&self, vr: ValueReference, ty: VarType) -> Result<&Variable, String> {
        match self.variables().get(vr as usize) {
            Some(v) if v.ty == ty => Ok(v),
            Some(v) => Err(format!(
                "{} is of type {}, not {}",
                v.label(),
                v.ty.xml_name(),
                ty.xml_name()
            )),
            None => Err(format!(
                "unknown value reference {vr} ({} has {} variables)",
                self.identifier,
                self.variables().len()
            )),
        }
    }
}
