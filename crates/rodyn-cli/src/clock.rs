//! The clock of `rodyn bench`: this thread's CPU time where the platform has one (so time
//! the thread is descheduled is not counted, as in the Pinocchio anchor's benchmark), wall
//! time elsewhere — and the output says which.

use std::time::Instant;

/// Which time [`Clock::now_ns`] measures.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Clock {
    /// CPU time of the calling thread.
    ThreadCpu,
    /// Wall time since the clock was made (no thread CPU clock here).
    Wall(Instant),
}

impl Clock {
    /// The thread CPU clock if it works here, otherwise wall time.
    pub fn detect() -> Clock {
        if thread_cpu().is_some() {
            Clock::ThreadCpu
        } else {
            Clock::Wall(Instant::now())
        }
    }

    /// The current time, ns.
    pub fn now_ns(&self) -> u64 {
        match self {
            Clock::ThreadCpu => thread_cpu().unwrap_or(0),
            Clock::Wall(t0) => t0.elapsed().as_nanos() as u64,
        }
    }

    /// What it measures, for the output.
    pub fn describe(&self) -> &'static str {
        match self {
            Clock::ThreadCpu => "thread CPU time",
            Clock::Wall(_) => "wall time: no thread CPU clock on this platform",
        }
    }

    /// The key of `describe` in JSON.
    pub fn key(&self) -> &'static str {
        match self {
            Clock::ThreadCpu => "thread_cpu",
            Clock::Wall(_) => "wall",
        }
    }
}

#[cfg(any(unix, windows))]
fn thread_cpu() -> Option<u64> {
    cpu_time::ThreadTime::try_now()
        .ok()
        .map(|t| t.as_duration().as_nanos() as u64)
}

#[cfg(not(any(unix, windows)))]
fn thread_cpu() -> Option<u64> {
    None
}
