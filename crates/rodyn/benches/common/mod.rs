//! Shared by the criterion benchmarks.

/// Thread CPU time in ns (time the thread is descheduled is not counted, as in the Pinocchio
/// anchor's benchmark), from the `cpu-time` crate — the clock `rodyn bench` uses too. Where
/// the platform has no thread CPU clock it falls back to wall time and says so on stderr, once.
pub fn thread_cpu_ns() -> u64 {
    #[cfg(any(unix, windows))]
    if let Ok(t) = cpu_time::ThreadTime::try_now() {
        return t.as_duration().as_nanos() as u64;
    }
    wall_ns()
}

fn wall_ns() -> u64 {
    use std::sync::OnceLock;
    static T0: OnceLock<std::time::Instant> = OnceLock::new();
    let t0 = T0.get_or_init(|| {
        eprintln!("note: no thread CPU clock here: timing wall time instead");
        std::time::Instant::now()
    });
    t0.elapsed().as_nanos() as u64
}
