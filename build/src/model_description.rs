//! modelDescription.xml, generated from the variable table `trilayer_fmu::variables`.
//!
//! Element order follows fmi2ModelDescription.xsd (docs/importers.md, item 8): ModelExchange, CoSimulation,
//! UnitDefinitions, LogCategories, DefaultExperiment, ModelVariables, ModelStructure.
//! The text is a pure function of the table and `trilayer_fmu::interface`, so the committed
//! file can be drift-checked byte for byte (`cargo fmu codegen --check`).

use quick_xml::events::{BytesDecl, BytesText, Event};
use quick_xml::Writer;
use trilayer_fmu::interface::{
    AUTHOR, CAPABILITIES, DEFAULT_EXPERIMENT, DESCRIPTION, MODEL_IDENTIFIER, VERSION,
};
use trilayer_fmu::variables::{self, Causality, Initial, Start, VarType, Variable, UNITS};

use crate::log_categories::LOG_CATEGORIES;

/// Path of the committed file, relative to the repository root.
pub const PATH: &str = "modelDescription/modelDescription.xml";

/// Fixed so that the file (and the FMU) is reproducible: the date of this interface
/// revision. Change it together with the interface (the GUID changes by itself).
pub const GENERATION_DATE_AND_TIME: &str = "2026-12-14T00:00:00Z";

/// A number as xs:double text: the shortest text that reads back as the same f64.
pub fn fmt_real(x: f64) -> String {
    let s = format!("{x:?}");
    match s.strip_suffix(".0") {
        Some(int) => int.to_string(),
        None => s,
    }
}

/// The 1-based index of a variable in `<ModelVariables>` (value reference = position).
fn index_of(v: &Variable) -> usize {
    v.vr as usize + 1
}

pub type Attrs = Vec<(&'static str, String)>;

pub fn empty(w: &mut Writer<Vec<u8>>, name: &str, attrs: &Attrs) -> std::io::Result<()> {
    w.create_element(name)
        .with_attributes(attrs.iter().map(|(k, v)| (*k, v.as_str())))
        .write_empty()?;
    Ok(())
}

pub fn comment(w: &mut Writer<Vec<u8>>, text: &str) -> std::io::Result<()> {
    w.write_event(Event::Comment(BytesText::from_escaped(text)))
}

fn type_element(v: &Variable) -> (&'static str, Attrs) {
    let mut a: Attrs = Vec::new();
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
        a.push(("derivative", (state + 1).to_string()));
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
    (v.ty.fmi_name(), a)
}

/// min/max are f64 in the table; an Integer's must be written as xs:int.
pub fn number_for(ty: VarType, x: f64) -> String {
    match ty {
        VarType::Integer => format!("{}", x as i64),
        _ => fmt_real(x),
    }
}

fn write_variables(w: &mut Writer<Vec<u8>>, vars: &[Variable]) -> std::io::Result<()> {
    for v in vars {
        comment(w, &format!(" index {} ", index_of(v)))?;
        let mut attrs: Attrs = vec![
            ("name", v.name.clone()),
            ("valueReference", v.vr.to_string()),
            ("description", v.description.clone()),
            ("causality", v.causality.fmi_name().into()),
            ("variability", v.variability.fmi_name().into()),
        ];
        if let Some(i) = v.initial {
            attrs.push(("initial", i.fmi_name().into()));
        }
        let (ty, ty_attrs) = type_element(v);
        w.create_element("ScalarVariable")
            .with_attributes(attrs.iter().map(|(k, v)| (*k, v.as_str())))
            .write_inner_content(|w| empty(w, ty, &ty_attrs))?;
    }
    Ok(())
}

/// `index`, `dependencies` / `dependenciesKind` of an output or a state derivative: its
/// exact dependencies on the continuous states and the inputs (the structural sparsity of
/// the model's Jacobian, `variables::dependencies`), all of kind `dependent`.
pub fn unknown_with_dependencies(v: &Variable) -> Attrs {
    let idx: Vec<String> = variables::dependencies(v.vr)
        .unwrap_or(&[])
        .iter()
        .map(|vr| (vr + 1).to_string())
        .collect();
    let kinds: Vec<&str> = idx.iter().map(|_| "dependent").collect();
    vec![
        ("index", index_of(v).to_string()),
        ("dependencies", idx.join(" ")),
        ("dependenciesKind", kinds.join(" ")),
    ]
}

/// The variables that are InitialUnknowns (FMI 2.0 §2.2.8, Model Exchange and
/// Co-Simulation in one file): the outputs with initial approx/calculated, the calculated
/// parameters, the continuous states and the state derivatives, each once, by index.
pub fn initial_unknowns(vars: &[Variable]) -> Vec<&Variable> {
    vars.iter()
        .filter(|v| {
            (matches!(v.causality, Causality::Output | Causality::Local)
                && v.initial != Some(Initial::Exact))
                || v.causality == Causality::CalculatedParameter
        })
        .collect()
}

/// `<ModelExchange>`: the same capabilities as `<CoSimulation>` where both have them;
/// no event indicators and nothing to do at completed integrator steps.
pub fn model_exchange_attrs() -> Attrs {
    let c = CAPABILITIES;
    vec![
        ("modelIdentifier", MODEL_IDENTIFIER.into()),
        ("completedIntegratorStepNotNeeded", "true".into()),
        (
            "canGetAndSetFMUstate",
            c.can_get_and_set_fmu_state.to_string(),
        ),
        (
            "canSerializeFMUstate",
            c.can_serialize_fmu_state.to_string(),
        ),
        (
            "canNotUseMemoryManagementFunctions",
            c.can_not_use_memory_management_functions.to_string(),
        ),
        (
            "providesDirectionalDerivative",
            c.provides_directional_derivative.to_string(),
        ),
    ]
}

fn write_model_structure(w: &mut Writer<Vec<u8>>, vars: &[Variable]) -> std::io::Result<()> {
    let outputs: Vec<&Variable> = vars
        .iter()
        .filter(|v| v.causality == Causality::Output)
        .collect();
    let derivatives: Vec<&Variable> = variables::derivative_variables()
        .iter()
        .map(|&vr| &vars[vr as usize])
        .collect();
    let initial = initial_unknowns(vars);
    w.create_element("ModelStructure")
        .write_inner_content(|w| {
            w.create_element("Outputs").write_inner_content(|w| {
                for v in &outputs {
                    empty(w, "Unknown", &unknown_with_dependencies(v))?;
                }
                Ok(())
            })?;
            // In state-vector order: the order of fmi2GetContinuousStates.
            w.create_element("Derivatives").write_inner_content(|w| {
                for v in &derivatives {
                    empty(w, "Unknown", &unknown_with_dependencies(v))?;
                }
                Ok(())
            })?;
            w.create_element("InitialUnknowns")
                .write_inner_content(|w| {
                    for v in &initial {
                        let mut a: Attrs = vec![("index", index_of(v).to_string())];
                        if v.zero_at_start {
                            a.push(("dependencies", String::new()));
                            a.push(("dependenciesKind", String::new()));
                        }
                        empty(w, "Unknown", &a)?;
                    }
                    Ok(())
                })?;
            Ok(())
        })?;
    Ok(())
}

pub fn write_units(w: &mut Writer<Vec<u8>>) -> std::io::Result<()> {
    const BASE: [&str; 8] = ["kg", "m", "s", "A", "K", "mol", "cd", "rad"];
    w.create_element("UnitDefinitions")
        .write_inner_content(|w| {
            for u in UNITS {
                w.create_element("Unit")
                    .with_attribute(("name", u.name))
                    .write_inner_content(|w| {
                        let base: Attrs = BASE
                            .iter()
                            .zip(u.base)
                            .filter(|(_, e)| *e != 0)
                            .map(|(n, e)| (*n, e.to_string()))
                            .collect();
                        empty(w, "BaseUnit", &base)?;
                        for (name, factor) in u.display {
                            let a: Attrs =
                                vec![("name", (*name).into()), ("factor", fmt_real(*factor))];
                            empty(w, "DisplayUnit", &a)?;
                        }
                        Ok(())
                    })?;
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
        ("fmiVersion", "2.0".into()),
        ("modelName", MODEL_IDENTIFIER.into()),
        ("guid", variables::guid().into()),
        ("description", DESCRIPTION.into()),
        ("author", AUTHOR.into()),
        ("version", VERSION.into()),
        (
            "generationTool",
            format!("fmu-build {}", env!("CARGO_PKG_VERSION")),
        ),
        ("generationDateAndTime", GENERATION_DATE_AND_TIME.into()),
        ("variableNamingConvention", "structured".into()),
        ("numberOfEventIndicators", "0".into()),
    ];
    w.create_element("fmiModelDescription")
        .with_attributes(root.iter().map(|(k, v)| (*k, v.as_str())))
        .write_inner_content(|w| {
            let c = CAPABILITIES;
            let cs: Attrs = vec![
                ("modelIdentifier", MODEL_IDENTIFIER.into()),
                (
                    "canHandleVariableCommunicationStepSize",
                    c.can_handle_variable_communication_step_size.to_string(),
                ),
                ("canInterpolateInputs", c.can_interpolate_inputs.to_string()),
                (
                    "maxOutputDerivativeOrder",
                    c.max_output_derivative_order.to_string(),
                ),
                (
                    "canGetAndSetFMUstate",
                    c.can_get_and_set_fmu_state.to_string(),
                ),
                (
                    "canSerializeFMUstate",
                    c.can_serialize_fmu_state.to_string(),
                ),
                (
                    "canNotUseMemoryManagementFunctions",
                    c.can_not_use_memory_management_functions.to_string(),
                ),
                (
                    "providesDirectionalDerivative",
                    c.provides_directional_derivative.to_string(),
                ),
            ];
            empty(w, "ModelExchange", &model_exchange_attrs())?;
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

/// `<LogCategories>`, the same in FMI 2.0 and 3.0.
pub fn write_log_categories(w: &mut Writer<Vec<u8>>) -> std::io::Result<()> {
    w.create_element("LogCategories").write_inner_content(|w| {
        for (name, description) in LOG_CATEGORIES {
            let a: Attrs = vec![
                ("name", (*name).into()),
                ("description", (*description).into()),
            ];
            empty(w, "Category", &a)?;
        }
        Ok(())
    })?;
    Ok(())
}

/// `<DefaultExperiment>` from `DEFAULT_EXPERIMENT`, the same in FMI 2.0 and 3.0.
pub fn write_default_experiment(w: &mut Writer<Vec<u8>>) -> std::io::Result<()> {
    let e = DEFAULT_EXPERIMENT;
    let de: Attrs = vec![
        ("startTime", fmt_real(e.start_time)),
        ("stopTime", fmt_real(e.stop_time)),
        ("tolerance", fmt_real(e.tolerance)),
        ("stepSize", fmt_real(e.step_size)),
    ];
    empty(w, "DefaultExperiment", &de)
}

/// The text `write` produces: UTF-8, two-space indent, LF line ends, final newline.
pub fn render(write: fn(&mut Writer<Vec<u8>>) -> std::io::Result<()>) -> String {
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
    // Writing into a Vec cannot fail; an error here would be a bug in the writer.
    write(&mut w).expect("writing XML into memory");
    let mut text = String::from_utf8(w.into_inner()).expect("quick-xml writes UTF-8");
    text.push('\n');
    text
}

/// The complete text of modelDescription.xml (UTF-8, LF line ends, final newline).
pub fn generate() -> String {
    render(write_document)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reals_read_back_exactly() {
        for x in [
            0.0,
            1.0,
            -1.5,
            5e-3,
            3.6e-10,
            1e20,
            57.295_779_513_082_32,
            0.1 + 0.2,
        ] {
            assert_eq!(fmt_real(x).parse::<f64>().unwrap(), x);
        }
        assert_eq!(fmt_real(20.0), "20");
        assert_eq!(fmt_real(1e-6), "1e-6");
    }

    #[test]
    fn reproducible_and_names_the_guid() {
        let a = generate();
        assert_eq!(a, generate());
        assert!(a.contains(&format!("guid=\"{}\"", variables::guid())));
        assert!(a.contains("generated by cargo fmu codegen"));
    }

    #[test]
    fn every_output_is_listed_once_with_matching_kinds() {
        let xml = generate();
        let outputs = xml.split("<Outputs>").nth(1).unwrap();
        let outputs = outputs.split("</Outputs>").next().unwrap();
        let n_out = variables::variables()
            .iter()
            .filter(|v| v.causality == Causality::Output)
            .count();
        assert_eq!(outputs.matches("<Unknown ").count(), n_out);
        // The terminal current depends on U (index 1) and the cell charges; the tip angle
        // on the joint angles only.
        let index = |name: &str| (variables::by_name(name).unwrap().vr + 1).to_string();
        let i = variables::by_name("i").unwrap();
        let mut deps = vec![index("U")];
        deps.extend((1..=5).map(|k| index(&format!("Q_cell[{k}]"))));
        assert!(outputs.contains(&format!(
            "<Unknown index=\"{}\" dependencies=\"{}\" dependenciesKind=\"{}\"/>",
            i.vr + 1,
            deps.join(" "),
            ["dependent"; 6].join(" ")
        )));
        let th = variables::by_name("theta_tip").unwrap();
        let deps: Vec<String> = (1..=5).map(|k| index(&format!("theta[{k}]"))).collect();
        assert!(outputs.contains(&format!(
            "<Unknown index=\"{}\" dependencies=\"{}\" dependenciesKind=\"{}\"/>",
            th.vr + 1,
            deps.join(" "),
            ["dependent"; 5].join(" ")
        )));
    }
}
