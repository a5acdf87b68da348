//! The reference result of the default experiment (`trilayer_fmu::interface::
//! DEFAULT_EXPERIMENT`, its drive included).
//!
//! The reference result is computed here by the safe core, `trilayer_fmu::simulation::
//! Simulation`, driven exactly as FMPy's `simulate_fmu` drives the FMU (docs/importers.md, item 11):
//! communication points `t_k = start + k·interval` (computed like FMPy, in f64), step size
//! `t_{k+1} − t_k` (resynchronised as fmi2DoStep does), the input set at `t_k` and held over
//! the step (sample-and-hold), outputs read at `t_{k+1}`. So the FMU run by FMPy with the same input table must give the same
//! numbers (tests/fmpy/test_reference.py compares them).

use trilayer_fmu::interface::{DefaultExperiment, MODEL_IDENTIFIER};
use trilayer_fmu::model::Params;
use trilayer_fmu::simulation::{SimError, Simulation};
use trilayer_fmu::variables::{self, Causality, InputVar, Slot};

use crate::model_description::fmt_real;

/// Path of the reference result inside the FMU.
pub const REFERENCE_ENTRY: &str = "extra/reference/default_experiment.csv";

/// The default experiment for the Python side (the tests, the demo, the sweep tool's
/// defaults), committed inside its package and drift-checked like modelDescription.xml.
pub const JSON_PATH: &str = "examples/trilayer_sweep/default_experiment.json";

/// The text of [`JSON_PATH`]: every field of `e`, numbers as shortest round-trip text.
pub fn to_json(e: &DefaultExperiment) -> String {
    let n = fmt_real;
    format!(
        r#"{{
  "generated": "by cargo fmu codegen from src/interface.rs, do not edit",
  "model_identifier": "{MODEL_IDENTIFIER}",
  "start_time": {},
  "stop_time": {},
  "step_size": {},
  "tolerance": {},
  "drive": {{
    "input": "U",
    "waveform": "square",
    "amplitude": {},
    "frequency": {},
    "note": "+amplitude in the first half period, then -amplitude; the tip force is 0"
  }}
}}
"#,
        n(e.start_time),
        n(e.stop_time),
        n(e.step_size),
        n(e.tolerance),
        n(e.drive.amplitude),
        n(e.drive.frequency),
    )
}

/// The communication points of `e`, as FMPy computes them: `start + k·interval`, the last
/// one cut to (or equal within `math.isclose`) the stop time.
pub fn grid(e: &DefaultExperiment) -> Vec<f64> {
    let mut t = vec![e.start_time];
    let mut n: u32 = 0;
    loop {
        let time = t[t.len() - 1];
        if time > e.stop_time || isclose(time, e.stop_time) {
            return t;
        }
        let mut next = e.start_time + f64::from(n + 1) * e.step_size;
        if next > e.stop_time && !isclose(next, e.stop_time) {
            next = e.stop_time;
        }
        t.push(next);
        n += 1;
    }
}

/// Python's `math.isclose(a, b)` with its defaults (rel_tol = 1e-9, abs_tol = 0).
pub fn isclose(a: f64, b: f64) -> bool {
    a == b || (a - b).abs() <= 1e-9 * a.abs().max(b.abs())
}

/// A result table: column names and rows, `time` first.
#[derive(Clone, Debug, PartialEq)]
pub struct ResultTable {
    pub columns: Vec<String>,
    pub rows: Vec<Vec<f64>>,
}

impl ResultTable {
    /// CSV with every number in Rust's shortest round-trip exponent form, so that a reader
    /// (numpy, Python's float) gets the very same f64 back.
    pub fn to_csv(&self) -> String {
        let mut s = self.columns.join(",");
        s.push('\n');
        for row in &self.rows {
            let cells: Vec<String> = row.iter().map(|x| format!("{x:e}")).collect();
            s.push_str(&cells.join(","));
            s.push('\n');
        }
        s
    }

    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let j = self.columns.iter().position(|c| c == name)?;
        Some(self.rows.iter().map(|r| r[j]).collect())
    }
}

/// Run the default experiment on the safe core. Columns: `time`, `U` (the input held
/// during the step that ended at this time; at t = start the initial input), then every
/// output of the variable table in value-reference order.
pub fn reference_result(e: &DefaultExperiment) -> Result<ResultTable, SimError> {
    let outputs: Vec<&variables::Variable> = variables::variables()
        .iter()
        .filter(|v| v.causality == Causality::Output)
        .collect();
    let mut columns = vec!["time".to_string(), "U".to_string()];
    columns.extend(outputs.iter().map(|v| v.name.clone()));

    let grid = grid(e);
    let mut sim = Simulation::new(Params::default(), e.tolerance, e.start_time)?;
    let record = |sim: &Simulation, t: f64, u: f64| -> Vec<f64> {
        let o = sim.outputs();
        let mut row = vec![t, u];
        row.extend(outputs.iter().map(|v| match v.slot {
            Slot::Output(id) => o.get(id),
            _ => f64::NAN,
        }));
        row
    };
    // Initialization Mode: the input at the start time is set before the first sample.
    let mut u = e.u_at(grid[0]);
    sim.set_input(InputVar::U, u);
    let mut rows = vec![record(&sim, grid[0], u)];
    for k in 0..grid.len() - 1 {
        u = e.u_at(grid[k]);
        sim.set_input(InputVar::U, u);
        // The step rule of fmi2DoStep (src/fmi2/instance.rs): the importer's step h from its
        // communication point t_k; when the FMU's time has drifted from t_k in the last
        // bits, the step that ends exactly at t_k + h.
        let h = grid[k + 1] - grid[k];
        let step = if grid[k] == sim.time() {
            h
        } else {
            grid[k] + h - sim.time()
        };
        sim.do_step(step)?;
        rows.push(record(&sim, grid[k + 1], u));
    }
    Ok(ResultTable { columns, rows })
}

#[cfg(test)]
mod tests {
    use super::*;
    use trilayer_fmu::interface::DEFAULT_EXPERIMENT;

    #[test]
    fn grid_is_fmpy_s() {
        let g = grid(&DEFAULT_EXPERIMENT);
        assert_eq!(g.len(), 2001);
        assert_eq!(g[0], 0.0);
        assert_eq!(g[2000], 20.0);
        assert_eq!(g[7], 7.0 * 0.01);
    }

    #[test]
    fn square_wave_switches_on_the_half_periods_of_the_grid() {
        let e = DEFAULT_EXPERIMENT;
        let g = grid(&e);
        for (k, u) in [
            (0, 1.1),
            (499, 1.1),
            (500, -1.1),
            (999, -1.1),
            (1000, 1.1),
            (1500, -1.1),
        ] {
            assert_eq!(e.u_at(g[k]), u, "k = {k}");
        }
    }

    #[test]
    fn csv_numbers_read_back_exactly() {
        let t = ResultTable {
            columns: vec!["time".into(), "x".into()],
            rows: vec![vec![0.1 + 0.2, -7.4e-3], vec![1e-300, 5.0]],
        };
        let csv = t.to_csv();
        let back: Vec<f64> = csv
            .lines()
            .skip(1)
            .flat_map(|l| l.split(',').map(|c| c.parse::<f64>().unwrap()))
            .collect();
        assert_eq!(back, vec![0.1 + 0.2, -7.4e-3, 1e-300, 5.0]);
    }
}
