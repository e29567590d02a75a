//! Pins that `replay.html` works in a real browser: headless Debian `chromium` opens the replay
//! of a paper-tank run (`flotilla run --replay`, and one in waves and wind), the page becomes ready with no console error
//! or uncaught exception (the page counts them from its first script on), its tank canvas is
//! not blank, pressing play (the page's `#autoplay` clicks the play button) advances the
//! displayed time, and a screenshot is written. The page's state comes back through
//! `chromium --dump-dom` reading `<pre id="status">`, which the page keeps up to date.
//!
//! The test needs chromium, which a fresh machine lacks, so plain `cargo test` lists it as
//! ignored (visibly, with the command that runs it); `.ci/run` installs chromium and runs it
//! with `cargo test --test replay_browser -- --ignored`, where a missing or failing browser
//! fails CI: it never passes silently. `FLOTILLA_CHROMIUM` names another binary;
//! `FLOTILLA_UPDATE_SCREENSHOT=1` also copies the screenshot to `docs/img/replay.png`.

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn chromium() -> PathBuf {
    if let Some(p) = std::env::var_os("FLOTILLA_CHROMIUM") {
        return PathBuf::from(p);
    }
    let path = std::env::var_os("PATH").unwrap_or_default();
    for name in ["chromium", "chromium-browser", "google-chrome"] {
        for dir in std::env::split_paths(&path) {
            let p = dir.join(name);
            if p.is_file() {
                return p;
            }
        }
    }
    panic!(
        "\n\n*** chromium NOT FOUND: the replay browser test cannot run. ***\n\
         Install it (`apt-get install -y chromium`; .ci/run does this) or point \
         FLOTILLA_CHROMIUM at a Chromium binary.\n\n"
    );
}

/// Runs headless chromium on `url` with `extra` flags; returns stdout. Killed after 90 s.
fn headless(profile: &Path, url: &str, extra: &[String]) -> String {
    let mut child = Command::new(chromium())
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-default-apps",
            "--disable-extensions",
            "--disable-sync",
            "--no-first-run",
            "--no-default-browser-check",
            "--mute-audio",
            "--hide-scrollbars",
            "--window-size=1280,720",
        ])
        .arg(format!("--user-data-dir={}", profile.display()))
        .args(extra)
        .arg(url)
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .expect("start chromium");
    let mut stdout = child.stdout.take().unwrap();
    let reader = std::thread::spawn(move || {
        let mut s = String::new();
        std::io::Read::read_to_string(&mut stdout, &mut s).ok();
        s
    });
    let start = Instant::now();
    loop {
        if child.try_wait().expect("wait for chromium").is_some() {
            break;
        }
        if start.elapsed() > Duration::from_secs(90) {
            let _ = child.kill();
            let _ = child.wait();
            panic!("chromium did not finish within 90 s");
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    reader.join().unwrap()
}

/// The page's status object from a DOM dump.
fn status(dom: &str) -> serde_json::Value {
    let open = dom
        .find("<pre id=\"status\"")
        .unwrap_or_else(|| panic!("no status element in the DOM:\n{dom}"));
    let body = &dom[open..];
    let start = body.find('>').unwrap() + 1;
    let end = body.find("</pre>").unwrap();
    let text = body[start..end]
        .replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&quot;", "\"")
        .replace("&amp;", "&");
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("status is not JSON ({e}): {text}"))
}

/// The first number after `t = ` in the displayed time.
fn shown_time(s: &serde_json::Value, key: &str) -> f64 {
    let text = s[key].as_str().unwrap_or_else(|| panic!("{key}: {s}"));
    text.trim_start_matches("t = ")
        .split(' ')
        .next()
        .unwrap()
        .parse()
        .unwrap_or_else(|_| panic!("{key}: `{text}`"))
}

/// Runs the paper tank with `args` and `--replay` into a fresh `name` directory; returns the
/// directory and the page's `file://` URL.
fn replay_of(name: &str, args: &[&str]) -> (PathBuf, String) {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let run = dir.join("run");
    let run_s = run.display().to_string();
    let mut all = vec![
        "run",
        concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/paper_tank.toml"),
    ];
    all.extend_from_slice(args);
    all.extend_from_slice(&["--out", &run_s, "--replay"]);
    let (code, out, err) = common::flotilla(&all);
    assert_eq!(code, 0, "{out}{err}");
    let page = run.join("replay.html");
    let url = format!("file://{}", page.canonicalize().unwrap().display());
    (dir, url)
}

/// Plays the page at `url` at 4× under a 3 s virtual clock and dumps its DOM: the page's status
/// and the DOM, once the page is checked ready, free of errors and not blank.
fn played(dir: &Path, url: &str) -> (serde_json::Value, String) {
    let dom = headless(
        &dir.join("profile-dom"),
        &format!("{url}#autoplay&speed=4"),
        &[
            "--virtual-time-budget=3000".into(),
            // without it the virtual clock sometimes ran out before any animation frame (time
            // stayed 0 with playing = true: 3 of 31 runs here, once in CI); with it 0 of 35
            "--run-all-compositor-stages-before-draw".into(),
            "--dump-dom".into(),
        ],
    );
    let s = status(&dom);
    eprintln!("page status: {s}");
    assert_eq!(s["ready"], true, "{s}");
    assert_eq!(s["errors"], 0, "console errors or exceptions: {s}");
    let non_blank = s["non_blank"].as_f64().unwrap();
    assert!(non_blank > 0.3, "the tank view is (nearly) blank: {s}");
    (s, dom)
}

#[test]
#[ignore = "needs chromium: cargo test --test replay_browser -- --ignored (.ci/run does)"]
fn chromium_renders_the_paper_tank_replay_and_play_advances_time() {
    let browser = chromium();
    eprintln!("chromium: {}", browser.display());
    let (dir, url) = replay_of("replay_browser", &["--duration", "20"]);
    let (s, _) = played(&dir, &url);
    assert_eq!(s["runs"], 1);
    let (before, after) = (shown_time(&s, "start_shown"), shown_time(&s, "shown"));
    assert_eq!(before, 0.0, "{s}");
    assert!(
        after > before,
        "play did not advance the displayed time: {s}"
    );

    // a screenshot in mid-run, with a trail behind the load
    let png = dir.join("replay.png");
    headless(
        &dir.join("profile-shot"),
        &format!("{url}#t=14&autoplay"),
        &[
            "--virtual-time-budget=2000".into(),
            format!("--screenshot={}", png.display()),
        ],
    );
    let bytes = std::fs::read(&png).expect("chromium wrote the screenshot");
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
    assert!(bytes.len() > 20_000, "{} bytes: a blank page?", bytes.len());
    if std::env::var_os("FLOTILLA_UPDATE_SCREENSHOT").is_some() {
        let docs = Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/img/replay.png");
        std::fs::copy(&png, docs).unwrap();
    }
}

#[test]
#[ignore = "needs chromium: cargo test --test replay_browser -- --ignored (.ci/run does)"]
fn chromium_plays_a_replay_with_waves_and_wind_without_errors() {
    // the sea's arrows and the elevation's caption run only where the world has a sea
    let (dir, url) = replay_of(
        "replay_browser_sea",
        &[
            "--duration",
            "6",
            "--set",
            "simulation.settle_time=1.0",
            "--set",
            "water.waves={spectrum={kind=\"jonswap\",hs=0.01,tp=0.8},toward=0.5}",
            "--set",
            "wind={speed=2.0,toward=1.0}",
        ],
    );
    let (_, dom) = played(&dir, &url);
    assert!(dom.contains("water at the load"), "no water legend");
    assert!(dom.contains("wind (top left"), "no wind legend");
}
