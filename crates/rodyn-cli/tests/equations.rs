//! `rodyn equations` end to end: the Python (SymPy) output checked by SymPy against the lecture's
//! closed form (or, without SymPy, evaluated with Python's `math` against it), every bundled
//! model's Python τ evaluated against RNEA, LaTeX/JSON structure, `--steps`, and bad input.

use rand::{rngs::StdRng, Rng, SeedableRng};
use serde_json::Value;
use std::io::Write;
use std::process::{Command, Output, Stdio};

fn rodyn(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_rodyn"))
        .args(args)
        .output()
        .expect("run rodyn")
}

fn ok(args: &[&str]) -> String {
    let o = rodyn(args);
    assert!(
        o.status.success(),
        "rodyn {args:?} failed: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8(o.stdout).expect("utf-8")
}

/// Runs `python3` on `script` with `input` on stdin; `None` if there is no python3.
fn python(script: &str, input: &str) -> Option<String> {
    let mut child = Command::new("python3")
        .arg("-c")
        .arg(script)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .ok()?;
    child
        .stdin
        .take()
        .expect("stdin")
        .write_all(input.as_bytes())
        .expect("write");
    let o = child.wait_with_output().expect("python3");
    assert!(
        o.status.success(),
        "python3 failed: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    Some(String::from_utf8(o.stdout).expect("utf-8"))
}

/// Is SymPy importable? (`RODYN_TEST_NO_SYMPY=1` exercises the plain-`math` fallback.)
fn has_sympy() -> bool {
    if std::env::var_os("RODYN_TEST_NO_SYMPY").is_some() {
        return false;
    }
    Command::new("python3")
        .args(["-c", "import sympy"])
        .output()
        .map(|o| o.status.success())
        .unwrap_or(false)
}

/// The lecture's corrected τ1, τ2 (errata 2, 3), per-link radius, L_i = a_i, in Python syntax.
const LECTURE: &str = "
lec_tau1 = ((m1/3 + m2)*a1**2 + m2*a2**2/3 + m2*a1*a2*cos(q2) + (m1*r1**2 + m2*r2**2)/4)*qdd1 \
 + (m2*a2**2/3 + m2*r2**2/4 + m2*a1*a2*cos(q2)/2)*qdd2 - m2*a1*a2*sin(q2)*qd1*qd2 \
 - m2*a1*a2*sin(q2)*qd2**2/2 + (m1/2 + m2)*g*a1*cos(q1) + m2*g*a2*cos(q1 + q2)/2
lec_tau2 = (m2*a2**2/3 + m2*r2**2/4 + m2*a1*a2*cos(q2)/2)*qdd1 + (m2*a2**2/3 + m2*r2**2/4)*qdd2 \
 + m2*a1*a2*sin(q2)*qd1**2/2 + m2*g*a2*cos(q1 + q2)/2
";

#[test]
fn two_link_python_equals_the_lecture_closed_form() {
    let out = ok(&[
        "equations",
        "two-link",
        "--params",
        "symbolic",
        "--format",
        "python",
        "--what",
        "all",
    ]);
    assert!(out.contains("# m1 = 2.0  kg, mass of link 1"), "{out}");
    assert!(out.contains("# g = 9.81  m/s^2"), "{out}");
    let lines: Vec<&str> = out.lines().filter(|l| !l.starts_with('#')).collect();
    for name in [
        "D1_1", "D1_2", "D2_2", "h1_1_2", "h1_2_2", "h2_1_1", "C1_2", "g1", "g2", "tau1", "tau2",
    ] {
        assert!(
            lines.iter().any(|l| l.starts_with(&format!("{name} = "))),
            "{name} missing: {out}"
        );
    }
    let body = lines.join("\n");
    if has_sympy() {
        // SymPy: sympify every right-hand side and check the difference simplifies to 0.
        let script = format!(
            "import sys\nfrom sympy import *\nq1,q2,qd1,qd2,qdd1,qdd2,m1,m2,a1,a2,r1,r2,g = symbols('q1 q2 qd1 qd2 qdd1 qdd2 m1 m2 a1 a2 r1 r2 g')\n\
             {LECTURE}\nd = {{}}\nfor line in sys.stdin.read().splitlines():\n    k, v = line.split(' = ', 1)\n    d[k] = sympify(v, locals=locals())\n\
             print(simplify(d['tau1'] - lec_tau1) == 0, simplify(d['tau2'] - lec_tau2) == 0, \
             simplify(d['C1_2'] - (-m2*a1*a2*sin(q2)*(qd1 + qd2)/2)) == 0)\n"
        );
        let res = python(&script, &body).expect("python3");
        assert_eq!(res.trim(), "True True True", "SymPy disagrees: {res}");
    } else if let Some(res) = python(
        &format!(
            "import sys, random\nfrom math import sin, cos\nlines = sys.stdin.read().splitlines()\nworst = 0\n\
             for _ in range(50):\n    env = {{k: random.uniform(-2, 2) for k in 'q1 q2 qd1 qd2 qdd1 qdd2'.split()}}\n\
             \n    env.update({{k: random.uniform(0.1, 3) for k in 'm1 m2 a1 a2 r1 r2 g'.split()}})\n\
             \n    env.update(sin=sin, cos=cos)\n    exec('\\n'.join(lines), env)\n    exec({LECTURE:?}, env)\n\
             \n    worst = max(worst, abs(env['tau1'] - env['lec_tau1']), abs(env['tau2'] - env['lec_tau2']))\nprint(worst)\n"
        ),
        &body,
    ) {
        let worst: f64 = res.trim().parse().expect("number");
        assert!(worst < 1e-12, "Python math disagrees by {worst}");
    }
}

/// τ of every bundled model in `--format python`, evaluated by Python's `math` at random states,
/// against `rodyn inverse` (RNEA).
#[test]
fn python_tau_of_every_small_bundled_model_matches_rnea() {
    if python("print(1)", "").is_none() {
        return;
    }
    let mut rng = StdRng::seed_from_u64(5);
    for name in [
        "two-link",
        "scara",
        "double-pendulum",
        "finger-edu",
        "ur5",
        "puma560",
        "puma560-akb",
        "stanford",
    ] {
        let eqs = ok(&["equations", name, "--format", "python"]);
        let info: Value = serde_json::from_str(&ok(&["info", name, "--json"])).expect("json");
        let n = info["dof"].as_u64().or_else(|| info["nv"].as_u64()).expect("dof") as usize;
        for _ in 0..3 {
            let v = |rng: &mut StdRng| (0..n).map(|_| rng.gen_range(-2.0..2.0)).collect::<Vec<f64>>();
            let (q, qd, qdd) = (v(&mut rng), v(&mut rng), v(&mut rng));
            let csv = |x: &[f64]| x.iter().map(|a| format!("{a:.17e}")).collect::<Vec<_>>().join(",");
            let rnea: Value = serde_json::from_str(&ok(&[
                "inverse",
                name,
                "--q",
                &csv(&q),
                "--qd",
                &csv(&qd),
                "--qdd",
                &csv(&qdd),
                "--json",
            ]))
            .expect("json");
            let tau_ref: Vec<f64> = rnea["tau"]
                .as_array()
                .expect("tau")
                .iter()
                .map(|x| x.as_f64().unwrap())
                .collect();
            let mut env = String::from("from math import sin, cos\n");
            for j in 0..n {
                env += &format!(
                    "q{0} = {1:.17e}\nqd{0} = {2:.17e}\nqdd{0} = {3:.17e}\n",
                    j + 1,
                    q[j],
                    qd[j],
                    qdd[j]
                );
            }
            let script = format!(
                "import sys\nsrc = sys.stdin.read()\nenv = {{}}\nexec({env:?} + src, env)\nprint(' '.join(repr(env['tau%d' % (i + 1)]) for i in range({n})))"
            );
            let out = python(&script, &eqs).expect("python3");
            let tau: Vec<f64> = out.split_whitespace().map(|x| x.parse().unwrap()).collect();
            let scale = tau_ref.iter().fold(1e-9f64, |a, x| a.max(x.abs()));
            for i in 0..n {
                let e = (tau[i] - tau_ref[i]).abs() / scale;
                assert!(
                    e < 1e-10,
                    "{name}: tau{} python {} vs rnea {} ({e:.1e})",
                    i + 1,
                    tau[i],
                    tau_ref[i]
                );
            }
        }
    }
}

#[test]
fn latex_and_json_structure() {
    let tex = ok(&["equations", "scara", "--params", "symbolic", "--format", "latex"]);
    assert!(
        tex.contains("\\begin{aligned}") && tex.contains("\\end{aligned}"),
        "{tex}"
    );
    assert_eq!(tex.lines().filter(|l| l.starts_with("\\tau_{")).count(), 4, "{tex}");
    assert!(tex.contains("% m1 = 5.0  kg"), "{tex}");
    let j: Value = serde_json::from_str(&ok(&[
        "equations",
        "two-link",
        "--params",
        "symbolic",
        "--format",
        "json",
        "--what",
        "all",
    ]))
    .expect("json");
    assert_eq!(j["D"].as_array().unwrap().len(), 2);
    assert_eq!(j["h"][1][0][0].as_str().unwrap(), "1/2*m2*a1*a2*sin(q2)");
    assert_eq!(j["gravity"][1].as_str().unwrap(), "1/2*m2*g*a2*cos(q1 + q2)");
    assert_eq!(j["tau"].as_array().unwrap().len(), 2);
    let names: Vec<&str> = j["parameters"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["name"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["a1", "m1", "r1", "a2", "m2", "r2", "g"]);
}

#[test]
fn steps_show_the_lecture_derivation() {
    let s = ok(&["equations", "two-link", "--params", "symbolic", "--steps"]);
    for needle in [
        "0T1 =",
        "0T2 =",
        "Q1 =",
        "U21 =",
        "U222 =",
        "J1 =",
        "D12 = m2 (1/3 a2^2 + 1/4 r2^2 + 1/2 a1 a2 c2)",
        "h211 = 1/2 m2 a1 a2 s2",
        "C2 = 1/2 m2 g a2 c12",
    ] {
        assert!(s.contains(needle), "--steps lacks `{needle}`:\n{s}");
    }
    // ⁰T2 of the lecture: [c12, -s12, 0, a1 c1 + a2 c12] in its first row.
    let t2 = s.split("0T2 =").nth(1).unwrap().lines().nth(1).unwrap();
    assert!(
        t2.contains("c12") && t2.contains("-s12") && t2.contains("a1 c1 + a2 c12"),
        "{t2}"
    );
    // J1 of the lecture's Case 2: m l²/3 and −m l/2.
    let j1 = s.split("J1 =").nth(1).unwrap();
    assert!(j1.contains("1/3 m1 a1^2") && j1.contains("-1/2 m1 a1"), "{j1}");
}

#[test]
fn bad_input_fails_cleanly() {
    let o = rodyn(&["equations", "no-such-model"]);
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("no-such-model") && !err.contains("panicked"), "{err}");
    assert!(o.stdout.is_empty());
    let o = rodyn(&["equations", "two-link", "--what", "nope"]);
    assert_eq!(o.status.code(), Some(2));
    let o = rodyn(&["equations", "two-link", "--format", "c", "--params", "symbolic"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stderr).contains("use --params numeric"));
    assert!(o.stdout.is_empty());
    let o = rodyn(&["equations", "two-link", "--format", "rust", "--what", "D"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--what all"));
    let o = rodyn(&["equations", "two-link", "--format", "rust", "--form", "fastest"]);
    assert_eq!(o.status.code(), Some(2));
    let o = rodyn(&["equations", "two-link", "--form", "newton-euler"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--format rust|c"));
    assert!(o.stdout.is_empty());
    // A URDF with symbolic parameters keeps its numbers, and says so.
    let o = rodyn(&["equations", "double-pendulum", "--params", "symbolic"]);
    assert!(o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("this model's numbers are used"));
}

/// The generated Rust and C (τ, M, h, g), from the closed form and from the customized
/// Newton–Euler recursion, compiled with rustc and cc, against RNEA, CRBA,
/// nonlinear_effects − gravity and gravity, to 1e-12 relative, on random states, for every bundled
/// model but the Panda (minutes to derive in a debug build) — a prismatic one (scara) included —
/// and the two Puma 560 tables.
#[test]
fn generated_rust_and_c_match_the_numeric_engines() {
    let dir = tempfile::tempdir().expect("tempdir");
    let root = format!("{}/../..", env!("CARGO_MANIFEST_DIR"));
    let models = [
        "two-link".to_string(),
        "scara".to_string(),
        "double-pendulum".to_string(),
        "finger-edu".to_string(),
        "ur5".to_string(),
        "kinova".to_string(),
        format!("{root}/models/puma560.toml"),
        format!("{root}/models/puma560-akb.toml"),
    ];
    let mut rng = StdRng::seed_from_u64(9);
    for spec in &models {
        let model = rodyn::bundled::load_model(spec).expect("model");
        let n = model.nv();
        let (states, input) = random_states(&mut rng, n);
        let mut outputs = vec![];
        for form in ["closed", "newton-euler"] {
            // Rust
            let code = ok(&["equations", spec, "--format", "rust", "--what", "all", "--form", form]);
            assert!(code.contains("// operations: tau:"), "operation counts are reported");
            let from = if form == "closed" {
                "from the closed form"
            } else {
                "from the Newton–Euler"
            };
            assert_eq!(code.matches(from).count(), 4, "{spec}: every function {from}");
            let bin = compile_rust(dir.path(), &code, n);
            outputs.push((format!("rust {form}"), run_with_input(&bin, &input)));
            // C
            let code = ok(&["equations", spec, "--format", "c", "--what", "all", "--form", form]);
            if let Some(bin) = compile_c(dir.path(), &code, n) {
                outputs.push((format!("c {form}"), run_with_input(&bin, &input)));
            }
        }
        check_against_engines(spec, &model, &states, &outputs);
    }
}

/// Defect 1 of issue 15: `rodyn equations --format c` did not finish on real robots (the xArm7
/// with its rounded π/2 rotations over 10 minutes, Baxter's 19-DOF tree over 60 s). From the
/// Newton–Euler form the C of τ, M, h and g of the xArm7, Baxter, the dual Panda (19 DOF) and a
/// random 30-DOF tree with arbitrary rpy origins and axes (9 prismatic joints) is generated,
/// compiled with cc and agrees with RNEA, CRBA, nonlinear_effects − gravity and gravity to
/// 1e-12 relative; so does the Rust of τ of the 30-DOF tree (compiled with rustc).
#[test]
fn generated_code_of_large_robots_matches_the_numeric_engines() {
    let dir = tempfile::tempdir().expect("tempdir");
    let root = format!("{}/../..", env!("CARGO_MANIFEST_DIR"));
    let fixtures = format!("{root}/crates/rodyn/tests/fixtures/robots");
    let mut rng = StdRng::seed_from_u64(15);
    for (spec, dof) in [
        (format!("{fixtures}/random30.urdf"), 30),
        (format!("{fixtures}/xarm7.urdf"), 7),
        (format!("{fixtures}/baxter.urdf"), 19),
        (format!("{root}/models/urdf/dual_panda.urdf"), 19),
    ] {
        let model = rodyn::bundled::load_model(&spec).expect("model");
        assert_eq!(model.nv(), dof, "{spec}");
        let (states, input) = random_states(&mut rng, dof);
        let o = rodyn(&[
            "equations",
            &spec,
            "--format",
            "c",
            "--what",
            "all",
            "--form",
            "newton-euler",
        ]);
        assert!(o.status.success(), "{spec}: {}", String::from_utf8_lossy(&o.stderr));
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(
            err.matches("(from the Newton–Euler; closed form not derived;").count(),
            4,
            "{spec}: no closed form is derived for the Newton–Euler form: {err}"
        );
        let code = String::from_utf8(o.stdout).expect("utf-8");
        let Some(bin) = compile_c(dir.path(), &code, dof) else {
            continue;
        };
        let mut outputs = vec![("c".to_string(), run_with_input(&bin, &input))];
        if dof == 30 {
            let code = ok(&["equations", &spec, "--format", "rust", "--form", "newton-euler"]);
            let bin = compile_rust_tau(dir.path(), &code, dof);
            outputs.push(("rust tau".to_string(), run_with_input(&bin, &input)));
        }
        check_against_engines(&spec, &model, &states, &outputs);
    }
}

/// The closed form is tried within a budget of term products (`--budget`): over it, generated code
/// with `--form best` (the default) comes from the Newton–Euler form and says so, and whatever
/// needs the closed form (text, `--form closed`) fails with a message naming the budget. The
/// xArm7 (its URDF names it UF_ROBOT) with a budget of 10⁶.
#[test]
fn the_closed_form_is_tried_within_its_budget() {
    let root = format!("{}/../..", env!("CARGO_MANIFEST_DIR"));
    let xarm = format!("{root}/crates/rodyn/tests/fixtures/robots/xarm7.urdf");
    let budget = ["--budget", "1000000"];
    let over = "needs more work than its budget (1000000)";
    let o = rodyn(&[&["equations", &xarm, "--format", "c", "--what", "all"], &budget[..]].concat());
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains(&format!("note: the closed form (Lagrange–Euler) of UF_ROBOT {over}: every function is generated from the Newton–Euler form")),
        "{err}"
    );
    assert_eq!(
        err.matches("(from the Newton–Euler; closed form not derived;").count(),
        4,
        "{err}"
    );
    let code = String::from_utf8(o.stdout).expect("utf-8");
    assert!(
        code.contains("void rodyn_mass_matrix(const double *q, double *m)"),
        "{code}"
    );
    // The same code as the Newton–Euler form asked for.
    let ne = ok(&[
        "equations",
        &xarm,
        "--format",
        "c",
        "--what",
        "all",
        "--form",
        "newton-euler",
    ]);
    assert_eq!(code, ne);
    for args in [
        vec!["--format", "c", "--form", "closed"],
        vec!["--format", "text"],
        vec!["--format", "json", "--what", "D"],
        vec!["--steps"],
    ] {
        let o = rodyn(&[&["equations", xarm.as_str()], &args[..], &budget[..]].concat());
        assert_eq!(o.status.code(), Some(1), "{args:?}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(over) && !err.contains("panicked"), "{args:?}: {err}");
        assert!(o.stdout.is_empty(), "{args:?}");
    }
    // Within the budget (the default one) the closed form is still derived and compared.
    let err = String::from_utf8_lossy(&rodyn(&["equations", "ur5", "--format", "c"]).stderr).into_owned();
    assert!(
        !err.contains("closed form not derived") && !err.contains("budget"),
        "{err}"
    );
    let o = rodyn(&["equations", "two-link", "--budget", "-1"]);
    assert_eq!(o.status.code(), Some(2), "a budget is a non-negative integer");
}

/// Five random states (q, q̇, q̈ in [−2, 2]) of `n` joints, and the same as input lines.
fn random_states(rng: &mut StdRng, n: usize) -> (Vec<Vec<f64>>, String) {
    let states: Vec<Vec<f64>> = (0..5)
        .map(|_| (0..3 * n).map(|_| rng.gen_range(-2.0..2.0)).collect())
        .collect();
    let input: String = states
        .iter()
        .map(|s| s.iter().map(|x| format!("{x:.17e}")).collect::<Vec<_>>().join(" ") + "\n")
        .collect();
    (states, input)
}

/// Compiles generated Rust (`tau`, `mass_matrix`, `h`, `gravity` of `n` joints) into a program
/// printing τ, M, h, g for each input line of q, q̇, q̈.
fn compile_rust(dir: &std::path::Path, code: &str, n: usize) -> std::path::PathBuf {
    rustc(
        dir,
        code,
        n,
        "let mut out: Vec<f64> = tau(&q, &qd, &qdd).to_vec();\n        out.extend(mass_matrix(&q));\n        \
         out.extend(h(&q, &qd));\n        out.extend(gravity(&q));",
    )
}

/// As [`compile_rust`], τ alone.
fn compile_rust_tau(dir: &std::path::Path, code: &str, n: usize) -> std::path::PathBuf {
    rustc(dir, code, n, "let out: Vec<f64> = tau(&q, &qd, &qdd).to_vec();")
}

fn rustc(dir: &std::path::Path, code: &str, n: usize, outputs: &str) -> std::path::PathBuf {
    let main = format!(
        "{code}\nfn main() {{\n    use std::io::BufRead;\n    for line in std::io::stdin().lock().lines() {{\n        \
         let v: Vec<f64> = line.unwrap().split_whitespace().map(|x| x.parse().unwrap()).collect();\n        \
         let q: [f64; {n}] = v[0..{n}].try_into().unwrap();\n        let qd: [f64; {n}] = v[{n}..{n2}].try_into().unwrap();\n        \
         let qdd: [f64; {n}] = v[{n2}..{n3}].try_into().unwrap();\n        \
         {outputs}\n        \
         println!(\"{{}}\", out.iter().map(|x| format!(\"{{x:e}}\")).collect::<Vec<_>>().join(\" \"));\n    }}\n}}\n",
        n2 = 2 * n,
        n3 = 3 * n
    );
    let src = dir.join("gen.rs");
    std::fs::write(&src, main).unwrap();
    let bin = dir.join("gen_rs");
    let o = Command::new("rustc")
        .args(["--edition", "2021", "-C", "opt-level=1", "-o"])
        .arg(&bin)
        .arg(&src)
        .output()
        .expect("rustc");
    assert!(
        o.status.success(),
        "rustc failed: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    bin
}

/// Compiles generated C (`rodyn_tau`, `rodyn_mass_matrix`, `rodyn_h`, `rodyn_gravity` of `n`
/// joints) into a program like [`compile_rust`]'s; `None` without a C compiler.
fn compile_c(dir: &std::path::Path, code: &str, n: usize) -> Option<std::path::PathBuf> {
    let cc = Command::new("cc")
        .arg("--version")
        .output()
        .map(|o| o.status.success())
        .unwrap_or(false);
    if !cc {
        return None;
    }
    let main = format!(
        "#include <stdio.h>\n{code}\nint main(void) {{\n    double v[{n3}], out[{len}];\n    for (;;) {{\n        \
         for (int k = 0; k < {n3}; k++) if (scanf(\"%lf\", &v[k]) != 1) return 0;\n        \
         rodyn_tau(v, v + {n}, v + {n2}, out);\n        rodyn_mass_matrix(v, out + {n});\n        \
         rodyn_h(v, v + {n}, out + {n} + {nn});\n        rodyn_gravity(v, out + {n2} + {nn});\n        \
         for (int k = 0; k < {len}; k++) printf(\"%.17g \", out[k]);\n        printf(\"\\n\");\n    }}\n}}\n",
        n2 = 2 * n,
        n3 = 3 * n,
        nn = n * n,
        len = 3 * n + n * n
    );
    let src = dir.join("gen.c");
    std::fs::write(&src, main).unwrap();
    let bin = dir.join("gen_c");
    let o = Command::new("cc")
        .args(["-O1", "-std=c99", "-o"])
        .arg(&bin)
        .arg(&src)
        .arg("-lm")
        .output()
        .expect("cc");
    assert!(o.status.success(), "cc failed: {}", String::from_utf8_lossy(&o.stderr));
    Some(bin)
}

/// Each output line (τ, then M row-major, h, g; or τ alone) of each program against RNEA, CRBA,
/// nonlinear_effects − gravity and gravity at its state, to 1e-12 relative to the largest value.
fn check_against_engines(spec: &str, model: &rodyn::Model, states: &[Vec<f64>], outputs: &[(String, String)]) {
    use rodyn::algorithms as alg;
    let n = model.nv();
    // The reference: the model as the derivation reads it (rotations whose entries are all
    // within 1e-9 of 0 or ±1 exact, which `rodyn equations` notes; UR5 and Kinova change by
    // < 5e-12).
    let model = snapped(model);
    let mut data = rodyn::Data::new(&model);
    for (lang, out) in outputs {
        let rows: Vec<Vec<f64>> = out
            .lines()
            .map(|l| l.split_whitespace().map(|x| x.parse().unwrap()).collect())
            .collect();
        assert_eq!(rows.len(), states.len(), "{spec} {lang}: one output line per state");
        for (s, row) in states.iter().zip(&rows) {
            let (q, qd, qdd) = (&s[..n], &s[n..2 * n], &s[2 * n..]);
            let mut expect: Vec<f64> = alg::rnea(&model, &mut data, q, qd, qdd).iter().copied().collect();
            let m = alg::crba(&model, &mut data, q).clone();
            for i in 0..n {
                for c in 0..n {
                    expect.push(m[(i, c)]);
                }
            }
            let g: Vec<f64> = alg::gravity(&model, &mut data, q).iter().copied().collect();
            let nle: Vec<f64> = alg::nonlinear_effects(&model, &mut data, q, qd)
                .iter()
                .copied()
                .collect();
            expect.extend(nle.iter().zip(&g).map(|(a, b)| a - b));
            expect.extend(g);
            assert!(
                row.len() == n || row.len() == expect.len(),
                "{spec} {lang}: {} outputs",
                row.len()
            );
            let scale = expect.iter().fold(1e-9f64, |a, x| a.max(x.abs()));
            for (k, (x, y)) in row.iter().zip(&expect).enumerate() {
                let e = (x - y).abs() / scale;
                assert!(
                    e < 1e-12,
                    "{spec} {lang}: output {k}: generated {x} vs engine {y} ({e:.1e})"
                );
            }
        }
    }
}

fn snapped(model: &rodyn::Model) -> rodyn::Model {
    let mut joints = model.joints().to_vec();
    for j in &mut joints {
        if let Some(exact) = rodyn::symbolic::params::snapped_rotation(&j.placement.rot) {
            j.placement.rot = exact;
        }
    }
    rodyn::Model::new(model.name(), joints, model.bodies().to_vec(), model.gravity()).expect("snapped model")
}

fn run_with_input(bin: &std::path::Path, input: &str) -> String {
    let mut child = Command::new(bin)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .expect("run generated program");
    child.stdin.take().unwrap().write_all(input.as_bytes()).unwrap();
    let o = child.wait_with_output().unwrap();
    assert!(o.status.success());
    String::from_utf8(o.stdout).unwrap()
}

/// By default, generated code with `--form best` tries the closed form only within 2000 units of
/// work per operation of the Newton–Euler τ: the Panda's (16 times Newton–Euler's size for τ) is
/// not derived, and the code is the Newton–Euler form's, with a note naming the work; an explicit
/// `--budget` is taken as given. The defaults in `--help` are the library's.
#[test]
fn best_code_does_not_derive_a_closed_form_it_cannot_pay_back() {
    use rodyn::symbolic::document::{BEST_WORK_PER_NEWTON_EULER_OP, CLOSED_FORM_BUDGET};
    let o = rodyn(&["equations", "panda", "--format", "c", "--what", "all"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains(&format!(
            "note: the closed form (Lagrange–Euler) of panda needs more work than {} ({BEST_WORK_PER_NEWTON_EULER_OP} \
             per operation of the Newton–Euler τ's 993,",
            993 * BEST_WORK_PER_NEWTON_EULER_OP
        )),
        "{err}"
    );
    assert_eq!(err.matches("closed form not derived").count(), 4, "{err}");
    let ne = ok(&[
        "equations",
        "panda",
        "--format",
        "c",
        "--what",
        "all",
        "--form",
        "newton-euler",
    ]);
    assert_eq!(String::from_utf8(o.stdout).expect("utf-8"), ne);
    // Within the payback (the UR5): the closed form is derived, and M and g come from it.
    let ur5 = ok(&["equations", "ur5", "--format", "c", "--what", "all"]);
    assert_eq!(ur5.matches("(from the closed form;").count(), 2, "{ur5}");
    let help = ok(&["equations", "--help"]);
    assert!(
        help.contains(&format!("Default: {CLOSED_FORM_BUDGET}"))
            && help.contains(&format!("no more than {BEST_WORK_PER_NEWTON_EULER_OP} per")),
        "{help}"
    );
}
