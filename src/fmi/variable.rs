//! The variable table: the one declaration of an FMU's interface. `modelDescription/<Id>.xml`,
//! the GUID, the documentation page and every check of the C layer (type, causality,
//! settable-in-state) are derived from it.

/// Value reference as in the XML and the C API.
pub type ValueReference = u32;

/// Base type of a scalar variable. Strings are not used by any model.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VarType {
    Real,
    Integer,
    Boolean,
}

impl VarType {
    pub const fn xml_name(self) -> &'static str {
        match self {
            VarType::Real => "Real",
            VarType::Integer => "Integer",
            VarType::Boolean => "Boolean",
        }
    }
}

/// FMI 2.0 causality.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    CalculatedParameter,
    Input,
    Output,
    Local,
    Independent,
}

impl Causality {
    pub const fn xml_name(self) -> &'static str {
        match self {
            Causality::Parameter => "parameter",
            Causality::CalculatedParameter => "calculatedParameter",
            Causality::Input => "input",
            Causality::Output => "output",
            Causality::Local => "local",
            Causality::Independent => "independent",
        }
    }
}

/// FMI 2.0 variability (`constant` is not used).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variability {
    Fixed,
    Tunable,
    Discrete,
    Continuous,
}

impl Variability {
    pub const fn xml_name(self) -> &'static str {
        match self {
            Variability::Fixed => "fixed",
            Variability::Tunable => "tunable",
            Variability::Discrete => "discrete",
            Variability::Continuous => "continuous",
        }
    }
}

/// FMI 2.0 `initial` attribute. `None` on a [`Variable`] means the attribute is omitted
/// (required for inputs and the independent variable).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Initial {
    Exact,
    Approx,
    Calculated,
}

impl Initial {
    pub const fn xml_name(self) -> &'static str {
        match self {
            Initial::Exact => "exact",
            Initial::Approx => "approx",
            Initial::Calculated => "calculated",
        }
    }
}

/// A start value; its type must match [`Variable::ty`] (checked by a unit test).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Value {
    Real(f64),
    Integer(i32),
    Boolean(bool),
}

/// One scalar variable. Build it with the `const fn` constructors and modifiers, e.g.
/// `Variable::input_real(0, "u_1", 0.0).unit("m").desc("...")`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Variable {
    pub name: &'static str,
    pub vr: ValueReference,
    pub ty: VarType,
    pub causality: Causality,
    pub variability: Variability,
    pub initial: Option<Initial>,
    pub start: Option<Value>,
    /// Unit name from [`crate::fmi::xml::UNITS`]; Real only.
    pub unit: Option<&'static str>,
    pub description: &'static str,
    /// For outputs (and calculated parameters): the value references of the knowns this
    /// variable depends on directly: inputs (direct feedthrough) and, for the initial
    /// unknowns, parameters. Empty = depends on none (e.g. a state).
    pub depends_on: &'static [ValueReference],
    /// As an initial unknown, this variable depends on every known (all inputs and exact
    /// parameters): the `dependencies` attribute is then omitted from `InitialUnknowns`,
    /// which is how FMI 2.0 says so. `depends_on` still gives the `Outputs` dependencies.
    pub initially_depends_on_all: bool,
}

impl Variable {
    const BASE: Variable = Variable {
        name: "",
        vr: 0,
        ty: VarType::Real,
        causality: Causality::Local,
        variability: Variability::Continuous,
        initial: None,
        start: None,
        unit: None,
        description: "",
        depends_on: &[],
        initially_depends_on_all: false,
    };

    /// A general constructor; prefer the specific ones below.
    pub const fn new(
        vr: ValueReference,
        name: &'static str,
        ty: VarType,
        causality: Causality,
        variability: Variability,
        initial: Option<Initial>,
        start: Option<Value>,
    ) -> Variable {
        Variable {
            name,
            vr,
            ty,
            causality,
            variability,
            initial,
            start,
            ..Variable::BASE
        }
    }

    /// Continuous Real input with a start value.
    pub const fn input_real(vr: ValueReference, name: &'static str, start: f64) -> Variable {
        Variable::new(
            vr,
            name,
            VarType::Real,
            Causality::Input,
            Variability::Continuous,
            None,
            Some(Value::Real(start)),
        )
    }

    /// Discrete Boolean input with a start value.
    pub const fn input_bool(vr: ValueReference, name: &'static str, start: bool) -> Variable {
        Variable::new(
            vr,
            name,
            VarType::Boolean,
            Causality::Input,
            Variability::Discrete,
            None,
            Some(Value::Boolean(start)),
        )
    }

    /// Real parameter (`initial = exact`), fixed or tunable.
    pub const fn param_real(
        vr: ValueReference,
        name: &'static str,
        variability: Variability,
        start: f64,
    ) -> Variable {
        Variable::new(
            vr,
            name,
            VarType::Real,
            Causality::Parameter,
            variability,
            Some(Initial::Exact),
            Some(Value::Real(start)),
        )
    }

    /// Integer parameter (`initial = exact`), fixed or tunable.
    pub const fn param_int(
        vr: ValueReference,
        name: &'static str,
        variability: Variability,
        start: i32,
    ) -> Variable {
        Variable::new(
            vr,
            name,
            VarType::Integer,
            Causality::Parameter,
            variability,
            Some(Initial::Exact),
            Some(Value::Integer(start)),
        )
    }

    /// Boolean parameter (`initial = exact`), fixed or tunable.
    pub const fn param_bool(
        vr: ValueReference,
        name: &'static str,
        variability: Variability,
        start: bool,
    ) -> Variable {
        Variable::new(
            vr,
            name,
            VarType::Boolean,
            Causality::Parameter,
            variability,
            Some(Initial::Exact),
            Some(Value::Boolean(start)),
        )
    }

    /// Output computed by the model (`initial = calculated`, no start value).
    pub const fn output(
        vr: ValueReference,
        name: &'static str,
        ty: VarType,
        variability: Variability,
    ) -> Variable {
        Variable::new(
            vr,
            name,
            ty,
            Causality::Output,
            variability,
            Some(Initial::Calculated),
            None,
        )
    }

    /// Calculated parameter (`initial = calculated`, no start value).
    pub const fn calculated_param(
        vr: ValueReference,
        name: &'static str,
        ty: VarType,
        variability: Variability,
    ) -> Variable {
        Variable::new(
            vr,
            name,
            ty,
            Causality::CalculatedParameter,
            variability,
            Some(Initial::Calculated),
            None,
        )
    }

    pub const fn unit(self, unit: &'static str) -> Variable {
        Variable {
            unit: Some(unit),
            ..self
        }
    }

    pub const fn desc(self, description: &'static str) -> Variable {
        Variable {
            description,
            ..self
        }
    }

    pub const fn depends_on(self, depends_on: &'static [ValueReference]) -> Variable {
        Variable { depends_on, ..self }
    }

    /// See [`Variable::initially_depends_on_all`].
    pub const fn initially_depends_on_all(self) -> Variable {
        Variable {
            initially_depends_on_all: true,
            ..self
        }
    }

    /// Whether the host may set this variable in the given phase (FMI 2.0 CS, section 4.2.4:
    /// inputs always; tunable parameters also during stepping; fixed parameters only before
    /// `fmi2ExitInitializationMode`; everything else never).
    pub fn settable(&self, initialized: bool) -> Result<(), String> {
        match (self.causality, self.variability) {
            (Causality::Input, _) => Ok(()),
            (Causality::Parameter, Variability::Tunable) => Ok(()),
            (Causality::Parameter, _) if !initialized => Ok(()),
            (Causality::Parameter, v) => Err(format!(
                "variable {} (vr {}) has variability {} and cannot be set after \
                 fmi2ExitInitializationMode",
                self.name,
                self.vr,
                v.xml_name()
            )),
            (c, _) => Err(format!(
                "variable {} (vr {}) has causality {} and cannot be set",
                self.name,
                self.vr,
                c.xml_name()
            )),
        }
    }
}

/// The variable with value reference `vr` and base type `ty`, or a message naming the vr.
pub fn lookup(
    table: &'static [Variable],
    vr: ValueReference,
    ty: VarType,
) -> Result<&'static Variable, String> {
    match table.iter().find(|v| v.vr == vr && v.ty == ty) {
        Some(v) => Ok(v),
        None => match table.iter().find(|v| v.vr == vr) {
            Some(v) => Err(format!(
                "vr {} ({}) is of type {}, not {}",
                vr,
                v.name,
                v.ty.xml_name(),
                ty.xml_name()
            )),
            None => Err(format!("unknown value reference {}", vr)),
        },
    }
}
