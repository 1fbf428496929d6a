//! The FMI 2.0 Co-Simulation instance state machine (standard, section 4.2.4) as a table:
//! each function names the states in which it may be called. One check at entry.

/// Instance states. `StepInProgress` exists in the standard but is never entered: this FMU
/// does not run asynchronously.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum State {
    Instantiated,
    InitializationMode,
    StepComplete,
    StepInProgress,
    StepFailed,
    StepCanceled,
    Terminated,
    Error,
    Fatal,
}

impl State {
    pub const fn name(self) -> &'static str {
        match self {
            State::Instantiated => "instantiated",
            State::InitializationMode => "initializationMode",
            State::StepComplete => "stepComplete",
            State::StepInProgress => "stepInProgress",
            State::StepFailed => "stepFailed",
            State::StepCanceled => "stepCanceled",
            State::Terminated => "terminated",
            State::Error => "error",
            State::Fatal => "fatal",
        }
    }

    const fn bit(self) -> u16 {
        1 << (self as u16)
    }

    /// Stable code for the serialized FMU state.
    pub const fn code(self) -> u8 {
        self as u8
    }

    pub fn from_code(code: u8) -> Option<State> {
        ALL.iter().copied().find(|s| s.code() == code)
    }
}

const ALL: [State; 9] = [
    State::Instantiated,
    State::InitializationMode,
    State::StepComplete,
    State::StepInProgress,
    State::StepFailed,
    State::StepCanceled,
    State::Terminated,
    State::Error,
    State::Fatal,
];

/// A set of states.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct States(u16);

impl States {
    pub const fn contains(self, s: State) -> bool {
        self.0 & s.bit() != 0
    }
}

const fn set(states: &[State]) -> States {
    let mut bits = 0;
    let mut i = 0;
    while i < states.len() {
        bits |= states[i].bit();
        i += 1;
    }
    States(bits)
}

use State::*;

/// Every state but `Fatal`: after a fatal error only `fmi2FreeInstance` is accepted.
const NOT_FATAL: States = set(&[
    Instantiated,
    InitializationMode,
    StepComplete,
    StepInProgress,
    StepFailed,
    StepCanceled,
    Terminated,
    Error,
]);
const GET: States = set(&[
    InitializationMode,
    StepComplete,
    StepFailed,
    StepCanceled,
    Terminated,
    Error,
]);
const SET: States = set(&[Instantiated, InitializationMode, StepComplete]);
const FMU_STATE: States = set(&[
    Instantiated,
    InitializationMode,
    StepComplete,
    StepFailed,
    StepCanceled,
    Terminated,
    Error,
]);
const STATUS: States = set(&[
    StepComplete,
    StepInProgress,
    StepFailed,
    StepCanceled,
    Terminated,
]);

/// The allowed states of one function.
pub struct Rule {
    pub function: &'static str,
    pub allowed: States,
}

/// The table. Functions without an instance (`fmi2GetVersion`, `fmi2GetTypesPlatform`,
/// `fmi2Instantiate`) are not listed.
pub const RULES: &[Rule] = &[
    rule("fmi2SetDebugLogging", NOT_FATAL),
    rule("fmi2FreeInstance", set(&ALL)),
    rule("fmi2SetupExperiment", set(&[Instantiated])),
    rule("fmi2EnterInitializationMode", set(&[Instantiated])),
    rule("fmi2ExitInitializationMode", set(&[InitializationMode])),
    rule(
        "fmi2Terminate",
        set(&[StepComplete, StepFailed, StepCanceled]),
    ),
    rule("fmi2Reset", NOT_FATAL),
    rule("fmi2GetReal", GET),
    rule("fmi2GetInteger", GET),
    rule("fmi2GetBoolean", GET),
    rule("fmi2GetString", GET),
    rule("fmi2SetReal", SET),
    rule("fmi2SetInteger", SET),
    rule("fmi2SetBoolean", SET),
    rule("fmi2SetString", SET),
    rule("fmi2GetFMUstate", FMU_STATE),
    rule("fmi2SetFMUstate", FMU_STATE),
    rule("fmi2FreeFMUstate", FMU_STATE),
    rule("fmi2SerializedFMUstateSize", FMU_STATE),
    rule("fmi2SerializeFMUstate", FMU_STATE),
    rule("fmi2DeSerializeFMUstate", FMU_STATE),
    rule("fmi2GetDirectionalDerivative", GET),
    rule("fmi2SetRealInputDerivatives", SET),
    rule(
        "fmi2GetRealOutputDerivatives",
        set(&[StepComplete, StepFailed, StepCanceled, Terminated, Error]),
    ),
    rule("fmi2DoStep", set(&[StepComplete])),
    rule("fmi2CancelStep", set(&[StepInProgress])),
    rule("fmi2GetStatus", STATUS),
    rule("fmi2GetRealStatus", STATUS),
    rule("fmi2GetIntegerStatus", STATUS),
    rule("fmi2GetBooleanStatus", STATUS),
    rule("fmi2GetStringStatus", STATUS),
];

const fn rule(function: &'static str, allowed: States) -> Rule {
    Rule { function, allowed }
}

/// Whether `function` may be called in `state`. Unknown names are never allowed.
pub fn allowed(function: &str, state: State) -> bool {
    RULES
        .iter()
        .find(|r| r.function == function)
        .is_some_and(|r| r.allowed.contains(state))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_has_no_duplicates() {
        for (i, r) in RULES.iter().enumerate() {
            assert!(
                RULES[i + 1..].iter().all(|o| o.function != r.function),
                "{} listed twice",
                r.function
            );
        }
    }

    #[test]
    fn only_free_instance_after_fatal() {
        for r in RULES {
            assert_eq!(
                r.allowed.contains(Fatal),
                r.function == "fmi2FreeInstance",
                "{}",
                r.function
            );
        }
    }

    #[test]
    fn codes_round_trip() {
        for s in ALL {
            assert_eq!(State::from_code(s.code()), Some(s));
        }
    }
}
