//! Everything derived from a variable table: the GUID, `modelDescription.xml` and the
//! documentation page. Pure functions of the registry entry; the generator binary
//! (`src/bin/gen_model_description.rs`) writes them to `modelDescription/`.

use std::fmt::Write;

use super::model::ModelEntry;
use super::variable::{Causality, Initial, Value, VarType, Variable};

/// Log categories accepted by `fmi2SetDebugLogging` (and declared in the XML).
pub const LOG_CATEGORIES: &[(&str, &str)] = &[
    (
        "logCalls",
        "Every call of an FMI function, with its arguments",
    ),
    (
        "logStatusWarning",
        "Messages of calls that return fmi2Warning",
    ),
    (
        "logStatusDiscard",
        "Messages of calls that return fmi2Discard",
    ),
    (
        "logStatusError",
        "Messages of calls that return fmi2Error (always logged)",
    ),
    (
        "logStatusFatal",
        "Messages of calls that return fmi2Fatal (always logged)",
    ),
    ("logAll", "All of the above"),
];

/// Units the tables may use, with their SI base-unit exponents
/// `[kg, m, s, A, K, mol, cd, rad]` (factor 1, offset 0 for all).
pub const UNITS: &[(&str, [i8; 8])] = &[
    ("m", [0, 1, 0, 0, 0, 0, 0, 0]),
    ("m2", [0, 2, 0, 0, 0, 0, 0, 0]),
    ("rad", [0, 0, 0, 0, 0, 0, 0, 1]),
    ("s", [0, 0, 1, 0, 0, 0, 0, 0]),
    ("1/s", [0, 0, -1, 0, 0, 0, 0, 0]),
    ("1/s2", [0, 0, -2, 0, 0, 0, 0, 0]),
    ("kg", [1, 0, 0, 0, 0, 0, 0, 0]),
    ("N", [1, 1, -2, 0, 0, 0, 0, 0]),
    ("N.m", [1, 2, -2, 0, 0, 0, 0, 0]),
    ("N.s", [1, 1, -1, 0, 0, 0, 0, 0]),
    ("N.s/m", [1, 0, -1, 0, 0, 0, 0, 0]),
    ("N.m.s", [1, 2, -1, 0, 0, 0, 0, 0]),
    ("N.m.s/rad", [1, 2, -1, 0, 0, 0, 0, -1]),
    ("N/m", [1, 0, -2, 0, 0, 0, 0, 0]),
    ("m/s", [0, 1, -1, 0, 0, 0, 0, 0]),
    ("m/s2", [0, 1, -2, 0, 0, 0, 0, 0]),
    ("m/s3", [0, 1, -3, 0, 0, 0, 0, 0]),
    ("rad/s", [0, 0, -1, 0, 0, 0, 0, 1]),
    ("rad/s2", [0, 0, -2, 0, 0, 0, 0, 1]),
    ("kg.m2", [1, 2, 0, 0, 0, 0, 0, 0]),
    ("kg/m", [1, -1, 0, 0, 0, 0, 0, 0]),
    ("kg.m2/s", [1, 2, -1, 0, 0, 0, 0, 0]),
];

const BASE_UNIT_ATTRS: [&str; 8] = ["kg", "m", "s", "A", "K", "mol", "cd", "rad"];

/// 128-bit FNV-1a.
fn fnv1a128(bytes: &[u8]) -> u128 {
    const OFFSET: u128 = 0x6c62_272e_07bb_0142_62b8_2175_6295_c58d;
    const PRIME: u128 = 0x0000_0000_0100_0000_0000_0000_0000_013b;
    bytes
        .iter()
        .fold(OFFSET, |h, &b| (h ^ b as u128).wrapping_mul(PRIME))
}

/// The bytes the GUID hashes: the identifier and, for every variable, every field that
/// belongs to the binary interface (descriptions and the default experiment do not), with
/// separators so that no two different tables give the same byte string.
fn interface_bytes(entry: &ModelEntry) -> Vec<u8> {
    let mut s = String::new();
    s.push_str(entry.identifier);
    for v in entry.variables {
        let _ = write!(
            s,
            "\x1e{}\x1f{}\x1f{}\x1f{}\x1f{}\x1f{}\x1f{}\x1f{}\x1f{:?}\x1f{}",
            v.name,
            v.vr,
            v.ty.xml_name(),
            v.causality.xml_name(),
            v.variability.xml_name(),
            v.initial.map_or("", Initial::xml_name),
            start_text(v).unwrap_or_default(),
            v.unit.unwrap_or(""),
            v.depends_on,
            v.initially_depends_on_all,
        );
    }
    s.into_bytes()
}

/// The GUID of a model: FNV-1a 128 of its interface, as `{8-4-4-4-12}` hex digits. It changes
/// exactly when the interface does.
pub fn guid(entry: &ModelEntry) -> String {
    let h = fnv1a128(&interface_bytes(entry));
    let x = format!("{:032x}", h);
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &x[0..8],
        &x[8..12],
        &x[12..16],
        &x[16..20],
        &x[20..32]
    )
}

/// Shortest decimal text that parses back to the same f64 (Rust's `Display`).
fn real_text(x: f64) -> String {
    format!("{}", x)
}

fn start_text(v: &Variable) -> Option<String> {
    v.start.map(|s| match s {
        Value::Real(x) => real_text(x),
        Value::Integer(i) => i.to_string(),
        Value::Boolean(b) => b.to_string(),
    })
}

fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            c => out.push(c),
        }
    }
    out
}

/// Checks a table for the rules the XML and the C layer rely on. Returns every problem.
pub fn check_table(entry: &ModelEntry) -> Vec<String> {
    let mut p = Vec::new();
    let vars = entry.variables;
    for (i, v) in vars.iter().enumerate() {
        let n = v.name;
        if vars[..i].iter().any(|o| o.vr == v.vr) {
            p.push(format!("{}: value reference {} used twice", n, v.vr));
        }
        if vars[..i].iter().any(|o| o.name == v.name) {
            p.push(format!("{}: name used twice", n));
        }
        if v.description.is_empty() {
            p.push(format!("{}: no description", n));
        }
        match (v.start, v.ty) {
            (None, _) => {}
            (Some(Value::Real(x)), VarType::Real) if x.is_finite() => {}
            (Some(Value::Integer(_)), VarType::Integer) => {}
            (Some(Value::Boolean(_)), VarType::Boolean) => {}
            (Some(s), t) => p.push(format!("{}: start {:?} does not fit type {:?}", n, s, t)),
        }
        if let Some(u) = v.unit {
            if v.ty != VarType::Real {
                p.push(format!("{}: unit on a non-Real variable", n));
            }
            if !UNITS.iter().any(|(name, _)| *name == u) {
                p.push(format!("{}: unit {} not in xml::UNITS", n, u));
            }
        }
        let needs_start = matches!(v.causality, Causality::Input | Causality::Parameter)
            || matches!(v.initial, Some(Initial::Exact | Initial::Approx));
        if needs_start != v.start.is_some() {
            p.push(format!(
                "{}: start value {} for causality {} / initial {:?}",
                n,
                if v.start.is_some() {
                    "not allowed"
                } else {
                    "required"
                },
                v.causality.xml_name(),
                v.initial
            ));
        }
        if matches!(v.causality, Causality::Input | Causality::Independent) && v.initial.is_some() {
            p.push(format!("{}: initial not allowed on an input", n));
        }
        for d in v.depends_on {
            match vars.iter().find(|o| o.vr == *d) {
                Some(o)
                    if o.causality == Causality::Input
                        || (o.causality == Causality::Parameter
                            && o.initial == Some(Initial::Exact)) => {}
                _ => p.push(format!(
                    "{}: dependency vr {} is not an input or exact parameter",
                    n, d
                )),
            }
        }
        if !v.depends_on.is_empty()
            && !matches!(
                v.causality,
                Causality::Output | Causality::CalculatedParameter
            )
        {
            p.push(format!("{}: dependencies on a non-output", n));
        }
    }
    p
}

/// 1-based index of every vr in the ModelVariables list.
fn index_of(vars: &[Variable], vr: u32) -> usize {
    vars.iter().position(|v| v.vr == vr).map_or(0, |i| i + 1)
}

fn unknown(vars: &[Variable], index: usize, deps: &[usize]) -> String {
    let mut d: Vec<usize> = deps.to_vec();
    d.sort_unstable();
    d.dedup();
    let d: Vec<String> = d.iter().map(usize::to_string).collect();
    let _ = vars;
    format!(
        "      <Unknown index=\"{}\" dependencies=\"{}\"/>\n",
        index,
        d.join(" ")
    )
}

/// `modelDescription.xml` of one model.
pub fn model_description(entry: &ModelEntry) -> String {
    let vars = entry.variables;
    let mut x = String::new();
    x.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let _ = writeln!(
        x,
        "<fmiModelDescription\n  fmiVersion=\"2.0\"\n  modelName=\"{id}\"\n  guid=\"{guid}\"\n  \
         description=\"{desc}\"\n  generationTool=\"quadfmu {ver}\"\n  \
         variableNamingConvention=\"structured\"\n  numberOfEventIndicators=\"0\">",
        id = entry.identifier,
        guid = guid(entry),
        desc = escape(entry.description),
        ver = env!("CARGO_PKG_VERSION"),
    );
    let _ = writeln!(
        x,
        "  <CoSimulation\n    modelIdentifier=\"{}\"\n    needsExecutionTool=\"false\"\n    \
         canHandleVariableCommunicationStepSize=\"true\"\n    canInterpolateInputs=\"false\"\n    \
         maxOutputDerivativeOrder=\"0\"\n    canRunAsynchronuously=\"false\"\n    \
         canBeInstantiatedOnlyOncePerProcess=\"false\"\n    \
         canNotUseMemoryManagementFunctions=\"true\"\n    canGetAndSetFMUstate=\"true\"\n    \
         canSerializeFMUstate=\"true\"\n    providesDirectionalDerivative=\"false\"/>",
        entry.identifier
    );
    let mut used: Vec<&str> = UNITS
        .iter()
        .map(|(u, _)| *u)
        .filter(|u| vars.iter().any(|v| v.unit == Some(u)))
        .collect();
    used.sort_unstable();
    if !used.is_empty() {
        x.push_str("  <UnitDefinitions>\n");
        for u in used {
            let exps = UNITS.iter().find(|(n, _)| *n == u).map(|(_, e)| *e);
            let mut attrs = String::new();
            for (name, e) in BASE_UNIT_ATTRS.iter().zip(exps.unwrap_or_default()) {
                if e != 0 {
                    let _ = write!(attrs, " {}=\"{}\"", name, e);
                }
            }
            let _ = writeln!(
                x,
                "    <Unit name=\"{}\">\n      <BaseUnit{}/>\n    </Unit>",
                escape(u),
                attrs
            );
        }
        x.push_str("  </UnitDefinitions>\n");
    }
    x.push_str("  <LogCategories>\n");
    for (name, desc) in LOG_CATEGORIES {
        let _ = writeln!(
            x,
            "    <Category name=\"{}\" description=\"{}\"/>",
            name,
            escape(desc)
        );
    }
    x.push_str("  </LogCategories>\n");
    let de = entry.default_experiment;
    let _ = writeln!(
        x,
        "  <DefaultExperiment startTime=\"{}\" stopTime=\"{}\" stepSize=\"{}\"/>",
        real_text(de.start),
        real_text(de.stop),
        real_text(de.step)
    );
    x.push_str("  <ModelVariables>\n");
    for (i, v) in vars.iter().enumerate() {
        let _ = writeln!(x, "    <!-- index {} -->", i + 1);
        let _ = write!(
            x,
            "    <ScalarVariable\n      name=\"{}\"\n      valueReference=\"{}\"\n      \
             description=\"{}\"\n      causality=\"{}\"\n      variability=\"{}\"",
            escape(v.name),
            v.vr,
            escape(v.description),
            v.causality.xml_name(),
            v.variability.xml_name()
        );
        if let Some(init) = v.initial {
            let _ = write!(x, "\n      initial=\"{}\"", init.xml_name());
        }
        x.push_str(">\n");
        let _ = write!(x, "      <{}", v.ty.xml_name());
        if let Some(s) = start_text(v) {
            let _ = write!(x, " start=\"{}\"", s);
        }
        if let Some(u) = v.unit {
            let _ = write!(x, " unit=\"{}\"", escape(u));
        }
        x.push_str("/>\n    </ScalarVariable>\n");
    }
    x.push_str("  </ModelVariables>\n");
    x.push_str("  <ModelStructure>\n");
    let deps = |v: &Variable, inputs_only: bool| -> Vec<usize> {
        v.depends_on
            .iter()
            .filter(|d| {
                !inputs_only
                    || vars
                        .iter()
                        .any(|o| o.vr == **d && o.causality == Causality::Input)
            })
            .map(|d| index_of(vars, *d))
            .collect()
    };
    let outputs: Vec<(usize, &Variable)> = vars
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Output)
        .collect();
    if !outputs.is_empty() {
        x.push_str("    <Outputs>\n");
        for (i, v) in &outputs {
            x.push_str(&unknown(vars, i + 1, &deps(v, true)));
        }
        x.push_str("    </Outputs>\n");
    }
    let initial: Vec<(usize, &Variable)> = vars
        .iter()
        .enumerate()
        .filter(|(_, v)| {
            (v.causality == Causality::Output
                && matches!(v.initial, Some(Initial::Approx | Initial::Calculated)))
                || v.causality == Causality::CalculatedParameter
        })
        .collect();
    if !initial.is_empty() {
        x.push_str("    <InitialUnknowns>\n");
        for (i, v) in &initial {
            if v.initially_depends_on_all {
                let _ = writeln!(x, "      <Unknown index=\"{}\"/>", i + 1);
            } else {
                x.push_str(&unknown(vars, i + 1, &deps(v, false)));
            }
        }
        x.push_str("    </InitialUnknowns>\n");
    }
    x.push_str("  </ModelStructure>\n");
    x.push_str("</fmiModelDescription>\n");
    x
}

/// `documentation/index.html` of one model: a table of every variable.
pub fn documentation(entry: &ModelEntry) -> String {
    let mut h = String::new();
    let _ = write!(
        h,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <title>{id}</title>\n<style>table{{border-collapse:collapse}}\
         td,th{{border:1px solid #999;padding:2px 6px;text-align:left}}</style>\n</head>\n\
         <body>\n<h1>{id}</h1>\n<p>{desc}</p>\n<p>FMI 2.0 Co-Simulation, GUID <code>{guid}</code>. \
         Default experiment: start {s} s, stop {e} s, step {st} s.</p>\n<table>\n\
         <tr><th>Name</th><th>vr</th><th>Type</th><th>Causality</th><th>Variability</th>\
         <th>Unit</th><th>Start</th><th>Depends on</th><th>Description</th></tr>\n",
        id = entry.identifier,
        desc = escape(entry.description),
        guid = guid(entry),
        s = real_text(entry.default_experiment.start),
        e = real_text(entry.default_experiment.stop),
        st = real_text(entry.default_experiment.step),
    );
    for v in entry.variables {
        let deps: Vec<&str> = v
            .depends_on
            .iter()
            .filter_map(|d| entry.variables.iter().find(|o| o.vr == *d).map(|o| o.name))
            .collect();
        let _ = writeln!(
            h,
            "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td>\
             <td>{}</td><td>{}</td></tr>",
            escape(v.name),
            v.vr,
            v.ty.xml_name(),
            v.causality.xml_name(),
            v.variability.xml_name(),
            escape(v.unit.unwrap_or("")),
            start_text(v).unwrap_or_default(),
            escape(&deps.join(", ")),
            escape(v.description)
        );
    }
    h.push_str("</table>\n</body>\n</html>\n");
    h
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fmi::models::MODELS;
    use crate::fmi::variable::Variability;

    #[test]
    fn fnv1a128_known_vectors() {
        // Reference values of the FNV-1a 128-bit hash.
        assert_eq!(fnv1a128(b""), 0x6c62272e07bb014262b821756295c58d);
        assert_eq!(fnv1a128(b"a"), 0xd228cb696f1a8caf78912b704e4a8964);
    }

    #[test]
    fn guid_format_and_sensitivity() {
        for m in MODELS {
            let g = guid(m);
            assert_eq!(g.len(), 38);
            assert!(g.starts_with('{') && g.ends_with('}'));
            let dashes: Vec<usize> = g.match_indices('-').map(|(i, _)| i).collect();
            assert_eq!(dashes, vec![9, 14, 19, 24]);
            assert_eq!(g, guid(m), "deterministic");
        }
        static A: [Variable; 1] = [Variable::param_real(0, "k", Variability::Fixed, 1.0).desc("d")];
        static B: [Variable; 1] = [Variable::param_real(0, "k", Variability::Fixed, 2.0).desc("d")];
        static C: [Variable; 1] = [Variable::param_real(0, "k", Variability::Fixed, 1.0).desc("e")];
        let mut e = MODELS[0];
        e.variables = &A;
        let ga = guid(&e);
        e.variables = &B;
        assert_ne!(ga, guid(&e), "start value is part of the interface");
        e.variables = &C;
        assert_eq!(ga, guid(&e), "description is not");
        e.identifier = "Other";
        assert_ne!(ga, guid(&e), "identifier is");
    }

    #[test]
    fn tables_are_consistent() {
        for m in MODELS {
            assert_eq!(check_table(m), Vec::<String>::new(), "{}", m.identifier);
        }
    }

    #[test]
    fn xml_structure() {
        for m in MODELS {
            let x = model_description(m);
            assert!(x.contains(&format!("guid=\"{}\"", guid(m))));
            assert!(x.contains(&format!("modelIdentifier=\"{}\"", m.identifier)));
            assert_eq!(x.matches("<ScalarVariable").count(), m.variables.len());
            for v in m.variables {
                if let Some(u) = v.unit {
                    assert!(x.contains(&format!("<Unit name=\"{}\">", u)), "{}", u);
                }
            }
            for (c, _) in LOG_CATEGORIES {
                assert!(x.contains(&format!("<Category name=\"{}\"", c)));
            }
            assert!(x.contains("canGetAndSetFMUstate=\"true\""));
            assert!(x.contains("<DefaultExperiment"));
        }
    }

    #[test]
    fn passthrough_dependencies_are_listed() {
        let m = MODELS
            .iter()
            .find(|m| m.identifier == "Passthrough")
            .expect("registered");
        let x = model_description(m);
        // y_1 (index 22) depends on u_1, u_5, u_9, u_13 (indices 1 5 9 13) in Outputs and,
        // in InitialUnknowns, also on the parameter gain (index 17).
        assert!(
            x.contains("<Unknown index=\"22\" dependencies=\"1 5 9 13\"/>"),
            "{}",
            x
        );
        assert!(x.contains("<Unknown index=\"22\" dependencies=\"1 5 9 13 17\"/>"));
        // x (a state) has no direct feedthrough.
        assert!(x.contains("<Unknown index=\"26\" dependencies=\"\"/>"));
    }

    #[test]
    fn escaping() {
        assert_eq!(escape("a<b & \"c\""), "a&lt;b &amp; &quot;c&quot;");
    }

    /// The checked-in files must equal what the tables generate.
    #[test]
    fn checked_in_model_descriptions_are_current() {
        let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/modelDescription");
        for m in MODELS {
            for (ext, text) in [("xml", model_description(m)), ("html", documentation(m))] {
                let path = format!("{}/{}.{}", dir, m.identifier, ext);
                let on_disk = std::fs::read_to_string(&path).unwrap_or_default();
                assert!(
                    on_disk == text,
                    "{} is out of date with the variable table of {}: regenerate it with \
                     `cargo run --bin gen_model_description` and commit the result",
                    path,
                    m.identifier
                );
            }
        }
    }
}
