//! What the FMI 2.0 and 3.0 fixtures (`fmi2.rs`, `fmi3.rs`) share: an FMU unzipped with its
//! library loaded, a fresh environment pointer per instance, and the messages the
//! instances log, kept per environment. `unsafe` is needed to load and call a C library.

use std::ffi::c_void;
use std::path::Path;
use std::sync::Mutex;

/// One logged message: environment pointer, instance name (FMI 2.0 only; empty in FMI
/// 3.0, whose logger does not pass it), status, category, message.
#[derive(Debug, Clone)]
pub struct Message {
    pub environment: usize,
    pub instance: String,
    pub status: i32,
    pub category: String,
    pub text: String,
}

pub static MESSAGES: Mutex<Vec<Message>> = Mutex::new(Vec::new());

/// Forgets the messages of `environment` (a long fuzzing run would keep them all).
pub fn discard_messages(environment: usize) {
    MESSAGES
        .lock()
        .unwrap()
        .retain(|m| m.environment != environment);
}

pub fn messages_of(environment: usize) -> Vec<Message> {
    MESSAGES
        .lock()
        .unwrap()
        .iter()
        .filter(|m| m.environment == environment)
        .cloned()
        .collect()
}

/// A unique environment pointer per instance, to find its messages.
pub fn environment() -> *mut c_void {
    static NEXT: Mutex<usize> = Mutex::new(0x1000);
    let mut next = NEXT.lock().unwrap();
    *next += 16;
    *next as *mut c_void
}

/// An FMU unzipped into a temporary folder (removed when this is dropped), its library
/// loaded.
pub struct Loaded {
    pub library: libloading::Library,
    /// The unzipped FMU's root.
    pub dir: tempfile::TempDir,
}

impl Loaded {
    /// Unzips `path` and loads its library `binaries/<platform>/VibratoryWrist.so`.
    pub fn open(path: &Path, platform: &str) -> Self {
        let dir = super::unzip(path);
        let so = dir
            .path()
            .join(format!("binaries/{platform}/VibratoryWrist.so"));
        let library = unsafe { libloading::Library::new(&so) }.expect("the library loads");
        Loaded { library, dir }
    }

    /// The exported function `name`.
    pub fn symbol<T: Copy>(&self, name: &str) -> T {
        unsafe {
            *self
                .library
                .get::<T>(name.as_bytes())
                .unwrap_or_else(|e| panic!("{name}: {e}"))
        }
    }
}
