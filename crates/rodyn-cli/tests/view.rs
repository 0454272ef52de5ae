//! The HTML viewer (`rodyn view`, `rodyn simulate --html`): one self-contained page whose poses
//! agree with the closed-form kinematics of the lecture's two-link arm, decimated for long runs,
//! and — in headless Chromium — loading without JavaScript errors, showing the robot, and moving
//! it with the time slider (screenshots kept under the target directory).
//!
//! The browser test needs Chromium (`chromium`, `chromium-browser` or `google-chrome` on PATH,
//! or `RODYN_CHROMIUM=/path`); `.ci/run` installs Debian's `chromium` when it is absent. Without
//! one the test fails, unless `RODYN_SKIP_BROWSER_TEST=1` says to skip it.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn rodyn(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_rodyn"))
        .args(args)
        .output()
        .expect("run rodyn")
}

fn ok(args: &[&str]) {
    let o = rodyn(args);
    assert!(
        o.status.success(),
        "rodyn {args:?} failed: {}",
        String::from_utf8_lossy(&o.stderr)
    );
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

/// The page's data (the JSON in `<script id="rodyn-data">`).
fn page_data(html: &str) -> serde_json::Value {
    let open = "<script type=\"application/json\" id=\"rodyn-data\">";
    let start = html.find(open).expect("data script") + open.len();
    let end = start + html[start..].find("</script>").unwrap();
    serde_json::from_str(&html[start..end]).expect("the data is JSON")
}

fn floats(v: &serde_json::Value) -> Vec<f64> {
    v.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect()
}

/// The two-link arm (a1 = 1 m, a2 = 0.7 m, planar, joints about z) in closed form: joint 2's
/// origin and the tip.
fn two_link(q1: f64, q2: f64) -> ([f64; 3], [f64; 3]) {
    let elbow = [q1.cos(), q1.sin(), 0.0];
    let tip = [elbow[0] + 0.7 * (q1 + q2).cos(), elbow[1] + 0.7 * (q1 + q2).sin(), 0.0];
    (elbow, tip)
}

/// Checks one sample of a two-link page (stride 9·2 + 3·2) against the closed form.
fn check_two_link_sample(frames: &[f64], k: usize, q1: f64, q2: f64) {
    let s = &frames[24 * k..24 * (k + 1)];
    let (elbow, tip) = two_link(q1, q2);
    let close = |a: &[f64], b: &[f64], tol: f64| a.iter().zip(b).all(|(x, y)| (x - y).abs() <= tol);
    let tol = 1.1e-5; // the page rounds coordinates to 10 µm
    assert!(close(&s[0..3], &[0.0; 3], tol), "joint 1 origin {:?}", &s[0..3]);
    assert!(close(&s[3..6], &[0.0, 0.0, 1.0], 1e-4), "joint 1 axis {:?}", &s[3..6]);
    assert!(
        close(&s[9..12], &elbow, tol),
        "sample {k}: joint 2 at {:?}, expected {elbow:?}",
        &s[9..12]
    );
    assert!(
        close(&s[12..15], &[0.0, 0.0, 1.0], 1e-4),
        "joint 2 axis {:?}",
        &s[12..15]
    );
    assert!(close(&s[15..18], &elbow, tol), "body 2 origin {:?}", &s[15..18]);
    // Attachments: link 1's end (DH frame 1, at the elbow), then link 2's end (the tip).
    assert!(close(&s[18..21], &elbow, tol), "link 1 end {:?}", &s[18..21]);
    assert!(
        close(&s[21..24], &tip, tol),
        "sample {k}: tip at {:?}, expected {tip:?}",
        &s[21..24]
    );
}

#[test]
fn a_still_pose_is_one_self_contained_page_with_the_forward_kinematics() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("pose.html");
    ok(&["view", "two-link", "--q", "0.5,0.7", "--output", out.to_str().unwrap()]);
    let html = std::fs::read_to_string(&out).unwrap();
    // Offline: nothing is loaded from elsewhere, three.js is inlined with its licence notice.
    for external in ["<script src", "<link", "@import", "<iframe", "<img"] {
        assert!(!html.contains(external), "the page refers to `{external}`");
    }
    assert!(html.contains("three.js 0.187.0") && html.contains("MIT licence"));
    assert!(html.contains("OrbitControls"));
    // Every script element closes where it should (the inlined code holds no `</script`).
    assert_eq!(html.matches("<script").count(), html.matches("</script>").count());
    assert_eq!(html.matches("<script").count(), 4);
    let d = page_data(&html);
    assert_eq!(d["model"], "two-link");
    assert_eq!(floats(&d["t"]), vec![0.0]);
    assert_eq!(floats(&d["q"]), vec![0.5, 0.7]);
    assert_eq!(d["joints"][1]["name"], "elbow");
    assert_eq!(d["joints"][1]["parent"], 0);
    assert_eq!(d["attachments"].as_array().unwrap().len(), 2);
    check_two_link_sample(&floats(&d["frames"]), 0, 0.5, 0.7);
    // The extent is the farthest point: the tip at full stretch is ≤ 1.7 m.
    let (_, tip) = two_link(0.5, 0.7);
    assert!((d["extent"].as_f64().unwrap() - (tip[0].hypot(tip[1]))).abs() < 1e-4);
}

#[test]
fn a_long_run_is_decimated_for_the_page() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("run.csv");
    let html = dir.path().join("run.html");
    ok(&[
        "simulate",
        "two-link",
        "--duration",
        "10",
        "--dt",
        "0.001",
        "--q0",
        "0.3,-0.5",
        "--output",
        csv.to_str().unwrap(),
        "--html",
        html.to_str().unwrap(),
    ]);
    let d = page_data(&std::fs::read_to_string(&html).unwrap());
    let t = floats(&d["t"]);
    assert_eq!(d["samples"], 10_001);
    // ⌈10000 / 1499⌉ = 7: every 7th sample, and the last.
    assert_eq!(t.len(), 10_000 / 7 + 2);
    assert!(t.len() <= 1500);
    assert_eq!(t[0], 0.0);
    assert!((t[1] - 0.007).abs() < 1e-12);
    assert!((t.last().unwrap() - 10.0).abs() < 1e-9);
    // The page's q are the CSV's rows at those times, and its poses their forward kinematics.
    let mut rows = Vec::new();
    for rec in csv::Reader::from_path(&csv).unwrap().records() {
        let rec = rec.unwrap();
        rows.push([0, 1, 2].map(|c| rec[c].parse::<f64>().unwrap()));
    }
    let q = floats(&d["q"]);
    let frames = floats(&d["frames"]);
    for (k, &tk) in t.iter().enumerate() {
        let row = if k + 1 == t.len() { 10_000 } else { 7 * k };
        assert!((rows[row][0] - tk).abs() < 1e-12, "{} {tk}", rows[row][0]);
        assert!((q[2 * k] - rows[row][1]).abs() <= 5e-6 && (q[2 * k + 1] - rows[row][2]).abs() <= 5e-6);
        check_two_link_sample(&frames, k, rows[row][1], rows[row][2]);
    }
    // The plots beside the robot: q, q̇, q̈, τ and the energies, one value per frame.
    let plots = d["plots"].as_array().unwrap();
    assert_eq!(plots.len(), 5);
    assert_eq!(plots[0]["title"], "joint positions q (rad)");
    assert_eq!(floats(&plots[0]["series"][0]["values"]).len(), t.len());
    // `rodyn view --run` replays the CSV: the same poses.
    let replay = dir.path().join("replay.html");
    ok(&[
        "view",
        "two-link",
        "--run",
        csv.to_str().unwrap(),
        "-o",
        replay.to_str().unwrap(),
    ]);
    let r = page_data(&std::fs::read_to_string(&replay).unwrap());
    assert_eq!(r["frames"], d["frames"]);
    assert_eq!(r["t"], d["t"]);
}

#[test]
fn bad_input_writes_no_page() {
    let dir = tempfile::tempdir().unwrap();
    let p = |name: &str| dir.path().join(name).to_str().unwrap().to_string();
    std::fs::write(p("noq2.csv"), "t,q1\n0,1\n").unwrap();
    std::fs::write(p("back.csv"), "t,q1,q2\n0,1,2\n-1,1,2\n").unwrap();
    std::fs::write(p("noq.csv"), "t,tau1,tau2\n0,1,2\n").unwrap();
    std::fs::write(p("ok.csv"), "t,q1,q2\n0,1,2\n").unwrap();
    fails(
        &["view", "two-link", "--q", "1,2,3", "-o", &p("v.html")],
        &["--q", "expected 2 values"],
    );
    fails(
        &["view", "two-link", "--q", "1,nan", "-o", &p("v.html")],
        &["not a finite number"],
    );
    fails(&["view", "no-such-robot", "-o", &p("v.html")], &["no-such-robot"]);
    fails(
        &["view", "two-link", "--run", &p("noq2.csv"), "-o", &p("v.html")],
        &["noq2.csv", "q2"],
    );
    fails(
        &["view", "two-link", "--run", &p("back.csv"), "-o", &p("v.html")],
        &["back.csv", "line 3", "before"],
    );
    fails(
        &["view", "two-link", "--run", &p("noq.csv"), "-o", &p("v.html")],
        &["noq.csv", "q1"],
    );
    fails(
        &["view", "two-link", "--run", &p("noq.csv"), "--q", "1,2"],
        &["cannot be used with"],
    );
    fails(
        &["view", "two-link", "-o", dir.path().to_str().unwrap()],
        &["is a directory"],
    );
    fails(
        &["view", "two-link", "--run", &p("ok.csv"), "-o", &p("ok.csv")],
        &["states file"],
    );
    assert!(!Path::new(&p("v.html")).exists());
    let left: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
    assert_eq!(left.len(), 4, "a failed view left a file");
}

// --- the browser test --------------------------------------------------------------------------

fn chromium() -> Option<PathBuf> {
    if let Some(p) = std::env::var_os("RODYN_CHROMIUM") {
        return Some(PathBuf::from(p));
    }
    let path = std::env::var_os("PATH")?;
    for dir in std::env::split_paths(&path) {
        for name in ["chromium", "chromium-browser", "google-chrome"] {
            let p = dir.join(name);
            if p.is_file() {
                return Some(p);
            }
        }
    }
    None
}

/// Runs headless Chromium on `url` with `extra` arguments (its own profile, software WebGL),
/// under `timeout` (coreutils): a browser that has not finished in 120 s is ended and tried once
/// more (on a loaded machine one sometimes hangs after its work is done); returns (stdout, stderr).
fn browse(chrome: &Path, url: &str, extra: &[&str]) -> (String, String) {
    for attempt in 1..=2 {
        let (status, out, err) = browse_once(chrome, url, extra);
        if status == Some(124) || status == Some(137) {
            eprintln!("chromium {url}: timed out (attempt {attempt})");
            continue;
        }
        assert!(status == Some(0), "chromium {url} failed ({status:?}): {err}");
        return (out, err);
    }
    panic!("chromium {url}: timed out twice");
}

fn browse_once(chrome: &Path, url: &str, extra: &[&str]) -> (Option<i32>, String, String) {
    let profile = tempfile::tempdir().unwrap();
    let o = Command::new("timeout")
        .args(["-k", "10", "120"])
        .arg(chrome)
        .args([
            "--disable-extensions",
            "--disable-component-update",
            "--disable-background-networking",
            "--disable-default-apps",
            "--disable-sync",
            "--no-default-browser-check",
            "--headless",
            "--no-sandbox",
            "--disable-dev-shm-usage",
            "--no-first-run",
            "--use-angle=swiftshader",
            "--enable-unsafe-swiftshader",
            "--window-size=1400,900",
            "--hide-scrollbars",
            "--enable-logging=stderr",
            "--v=0",
            "--virtual-time-budget=1500",
        ])
        .arg(format!("--user-data-dir={}", profile.path().display()))
        .args(extra)
        .arg(url)
        .output()
        .expect("run chromium (through coreutils' timeout)");
    (
        o.status.code(),
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

/// The rendered DOM of `url`: checks that the page drew without errors; returns the frame shown.
fn loads_without_errors(chrome: &Path, url: &str) -> usize {
    let (dom, log) = browse(chrome, url, &["--dump-dom"]);
    for bad in ["Uncaught", "SyntaxError", "ReferenceError", "TypeError"] {
        assert!(!log.contains(bad), "{url}: the browser logged `{bad}`: {log}");
    }
    let body = dom
        .find("<body")
        .map(|i| &dom[i..dom[i..].find('>').unwrap() + i])
        .unwrap_or("");
    assert!(
        body.contains("data-errors=\"0\""),
        "{url}: the page reported errors: {body}\n{}",
        errors(&dom)
    );
    assert!(
        body.contains("data-ready=\"1\""),
        "{url}: the page did not draw: {body}"
    );
    let at = body.find("data-frame=\"").expect("data-frame") + 12;
    body[at..at + body[at..].find('"').unwrap()].parse().unwrap()
}

fn errors(dom: &str) -> String {
    dom.find("<pre id=\"errors\"")
        .map(|i| dom[i..].chars().take(2000).collect())
        .unwrap_or_default()
}

/// RGB pixels of the 3D view in a 1400 × 900 screenshot: x < 950 (the side panel is 420 wide),
/// 40 ≤ y < 840 (below the title, above the controls).
fn scene_pixels(path: &Path) -> Vec<[u8; 3]> {
    let mut decoder = png::Decoder::new(std::fs::File::open(path).unwrap());
    decoder.set_transformations(png::Transformations::normalize_to_color8());
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!((info.width, info.height), (1400, 900), "{}", path.display());
    let channels = info.color_type.samples();
    let mut px = Vec::new();
    for y in 40..840 {
        for x in 0..950 {
            let i = (y * 1400 + x) * channels;
            px.push([buf[i], buf[i + 1], buf[i + 2]]);
        }
    }
    px
}

/// Hue (degrees) and saturation of a pixel.
fn hue_saturation([r, g, b]: [u8; 3]) -> (f64, f64) {
    let (r, g, b) = (r as f64 / 255.0, g as f64 / 255.0, b as f64 / 255.0);
    let (max, min) = (r.max(g).max(b), r.min(g).min(b));
    let c = max - min;
    if c < 1e-9 {
        return (0.0, 0.0);
    }
    let h = if max == r {
        60.0 * ((g - b) / c).rem_euclid(6.0)
    } else if max == g {
        60.0 * ((b - r) / c + 2.0)
    } else {
        60.0 * ((r - g) / c + 4.0)
    };
    (h, c / max)
}

/// Pixels of joint 2's orange (#ff7f0e, hue 28°) and joint 5's purple (#9467bd, hue 271°): colours
/// no other part of the scene (grey links, grid, red/green/blue world axes) has.
fn joint_colours(px: &[[u8; 3]]) -> (usize, usize) {
    let (mut orange, mut purple) = (0, 0);
    for &p in px {
        let (h, s) = hue_saturation(p);
        if s > 0.55 && (20.0..40.0).contains(&h) {
            orange += 1;
        }
        if s > 0.3 && (258.0..285.0).contains(&h) {
            purple += 1;
        }
    }
    (orange, purple)
}

#[test]
fn the_page_renders_in_headless_chromium() {
    let Some(chrome) = chromium() else {
        if std::env::var_os("RODYN_SKIP_BROWSER_TEST").is_some_and(|v| v == "1") {
            eprintln!("SKIPPED: no Chromium (RODYN_SKIP_BROWSER_TEST=1)");
            return;
        }
        panic!(
            "the viewer's browser test needs Chromium: install it (Debian: apt-get install chromium), \
             set RODYN_CHROMIUM=/path/to/chrome, or set RODYN_SKIP_BROWSER_TEST=1 to skip this test"
        );
    };
    let shots = Path::new(env!("CARGO_TARGET_TMPDIR")).join("view-screenshots");
    std::fs::create_dir_all(&shots).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("run.csv");
    let run = dir.path().join("ur5-run.html");
    let pose = dir.path().join("ur5-pose.html");
    ok(&[
        "simulate",
        "ur5",
        "--duration",
        "2",
        "--dt",
        "0.002",
        "--q0",
        "0.3,-1.0,1.2,0.5,-0.4,0.2",
        "--output",
        csv.to_str().unwrap(),
        "--html",
        run.to_str().unwrap(),
    ]);
    ok(&[
        "view",
        "ur5",
        "--q",
        "0.3,-1.0,1.2,0.5,-0.4,0.2",
        "-o",
        pose.to_str().unwrap(),
    ]);
    let frames = page_data(&std::fs::read_to_string(&run).unwrap())["t"]
        .as_array()
        .unwrap()
        .len();
    assert_eq!(frames, 1001);
    let url = |p: &Path, fragment: &str| format!("file://{}{fragment}", p.display());

    // The still pose: drawn, no errors, the robot's joints visible.
    assert_eq!(loads_without_errors(&chrome, &url(&pose, "")), 0);
    let still = shots.join("ur5-pose.png");
    browse(
        &chrome,
        &url(&pose, ""),
        &[&format!("--screenshot={}", still.display())],
    );
    let (orange, purple) = joint_colours(&scene_pixels(&still));
    assert!(
        orange > 300 && purple > 300,
        "joints 2 and 5 barely visible: {orange}, {purple} pixels"
    );

    // The run, with the slider moved to the first and to the last frame (through its own input
    // handler): the page shows those frames, and the robot has moved between them.
    let last = frames - 1;
    assert_eq!(loads_without_errors(&chrome, &url(&run, "#frame=0")), 0);
    assert_eq!(
        loads_without_errors(&chrome, &url(&run, &format!("#frame={last}"))),
        last
    );
    let first_shot = shots.join("ur5-run-first.png");
    let last_shot = shots.join("ur5-run-last.png");
    browse(
        &chrome,
        &url(&run, "#frame=0"),
        &[&format!("--screenshot={}", first_shot.display())],
    );
    browse(
        &chrome,
        &url(&run, &format!("#frame={last}")),
        &[&format!("--screenshot={}", last_shot.display())],
    );
    let (a, b) = (scene_pixels(&first_shot), scene_pixels(&last_shot));
    let (orange, purple) = joint_colours(&a);
    assert!(
        orange > 300 && purple > 300,
        "first frame: joints barely visible: {orange}, {purple}"
    );
    let changed = a
        .iter()
        .zip(&b)
        .filter(|(p, q)| p.iter().zip(q.iter()).map(|(x, y)| x.abs_diff(*y) as u32).sum::<u32>() > 40)
        .count();
    assert!(
        changed > a.len() / 200,
        "the pose did not change between the first and the last frame: {changed} pixels differ"
    );
    // The same frame twice renders the same picture (the difference above is the motion).
    let again = shots.join("ur5-run-first-again.png");
    browse(
        &chrome,
        &url(&run, "#frame=0"),
        &[&format!("--screenshot={}", again.display())],
    );
    let c = scene_pixels(&again);
    let noise = a.iter().zip(&c).filter(|(p, q)| p != q).count();
    assert!(
        noise < changed / 10,
        "the same frame rendered differently: {noise} vs {changed} pixels"
    );
    eprintln!("screenshots: {}", shots.display());
}
