//! The one byte format of a complete [`Simulation`] state (an FMU state), written and read
//! here only. All numbers little-endian, floats as IEEE bits, so bytes move between
//! processes, instances and machines unchanged, and a restored run continues bit for bit.
//!
//! ```text
//! magic            8 bytes   given by the caller (one per FMI layer)
//! format version   u32       FORMAT_VERSION
//! token            u32 length + UTF-8 bytes (the caller's identity token, e.g. the GUID)
//! payload length   u64
//! payload          layer byte u8 (the caller's own state, e.g. its state machine),
//!                  phase u8 (0 configuring, 1 numerics built, 2 initialized),
//!                  start time f64, stop time (u8 flag, f64), tolerance (u8 flag, f64),
//!                  last successful time f64, max steps u64,
//!                  inputs 3 × f64, input slopes 3 × f64,
//!                  parameters: u32 count, then per parameter row of the variable table
//!                  a type tag u8 (0 Real, 1 Integer, 2 Boolean) and 8 bytes,
//!                  when phase ≥ 1 the numerics:
//!                    warning record u64 (laws warned: bits 0–3, pending: 4–7,
//!                    inputs warned: 8–10),
//!                    assumed input t0, u, F_x, F_y, du, dF_x, dF_y f64,
//!                    integrator: dim u64, t, h, h_acc, err_acc f64, controller flags u64,
//!                    steps, rejected, rhs, Jacobians, LU, solves u64, y[dim] f64,
//!                    look-ahead flag u8 and, when 1: t_out, t0, h f64,
//!                    y0[dim], d1[dim], d2[dim] f64
//! checksum         u64       FNV-1a 64 of every byte before it
//! ```
//! The integrator's tolerances are not stored: they follow from the parameters and the
//! tolerance, so the state holds the relative tolerance once. Parameters go through the
//! variable table's parameter rows, so a new parameter needs its `Params` field and its
//! row, nothing here.
//!
//! Reading checks, in this order: length of the header, magic, version, token, payload
//! length against the byte count, checksum, then the payload field by field (the stored
//! parameters are validated by building the model from them, the integrator state
//! against that model). Each refusal says what was wrong.

use crate::fnv::fnv1a64;
use crate::model::Input;
use crate::solver::{IntegratorState, LookAhead, Stats};
use crate::variables::{variables, Slot};

use super::bytes::{Reader, Writer};
use super::numerics::{Numerics, DEFAULT_MAX_STEPS};
use super::{Experiment, SimError, Simulation};

/// Version of the format of the module doc.
pub const FORMAT_VERSION: u32 = 2;

/// The magic number of states of the safe Rust API ([`Simulation::serialize`]).
pub const RUST_API_MAGIC: [u8; 8] = *b"TRLYCORE";

fn rust_api_format() -> StateFormat<'static> {
    StateFormat::with_guid(RUST_API_MAGIC, "GUID")
}

/// Who writes and reads a state: the magic number and the identity token (with its name
/// for messages) of one FMI layer. States of another magic or token are refused.
#[derive(Clone, Copy, Debug)]
pub struct StateFormat<'a> {
    /// The first eight bytes of every state of this layer.
    pub magic: [u8; 8],
    /// What the token is called in messages ("GUID", "instantiationToken").
    pub token_name: &'a str,
    /// The identity token (GUID or instantiationToken) a state must carry.
    pub token: &'a str,
}

impl StateFormat<'static> {
    /// The format of this FMU's layer with magic number `magic`, its token the GUID
    /// (`crate::variables::guid`), called `token_name` in messages.
    pub fn with_guid(magic: [u8; 8], token_name: &'static str) -> StateFormat<'static> {
        StateFormat {
            magic,
            token_name,
            token: crate::variables::guid(),
        }
    }
}

/// The parameter rows of the variable table, in table order.
fn parameter_rows() -> impl Iterator<Item = (&'static str, &'static Slot)> {
    variables()
        .iter()
        .map(|v| (v.name.as_str(), &v.slot))
        .filter(|(_, s)| {
            matches!(
                s,
                Slot::RealParam { .. } | Slot::IntParam { .. } | Slot::BoolParam { .. }
            )
        })
}

impl Simulation {
    /// The complete state in the format of src/simulation/state_codec.rs, with the
    /// caller's `layer` byte (its own state, e.g. the FMI state machine).
    pub(crate) fn serialize_as(&self, format: &StateFormat, layer: u8) -> Vec<u8> {
        let payload = self.payload(layer);
        let mut w = Writer(Vec::with_capacity(payload.len() + 72));
        w.0.extend_from_slice(&format.magic);
        w.u32(FORMAT_VERSION);
        w.u32(format.token.len() as u32);
        w.0.extend_from_slice(format.token.as_bytes());
        w.u64(payload.len() as u64);
        w.0.extend_from_slice(&payload);
        let sum = fnv1a64(&w.0);
        w.u64(sum);
        w.0
    }

    fn payload(&self, layer: u8) -> Vec<u8> {
        let mut w = Writer(Vec::with_capacity(1024));
        w.u8(layer);
        w.u8(match (&self.numerics, self.initialized) {
            (None, _) => 0,
            (Some(_), false) => 1,
            (Some(_), true) => 2,
        });
        let e = &self.experiment;
        w.f64(e.start_time);
        w.opt(e.stop_time);
        w.opt(e.tolerance);
        w.f64(self.last_successful_time);
        w.u64(self.max_steps);
        w.f64s(&self.inputs);
        w.f64s(&self.slopes);
        let rows: Vec<_> = parameter_rows().collect();
        w.u32(rows.len() as u32);
        for (_, slot) in rows {
            match slot {
                Slot::RealParam { get, .. } => {
                    w.u8(0);
                    w.f64(get(&self.params));
                }
                Slot::IntParam { get, .. } => {
                    w.u8(1);
                    w.u64(i64::from(get(&self.params)) as u64);
                }
                Slot::BoolParam { get, .. } => {
                    w.u8(2);
                    w.u64(u64::from(get(&self.params)));
                }
                _ => {}
            }
        }
        if let Some(n) = &self.numerics {
            w.u64(n.warned | n.pending << 4 | u64::from(n.inputs_warned) << 8);
            let a = &n.assumed;
            w.f64s(&[
                a.t0,
                a.u,
                a.f_tip[0],
                a.f_tip[1],
                a.du,
                a.df_tip[0],
                a.df_tip[1],
            ]);
            let s = n.solver().state();
            w.u64(s.y.len() as u64);
            w.f64s(&[s.t, s.h, s.h_acc, s.err_acc]);
            w.u64(s.flags);
            let st = &s.stats;
            for v in [
                st.steps,
                st.rejected,
                st.rhs_evals,
                st.jac_evals,
                st.lu_decomps,
                st.solves,
            ] {
                w.u64(v);
            }
            w.f64s(&s.y);
            match &s.look_ahead {
                None => w.u8(0),
                Some(la) => {
                    w.u8(1);
                    w.f64s(&[la.t_out, la.t0, la.h]);
                    w.f64s(&la.y0);
                    w.f64s(&la.d1);
                    w.f64s(&la.d2);
                }
            }
        }
        w.0
    }

    /// Read bytes written by [`Simulation::serialize`] with the same `format`; returns
    /// the simulation and the caller's layer byte. `Err` ([`SimError::State`]) says what
    /// was wrong with the bytes.
    pub(crate) fn deserialize_as(
        bytes: &[u8],
        format: &StateFormat,
    ) -> Result<(Simulation, u8), SimError> {
        read(bytes, format).map_err(SimError::State)
    }

    /// Append the complete state to `out`, in the format of the safe Rust API
    /// ([`RUST_API_MAGIC`], the GUID as token).
    pub fn serialize(&self, out: &mut Vec<u8>) {
        out.extend_from_slice(&self.serialize_as(&rust_api_format(), 0));
    }

    /// Rebuild a simulation from [`Simulation::serialize`]'s bytes; refuses truncated,
    /// corrupt or foreign bytes with [`SimError::State`] saying what was wrong.
    pub fn deserialize(bytes: &[u8]) -> Result<Simulation, SimError> {
        Simulation::deserialize_as(bytes, &rust_api_format()).map(|(s, _)| s)
    }
}

fn read(bytes: &[u8], format: &StateFormat) -> Result<(Simulation, u8), String> {
    let mut r = Reader { bytes, pos: 0 };
    if bytes.is_empty() {
        return Err("empty: 0 bytes".into());
    }
    let magic = r.array::<8>("the magic number")?;
    if magic != format.magic {
        return Err(format!(
            "bad magic number {magic:02x?}: not a serialized state of this FMU (or of another FMI version)"
        ));
    }
    let version = r.u32("the format version")?;
    if version != FORMAT_VERSION {
        return Err(format!(
            "format version {version}, this FMU reads version {FORMAT_VERSION}"
        ));
    }
    let token_len = r.u32(&format!("the {} length", format.token_name))? as usize;
    let token = r.take(token_len, &format!("the {}", format.token_name))?;
    if token != format.token.as_bytes() {
        return Err(format!(
            "{name} {} is not this FMU's {name} {}",
            String::from_utf8_lossy(token),
            format.token,
            name = format.token_name,
        ));
    }
    let payload_len = r.u64("the payload length")?;
    let header_len = r.pos;
    let expected_total = (header_len as u64)
        .checked_add(payload_len)
        .and_then(|n| n.checked_add(8));
    if expected_total != Some(bytes.len() as u64) {
        return Err(format!(
            "length mismatch: the header announces {payload_len} payload bytes, so {} bytes in all, but {} were given",
            expected_total.map_or_else(|| "too many".to_string(), |n| n.to_string()),
            bytes.len()
        ));
    }
    let body_end = bytes.len() - 8;
    let stored = u64::from_le_bytes(
        bytes[body_end..]
            .try_into()
            .map_err(|_| "internal: checksum slice".to_string())?,
    );
    let computed = fnv1a64(&bytes[..body_end]);
    if stored != computed {
        return Err(format!(
            "checksum mismatch: stored {stored:016x}, computed {computed:016x} (the bytes were changed)"
        ));
    }
    let mut r = Reader {
        bytes: &bytes[header_len..body_end],
        pos: 0,
    };
    let out = read_payload(&mut r).map_err(|e| format!("payload: {e}"))?;
    if r.pos != r.bytes.len() {
        return Err(format!(
            "payload: {} bytes left over after the last field",
            r.bytes.len() - r.pos
        ));
    }
    Ok(out)
}

fn read_payload(r: &mut Reader) -> Result<(Simulation, u8), String> {
    let layer = r.u8("the layer state")?;
    let phase = r.u8("the phase")?;
    if phase > 2 {
        return Err(format!("phase byte {phase} is not 0, 1 or 2"));
    }
    let start_time = r.finite("the start time")?;
    let stop_time = r.opt("the stop time")?;
    let tolerance = r.opt("the tolerance")?;
    let last_successful_time = r.finite("the last successful time")?;
    let max_steps = r.u64("max_steps")?;
    // The per-step work bound is part of the FMU's contract: a stored state may not
    // lift it (or set it to 0).
    if !(1..=DEFAULT_MAX_STEPS).contains(&max_steps) {
        return Err(format!(
            "max_steps {max_steps} is not in 1..={DEFAULT_MAX_STEPS}"
        ));
    }
    let inputs = r.finites::<3>("the inputs")?;
    let slopes = r.finites::<3>("the input slopes")?;
    let mut sim = Simulation::with_start_values();
    let count = r.u32("the parameter count")? as usize;
    let rows: Vec<_> = parameter_rows().collect();
    if count != rows.len() {
        return Err(format!("{count} parameters, this FMU has {}", rows.len()));
    }
    let params = &mut sim.params;
    for (name, slot) in rows {
        let tag = r.u8(name)?;
        let raw = r.u64(name)?;
        match (slot, tag) {
            (Slot::RealParam { set, .. }, 0) => set(params, f64::from_bits(raw)),
            (Slot::IntParam { set, .. }, 1) => {
                let v = i32::try_from(raw as i64).map_err(|_| {
                    format!("parameter {name}: {} is no 32-bit integer", raw as i64)
                })?;
                set(params, v);
            }
            (Slot::BoolParam { set, .. }, 2) => match raw {
                0 | 1 => set(params, raw == 1),
                _ => return Err(format!("parameter {name}: {raw} is not a Boolean")),
            },
            _ => return Err(format!("parameter {name}: type tag {tag} does not fit")),
        }
    }
    if let Some(tol) = tolerance {
        if !(tol > 0.0 && tol.is_finite()) {
            return Err(format!("the tolerance {tol} is not positive and finite"));
        }
    }
    // The time interval through the core's own check.
    sim.set_experiment(Experiment {
        tolerance,
        start_time,
        stop_time,
    })
    .map_err(|e| e.to_string())?;
    sim.inputs = inputs;
    sim.slopes = slopes;
    sim.max_steps = max_steps;
    sim.last_successful_time = last_successful_time;
    if phase >= 1 {
        let numerics = read_numerics(r, &sim)?;
        sim.numerics = Some(numerics);
        sim.initialized = phase == 2;
    }
    Ok((sim, layer))
}

fn read_numerics(r: &mut Reader, sim: &Simulation) -> Result<Numerics, String> {
    let record = r.u64("the warning record")?;
    if record >> 11 != 0 {
        return Err(format!("unknown warning flags {record:#x}"));
    }
    let [t0, u, fx, fy, du, dfx, dfy] = r.finites::<7>("the assumed input")?;
    let dim = r.u64("the state dimension")?;
    // The model built from the stored parameters validates them and knows its dimension.
    let mut n = Numerics::new(sim.params.clone(), sim.rtol(), sim.experiment.start_time)
        .map_err(|e| format!("the stored parameters are invalid: {e}"))?;
    let model_dim = n.dim();
    if dim != model_dim as u64 {
        return Err(format!(
            "{dim} states stored, the model of these parameters has {model_dim}"
        ));
    }
    let [t, h, h_acc, err_acc] = r.finites::<4>("the integrator's time and step sizes")?;
    let flags = r.u64("the controller flags")?;
    let stats = Stats {
        steps: r.u64("the step count")?,
        rejected: r.u64("the rejected count")?,
        rhs_evals: r.u64("the rhs count")?,
        jac_evals: r.u64("the Jacobian count")?,
        lu_decomps: r.u64("the LU count")?,
        solves: r.u64("the solve count")?,
    };
    let y = r.finite_vec(model_dim, "the state vector")?;
    let look_ahead = if r.flag("the look-ahead flag")? {
        let [t_out, t0, h] = r.finites::<3>("the look-ahead step")?;
        Some(LookAhead {
            t_out,
            t0,
            h,
            y0: r.finite_vec(model_dim, "the look-ahead start state")?,
            d1: r.finite_vec(model_dim, "the look-ahead coefficients")?,
            d2: r.finite_vec(model_dim, "the look-ahead coefficients")?,
        })
    } else {
        None
    };
    let state = IntegratorState {
        t,
        y,
        h,
        h_acc,
        err_acc,
        flags,
        stats,
        tol: n.solver().tolerances().clone(),
        look_ahead,
    };
    state
        .check()
        .map_err(|e| format!("integrator state: {e}"))?;
    n.solver_mut().set_state(&state);
    n.assumed = Input {
        t0,
        u,
        f_tip: [fx, fy],
        du,
        df_tip: [dfx, dfy],
    };
    n.warned = record & 0xf;
    n.pending = record >> 4 & 0xf;
    n.inputs_warned = (record >> 8 & 0x7) as u8;
    // What the outputs see: the held inputs, without new scale warnings.
    n.held_restore(sim.inputs);
    Ok(n)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{InputVar, Params};

    const A: StateFormat = StateFormat {
        magic: *b"LAYER--A",
        token_name: "GUID",
        token: "{a}",
    };

    fn stepped() -> Simulation {
        let p = Params {
            n: 3,
            massless: true,
            zeta: 0.8,
            ..Params::default()
        };
        let mut s = Simulation::new(p, 1e-7, 0.5).unwrap();
        s.set_input(InputVar::U, 1.1);
        s.do_step(0.25).unwrap();
        s.set_input_derivative(InputVar::FTipY, -1e-6);
        s
    }

    #[test]
    fn another_layers_magic_or_token_is_refused() {
        let bytes = stepped().serialize_as(&A, 7);
        let (back, layer) = Simulation::deserialize_as(&bytes, &A).unwrap();
        assert_eq!((layer, back.serialize_as(&A, 7)), (7, bytes.clone()));
        let other_magic = StateFormat {
            magic: *b"LAYER--B",
            ..A
        };
        let e = Simulation::deserialize_as(&bytes, &other_magic).unwrap_err();
        assert!(e.to_string().contains("bad magic number"), "{e}");
        let other_token = StateFormat {
            token_name: "instantiationToken",
            token: "{b}",
            ..A
        };
        let e = Simulation::deserialize_as(&bytes, &other_token).unwrap_err();
        assert!(
            e.to_string()
                .contains("instantiationToken {a} is not this FMU's instantiationToken {b}"),
            "{e}"
        );
    }

    #[test]
    fn every_parameter_kind_and_the_experiment_round_trip() {
        let a = stepped();
        let b = Simulation::deserialize_as(&a.serialize_as(&A, 0), &A)
            .unwrap()
            .0;
        assert_eq!(b.params(), a.params());
        assert_eq!(b.experiment(), a.experiment());
        assert_eq!(b.rtol(), 1e-7);
        assert_eq!(b.input_derivative(InputVar::FTipY), -1e-6);
        assert_eq!(
            b.integrator().unwrap().state(),
            a.integrator().unwrap().state()
        );
        assert!(b.is_initialized());
    }

    #[test]
    fn a_configuring_state_restores_and_initializes() {
        let mut a = Simulation::with_start_values();
        a.params_mut().n = 4;
        a.setup_experiment(Some(1e-5), 1.0, Some(3.0)).unwrap();
        a.set_input(InputVar::U, 0.7);
        let bytes = a.serialize_as(&A, 1);
        let (mut b, _) = Simulation::deserialize_as(&bytes, &A).unwrap();
        assert!(!b.is_initialized() && b.integrator().is_none());
        for s in [&mut a, &mut b] {
            s.initialize().unwrap();
            s.do_step_at(1.0, 0.5).unwrap();
        }
        assert_eq!(a.serialize_as(&A, 3), b.serialize_as(&A, 3));
    }

    #[test]
    fn a_parameter_the_model_refuses_is_refused_by_name() {
        let mut a = stepped();
        a.params.zeta = -1.0;
        let e = Simulation::deserialize_as(&a.serialize_as(&A, 0), &A).unwrap_err();
        assert!(
            e.to_string().contains("the stored parameters are invalid"),
            "{e}"
        );
        assert!(e.to_string().contains("zeta"), "{e}");
    }
}
