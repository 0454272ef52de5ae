//! The thread pool batches run on: rayon's global pool (every core, or `RAYON_NUM_THREADS`), or
//! one of a chosen size set by `rodyn.set_num_threads`.

use pyo3::prelude::*;
use std::sync::{Arc, Mutex};

static POOL: Mutex<Option<Arc<rayon::ThreadPool>>> = Mutex::new(None);

fn pool() -> Option<Arc<rayon::ThreadPool>> {
    POOL.lock().unwrap_or_else(|e| e.into_inner()).clone()
}

/// Runs `f` on the chosen pool (rayon's global one by default).
pub fn install<T: Send>(f: impl FnOnce() -> T + Send) -> T {
    match pool() {
        Some(p) => p.install(f),
        None => f(),
    }
}

/// Sets the number of threads batched calls use; ``None`` goes back to the default (every core,
/// or the ``RAYON_NUM_THREADS`` environment variable). Single-state calls always run on the
/// calling thread.
#[pyfunction]
#[pyo3(signature = (threads=None))]
pub fn set_num_threads(threads: Option<usize>) -> PyResult<()> {
    let new = match threads {
        None => None,
        Some(0) => return Err(crate::errors::value_error("threads: must be at least 1, got 0")),
        Some(t) => Some(Arc::new(
            rayon::ThreadPoolBuilder::new()
                .num_threads(t)
                .thread_name(|i| format!("rodyn-{i}"))
                .build()
                .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(format!("cannot start {t} threads: {e}")))?,
        )),
    };
    *POOL.lock().unwrap_or_else(|e| e.into_inner()) = new;
    Ok(())
}

/// The number of threads batched calls use (``set_num_threads``; by default every core).
#[pyfunction]
pub fn get_num_threads() -> usize {
    match pool() {
        Some(p) => p.current_num_threads(),
        None => rayon::current_num_threads(),
    }
}
