//! A shared library opened with `dlopen` and its symbols, with `dlerror`'s reason in every
//! error (the peers' libraries: `examples/casadi_pair.rs`, `examples/pinocchio_peer.rs`).

use std::ffi::{CStr, CString, c_char, c_void};

/// An open library (never closed: the peers use it until the process ends).
pub(crate) struct Library {
    path: String,
    handle: *mut c_void,
}

impl Library {
    /// `dlopen(path, RTLD_NOW | RTLD_LOCAL)`.
    pub(crate) fn open(path: &str) -> Result<Self, String> {
        let c_path = CString::new(path).map_err(|_| format!("{path}: path contains NUL"))?;
        // SAFETY: dlopen is called with a NUL-terminated path, as documented.
        let handle = unsafe { libc::dlopen(c_path.as_ptr(), libc::RTLD_NOW | libc::RTLD_LOCAL) };
        if handle.is_null() {
            return Err(format!("dlopen {path}: {}", dl_error()));
        }
        Ok(Self {
            path: path.into(),
            handle,
        })
    }

    /// The address of symbol `name` (to be transmuted by the caller to its declared type).
    pub(crate) fn symbol(&self, name: &str) -> Result<*mut c_void, String> {
        let c = CString::new(name).map_err(|_| format!("symbol name {name:?} contains NUL"))?;
        // SAFETY: `handle` is a live handle from dlopen; the name is NUL-terminated.
        let p = unsafe { libc::dlsym(self.handle, c.as_ptr()) };
        if p.is_null() {
            Err(format!("{}: no symbol {name}: {}", self.path, dl_error()))
        } else {
            Ok(p)
        }
    }
}

fn dl_error() -> String {
    // SAFETY: dlerror returns NULL or a NUL-terminated string owned by libc.
    unsafe {
        let e: *const c_char = libc::dlerror();
        if e.is_null() {
            "unknown error".into()
        } else {
            CStr::from_ptr(e).to_string_lossy().into_owned()
        }
    }
}
