//! The Lagrange–Euler engine is written once over [`rodyn::Real`]. Run on dual numbers
//! (a + b ε, ε² = 0) it differentiates itself exactly, which checks the lecture's identities:
//! C_i = ∂P/∂q_i, and h_icd = ½ (∂D_ic/∂q_d + ∂D_id/∂q_c − ∂D_cd/∂q_i), the Christoffel symbols of D.

use num_traits::{One, Zero};
use rand::{rngs::StdRng, Rng, SeedableRng};
use rodyn::lagrange_euler::{self as le, LeData};
use rodyn::Real;
use std::ops::{Add, AddAssign, Mul, MulAssign, Neg, Sub, SubAssign};

#[derive(Clone, Copy, Debug, PartialEq)]
struct Dual {
    re: f64,
    eps: f64,
}

impl Dual {
    fn var(re: f64) -> Dual {
        Dual { re, eps: 1.0 }
    }
    fn cst(re: f64) -> Dual {
        Dual { re, eps: 0.0 }
    }
}

impl Add for Dual {
    type Output = Dual;
    fn add(self, o: Dual) -> Dual {
        Dual {
            re: self.re + o.re,
            eps: self.eps + o.eps,
        }
    }
}
impl Sub for Dual {
    type Output = Dual;
    fn sub(self, o: Dual) -> Dual {
        Dual {
            re: self.re - o.re,
            eps: self.eps - o.eps,
        }
    }
}
impl Mul for Dual {
    type Output = Dual;
    fn mul(self, o: Dual) -> Dual {
        Dual {
            re: self.re * o.re,
            eps: self.re * o.eps + self.eps * o.re,
        }
    }
}
impl Neg for Dual {
    type Output = Dual;
    fn neg(self) -> Dual {
        Dual {
            re: -self.re,
            eps: -self.eps,
        }
    }
}
impl AddAssign for Dual {
    fn add_assign(&mut self, o: Dual) {
        *self = *self + o;
    }
}
impl SubAssign for Dual {
    fn sub_assign(&mut self, o: Dual) {
        *self = *self - o;
    }
}
impl MulAssign for Dual {
    fn mul_assign(&mut self, o: Dual) {
        *self = *self * o;
    }
}
impl Zero for Dual {
    fn zero() -> Dual {
        Dual::cst(0.0)
    }
    fn is_zero(&self) -> bool {
        self.re == 0.0 && self.eps == 0.0
    }
}
impl One for Dual {
    fn one() -> Dual {
        Dual::cst(1.0)
    }
}
impl Real for Dual {
    fn from_f64(x: f64) -> Dual {
        Dual::cst(x)
    }
    fn sin(&self) -> Dual {
        Dual {
            re: self.re.sin(),
            eps: self.eps * self.re.cos(),
        }
    }
    fn cos(&self) -> Dual {
        Dual {
            re: self.re.cos(),
            eps: -self.eps * self.re.sin(),
        }
    }
}

/// q as duals seeded along joint k.
fn seeded(q: &[f64], k: usize) -> Vec<Dual> {
    q.iter()
        .enumerate()
        .map(|(i, &x)| if i == k { Dual::var(x) } else { Dual::cst(x) })
        .collect()
}

fn check(name: &str) {
    let model = rodyn::bundled::load_model(name).unwrap();
    let n = model.nv();
    let mut rng = StdRng::seed_from_u64(21);
    let mut real = LeData::<f64>::new(&model);
    let mut dual = LeData::<Dual>::new(&model);
    for _ in 0..5 {
        let q: Vec<f64> = (0..n).map(|_| rng.gen_range(-2.0..2.0)).collect();
        let qd: Vec<f64> = (0..n).map(|_| rng.gen_range(-1.0..1.0)).collect();
        le::inverse_dynamics(&mut real, &q, &qd, &vec![0.0; n]);
        let h: Vec<Vec<Vec<f64>>> = (0..n)
            .map(|i| (0..n).map(|c| (0..n).map(|d| real.h_icd(i, c, d)).collect()).collect())
            .collect();
        // ∂D/∂q_k and ∂P/∂q_k, exactly.
        let mut dd = Vec::new();
        for k in 0..n {
            let qk = seeded(&q, k);
            le::mass_matrix(&mut dual, &qk);
            // The real parts are the f64 engine's numbers, to the last bit.
            for i in 0..n {
                for c in 0..n {
                    assert_eq!(dual.d[(i, c)].re, real.d[(i, c)], "{name}: dual and f64 engines differ");
                }
            }
            let dp = le::potential_energy(&dual).eps;
            assert!(
                (dp - real.c[k]).abs() <= 1e-12 * (1.0 + dp.abs()),
                "{name}: C{} = {} but ∂P/∂q = {dp}",
                k + 1,
                real.c[k]
            );
            dd.push(dual.d.map(|x| x.eps));
        }
        for i in 0..n {
            for c in 0..n {
                for d in 0..n {
                    // Christoffel symbol of the first kind: ½ (∂D_ic/∂q_d + ∂D_id/∂q_c − ∂D_cd/∂q_i).
                    let want = 0.5 * (dd[d][(i, c)] + dd[c][(i, d)] - dd[i][(c, d)]);
                    let got = h[i][c][d];
                    assert_eq!(got, h[i][d][c], "{name}: h_icd must be symmetric in c, d");
                    assert!(
                        (got - want).abs() <= 1e-10 * (1.0 + want.abs()),
                        "{name}: h{}{}{} {got} vs Christoffel {want}",
                        i + 1,
                        c + 1,
                        d + 1
                    );
                }
            }
        }
    }
}

#[test]
fn dual_numbers_run_the_same_engine_and_confirm_the_identities() {
    for name in ["two-link", "scara", "ur5", "panda"] {
        check(name);
    }
}
