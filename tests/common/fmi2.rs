//! The FMI 2.0 library loaded with `libloading` as a C importer sees it: shared by the
//! FMI 2.0 integration tests. `unsafe` is needed to call a C library.

use std::ffi::{c_char, c_int, c_uint, c_void, CStr, CString};
use std::path::Path;
use std::sync::Mutex;

use vibratory_wrist::fmi::model_description::guid;
use vibratory_wrist::variables;

pub type Component = *mut c_void;
pub type Status = c_int;
pub const OK: Status = 0;
pub const ERROR: Status = 3;
/// `fmi2Type`.
pub const MODEL_EXCHANGE: c_int = 0;
pub const CO_SIMULATION: c_int = 1;

/// The FMI 2.0 logger is variadic; the FMU always calls it with the format "%s" and one
/// string argument, which on x86_64 (System V) arrives like a sixth pointer argument.
pub type Logger = unsafe extern "C" fn(
    *mut c_void,
    *const c_char,
    Status,
    *const c_char,
    *const c_char,
    *const c_char,
);

#[repr(C)]
pub struct Callbacks {
    pub logger: Option<Logger>,
    pub allocate: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
    pub free: Option<unsafe extern "C" fn(*mut c_void)>,
    pub step_finished: Option<unsafe extern "C" fn(*mut c_void, Status)>,
    pub environment: *mut c_void,
}

// Each test binary uses a part of the shared fixture.
#[allow(unused_imports)]
pub use super::loaded::{discard_messages, environment, messages_of, Message, MESSAGES};

/// Callbacks of the live instances (instance, callbacks), freed with the instance.
static CALLBACKS: Mutex<Vec<(usize, usize)>> = Mutex::new(Vec::new());

pub unsafe extern "C" fn logger(
    environment: *mut c_void,
    instance: *const c_char,
    status: Status,
    category: *const c_char,
    format: *const c_char,
    argument: *const c_char,
) {
    let text = |p: *const c_char| CStr::from_ptr(p).to_string_lossy().into_owned();
    assert_eq!(text(format), "%s", "the message is passed as an argument");
    MESSAGES.lock().unwrap().push(Message {
        environment: environment as usize,
        instance: text(instance),
        status,
        category: text(category),
        text: text(argument),
    });
}

/// An FMU loaded, with the URI of its resources folder this standard's instantiation takes.
pub struct Fmu {
    pub loaded: super::loaded::Loaded,
    pub resources: String,
}

pub fn open(path: &Path) -> Fmu {
    let loaded = super::loaded::Loaded::open(path, "linux64");
    let resources = url_of(&loaded.dir.path().join("resources"));
    Fmu { loaded, resources }
}

pub fn url_of(path: &Path) -> String {
    format!("file://{}", path.display())
}

impl Fmu {
    pub fn symbol<T: Copy>(&self, name: &str) -> T {
        self.loaded.symbol(name)
    }

    /// Instantiates with logging on and a fresh environment pointer.
    pub fn instantiate(&self, name: &str, guid: &str, resources: &str) -> (Component, usize) {
        self.instantiate_as(CO_SIMULATION, name, guid, resources)
    }

    /// `fmi2Instantiate` with `fmu_type` (fmi2ModelExchange 0, fmi2CoSimulation 1).
    pub fn instantiate_as(
        &self,
        fmu_type: c_int,
        name: &str,
        guid: &str,
        resources: &str,
    ) -> (Component, usize) {
        let environment = environment();
        // The callbacks must outlive the instance: kept until `free`, or leaked when the
        // instantiation fails (a few refused calls per test).
        let callbacks = Box::into_raw(Box::new(Callbacks {
            logger: Some(logger),
            allocate: None,
            free: None,
            step_finished: None,
            environment,
        }));
        let f: unsafe extern "C" fn(
            *const c_char,
            c_int,
            *const c_char,
            *const c_char,
            *const Callbacks,
            c_int,
            c_int,
        ) -> Component = self.symbol("fmi2Instantiate");
        let name = CString::new(name).unwrap();
        let guid = CString::new(guid).unwrap();
        let resources = CString::new(resources).unwrap();
        let c = unsafe {
            f(
                name.as_ptr(),
                fmu_type,
                guid.as_ptr(),
                resources.as_ptr(),
                callbacks,
                0,
                1,
            )
        };
        if !c.is_null() {
            CALLBACKS
                .lock()
                .unwrap()
                .push((c as usize, callbacks as usize));
        }
        (c, environment as usize)
    }

    /// A fresh model-exchange instance.
    pub fn new_me_instance(&self) -> (Component, usize) {
        let (c, e) = self.instantiate_as(MODEL_EXCHANGE, "wrist", guid(), &self.resources);
        assert!(!c.is_null());
        (c, e)
    }

    pub fn new_instance(&self) -> (Component, usize) {
        let (c, e) = self.instantiate("wrist", guid(), &self.resources);
        assert!(!c.is_null());
        (c, e)
    }

    pub fn free(&self, c: Component) {
        let f: unsafe extern "C" fn(Component) = self.symbol("fmi2FreeInstance");
        unsafe { f(c) }
        let mut kept = CALLBACKS.lock().unwrap();
        if let Some(i) = kept.iter().position(|&(k, _)| k == c as usize) {
            let (_, callbacks) = kept.swap_remove(i);
            drop(unsafe { Box::from_raw(callbacks as *mut Callbacks) });
        }
    }

    pub fn call0(&self, name: &str, c: Component) -> Status {
        let f: unsafe extern "C" fn(Component) -> Status = self.symbol(name);
        unsafe { f(c) }
    }

    pub fn setup(&self, c: Component, stop: Option<f64>) -> Status {
        let f: unsafe extern "C" fn(Component, c_int, f64, f64, c_int, f64) -> Status =
            self.symbol("fmi2SetupExperiment");
        unsafe {
            f(
                c,
                0,
                0.0,
                0.0,
                c_int::from(stop.is_some()),
                stop.unwrap_or(0.0),
            )
        }
    }

    pub fn set_real(&self, c: Component, vrs: &[u32], values: &[f64]) -> Status {
        let f: unsafe extern "C" fn(Component, *const c_uint, usize, *const f64) -> Status =
            self.symbol("fmi2SetReal");
        unsafe { f(c, vrs.as_ptr(), vrs.len(), values.as_ptr()) }
    }

    pub fn get_real(&self, c: Component, vrs: &[u32]) -> (Status, Vec<f64>) {
        let f: unsafe extern "C" fn(Component, *const c_uint, usize, *mut f64) -> Status =
            self.symbol("fmi2GetReal");
        let mut values = vec![f64::NAN; vrs.len()];
        let status = unsafe { f(c, vrs.as_ptr(), vrs.len(), values.as_mut_ptr()) };
        (status, values)
    }

    pub fn do_step(&self, c: Component, t: f64, h: f64) -> Status {
        let f: unsafe extern "C" fn(Component, f64, f64, c_int) -> Status =
            self.symbol("fmi2DoStep");
        unsafe { f(c, t, h, 1) }
    }

    /// Instantiated -> Initialization Mode -> Step Mode with a stop time of 10 s.
    pub fn initialized(&self) -> (Component, usize) {
        let (c, e) = self.new_instance();
        assert_eq!(self.setup(c, Some(10.0)), OK);
        assert_eq!(self.call0("fmi2EnterInitializationMode", c), OK);
        assert_eq!(self.call0("fmi2ExitInitializationMode", c), OK);
        (c, e)
    }

    /// Steps of `h` from `t0` to `t1`, returning the outputs after each step.
    pub fn run(&self, c: Component, t0: f64, t1: f64, h: f64) -> Vec<Vec<f64>> {
        let outputs: Vec<u32> = variables::of_causality(variables::Causality::Output)
            .map(|v| v.value_reference)
            .collect();
        let n = ((t1 - t0) / h).round() as usize;
        (0..n)
            .map(|k| {
                let t = t0 + k as f64 * h;
                assert_eq!(self.do_step(c, t, h), OK, "step at {t}");
                let (status, values) = self.get_real(c, &outputs);
                assert_eq!(status, OK);
                values
            })
            .collect()
    }
}

pub fn vr(name: &str) -> u32 {
    variables::by_name(name).unwrap().value_reference
}

/// Gets an FMU state, runs `f` with it, frees it; the status of the first failing call.
pub fn with_state(fmu: &Fmu, c: Component, f: impl Fn(*mut c_void, Component) -> Status) -> Status {
    let get: unsafe extern "C" fn(Component, *mut *mut c_void) -> Status =
        fmu.symbol("fmi2GetFMUstate");
    let free: unsafe extern "C" fn(Component, *mut *mut c_void) -> Status =
        fmu.symbol("fmi2FreeFMUstate");
    let mut state: *mut c_void = std::ptr::null_mut();
    let status = unsafe { get(c, &mut state) };
    if status != OK {
        return status;
    }
    let status = f(state, c);
    let freed = unsafe { free(c, &mut state) };
    assert!(state.is_null(), "fmi2FreeFMUstate sets the pointer to NULL");
    if status != OK {
        status
    } else {
        freed
    }
}

pub fn serialize(fmu: &Fmu, c: Component, state: *mut c_void) -> (Status, Vec<u8>) {
    let size_of: unsafe extern "C" fn(Component, *mut c_void, *mut usize) -> Status =
        fmu.symbol("fmi2SerializedFMUstateSize");
    let serialize: unsafe extern "C" fn(Component, *mut c_void, *mut c_char, usize) -> Status =
        fmu.symbol("fmi2SerializeFMUstate");
    let mut size = 0;
    let status = unsafe { size_of(c, state, &mut size) };
    if status != OK {
        return (status, Vec::new());
    }
    let mut bytes = vec![0u8; size];
    let status = unsafe { serialize(c, state, bytes.as_mut_ptr().cast(), size) };
    (status, bytes)
}
