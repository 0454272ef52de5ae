//! `rodyn plot` and `rodyn simulate --plot` end to end: PNG files that decode at the size the
//! panels call for, SVG files with the labels (units, joint names), lines drawn where the data
//! says, every CSV rodyn writes accepted, and bad input refused without an output file.

use std::path::Path;
use std::process::{Command, Output};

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
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn fails(args: &[&str], needles: &[&str]) {
    let o = rodyn(args);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(matches!(o.status.code(), Some(1) | Some(2)), "rodyn {args:?}: {err}");
    assert!(!err.contains("panicked"), "{err}");
    for n in needles {
        assert!(
            err.contains(n),
            "rodyn {args:?}: error should mention `{n}`, got: {err}"
        );
    }
}

/// (width, height, RGB pixels) of a PNG file.
fn decode_png(path: &Path) -> (u32, u32, Vec<u8>) {
    let decoder = png::Decoder::new(std::fs::File::open(path).unwrap());
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!(info.color_type, png::ColorType::Rgb);
    buf.truncate(info.buffer_size());
    (info.width, info.height, buf)
}

/// The figure's height for `panels` panels (title band 56, 270 per panel, 10 below).
fn height(panels: u32) -> u32 {
    56 + 270 * panels + 10
}

/// Files in `dir` (to see that nothing, not even a temporary file, was left behind).
fn files(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

fn simulate_ur5(csv: &str, extra: &[&str]) {
    let mut args = vec![
        "simulate",
        "ur5",
        "--duration",
        "1",
        "--dt",
        "0.002",
        "--q0",
        "0.3,-1.0,1.2,0.5,-0.4,0.2",
        "--output",
        csv,
    ];
    args.extend_from_slice(extra);
    ok(&args);
}

#[test]
fn a_simulation_plots_as_png_and_svg_with_units_and_joint_names() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("run.csv");
    let png_path = dir.path().join("run.png");
    let svg_path = dir.path().join("run.svg");
    let c = csv.to_str().unwrap();
    // --plot on simulate, and rodyn plot on the CSV: the same picture.
    simulate_ur5(c, &["--plot", png_path.to_str().unwrap()]);
    let direct = std::fs::read(&png_path).unwrap();
    let again = dir.path().join("again.png");
    ok(&[
        "plot",
        c,
        "--model",
        "ur5",
        "--title",
        "ur5 — simulation",
        "--output",
        again.to_str().unwrap(),
    ]);
    assert_eq!(
        direct,
        std::fs::read(&again).unwrap(),
        "simulate --plot and rodyn plot differ"
    );
    // Panels q, q̇, q̈, τ, energies: 1400 × (56 + 5·270 + 10), and not blank: the lines' colours.
    let (w, h, px) = decode_png(&png_path);
    assert_eq!((w, h), (1400, height(5)));
    let coloured = px
        .chunks(3)
        .filter(|p| p.iter().max().unwrap() - p.iter().min().unwrap() > 80)
        .count();
    assert!(coloured > 20_000, "only {coloured} coloured pixels");
    ok(&["plot", c, "--model", "ur5", "--output", svg_path.to_str().unwrap()]);
    let svg = std::fs::read_to_string(&svg_path).unwrap();
    assert!(svg.starts_with("<svg"), "{}", &svg[..80]);
    for label in [
        "joint positions q (rad)",
        "joint velocities dq/dt (rad/s)",
        "joint accelerations d²q/dt² (rad/s²)",
        "joint torques τ (N·m)",
        "energies (J)",
        "time t (s)",
        "q1  shoulder_pan_joint",
        "tau6  wrist_3_joint",
        "total K + P",
        "ur5 — run.csv",
    ] {
        assert!(svg.contains(label), "the SVG lacks `{label}`");
    }
    // Without a model the unit is either and the legend has no names.
    let bare = dir.path().join("bare.svg");
    ok(&["plot", c, "--output", bare.to_str().unwrap()]);
    let svg = std::fs::read_to_string(&bare).unwrap();
    assert!(svg.contains("joint positions q (rad | m)") && !svg.contains("shoulder_pan_joint"));
}

/// The data lines of an SVG figure (drawn 2 wide; axes and ticks are 1 wide, legend strokes 3).
fn lines(svg: &str) -> Vec<&str> {
    svg.split("<polyline")
        .skip(1)
        .filter(|p| p.contains("stroke-width=\"2\""))
        .collect()
}

/// The points of the `k`-th data line of an SVG figure.
fn polyline(svg: &str, k: usize) -> Vec<(f64, f64)> {
    let attr = lines(svg)[k];
    let p = attr.find("points=\"").unwrap() + 8;
    let end = attr[p..].find('"').unwrap();
    attr[p..p + end]
        .split_whitespace()
        .map(|xy| {
            let (x, y) = xy.split_once(',').unwrap();
            (x.parse().unwrap(), y.parse().unwrap())
        })
        .collect()
}

#[test]
fn lines_are_drawn_where_the_data_says() {
    // q1 = 2t − 1 over t ∈ [0, 1] (a straight rising line), q2 = 0.5 (flat).
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("line.csv");
    let mut text = String::from("t,q1,q2\n");
    for k in 0..=100 {
        let t = k as f64 / 100.0;
        text += &format!("{t},{},{}\n", 2.0 * t - 1.0, 0.5);
    }
    std::fs::write(&csv, text).unwrap();
    let svg_path = dir.path().join("line.svg");
    ok(&["plot", csv.to_str().unwrap(), "--output", svg_path.to_str().unwrap()]);
    let svg = std::fs::read_to_string(&svg_path).unwrap();
    let rising = polyline(&svg, 0);
    let flat = polyline(&svg, 1);
    assert_eq!(rising.len(), 101);
    // Screen y grows downwards: q1 rises, so y falls; equal steps in t and q give equal steps.
    let (x0, y0) = rising[0];
    let (x1, y1) = rising[100];
    assert!(x1 > x0 + 500.0 && y1 < y0 - 100.0, "{:?} {:?}", rising[0], rising[100]);
    for (k, &(x, y)) in rising.iter().enumerate() {
        let s = k as f64 / 100.0;
        assert!((x - (x0 + s * (x1 - x0))).abs() <= 1.0, "point {k}: x {x}");
        assert!((y - (y0 + s * (y1 - y0))).abs() <= 1.0, "point {k}: y {y}");
    }
    // q2 = 0.5 lies at 3/4 of the way from q1's bottom (−1) to its top (+1).
    assert!(
        flat.iter().all(|&(_, y)| (y - (y0 + 0.75 * (y1 - y0))).abs() <= 1.0),
        "{:?}",
        flat[0]
    );
}

#[test]
fn every_csv_rodyn_writes_can_be_plotted() {
    let dir = tempfile::tempdir().unwrap();
    let p = |name: &str| dir.path().join(name).to_str().unwrap().to_string();
    let traj = p("traj.csv");
    ok(&[
        "trajectory",
        "two-link",
        "--via",
        "0,0;1,-0.5",
        "--times",
        "0,1",
        "--profile",
        "quintic",
        "--rate",
        "100",
        "--output",
        &traj,
    ]);
    // A trajectory: q, q̇, q̈ against t.
    ok(&["plot", &traj, "--model", "two-link", "--output", &p("traj.png")]);
    let (w, h, _) = decode_png(Path::new(&p("traj.png")));
    assert_eq!((w, h), (1400, height(3)));
    // Batches: against the row number.
    for (cmd, out, label) in [
        ("inverse", "tau.csv", "joint torques τ (N·m)"),
        ("gravity", "g.csv", "gravity torques g(q) (N·m)"),
        ("energy", "e.csv", "energies (J)"),
        ("mass-matrix", "m.csv", "mass matrix, diagonal M_ii"),
        ("coriolis", "c.csv", "Coriolis matrix, diagonal C_ii"),
    ] {
        ok(&[cmd, "two-link", "--states", &traj, "--output", &p(out)]);
        let fig = p(&format!("{out}.svg"));
        ok(&["plot", &p(out), "--model", "two-link", "--output", &fig]);
        let svg = std::fs::read_to_string(&fig).unwrap();
        assert!(
            svg.contains(label) && svg.contains("row of the CSV"),
            "{cmd}: no `{label}`"
        );
    }
    let qdd = p("qdd.csv");
    let states = p("states.csv");
    let mut text = String::from("q1,q2,qd1,qd2,tau1,tau2\n");
    for k in 0..20 {
        text += &format!("{},{},0,0,1,0\n", k as f64 * 0.1, -0.2);
    }
    std::fs::write(&states, text).unwrap();
    ok(&["forward", "two-link", "--states", &states, "--output", &qdd]);
    ok(&["plot", &qdd, "--output", &p("qdd.png")]);
    let (w, h, _) = decode_png(Path::new(&p("qdd.png")));
    assert_eq!((w, h), (1400, height(1)));
}

#[test]
fn computed_torque_runs_plot_the_tracking_error() {
    let dir = tempfile::tempdir().unwrap();
    let p = |name: &str| dir.path().join(name).to_str().unwrap().to_string();
    let traj = p("traj.csv");
    ok(&[
        "trajectory",
        "two-link",
        "--via",
        "0,0;1,-0.5",
        "--times",
        "0,1",
        "--profile",
        "quintic",
        "--rate",
        "200",
        "--output",
        &traj,
    ]);
    let control = format!("computed-torque:{traj}");
    ok(&[
        "simulate",
        "two-link",
        "--duration",
        "1",
        "--dt",
        "0.005",
        "--control",
        &control,
        "--q0",
        "0.01,0",
        "--output",
        &p("run.csv"),
        "--plot",
        &p("run.svg"),
    ]);
    let svg = std::fs::read_to_string(p("run.svg")).unwrap();
    assert!(svg.contains("tracking error q − q_ref (rad)") && svg.contains("e1  shoulder"));
    // rodyn plot --reference draws the same figure (title aside).
    ok(&[
        "plot",
        &p("run.csv"),
        "--model",
        "two-link",
        "--reference",
        &traj,
        "--title",
        "two-link — simulation",
        "--output",
        &p("again.svg"),
    ]);
    assert_eq!(svg, std::fs::read_to_string(p("again.svg")).unwrap());
    assert_eq!(lines(&svg).len(), 2 * 4 + 3 + 2, "q, qd, qdd, tau, energies, error");
}

#[test]
fn bad_input_is_refused_without_an_output_file() {
    let dir = tempfile::tempdir().unwrap();
    let p = |name: &str| dir.path().join(name).to_str().unwrap().to_string();
    std::fs::write(p("other.csv"), "a,b\n1,2\n").unwrap();
    std::fs::write(p("text.csv"), "t,q1\n0,1\n0.1,abc\n").unwrap();
    std::fs::write(p("nan.csv"), "t,q1\n0,1\n0.1,NaN\n").unwrap();
    std::fs::write(p("empty.csv"), "t,q1\n").unwrap();
    std::fs::write(p("ragged.csv"), "t,q1\n0,1,2\n").unwrap();
    std::fs::write(p("wide.csv"), "t,q1,q9\n0,1,2\n").unwrap();
    std::fs::write(p("run.csv"), "t,q1\n0,1\n1,2\n").unwrap();
    let before = files(dir.path());
    fails(
        &["plot", &p("other.csv"), "-o", &p("f.png")],
        &["other.csv", "nothing to plot", "a,b"],
    );
    fails(
        &["plot", &p("text.csv"), "-o", &p("f.png")],
        &["text.csv", "line 3", "q1", "abc"],
    );
    fails(&["plot", &p("nan.csv"), "-o", &p("f.svg")], &["line 3", "not finite"]);
    fails(&["plot", &p("empty.csv"), "-o", &p("f.png")], &["no data rows"]);
    fails(
        &["plot", &p("ragged.csv"), "-o", &p("f.png")],
        &["ragged.csv", "line 2"],
    );
    fails(
        &["plot", &p("wide.csv"), "--model", "two-link", "-o", &p("f.png")],
        &["joint 9", "2 joints"],
    );
    fails(&["plot", &p("missing.csv"), "-o", &p("f.png")], &["missing.csv"]);
    fails(&["plot", &p("run.csv"), "-o", &p("f.jpg")], &["f.jpg", ".png or .svg"]);
    fails(&["plot", &p("run.csv"), "-o", &p("run.csv")], &[".png or .svg"]);
    fails(
        &["plot", &p("run.csv"), "-o", &p("f.png"), "--model", "no-such-model"],
        &["no-such-model"],
    );
    fails(
        &["plot", &p("run.csv"), "--reference", &p("run.csv"), "-o", &p("f.png")],
        &["qd1"],
    );
    fails(
        &["plot", &p("run.csv"), "-o", dir.path().to_str().unwrap()],
        &[".png or .svg"],
    );
    assert_eq!(files(dir.path()), before, "a failed plot left a file");
    // simulate refuses a bad --plot before running, and writes neither the CSV nor the figure.
    fails(
        &[
            "simulate",
            "two-link",
            "--duration",
            "0.1",
            "--dt",
            "0.01",
            "-o",
            &p("sim.csv"),
            "--plot",
            &p("sim.gif"),
        ],
        &["--plot", "sim.gif", ".png or .svg"],
    );
    fails(
        &[
            "simulate",
            "two-link",
            "--duration",
            "0.1",
            "--dt",
            "0.01",
            "-o",
            &p("sim.csv"),
            "--html",
            &p("sim.csv"),
        ],
        &["--html", "also the --output file"],
    );
    assert_eq!(files(dir.path()), before, "a failed simulate left a file");
    // A failed plot leaves an existing figure as it was.
    std::fs::write(p("keep.png"), b"old").unwrap();
    fails(&["plot", &p("text.csv"), "-o", &p("keep.png")], &["abc"]);
    assert_eq!(std::fs::read(p("keep.png")).unwrap(), b"old");
}
