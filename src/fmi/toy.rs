//! The neutral core against a third, made-up interface kind: a `Version` with two functions
//! and its own state names, as a Model Exchange interface would plug in. It exercises the
//! guard (handle check, call-order table, error rule, panic boundary, failure logging) and
//! the shared get/set rules with no FMI version involved.

use std::cell::RefCell;

use crate::variables::{by_name, VarType};

use super::capabilities::Capability;
use super::guard::{free_instance, guarded, into_handle};
use super::instance::Instance;
use super::logging::{Category, Log};
use super::status::{Failure, Status};
use super::version::{Machine, Version};

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum ToyState {
    Instantiated,
    Init,
    Stepping,
    Failed,
    Terminated,
    Fatal,
}

impl Machine for ToyState {
    const INSTANTIATED: Self = ToyState::Instantiated;
    const INITIALIZATION_MODE: Self = ToyState::Init;
    const STEPPING: Self = ToyState::Stepping;
    const STEP_FAILED: Self = ToyState::Failed;
    const TERMINATED: Self = ToyState::Terminated;
    const FATAL: Self = ToyState::Fatal;

    fn name(self) -> &'static str {
        match self {
            ToyState::Instantiated => "toy-instantiated",
            ToyState::Init => "toy-init",
            ToyState::Stepping => "toy-stepping",
            ToyState::Failed => "toy-failed",
            ToyState::Terminated => "toy-terminated",
            ToyState::Fatal => "toy-fatal",
        }
    }

    fn to_byte(self) -> u8 {
        self as u8
    }

    fn from_byte(_: u8) -> Option<Self> {
        None
    }

    fn saved_initialization(self) -> Option<Option<bool>> {
        None
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum ToyCall {
    Step,
    Get,
}

#[derive(Default)]
struct ToyLogger(RefCell<Vec<(Status, Category, String)>>);

impl Log for ToyLogger {
    fn is_enabled(&self, _: Category) -> bool {
        true
    }

    fn log(&self, status: Status, category: Category, text: &str) {
        self.0
            .borrow_mut()
            .push((status, category, text.to_string()));
    }

    fn set_debug_logging(&mut self, _: bool, _: &[&str]) -> Result<(), String> {
        Ok(())
    }
}

struct Toy;

impl Version for Toy {
    type State = ToyState;
    type Call = ToyCall;
    type Logger = ToyLogger;

    const STANDARD: &'static str = "TOY";
    const INSTANCE_MAGIC: u64 = 0x544f_5949_4e53_5400;
    const STATE_MAGIC: u64 = 0x544f_5953_5441_5400;
    const TOKEN_NAME: &'static str = "token";
    const STATE_ARG: (&'static str, &'static str) = ("s", "*s");
    const EXIT_INITIALIZATION_MODE: ToyCall = ToyCall::Step;
    const SERIALIZED_STATE_SIZE: ToyCall = ToyCall::Get;
    const HAS_TIME: bool = false;

    fn name(call: ToyCall) -> &'static str {
        match call {
            ToyCall::Step => "toyStep",
            ToyCall::Get => "toyGet",
        }
    }

    fn allowed(call: ToyCall, state: ToyState) -> bool {
        match call {
            ToyCall::Step => state == ToyState::Stepping,
            ToyCall::Get => state != ToyState::Fatal,
        }
    }

    fn after_error(state: ToyState) -> ToyState {
        if state == ToyState::Fatal {
            state
        } else {
            ToyState::Terminated
        }
    }

    fn type_name(ty: VarType) -> &'static str {
        match ty {
            VarType::Real => "ToyReal",
            VarType::Integer => "ToyInt",
            VarType::Boolean => "ToyBool",
        }
    }

    fn check_lengths(n_vr: usize, n_values: usize) -> Result<(), Failure> {
        if n_vr == n_values {
            Ok(())
        } else {
            Err(Failure::error("lengths differ"))
        }
    }

    fn attribute(_: Capability) -> &'static str {
        "toyCapability"
    }
}

#[test]
fn the_guard_applies_any_versions_table_error_rule_and_panic_boundary() {
    let p = into_handle(Instance::<Toy>::new(ToyLogger::default(), "toyInstantiate"));
    let n = by_name("n").map(|v| v.vr).unwrap_or(0);
    // SAFETY: `p` is live until free_instance below; the closures touch no pointer.
    unsafe {
        assert_eq!(
            guarded::<Toy>(p, ToyCall::Step, |_| Ok(Status::Ok)),
            Status::Error
        );
        // The toy's error rule moved it to its terminated state, where Get is allowed.
        let mut state = None;
        guarded::<Toy>(p, ToyCall::Get, |i| {
            state = Some(i.machine);
            Ok(Status::Ok)
        });
        assert_eq!(state, Some(ToyState::Terminated));
        let mut out = [0.0];
        assert_eq!(
            guarded::<Toy>(p, ToyCall::Get, |i| i.get_real(&[n], &mut out)),
            Status::Error
        );
        assert_eq!(
            guarded::<Toy>(p, ToyCall::Get, |_| panic!("toy boom")),
            Status::Fatal
        );
        assert_eq!(
            guarded::<Toy>(p, ToyCall::Get, |_| Ok(Status::Ok)),
            Status::Error
        );
        // Another version's pointer, or none, is refused without a word.
        assert_eq!(
            guarded::<Toy>(std::ptr::null_mut(), ToyCall::Get, |_| Ok(Status::Ok)),
            Status::Error
        );
    }
    let log: Vec<(Status, String)> = {
        // The instance is fatal now, refused by the guard: read its log behind the handle.
        // SAFETY: `p` is still a live toy instance.
        let h = unsafe { super::handle::Tagged::<Instance<Toy>>::get(p) }.expect("live");
        h.value
            .logger
            .0
            .borrow()
            .iter()
            .map(|(s, _, t)| (*s, t.clone()))
            .collect()
    };
    assert_eq!(
        log,
        [
            (
                Status::Error,
                "toyStep: illegal call sequence (state toy-instantiated)".into()
            ),
            (
                Status::Error,
                format!("toyGet: variable n (value reference {n}) is ToyInt, not ToyReal")
            ),
            (
                Status::Fatal,
                "toyGet: internal error (panic: toy boom); the instance is unusable, free it"
                    .into()
            ),
            (
                Status::Error,
                "toyGet: illegal call sequence (state toy-fatal)".into()
            ),
        ]
    );
    // SAFETY: `p` is not used after this.
    unsafe { free_instance::<Toy>(p) };
}
