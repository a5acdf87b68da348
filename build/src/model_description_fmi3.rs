//! modelDescription.xml of the FMI 3.0 FMU, generated from the same variable table
//! (`trilayer_fmu::variables`) as the FMI 2.0 one, with the FMI 3.0 shapes:
//!
//! - `instantiationToken` (the FMI 2.0 GUID's place), `fmiVersion="3.0"`;
//! - `<Float64>`, `<Int32>`, `<Boolean>` elements for Real, Integer, Boolean, with the FMI
//!   2.0 names (scalars; `v[3]` is a legal FMI 3.0 name and keeps the FMU readable by
//!   importers without array support);
//! - the independent variable `time` (value reference after the table's last);
//! - `<ModelStructure>` by value reference: `<Output>` with the feed-through
//!   dependencies, `<InitialUnknown>` as in FMI 2.0;
//! - `<CoSimulation>` with the capability flags this FMU has (FMU state get/set and
//!   serialization, variable step size); no `canInterpolateInputs` (FMI 3.0 has no input
//!   derivatives) and no `hasEventMode`.
//!
//! Element order follows fmi3ModelDescription.xsd. A pure function of the table, so the
//! committed file is drift-checked byte for byte with the FMI 2.0 one (`cargo fmu codegen
//! --check`).

use quick_xml::events::{BytesDecl, Event};
use quick_xml::Writer;
use trilayer_fmu::interface::instantiation_token;
use trilayer_fmu::interface::{AUTHOR, CAPABILITIES, DESCRIPTION, MODEL_IDENTIFIER, VERSION};
use trilayer_fmu::variables::time_value_reference;
use trilayer_fmu::variables::{self, Causality, Start, VarType, Variable};

use crate::model_description::{
    comment, empty, fmt_real, number_for, render, write_default_experiment, write_log_categories,
    write_units, Attrs, GENERATION_DATE_AND_TIME,
};

/// Whether the FMI 3.0 FMU declares `<ModelExchange>` (its exports are implemented).
const FMI3_MODEL_EXCHANGE: bool = true;

/// Path of the committed file, relative to the repository root.
pub const PATH: &str = "modelDescription/fmi3/modelDescription.xml";

fn variable_attrs(v: &Variable) -> Attrs {
    let mut a: Attrs = vec![
        ("name", v.name.clone()),
        ("valueReference", v.vr.to_string()),
        ("description", v.description.clone()),
        ("causality", v.causality.fmi_name().into()),
        ("variability", v.variability.fmi_name().into()),
    ];
    if let Some(i) = v.initial {
        a.push(("initial", i.fmi_name().into()));
    }
    if v.ty == VarType::Real {
        if let Some(u) = v.unit {
            a.push(("unit", u.into()));
        }
        if let Some(du) = v.display_unit {
            a.push(("displayUnit", du.into()));
        }
    }
    if let Some(min) = v.min {
        a.push(("min", number_for(v.ty, min)));
    }
    if let Some(max) = v.max {
        a.push(("max", number_for(v.ty, max)));
    }
    if let Some(state) = v.derivative_of {
        a.push(("derivative", state.to_string()));
    }
    if let Some(nominal) = v.nominal {
        a.push(("nominal", fmt_real(nominal)));
    }
    if let Some(start) = v.start {
        let s = match start {
            Start::Real(x) => fmt_real(x),
            Start::Integer(i) => i.to_string(),
            Start::Boolean(b) => b.to_string(),
        };
        a.push(("start", s));
    }
    a
}

fn write_variables(w: &mut Writer<Vec<u8>>, vars: &[Variable]) -> std::io::Result<()> {
    let time: Attrs = vec![
        ("name", "time".into()),
        ("valueReference", time_value_reference().to_string()),
        ("description", "Simulation time".into()),
        ("causality", "independent".into()),
        ("variability", "continuous".into()),
        ("unit", "s".into()),
    ];
    empty(w, "Float64", &time)?;
    for v in vars {
        empty(w, v.ty.fmi3_name(), &variable_attrs(v))?;
    }
    Ok(())
}

/// `valueReference`, `dependencies` / `dependenciesKind` of an output or a state
/// derivative: its exact dependencies on the continuous states and the inputs
/// (`variables::dependencies`), all of kind `dependent`.
fn unknown_with_dependencies(v: &Variable) -> Attrs {
    let deps: Vec<String> = variables::dependencies(v.vr)
        .unwrap_or(&[])
        .iter()
        .map(u32::to_string)
        .collect();
    let kinds: Vec<&str> = deps.iter().map(|_| "dependent").collect();
    vec![
        ("valueReference", v.vr.to_string()),
        ("dependencies", deps.join(" ")),
        ("dependenciesKind", kinds.join(" ")),
    ]
}

/// `<ModelExchange>` (FMI 3.0 §3): the shared capability flags; no event mode needed,
/// no completed-integrator-step work; adjoint derivatives from the same matrices.
fn model_exchange_attrs() -> Attrs {
    let c = &CAPABILITIES;
    let flag = |b: bool| b.to_string();
    vec![
        ("modelIdentifier", MODEL_IDENTIFIER.into()),
        ("needsCompletedIntegratorStep", "false".into()),
        ("canGetAndSetFMUState", flag(c.can_get_and_set_fmu_state)),
        ("canSerializeFMUState", flag(c.can_serialize_fmu_state)),
        (
            "providesDirectionalDerivatives",
            flag(c.provides_directional_derivative),
        ),
        (
            "providesAdjointDerivatives",
            flag(c.provides_directional_derivative),
        ),
    ]
}

fn write_model_structure(w: &mut Writer<Vec<u8>>, vars: &[Variable]) -> std::io::Result<()> {
    w.create_element("ModelStructure")
        .write_inner_content(|w| {
            for v in vars.iter().filter(|v| v.causality == Causality::Output) {
                empty(w, "Output", &unknown_with_dependencies(v))?;
            }
            // In state-vector order: the order of fmi3GetContinuousStates.
            for &vr in variables::derivative_variables() {
                let v = &vars[vr as usize];
                empty(
                    w,
                    "ContinuousStateDerivative",
                    &unknown_with_dependencies(v),
                )?;
            }
            // As in FMI 2.0: outputs with initial calculated, the calculated parameters,
            // the continuous states and their derivatives.
            for v in crate::model_description::initial_unknowns(vars) {
                let mut a: Attrs = vec![("valueReference", v.vr.to_string())];
                if v.zero_at_start {
                    a.push(("dependencies", String::new()));
                    a.push(("dependenciesKind", String::new()));
                }
                empty(w, "InitialUnknown", &a)?;
            }
            Ok(())
        })?;
    Ok(())
}

fn write_document(w: &mut Writer<Vec<u8>>) -> std::io::Result<()> {
    let vars = variables::variables();
    w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))?;
    comment(
        w,
        " generated by cargo fmu codegen from src/variables.rs, do not edit ",
    )?;
    let root: Attrs = vec![
        ("fmiVersion", "3.0".into()),
        ("modelName", MODEL_IDENTIFIER.into()),
        ("instantiationToken", instantiation_token().into()),
        ("description", DESCRIPTION.into()),
        ("author", AUTHOR.into()),
        ("version", VERSION.into()),
        (
            "generationTool",
            format!("fmu-build {}", env!("CARGO_PKG_VERSION")),
        ),
        ("generationDateAndTime", GENERATION_DATE_AND_TIME.into()),
        ("variableNamingConvention", "structured".into()),
    ];
    w.create_element("fmiModelDescription")
        .with_attributes(root.iter().map(|(k, v)| (*k, v.as_str())))
        .write_inner_content(|w| {
            // The flags FMI 3.0 shares with FMI 2.0, from the one list of capabilities;
            // canInterpolateInputs has no FMI 3.0 counterpart, the memory functions are gone.
            let c = &CAPABILITIES;
            let flag = |b: bool| b.to_string();
            let cs: Attrs = vec![
                ("modelIdentifier", MODEL_IDENTIFIER.into()),
                (
                    "canHandleVariableCommunicationStepSize",
                    flag(c.can_handle_variable_communication_step_size),
                ),
                ("canGetAndSetFMUState", flag(c.can_get_and_set_fmu_state)),
                ("canSerializeFMUState", flag(c.can_serialize_fmu_state)),
                (
                    "providesDirectionalDerivatives",
                    flag(c.provides_directional_derivative),
                ),
            ];
            if FMI3_MODEL_EXCHANGE {
                empty(w, "ModelExchange", &model_exchange_attrs())?;
            }
            empty(w, "CoSimulation", &cs)?;
            write_units(w)?;
            write_log_categories(w)?;
            write_default_experiment(w)?;
            w.create_element("ModelVariables")
                .write_inner_content(|w| write_variables(w, vars))?;
            write_model_structure(w, vars)
        })?;
    Ok(())
}

/// The complete text of the FMI 3.0 modelDescription.xml (UTF-8, LF, final newline).
pub fn generate() -> String {
    render(write_document)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_variable_and_time_once_with_its_fmi3_type() {
        let xml = generate();
        let vars = variables::variables();
        for v in vars {
            let needle = format!(
                "<{} name=\"{}\" valueReference=\"{}\"",
                v.ty.fmi3_name(),
                v.name,
                v.vr
            );
            assert_eq!(xml.matches(&needle).count(), 1, "{needle}");
        }
        assert!(xml.contains(&format!(
            "<Float64 name=\"time\" valueReference=\"{}\"",
            vars.len()
        )));
        assert!(!xml.contains("canInterpolateInputs"));
        assert!(!xml.contains("ScalarVariable"));
        let n_out = vars
            .iter()
            .filter(|v| v.causality == Causality::Output)
            .count();
        assert_eq!(xml.matches("<Output ").count(), n_out);
        // The terminal current depends on U and the cell charges, exactly.
        let vr = |name: &str| variables::by_name(name).unwrap().vr.to_string();
        let mut deps = vec![vr("U")];
        deps.extend((1..=5).map(|k| vr(&format!("Q_cell[{k}]"))));
        assert!(xml.contains(&format!(
            "<Output valueReference=\"{}\" dependencies=\"{}\" dependenciesKind=\"{}\"/>",
            vr("i"),
            deps.join(" "),
            ["dependent"; 6].join(" ")
        )));
        assert_eq!(xml.matches("<ContinuousStateDerivative ").count(), 22);
        assert!(xml.contains("<ModelExchange modelIdentifier="));
    }
}
