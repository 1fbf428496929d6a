//! Declaring an adapter's variables once: each [`Field`] pairs a [`Variable`] with how to read
//! (and, for inputs and parameters, write) it. The value reference of a field is its position
//! in the table, so the XML, the GUID and the accessors all come from the same line.

use crate::fmi::variable::{Causality, ValueReference, Variable};

/// How the adapter reads and writes one variable.
pub enum Access<M> {
    Real(fn(&M) -> f64, Option<fn(&mut M, f64)>),
    Integer(fn(&M) -> i32, Option<fn(&mut M, i32)>),
    Boolean(fn(&M) -> bool, Option<fn(&mut M, bool)>),
}

/// One declared variable and its accessors.
pub struct Field<M> {
    pub var: Variable,
    pub access: Access<M>,
}

/// The variables of `fields`, with value reference = position (`N` must be `fields.len()`).
pub const fn variables<M, const N: usize>(fields: &[Field<M>]) -> [Variable; N] {
    assert!(fields.len() == N);
    let mut out = [fields[0].var; N];
    let mut i = 0;
    while i < N {
        let mut v = fields[i].var;
        v.vr = i as ValueReference;
        out[i] = v;
        i += 1;
    }
    out
}

/// Marks every output of `vars` as depending, at initialization, on all knowns (a controller's
/// initial outputs depend on its inputs and on every gain).
pub const fn outputs_initially_depend_on_all<const N: usize>(
    mut vars: [Variable; N],
) -> [Variable; N] {
    let mut i = 0;
    while i < N {
        if matches!(vars[i].causality, Causality::Output) {
            vars[i] = vars[i].initially_depends_on_all();
        }
        i += 1;
    }
    vars
}

/// `v` with `unit` attached unless it is empty (dimensionless).
pub const fn with_unit(v: Variable, unit: &'static str) -> Variable {
    if unit.is_empty() {
        v
    } else {
        v.unit(unit)
    }
}

/// Value references `0..N` (for `depends_on` of direct-feedthrough outputs).
pub const fn first_n<const N: usize>() -> [ValueReference; N] {
    let mut out = [0; N];
    let mut i = 0;
    while i < N {
        out[i] = i as ValueReference;
        i += 1;
    }
    out
}

pub fn get_real<M>(fields: &[Field<M>], m: &M, vr: ValueReference) -> Option<f64> {
    match fields.get(vr as usize)?.access {
        Access::Real(get, _) => Some(get(m)),
        _ => None,
    }
}

pub fn set_real<M>(fields: &[Field<M>], m: &mut M, vr: ValueReference, v: f64) -> bool {
    match fields.get(vr as usize).map(|f| &f.access) {
        Some(Access::Real(_, Some(set))) => {
            set(m, v);
            true
        }
        _ => false,
    }
}

pub fn get_integer<M>(fields: &[Field<M>], m: &M, vr: ValueReference) -> Option<i32> {
    match fields.get(vr as usize)?.access {
        Access::Integer(get, _) => Some(get(m)),
        _ => None,
    }
}

pub fn set_integer<M>(fields: &[Field<M>], m: &mut M, vr: ValueReference, v: i32) -> bool {
    match fields.get(vr as usize).map(|f| &f.access) {
        Some(Access::Integer(_, Some(set))) => {
            set(m, v);
            true
        }
        _ => false,
    }
}

pub fn get_boolean<M>(fields: &[Field<M>], m: &M, vr: ValueReference) -> Option<bool> {
    match fields.get(vr as usize)?.access {
        Access::Boolean(get, _) => Some(get(m)),
        _ => None,
    }
}

pub fn set_boolean<M>(fields: &[Field<M>], m: &mut M, vr: ValueReference, v: bool) -> bool {
    match fields.get(vr as usize).map(|f| &f.access) {
        Some(Access::Boolean(_, Some(set))) => {
            set(m, v);
            true
        }
        _ => false,
    }
}

/// Implements the `get_*`/`set_*` methods of [`FmuModel`](crate::fmi::FmuModel) from a
/// field table.
macro_rules! table_accessors {
    ($fields:expr) => {
        fn get_real(&self, vr: ValueReference) -> Option<f64> {
            table::get_real(&$fields, self, vr)
        }
        fn set_real(&mut self, vr: ValueReference, v: f64) -> bool {
            let ok = table::set_real(&$fields, self, vr, v);
            self.invalidate();
            ok
        }
        fn get_integer(&self, vr: ValueReference) -> Option<i32> {
            table::get_integer(&$fields, self, vr)
        }
        fn set_integer(&mut self, vr: ValueReference, v: i32) -> bool {
            let ok = table::set_integer(&$fields, self, vr, v);
            self.invalidate();
            ok
        }
        fn get_boolean(&self, vr: ValueReference) -> Option<bool> {
            table::get_boolean(&$fields, self, vr)
        }
        fn set_boolean(&mut self, vr: ValueReference, v: bool) -> bool {
            let ok = table::set_boolean(&$fields, self, vr, v);
            self.invalidate();
            ok
        }
    };
}
pub(crate) use table_accessors;

/// A fixed Real parameter stored at `self.$root $path`, whose start value is
/// `$default $path` (`$default` has the type of the field `$root`).
macro_rules! real_param {
    ($default:expr, $name:literal, $unit:literal, $desc:literal, $root:ident $($path:tt)*) => {
        table::Field {
            var: table::with_unit(
                Variable::param_real(0, $name, Variability::Fixed, $default $($path)*),
                $unit,
            )
            .desc($desc),
            access: table::Access::Real(|m| m.$root $($path)*, Some(|m, v| m.$root $($path)* = v)),
        }
    };
}
pub(crate) use real_param;

/// A Real input stored at `self.$($path)+` (start 0).
macro_rules! real_input {
    ($name:literal, $unit:literal, $desc:literal, $($path:tt)+) => {
        table::Field {
            var: table::with_unit(Variable::input_real(0, $name, 0.0), $unit).desc($desc),
            access: table::Access::Real(|m| m.$($path)+, Some(|m, v| m.$($path)+ = v)),
        }
    };
}
pub(crate) use real_input;

/// A Real output computed by `$get(&self)`, depending on `$deps` (inputs: direct
/// feedthrough; exact parameters: initial dependencies).
macro_rules! real_output {
    ($name:literal, $unit:literal, $desc:literal, $deps:expr, $get:expr) => {
        table::Field {
            var: table::with_unit(
                Variable::output(0, $name, VarType::Real, Variability::Continuous),
                $unit,
            )
            .desc($desc)
            .depends_on($deps),
            access: table::Access::Real($get, None),
        }
    };
}
pub(crate) use real_output;

/// A Boolean output computed by `$get(&self)`, depending on `$deps`.
macro_rules! bool_output {
    ($name:literal, $desc:literal, $deps:expr, $get:expr) => {
        table::Field {
            var: Variable::output(0, $name, VarType::Boolean, Variability::Discrete)
                .desc($desc)
                .depends_on($deps),
            access: table::Access::Boolean($get, None),
        }
    };
}
pub(crate) use bool_output;

/// A fixed Integer parameter with explicit accessors.
macro_rules! int_param {
    ($name:literal, $desc:literal, $start:expr, $get:expr, $set:expr) => {
        table::Field {
            var: Variable::param_int(0, $name, Variability::Fixed, $start).desc($desc),
            access: table::Access::Integer($get, Some($set)),
        }
    };
}
pub(crate) use int_param;
