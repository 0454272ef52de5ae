//! Running the `rodyn` binary from the command tests (`derivatives`, `kinematics`, `regressor`):
//! its output, success with stdout as text or JSON. Each test keeps its own `fails` (what a failure
//! must look like differs). Included with `#[path = "support/run.rs"] mod run;`.
#![allow(dead_code)]

use serde_json::Value;
use std::process::{Command, Output};

/// Runs `rodyn ARGS`, capturing stdout and stderr.
pub fn rodyn(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_rodyn"))
        .args(args)
        .output()
        .expect("run rodyn")
}

pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Runs and expects success; returns stdout.
pub fn ok(args: &[&str]) -> String {
    let o = rodyn(args);
    assert!(o.status.success(), "rodyn {args:?} failed: {}", stderr(&o));
    String::from_utf8(o.stdout).expect("utf-8")
}

/// Runs and expects success with one JSON value on stdout.
pub fn json(args: &[&str]) -> Value {
    serde_json::from_str(&ok(args)).expect("valid JSON")
}

/// A JSON array of numbers.
pub fn floats(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap_or_else(|| panic!("not an array: {v}"))
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}
