//! Closed-form equations of motion: the lecture's derivation done symbolically.
//!
//! * [`expr`]: the expression type [`Expr`] — sparse polynomials with exact rational coefficients
//!   in sin q_k, cos q_k, parameters and rates, with s² + c² = 1 built into a canonical form. It
//!   implements [`crate::Real`], so the generic Lagrange–Euler engine runs on it unchanged.
//! * [`params`]: the symbols, and the model's constants as expressions (the model's numbers as
//!   exact rationals, or named DH parameters).
//! * [`derive`](mod@derive): D_ic, h_icd, C_i and τ_i of a model.
//! * [`document`](mod@document): the documents `rodyn equations` prints (text, LaTeX, Python,
//!   Rust, C, the steps), for the command line and Python alike.
//! * [`codegen`]: self-contained Rust or C functions for τ, M, h, g (Horner schemes, common
//!   subexpressions computed once, sin/cos once), with their operation counts, each from the
//!   closed form or from [`newton_euler`](mod@newton_euler), whichever is cheaper.
//! * [`newton_euler`](mod@newton_euler): a customized Newton–Euler code generator (SYMORO's
//!   method): the RNEA unrolled on the model's numbers, its zeros and ones exploited.
//! * [`print`](mod@print): readable output (text, LaTeX, Python/SymPy) with the simplifications a reader
//!   expects: collected coefficients, common factors pulled out, angle sums (c1 c2 − s1 s2 = c12).

pub mod codegen;
mod dag;
pub mod derive;
pub mod document;
pub mod expr;
pub mod newton_euler;
pub mod params;
pub mod print;

pub use derive::{derive, derive_with, derive_within, Equations, HMethod, Wanted};
pub use expr::{rational_from_f64, within_budget, Expr, Mono, Var, VarKind, Q};
pub use params::{ParamMode, Role, Setup, Symbol, Symbols};
