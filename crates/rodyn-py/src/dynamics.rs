//! The O(n) algorithms (RNEA, ABA, CRBA, ...) on one state or a batch, one definition each.
//!
//! An algorithm is an [`Algorithm`]: its input names, the shape of its result, and its
//! computation on one state (the model's workspace) and on a batch (`rodyn::batch`). The
//! `algorithm!` macro writes both that definition and the Python function (docstring,
//! signature `(model, inputs..., *, out=None)`), whose body is the one generic [`run`]: read
//! the inputs with [`read`], check them with [`check_states`] (GIL held), then compute with
//! [`compute`] (one state with the GIL held, a batch with it released). The vectorcall entry
//! points of [`fastcall`](crate::fastcall) run the same [`run`].

use crate::arrays::{check_states, compute, read, Input, Kind};
use crate::model::PyModel;
use pyo3::prelude::*;
use rodyn::{algorithms as alg, batch, Data, Model};

/// One algorithm exposed to Python, with its K input arrays.
pub trait Algorithm<const K: usize> {
    /// The Python name.
    const NAME: &'static str;
    /// The names of the input arrays, in signature order (after `model`).
    const INPUTS: [&'static str; K];
    /// The result of one state: a vector, a matrix or a number.
    const KIND: Kind;
    /// The result of one state (inputs of shape (n,)) into `out`, on the model's workspace.
    fn single(model: &Model, data: &mut Data, inputs: [&[f64]; K], out: &mut [f64]);
    /// The results of N states (inputs of shape (N, n), row-major) into `out`.
    fn batch(model: &Model, inputs: [&[f64]; K], out: &mut [f64]) -> rodyn::Result<()>;
}

/// Reads the K input arrays `args` named `names` (in order, stopping at the first error) and
/// checks them as one state or a batch ([`check_states`]): the inputs and `None` for one
/// state, `Some(N)` for N.
pub fn read_states<'a, 'py, const K: usize>(
    n: usize,
    args: [&'a Bound<'py, PyAny>; K],
    names: [&str; K],
) -> PyResult<([Input<'a, 'py>; K], Option<usize>)> {
    let mut error = None;
    let inputs: [Option<Input<'a, 'py>>; K] = std::array::from_fn(|i| match error {
        Some(_) => None,
        None => read(args[i], names[i], true).map_err(|e| error = Some(e)).ok(),
    });
    if let Some(e) = error {
        return Err(e);
    }
    let inputs = inputs.map(|a| a.expect("every input was read"));
    let named: [(&str, &Input<'_, '_>); K] = std::array::from_fn(|i| (names[i], &inputs[i]));
    let count = check_states(n, &named)?;
    Ok((inputs, count))
}

/// Reads, checks and computes algorithm `A` on `args` (its inputs in signature order), into
/// `out` if given: the body of every function of this module.
pub fn run<'py, A: Algorithm<K>, const K: usize>(
    model: &Bound<'py, PyModel>,
    args: [&Bound<'py, PyAny>; K],
    out: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let m = model.get();
    let (inputs, count) = read_states(m.model.nv(), args, A::INPUTS)?;
    let values: [&[f64]; K] = std::array::from_fn(|i| inputs[i].values());
    compute(
        model.py(),
        m,
        count,
        A::KIND,
        &values,
        out,
        |d, r| A::single(&m.model, d, values, r),
        |r| A::batch(&m.model, values, r),
    )
}

/// Defines an algorithm: its [`Algorithm`] (a unit struct) and its Python function.
///
/// `fn NAME(INPUTS...) -> KIND as STRUCT<K>;`, then `single |model, data, out| EXPR;` and
/// `batch |model, out| EXPR;`, where the expressions see the inputs by their names.
macro_rules! algorithm {
    (
        $(#[$attr:meta])*
        fn $name:ident($($arg:ident),+) -> $kind:ident as $alg:ident<$k:literal>;
        single |$m:ident, $d:ident, $r:ident| $single:expr;
        batch |$bm:ident, $br:ident| $batch:expr;
    ) => {
        #[doc = concat!("The definition of [`", stringify!($name), "()`](", stringify!($name), ").")]
        pub struct $alg;

        impl Algorithm<$k> for $alg {
            const NAME: &'static str = stringify!($name);
            const INPUTS: [&'static str; $k] = [$(stringify!($arg)),+];
            const KIND: Kind = Kind::$kind;
            #[inline(always)]
            fn single($m: &Model, $d: &mut Data, [$($arg),+]: [&[f64]; $k], $r: &mut [f64]) {
                $single;
            }
            #[inline(always)]
            fn batch($bm: &Model, [$($arg),+]: [&[f64]; $k], $br: &mut [f64]) -> rodyn::Result<()> {
                $batch
            }
        }

        $(#[$attr])*
        #[pyfunction]
        #[pyo3(signature = (model, $($arg),+, *, out=None))]
        pub fn $name<'py>(
            model: &Bound<'py, PyModel>,
            $($arg: &Bound<'py, PyAny>,)+
            out: Option<&Bound<'py, PyAny>>,
        ) -> PyResult<Bound<'py, PyAny>> {
            run::<$alg, $k>(model, [$($arg),+], out)
        }
    };
}

algorithm! {
    /// Inverse dynamics by the recursive Newton–Euler algorithm:
    /// tau = M(q) qdd + C(q, qd) qd + g(q).
    ///
    /// q (rad or m), qd (rad/s or m/s), qdd (rad/s² or m/s²): shape (n,) for one state or (N, n) for
    /// N states (computed in parallel). Returns tau (N·m or N) of the same shape, into ``out`` if
    /// given (a writeable C-contiguous float64 array of that shape sharing no memory with the
    /// inputs, which is returned). Same as Pinocchio's ``pin.rnea(model, data, q, v, a)``.
    fn rnea(q, qd, qdd) -> Vector as Rnea<3>;
    single |m, d, r| r.copy_from_slice(alg::rnea(m, d, q, qd, qdd).as_slice());
    batch |m, r| batch::rnea(m, q, qd, qdd, r);
}

algorithm! {
    /// Forward dynamics by the articulated-body algorithm:
    /// qdd = M(q)⁻¹ (tau − C(q, qd) qd − g(q)).
    ///
    /// q (rad or m), qd (rad/s or m/s), tau (N·m or N): shape (n,) or (N, n). Returns qdd (rad/s² or
    /// m/s²) of the same shape (into ``out`` if given). Same as Pinocchio's ``pin.aba``.
    fn aba(q, qd, tau) -> Vector as Aba<3>;
    single |m, d, r| r.copy_from_slice(alg::aba(m, d, q, qd, tau).as_slice());
    batch |m, r| batch::aba(m, q, qd, tau, r);
}

algorithm! {
    /// Forward dynamics by the mass matrix's tree-sparse LTDL (Cholesky) factorization:
    /// qdd = M(q)⁻¹ (tau − nle(q, qd)), the same result as ``aba``.
    ///
    /// q, qd, tau: shape (n,) or (N, n). Returns qdd of the same shape (into ``out`` if given).
    fn forward_dynamics_cholesky(q, qd, tau) -> Vector as ForwardDynamicsCholesky<3>;
    single |m, d, r| r.copy_from_slice(alg::forward_dynamics_cholesky(m, d, q, qd, tau).as_slice());
    batch |m, r| batch::forward_dynamics_cholesky(m, q, qd, tau, r);
}

algorithm! {
    /// The joint-space mass (inertia) matrix M(q) by the composite-rigid-body algorithm, full and
    /// symmetric (kg·m², kg·m or kg by joint types).
    ///
    /// q: shape (n,) or (N, n). Returns shape (n, n) or (N, n, n) (into ``out`` if given). Same as
    /// Pinocchio's ``pin.crba`` after symmetrizing.
    fn crba(q) -> Matrix as Crba<1>;
    // M is symmetric with both triangles filled: its column-major storage is row-major.
    single |m, d, r| r.copy_from_slice(alg::crba(m, d, q).as_slice());
    batch |m, r| batch::crba(m, q, r);
}

algorithm! {
    /// The inverse mass matrix M(q)⁻¹ (symmetric), from the LTDL factorization of M.
    ///
    /// q: shape (n,) or (N, n). Returns shape (n, n) or (N, n, n) (into ``out`` if given). Pinocchio:
    /// ``pin.computeMinverse``.
    fn mass_matrix_inverse(q) -> Matrix as MassMatrixInverse<1>;
    single |m, d, r| batch::copy_row_major(alg::mass_matrix_inverse(m, d, q), r);
    batch |m, r| batch::mass_matrix_inverse(m, q, r);
}

algorithm! {
    /// The Coriolis matrix C(q, qd), Christoffel-consistent: C qd = nle − g and Ṁ − 2C is
    /// skew-symmetric (Pinocchio's ``pin.computeCoriolisMatrix``).
    ///
    /// q, qd: shape (n,) or (N, n). Returns shape (n, n) or (N, n, n) (into ``out`` if given);
    /// C @ qd is the Coriolis and centrifugal torque (N·m or N).
    fn coriolis_matrix(q, qd) -> Matrix as CoriolisMatrix<2>;
    single |m, d, r| batch::copy_row_major(alg::coriolis_matrix(m, d, q, qd), r);
    batch |m, r| batch::coriolis_matrix(m, q, qd, r);
}

algorithm! {
    /// The gravity torques g(q) (N·m or N): the torques that hold the robot still at q
    /// (the lecture's C vector; Pinocchio's ``pin.computeGeneralizedGravity``).
    ///
    /// q: shape (n,) or (N, n). Returns the same shape (into ``out`` if given).
    fn gravity(q) -> Vector as Gravity<1>;
    single |m, d, r| r.copy_from_slice(alg::gravity(m, d, q).as_slice());
    batch |m, r| batch::gravity(m, q, r);
}

algorithm! {
    /// The nonlinear effects C(q, qd) qd + g(q) (N·m or N): inverse dynamics at qdd = 0
    /// (Pinocchio's ``pin.nonLinearEffects``).
    ///
    /// q, qd: shape (n,) or (N, n). Returns the same shape (into ``out`` if given).
    fn nonlinear_effects(q, qd) -> Vector as NonlinearEffects<2>;
    single |m, d, r| r.copy_from_slice(alg::nonlinear_effects(m, d, q, qd).as_slice());
    batch |m, r| batch::nonlinear_effects(m, q, qd, r);
}

algorithm! {
    /// The kinetic energy K = ½ qdᵀ M(q) qd, J.
    ///
    /// q, qd: shape (n,) or (N, n). Returns a float for one state, shape (N,) for a batch (into
    /// ``out`` if given: shape () or (N,)).
    fn kinetic_energy(q, qd) -> Scalar as KineticEnergy<2>;
    single |m, d, r| r[0] = alg::kinetic_energy(m, d, q, qd);
    batch |m, r| batch::kinetic_energy(m, q, qd, r);
}

algorithm! {
    /// The potential energy P = −Σ mᵢ gᵀ cᵢ (J, zero with every centre of mass at the base origin).
    ///
    /// q: shape (n,) or (N, n). Returns a float for one state, shape (N,) for a batch (into ``out``
    /// if given: shape () or (N,)).
    fn potential_energy(q) -> Scalar as PotentialEnergy<1>;
    single |m, d, r| r[0] = alg::potential_energy(m, d, q);
    batch |m, r| batch::potential_energy(m, q, r);
}
