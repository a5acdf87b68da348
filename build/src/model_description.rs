//! modelDescription.xml of the FMI 2.0 and of the FMI 3.0 FMU, generated from the one
//! variable table `trilayer_fmu::variables`. Element order follows each version's xsd
//! (docs/importers.md, item 8): ModelExchange, CoSimulation, UnitDefinitions, LogCategories,
//! DefaultExperiment, ModelVariables, ModelStructure. FMI 3.0 differs in shape only:
//!
//! - `instantiationToken` in the FMI 2.0 GUID's place, `fmiVersion="3.0"`;
//! - `<Float64>`, `<Int32>`, `<Boolean>` elements with the FMI 2.0 names (scalars; `v[3]` is
//!   a legal FMI 3.0 name), and the independent variable `time` (value reference after the
//!   table's last);
//! - `<ModelStructure>` by value reference, not by index, and `derivative` likewise;
//! - `<CoSimulation>` without `canInterpolateInputs` (FMI 3.0 has no input derivatives) and
//!   the memory-management flags; `<ModelExchange>` with `needsCompletedIntegratorStep` and
//!   adjoint derivatives.
//!
//! The text is a pure function of the table and `trilayer_fmu::interface`, so the committed
//! files are drift-checked byte for byte (`cargo fmu codegen --check`).

use quick_xml::events::{BytesDecl, BytesText, Event};
use quick_xml::Writer;
use trilayer_fmu::interface::{
    instantiation_token, AUTHOR, CAPABILITIES, DEFAULT_EXPERIMENT, DESCRIPTION, MODEL_IDENTIFIER,
    VERSION,
};
use trilayer_fmu::variables::{
    self, time_value_reference, Causality, Initial, Start, VarType, Variable, UNITS,
};

use crate::log_categories::LOG_CATEGORIES;
use crate::Fmi;

/// Paths of the committed files, relative to the repository root.
pub const PATH_FMI2: &str = "modelDescription/modelDescription.xml";
pub const PATH_FMI3: &str = "modelDescription/fmi3/modelDescription.xml";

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

type Attrs = Vec<(&'static str, String)>;

fn empty(w: &mut Writer<Vec<u8>>, name: &str, attrs: &Attrs) -> std::io::Result<()> {
    w.create_element(name)
        .with_attributes(attrs.iter().map(|(k, v)| (*k, v.as_str())))
        .write_empty()?;
    Ok(())
}

fn comment(w: &mut Writer<Vec<u8>>, text: &str) -> std::io::Result<()> {
    w.write_event(Event::Comment(BytesText::from_escaped(text)))
}

/// min/max are f64 in the table; an Integer's must be written as xs:int.
fn number_for(ty: VarType, x: f64) -> String {
    match ty {
        VarType::Integer => format!("{}", x as i64),
        _ => fmt_real(x),
    }
}

/// How `<ModelStructure>` names a variable: FMI 2.0 by its 1-based index in
/// `<ModelVariables>` (value reference = position), FMI 3.0 by value reference.
fn id(fmi: Fmi, v: &Variable) -> (&'static str, u32) {
    match fmi {
        Fmi::V2 => ("index", v.vr + 1),
        Fmi::V3 => ("valueReference", v.vr),
    }
}

/// The attributes of a variable, then those of its type (FMI 2.0's type element).
fn variable_attrs(fmi: Fmi, v: &Variable) -> (Attrs, Attrs) {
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
    let mut t: Attrs = Vec::new();
    if v.ty == VarType::Real {
        if let Some(u) = v.unit {
            t.push(("unit", u.into()));
        }
        if let Some(du) = v.display_unit {
            t.push(("displayUnit", du.into()));
        }
    }
    if let Some(min) = v.min {
        t.push(("min", number_for(v.ty, min)));
    }
    if let Some(max) = v.max {
        t.push(("max", number_for(v.ty, max)));
    }
    if let Some(state) = v.derivative_of {
        let state = &variables::variables()[state as usize];
        t.push(("derivative", id(fmi, state).1.to_string()));
    }
    if let Some(nominal) = v.nominal {
        t.push(("nominal", fmt_real(nominal)));
    }
    if let Some(start) = v.start {
        let s = match start {
            Start::Real(x) => fmt_real(x),
            Start::Integer(i) => i.to_string(),
            Start::Boolean(b) => b.to_string(),
        };
        t.push(("start", s));
    }
    (a, t)
}

fn write_variables(w: &mut Writer<Vec<u8>>, fmi: Fmi, vars: &[Variable]) -> std::io::Result<()> {
    if fmi == Fmi::V3 {
        let time: Attrs = vec![
            ("name", "time".into()),
            ("valueReference", time_value_reference().to_string()),
            ("description", "Simulation time".into()),
            ("causality", "independent".into()),
            ("variability", "continuous".into()),
            ("unit", "s".into()),
        ];
        empty(w, "Float64", &time)?;
    }
    for v in vars {
        let (mut attrs, ty_attrs) = variable_attrs(fmi, v);
        match fmi {
            Fmi::V2 => {
                comment(w, &format!(" index {} ", v.vr + 1))?;
                w.create_element("ScalarVariable")
                    .with_attributes(attrs.iter().map(|(k, v)| (*k, v.as_str())))
                    .write_inner_content(|w| empty(w, v.ty.fmi_name(), &ty_attrs))?;
            }
            Fmi::V3 => {
                attrs.extend(ty_attrs);
                empty(w, v.ty.fmi3_name(), &attrs)?;
            }
        }
    }
    Ok(())
}

/// An output's or a state derivative's `dependencies` / `dependenciesKind`: its exact
/// dependencies on the continuous states and the inputs (the structural sparsity of the
/// model's Jacobian, `variables::dependencies`), all of kind `dependent`.
fn unknown_with_dependencies(fmi: Fmi, v: &Variable) -> Attrs {
    let vars = variables::variables();
    let deps: Vec<String> = variables::dependencies(v.vr)
        .unwrap_or(&[])
        .iter()
        .map(|&vr| id(fmi, &vars[vr as usize]).1.to_string())
        .collect();
    let kinds: Vec<&str> = deps.iter().map(|_| "dependent").collect();
    let (key, own) = id(fmi, v);
    vec![
        (key, own.to_string()),
        ("dependencies", deps.join(" ")),
        ("dependenciesKind", kinds.join(" ")),
    ]
}

/// The InitialUnknowns (FMI 2.0 §2.2.8, Model Exchange and Co-Simulation in one file; FMI
/// 3.0 alike): the outputs and locals with initial approx/calculated, the calculated
/// parameters, the continuous states and the state derivatives, each once, in order.
pub fn initial_unknowns(vars: &[Variable]) -> Vec<&Variable> {
    vars.iter()
        .filter(|v| {
            (matches!(v.causality, Causality::Output | Causality::Local)
                && v.initial != Some(Initial::Exact))
                || v.causality == Causality::CalculatedParameter
        })
        .collect()
}

fn write_model_structure(
    w: &mut Writer<Vec<u8>>,
    fmi: Fmi,
    vars: &[Variable],
) -> std::io::Result<()> {
    let outputs: Vec<&Variable> = vars
        .iter()
        .filter(|v| v.causality == Causality::Output)
        .collect();
    // In state-vector order: the order of GetContinuousStates.
    let derivatives: Vec<&Variable> = variables::derivative_variables()
        .iter()
        .map(|&vr| &vars[vr as usize])
        .collect();
    let initial = initial_unknowns(vars);
    let write_unknowns =
        |w: &mut Writer<Vec<u8>>, element: &str, of: &[&Variable]| -> std::io::Result<()> {
            for v in of {
                empty(w, element, &unknown_with_dependencies(fmi, v))?;
            }
            Ok(())
        };
    let write_initial = |w: &mut Writer<Vec<u8>>, element: &str| -> std::io::Result<()> {
        for v in &initial {
            let (key, own) = id(fmi, v);
            let mut a: Attrs = vec![(key, own.to_string())];
            if v.zero_at_start {
                a.push(("dependencies", String::new()));
                a.push(("dependenciesKind", String::new()));
            }
            empty(w, element, &a)?;
        }
        Ok(())
    };
    w.create_element("ModelStructure")
        .write_inner_content(|w| match fmi {
            Fmi::V2 => {
                w.create_element("Outputs")
                    .write_inner_content(|w| write_unknowns(w, "Unknown", &outputs))?;
                w.create_element("Derivatives")
                    .write_inner_content(|w| write_unknowns(w, "Unknown", &derivatives))?;
                w.create_element("InitialUnknowns")
                    .write_inner_content(|w| write_initial(w, "Unknown"))?;
                Ok(())
            }
            Fmi::V3 => {
                write_unknowns(w, "Output", &outputs)?;
                write_unknowns(w, "ContinuousStateDerivative", &derivatives)?;
                write_initial(w, "InitialUnknown")
            }
        })?;
    Ok(())
}

fn write_units(w: &mut Writer<Vec<u8>>) -> std::io::Result<()> {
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

fn write_document(w: &mut Writer<Vec<u8>>, fmi: Fmi) -> std::io::Result<()> {
    let vars = variables::variables();
    w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))?;
    comment(
        w,
        " generated by cargo fmu codegen from src/variables.rs, do not edit ",
    )?;
    let mut root: Attrs = match fmi {
        Fmi::V2 => vec![
            ("fmiVersion", "2.0".into()),
            ("modelName", MODEL_IDENTIFIER.into()),
            ("guid", variables::guid().into()),
        ],
        Fmi::V3 => vec![
            ("fmiVersion", "3.0".into()),
            ("modelName", MODEL_IDENTIFIER.into()),
            ("instantiationToken", instantiation_token().into()),
        ],
    };
    root.extend([
        ("description", DESCRIPTION.into()),
        ("author", AUTHOR.into()),
        ("version", VERSION.into()),
        (
            "generationTool",
            format!("fmu-build {}", env!("CARGO_PKG_VERSION")),
        ),
        ("generationDateAndTime", GENERATION_DATE_AND_TIME.into()),
        ("variableNamingConvention", "structured".into()),
    ]);
    if fmi == Fmi::V2 {
        root.push(("numberOfEventIndicators", "0".into()));
    }
    // The capability flags, from the one list; FMI 3.0 spells FMUState with a capital S,
    // has no canInterpolateInputs and no memory-management functions.
    let c = CAPABILITIES;
    let flag = |b: bool| b.to_string();
    let variable_step = (
        "canHandleVariableCommunicationStepSize",
        flag(c.can_handle_variable_communication_step_size),
    );
    let cs: Attrs = match fmi {
        Fmi::V2 => vec![
            ("modelIdentifier", MODEL_IDENTIFIER.into()),
            variable_step,
            ("canInterpolateInputs", flag(c.can_interpolate_inputs)),
            (
                "maxOutputDerivativeOrder",
                c.max_output_derivative_order.to_string(),
            ),
            ("canGetAndSetFMUstate", flag(c.can_get_and_set_fmu_state)),
            ("canSerializeFMUstate", flag(c.can_serialize_fmu_state)),
            (
                "canNotUseMemoryManagementFunctions",
                flag(c.can_not_use_memory_management_functions),
            ),
            (
                "providesDirectionalDerivative",
                flag(c.provides_directional_derivative),
            ),
        ],
        Fmi::V3 => vec![
            ("modelIdentifier", MODEL_IDENTIFIER.into()),
            variable_step,
            ("canGetAndSetFMUState", flag(c.can_get_and_set_fmu_state)),
            ("canSerializeFMUState", flag(c.can_serialize_fmu_state)),
            (
                "providesDirectionalDerivatives",
                flag(c.provides_directional_derivative),
            ),
        ],
    };
    // Model Exchange: the shared flags; no event indicators, nothing to do at completed
    // integrator steps; FMI 3.0's adjoint derivatives come from the same matrices.
    let me: Attrs = match fmi {
        Fmi::V2 => vec![
            ("modelIdentifier", MODEL_IDENTIFIER.into()),
            ("completedIntegratorStepNotNeeded", "true".into()),
            ("canGetAndSetFMUstate", flag(c.can_get_and_set_fmu_state)),
            ("canSerializeFMUstate", flag(c.can_serialize_fmu_state)),
            (
                "canNotUseMemoryManagementFunctions",
                flag(c.can_not_use_memory_management_functions),
            ),
            (
                "providesDirectionalDerivative",
                flag(c.provides_directional_derivative),
            ),
        ],
        Fmi::V3 => vec![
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
        ],
    };
    w.create_element("fmiModelDescription")
        .with_attributes(root.iter().map(|(k, v)| (*k, v.as_str())))
        .write_inner_content(|w| {
            empty(w, "ModelExchange", &me)?;
            empty(w, "CoSimulation", &cs)?;
            write_units(w)?;
            write_log_categories(w)?;
            write_default_experiment(w)?;
            w.create_element("ModelVariables")
                .write_inner_content(|w| write_variables(w, fmi, vars))?;
            write_model_structure(w, fmi, vars)
        })?;
    Ok(())
}

/// `<LogCategories>`, the same in FMI 2.0 and 3.0.
fn write_log_categories(w: &mut Writer<Vec<u8>>) -> std::io::Result<()> {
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
fn write_default_experiment(w: &mut Writer<Vec<u8>>) -> std::io::Result<()> {
    let e = DEFAULT_EXPERIMENT;
    let de: Attrs = vec![
        ("startTime", fmt_real(e.start_time)),
        ("stopTime", fmt_real(e.stop_time)),
        ("tolerance", fmt_real(e.tolerance)),
        ("stepSize", fmt_real(e.step_size)),
    ];
    empty(w, "DefaultExperiment", &de)
}

/// The complete text of the modelDescription.xml of `fmi`: UTF-8, two-space indent, LF
/// line ends, final newline.
pub fn generate(fmi: Fmi) -> String {
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
    // Writing into a Vec cannot fail; an error here would be a bug in the writer.
    write_document(&mut w, fmi).expect("writing XML into memory");
    let mut text = String::from_utf8(w.into_inner()).expect("quick-xml writes UTF-8");
    text.push('\n');
    text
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
        let a = generate(Fmi::V2);
        assert_eq!(a, generate(Fmi::V2));
        assert!(a.contains(&format!("guid=\"{}\"", variables::guid())));
        assert!(a.contains("generated by cargo fmu codegen"));
    }

    #[test]
    fn every_output_is_listed_once_with_matching_kinds() {
        let xml = generate(Fmi::V2);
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

    #[test]
    fn every_variable_and_time_once_with_its_fmi3_type() {
        let xml = generate(Fmi::V3);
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
