//! FMI 2.0 Co-Simulation export layer: the only module of the crate with `extern "C"` and
//! `unsafe`. One cdylib serves every model; each FMU ships it renamed to
//! `<modelIdentifier>.so` and `fmi2Instantiate` picks the model by the GUID it is given.
//!
//! - [`variable`]: the variable table, the single declaration of an interface;
//! - [`model`]: the [`FmuModel`] trait each adapter implements, and its object-safe wrapper;
//! - [`models`]: the adapters and the registry [`models::MODELS`];
//! - [`xml`]: GUID, `modelDescription.xml` and documentation derived from a table;
//! - [`state`]: the FMI 2.0 CS state machine as a table;
//! - [`api`]: the exported C functions, each behind one guard (nulls, state, panics);
//! - [`types`]: the C types of the standard's headers.
//!
//! # Adding an FMU
//!
//! 1. Write `src/fmi/models/<name>.rs` with a type implementing [`FmuModel`];
//! 2. add `pub mod <name>;` and `ModelEntry::of::<name::Type>()` to `src/fmi/models/mod.rs`;
//! 3. run `cargo run --bin gen_model_description` and commit `modelDescription/<Id>.*`;
//!    `make fmus` packages every registered model.
//!
//! The unit tests check every registered table (unique value references and names, start
//! values, units, dependencies), that the adapter handles every variable of its table and
//! starts at the declared start values, and that the checked-in XML is current.
//!
//! # Example adapter
//!
//! ```
//! use quadfmu::fmi::model::{DefaultExperiment, FmuModel};
//! use quadfmu::fmi::variable::{ValueReference, VarType, Variability, Variable};
//! use serde::{Deserialize, Serialize};
//!
//! /// y = k * u, with a tunable gain k > 0.
//! #[derive(Clone, Serialize, Deserialize)]
//! struct Gain { k: f64, u: f64 }
//!
//! impl FmuModel for Gain {
//!     const IDENTIFIER: &'static str = "Gain";
//!     const DESCRIPTION: &'static str = "y = k u";
//!     const VARIABLES: &'static [Variable] = &[
//!         Variable::param_real(0, "k", Variability::Tunable, 2.0).desc("Gain, > 0"),
//!         Variable::input_real(1, "u", 0.0).unit("m").desc("Input"),
//!         Variable::output(2, "y", VarType::Real, Variability::Continuous)
//!             .unit("m").desc("Output").depends_on(&[1, 0]),
//!     ];
//!     const DEFAULT_EXPERIMENT: DefaultExperiment =
//!         DefaultExperiment { start: 0.0, stop: 1.0, step: 0.01 };
//!     fn new() -> Self { Gain { k: 2.0, u: 0.0 } }
//!     fn get_real(&self, vr: ValueReference) -> Option<f64> {
//!         match vr { 0 => Some(self.k), 1 => Some(self.u), 2 => Some(self.k * self.u), _ => None }
//!     }
//!     fn set_real(&mut self, vr: ValueReference, v: f64) -> bool {
//!         match vr { 0 => self.k = v, 1 => self.u = v, _ => return false }
//!         true
//!     }
//!     fn exit_initialization(&mut self) -> Result<(), String> { self.update_parameters() }
//!     fn update_parameters(&mut self) -> Result<(), String> {
//!         if self.k > 0.0 { Ok(()) } else { Err(format!("k must be > 0, got {}", self.k)) }
//!     }
//!     fn do_step(&mut self, _t: f64, _h: f64) -> Result<(), String> { Ok(()) }
//! }
//! ```
//!
//! A real adapter holds the core objects (e.g. an `Option<Controller>` built in
//! `exit_initialization` from the parameter fields), maps inputs/outputs in `get_*`/`set_*`
//! and calls the core in `do_step`; it must not assume `exit_initialization` ran before a
//! `get_*` (the host may read outputs in initialization mode).
//!
//! Test hook: the `Passthrough` model's `fault_injection` parameter makes `do_step` panic (1)
//! or fail (2), or `exit_initialization` fail (3); see [`models::passthrough`].

pub mod api;
pub(crate) mod cslice;
pub mod model;
pub mod models;
pub mod state;
pub mod types;
pub mod variable;
pub mod xml;

pub use model::{DefaultExperiment, FmuModel, ModelEntry};
pub use variable::{Causality, Initial, ValueReference, VarType, Variability, Variable};
