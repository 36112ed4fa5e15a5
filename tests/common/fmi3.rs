//! The FMI 3.0 library loaded with `libloading` as a C importer sees it: shared by the
//! FMI 3.0 integration tests. `unsafe` is needed to call a C library.

use std::ffi::{c_char, c_void, CStr, CString};
use std::path::Path;

use vibratory_wrist::variables;

pub type Instance = *mut c_void;
pub type Status = i32;
pub type V = *mut c_void;
pub const OK: Status = 0;
pub const ERROR: Status = 3;

pub type LogMessage = unsafe extern "C" fn(*mut c_void, Status, *const c_char, *const c_char);

// Each test binary uses a part of the shared fixture.
#[allow(unused_imports)]
pub use super::loaded::{discard_messages, environment, messages_of, Message, MESSAGES};

pub unsafe extern "C" fn log_message(
    environment: *mut c_void,
    status: Status,
    category: *const c_char,
    message: *const c_char,
) {
    let text = |p: *const c_char| CStr::from_ptr(p).to_string_lossy().into_owned();
    MESSAGES.lock().unwrap().push(Message {
        environment: environment as usize,
        instance: String::new(),
        status,
        category: text(category),
        text: text(message),
    });
}

/// An FMU loaded, with the URI of its resources folder this standard's instantiation takes.
pub struct Fmu {
    pub loaded: super::loaded::Loaded,
    pub resources: String,
}

pub fn open(path: &Path) -> Fmu {
    let loaded = super::loaded::Loaded::open(path, "x86_64-linux");
    let resources = format!("{}/", loaded.dir.path().join("resources").display());
    Fmu { loaded, resources }
}

pub fn vr(name: &str) -> u32 {
    variables::by_name(name).unwrap().value_reference
}

pub type InstantiateCs = unsafe extern "C" fn(
    *const c_char,
    *const c_char,
    *const c_char,
    bool,
    bool,
    bool,
    bool,
    *const u32,
    usize,
    *mut c_void,
    Option<LogMessage>,
    *const c_void,
) -> Instance;

pub type InstantiateMe = unsafe extern "C" fn(
    *const c_char,
    *const c_char,
    *const c_char,
    bool,
    bool,
    *mut c_void,
    Option<LogMessage>,
) -> Instance;

fn variables_token() -> &'static str {
    vibratory_wrist::fmi::model_description::guid()
}

impl Fmu {
    pub fn symbol<T: Copy>(&self, name: &str) -> T {
        self.loaded.symbol(name)
    }

    pub fn instantiate(&self, token: &str, resources: &str, event_mode: bool) -> (Instance, usize) {
        let environment = environment();
        let f: InstantiateCs = self.symbol("fmi3InstantiateCoSimulation");
        let (name, token) = (CString::new("wrist").unwrap(), CString::new(token).unwrap());
        let resources = CString::new(resources).unwrap();
        let c = unsafe {
            f(
                name.as_ptr(),
                token.as_ptr(),
                resources.as_ptr(),
                false,
                true,
                event_mode,
                false,
                std::ptr::null(),
                0,
                environment,
                Some(log_message),
                std::ptr::null(),
            )
        };
        (c, environment as usize)
    }

    /// `fmi3InstantiateModelExchange` with this FMU's token and resources.
    pub fn instantiate_me(&self) -> (Instance, usize) {
        let environment = environment();
        let f: InstantiateMe = self.symbol("fmi3InstantiateModelExchange");
        let (name, token) = (
            CString::new("wrist").unwrap(),
            CString::new(variables_token()).unwrap(),
        );
        let resources = CString::new(self.resources.as_str()).unwrap();
        let c = unsafe {
            f(
                name.as_ptr(),
                token.as_ptr(),
                resources.as_ptr(),
                false,
                true,
                environment,
                Some(log_message),
            )
        };
        (c, environment as usize)
    }

    pub fn call0(&self, name: &str, c: Instance) -> Status {
        let f: unsafe extern "C" fn(Instance) -> Status = self.symbol(name);
        unsafe { f(c) }
    }

    pub fn enter_initialization(&self, c: Instance, stop: Option<f64>) -> Status {
        let f: unsafe extern "C" fn(Instance, bool, f64, f64, bool, f64) -> Status =
            self.symbol("fmi3EnterInitializationMode");
        unsafe { f(c, false, 0.0, 0.0, stop.is_some(), stop.unwrap_or(0.0)) }
    }

    pub fn get_f64(&self, c: Instance, vrs: &[u32]) -> (Status, Vec<f64>) {
        let f: unsafe extern "C" fn(Instance, *const u32, usize, *mut f64, usize) -> Status =
            self.symbol("fmi3GetFloat64");
        let mut values = vec![f64::NAN; vrs.len()];
        let status = unsafe { f(c, vrs.as_ptr(), vrs.len(), values.as_mut_ptr(), vrs.len()) };
        (status, values)
    }

    pub fn set_f64(&self, c: Instance, vrs: &[u32], values: &[f64]) -> Status {
        let f: unsafe extern "C" fn(Instance, *const u32, usize, *const f64, usize) -> Status =
            self.symbol("fmi3SetFloat64");
        unsafe { f(c, vrs.as_ptr(), vrs.len(), values.as_ptr(), values.len()) }
    }

    pub fn do_step(&self, c: Instance, t: f64, h: f64) -> Status {
        let f: unsafe extern "C" fn(
            Instance,
            f64,
            f64,
            bool,
            *mut bool,
            *mut bool,
            *mut bool,
            *mut f64,
        ) -> Status = self.symbol("fmi3DoStep");
        let (mut event, mut terminate, mut early, mut last) = (true, true, true, f64::NAN);
        let status = unsafe {
            f(
                c,
                t,
                h,
                true,
                &mut event,
                &mut terminate,
                &mut early,
                &mut last,
            )
        };
        if status == OK {
            assert!(!event && !terminate && !early);
            assert_eq!(last, t + h);
        }
        status
    }

    pub fn free(&self, c: Instance) {
        let f: unsafe extern "C" fn(Instance) = self.symbol("fmi3FreeInstance");
        unsafe { f(c) }
    }

    pub fn run(&self, c: Instance, t0: f64, t1: f64, h: f64) -> Vec<Vec<f64>> {
        let outputs: Vec<u32> = variables::of_causality(variables::Causality::Output)
            .map(|v| v.value_reference)
            .collect();
        let n = ((t1 - t0) / h).round() as usize;
        (0..n)
            .map(|k| {
                let t = t0 + k as f64 * h;
                assert_eq!(self.do_step(c, t, h), OK, "step at {t}");
                let (status, values) = self.get_f64(c, &outputs);
                assert_eq!(status, OK);
                values
            })
            .collect()
    }
}

pub fn with_state(fmu: &Fmu, c: Instance, f: impl Fn(V, Instance) -> Status) -> Status {
    let get: unsafe extern "C" fn(Instance, *mut V) -> Status = fmu.symbol("fmi3GetFMUState");
    let free: unsafe extern "C" fn(Instance, *mut V) -> Status = fmu.symbol("fmi3FreeFMUState");
    let mut state: V = std::ptr::null_mut();
    let status = unsafe { get(c, &mut state) };
    if status != OK {
        return status;
    }
    let status = f(state, c);
    let freed = unsafe { free(c, &mut state) };
    assert!(state.is_null());
    if status != OK {
        status
    } else {
        freed
    }
}

pub fn serialize(fmu: &Fmu, c: Instance, state: V) -> (Status, Vec<u8>) {
    let size_of: unsafe extern "C" fn(Instance, V, *mut usize) -> Status =
        fmu.symbol("fmi3SerializedFMUStateSize");
    let serialize: unsafe extern "C" fn(Instance, V, *mut u8, usize) -> Status =
        fmu.symbol("fmi3SerializeFMUState");
    let mut size = 0;
    let status = unsafe { size_of(c, state, &mut size) };
    if status != OK {
        return (status, Vec::new());
    }
    let mut bytes = vec![0u8; size];
    (
        unsafe { serialize(c, state, bytes.as_mut_ptr(), size) },
        bytes,
    )
}
