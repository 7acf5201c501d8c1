//! `motus report` rendered in headless Chromium (Debian's `chromium`; `.ci/run` installs it
//! and these tests FAIL without it): the page loads without console messages, it parses as
//! XML (Chromium's XML parser on the `.xhtml` copy), every MathML element is laid out with a
//! nonzero size, a screenshot has a non-white area of a page of text and curves, and the
//! bytes are the same on every run. The browser is driven from its command line
//! (`--dump-dom`, `--screenshot`, `--enable-logging=stderr`): no Node, no driver.

use std::path::{Path, PathBuf};
use std::process::Command;

fn motus() -> Command {
    Command::new(env!("CARGO_BIN_EXE_motus"))
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The browser: `$CHROMIUM` or `chromium` on the path; a missing browser fails the test.
fn chromium_path() -> PathBuf {
    let name = std::env::var_os("CHROMIUM").unwrap_or_else(|| "chromium".into());
    let found = std::env::split_paths(&std::env::var_os("PATH").unwrap_or_default())
        .map(|dir| dir.join(&name))
        .find(|p| p.is_file())
        .or_else(|| Some(PathBuf::from(&name)).filter(|p| p.is_absolute() && p.is_file()));
    found.unwrap_or_else(|| {
        panic!("chromium is not installed: `apt-get install -y chromium` (.ci/run does it); the report tests need a browser")
    })
}

/// What one headless run printed.
struct Run {
    stdout: String,
    stderr: String,
}

/// Chromium on `page` with `flags`, a profile of its own under `dir`.
fn chromium(dir: &Path, page: &Path, flags: &[&str]) -> Run {
    let profile = dir.join("profile");
    let output = Command::new(chromium_path())
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--no-first-run",
            "--enable-logging=stderr",
            "--v=0",
        ])
        .arg(format!("--user-data-dir={}", profile.display()))
        .args(flags)
        .arg(format!("file://{}", page.display()))
        .output()
        .expect("chromium runs");
    assert!(output.status.success(), "chromium failed: {}", String::from_utf8_lossy(&output.stderr));
    Run {
        stdout: String::from_utf8_lossy(&output.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&output.stderr).into_owned(),
    }
}

/// The console messages (errors, warnings, logs) Chromium reported for the page.
fn console_messages(run: &Run) -> Vec<&str> {
    run.stderr.lines().filter(|l| l.contains(":CONSOLE")).collect()
}

/// `motus report MODEL -o DIR/NAME.html`, and the page's text.
fn report(model: &Path, dir: &Path, name: &str) -> (PathBuf, String) {
    let out = dir.join(format!("{name}.html"));
    let run = motus().arg("report").arg(model).arg("-o").arg(&out).output().unwrap();
    assert!(
        run.status.success(),
        "motus report {}: {}",
        model.display(),
        String::from_utf8_lossy(&run.stderr)
    );
    let text = std::fs::read_to_string(&out).unwrap();
    (out, text)
}

/// The page with a script (for the test only: the report has none) that writes the laid-out
/// size of every `<math>` and `<svg>` into the page, for `--dump-dom` to show.
fn with_measuring_script(html: &str) -> String {
    let script = "<script>/*<![CDATA[*/(function(){var out=[];\
        ['math','svg'].forEach(function(tag){var all=document.getElementsByTagName(tag);\
        for(var i=0;i<all.length;i++){var r=all[i].getBoundingClientRect();out.push(tag+' '+r.width+' '+r.height);}});\
        var p=document.createElement('pre');p.id='motus-sizes';p.textContent=out.join(';');document.body.appendChild(p);})();/*]]>*/</script>";
    html.replacen("</body>", &format!("{script}</body>"), 1)
}

/// The sizes the script wrote: (tag, width, height).
fn sizes(dom: &str) -> Vec<(String, f64, f64)> {
    let start = dom.find("<pre id=\"motus-sizes\">").expect("the measuring script ran")
        + "<pre id=\"motus-sizes\">".len();
    let end = start + dom[start..].find("</pre>").unwrap();
    dom[start..end]
        .split(';')
        .filter(|s| !s.is_empty())
        .map(|s| {
            let parts: Vec<&str> = s.split(' ').collect();
            (parts[0].to_owned(), parts[1].parse().unwrap(), parts[2].parse().unwrap())
        })
        .collect()
}

/// The fraction of pixels of a PNG that are not white (any channel below 240).
fn non_white_fraction(png_path: &Path) -> (f64, u32, u32) {
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(png_path).unwrap()));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    let channels = info.color_type.samples();
    assert!(channels >= 3, "an RGB screenshot, not {:?}", info.color_type);
    let pixels = &buf[..info.buffer_size()];
    let (mut dark, mut total) = (0u64, 0u64);
    for px in pixels.chunks(channels) {
        total += 1;
        if px[..3].iter().any(|&c| c < 240) {
            dark += 1;
        }
    }
    (dark as f64 / total as f64, info.width, info.height)
}

/// Every check on the report of one model.
fn check_page(model: &Path, name: &str) {
    let dir = tempfile::tempdir().unwrap();
    let (page, html) = report(model, dir.path(), name);
    // self-contained: no script, nothing fetched (the only URLs are the XML namespaces)
    assert!(!html.contains("<script"), "{name}: the report has a script");
    for url in html.match_indices("http").map(|(i, _)| &html[i..(i + 40).min(html.len())]) {
        assert!(
            url.starts_with("http://www.w3.org/1999/xhtml")
                || url.starts_with("http://www.w3.org/1998/Math/MathML")
                || url.starts_with("http://www.w3.org/2000/svg"),
            "{name}: a URL that is not a namespace: {url}"
        );
    }
    for attr in ["src=", "href=\"http", "url("] {
        assert!(!html.contains(attr), "{name}: the page refers to something outside it ({attr})");
    }
    // deterministic bytes
    let (_, again) = report(model, dir.path(), &format!("{name}-again"));
    assert!(html == again, "{name}: two runs gave different bytes");

    // loads without a console message
    let loaded = chromium(dir.path(), &page, &["--dump-dom"]);
    assert!(console_messages(&loaded).is_empty(), "{name}: console: {:?}", console_messages(&loaded));
    assert!(loaded.stdout.contains("<math"), "{name}: the DOM has no MathML");

    // well-formed: the same bytes as XHTML go through the browser's XML parser, which
    // replaces the page by a <parsererror> on the first error
    let xhtml = dir.path().join(format!("{name}.xhtml"));
    std::fs::write(&xhtml, &html).unwrap();
    let parsed = chromium(dir.path(), &xhtml, &["--dump-dom"]);
    assert!(!parsed.stdout.contains("parsererror"), "{name}: not well-formed XML:\n{}", parsed.stdout);
    assert!(parsed.stdout.contains("<math"), "{name}: the XHTML DOM has no MathML");

    // every MathML element and the plot laid out with a nonzero size
    let measured = dir.path().join(format!("{name}-measured.html"));
    std::fs::write(&measured, with_measuring_script(&html)).unwrap();
    let run = chromium(dir.path(), &measured, &["--dump-dom"]);
    assert!(console_messages(&run).is_empty(), "{name}: console: {:?}", console_messages(&run));
    let sizes = sizes(&run.stdout);
    let maths = sizes.iter().filter(|(t, _, _)| t == "math").count();
    assert_eq!(maths, html.matches("<math ").count(), "{name}: every <math> measured");
    assert!(maths >= 2, "{name}: equations and reactions as MathML ({maths})");
    assert_eq!(sizes.iter().filter(|(t, _, _)| t == "svg").count(), 1, "{name}: one plot");
    for (tag, w, h) in &sizes {
        assert!(*w > 1.0 && *h > 1.0, "{name}: a <{tag}> laid out as {w} x {h}");
    }

    // the screenshot: text, equations and curves on white
    let shot = dir.path().join(format!("{name}.png"));
    chromium(dir.path(), &page, &[&format!("--screenshot={}", shot.display()), "--window-size=1000,1400"]);
    let (dark, w, h) = non_white_fraction(&shot);
    assert_eq!((w, h), (1000, 1400), "{name}: the screenshot's size");
    assert!((0.02..0.6).contains(&dark), "{name}: {:.1}% of the screenshot is not white", 100.0 * dark);
}

#[test]
fn damped_oscillator_report_renders() {
    check_page(&root().join("examples/damped-oscillator.toml"), "damped-oscillator");
}

#[test]
fn pendulum_report_renders() {
    check_page(&root().join("examples/pendulum-cylindrical.toml"), "pendulum-cylindrical");
}

/// A prescribed motion: no equation of motion, the reactions against t.
#[test]
fn prescribed_motion_report_renders() {
    check_page(&root().join("examples/amusement-ride.toml"), "amusement-ride");
}

/// A model whose name is markup: escaped in the title, the heading and the plot, so the page
/// still parses and runs nothing.
#[test]
fn markup_in_the_model_is_text() {
    let model = root().join("tests/data/report/markup-name.toml");
    check_page(&model, "markup-name");
    let dir = tempfile::tempdir().unwrap();
    let (_, html) = report(&model, dir.path(), "markup");
    assert!(html.contains(
        "<h1>pendulum &lt;script&gt;alert(1)&lt;/script&gt; &amp; &quot;quotes&quot; &#39;q&#39; ]]&gt;</h1>"
    ));
}

/// The console check can fail: a page that logs an error is caught.
#[test]
fn console_errors_are_seen() {
    let dir = tempfile::tempdir().unwrap();
    let page = dir.path().join("bad.html");
    std::fs::write(
        &page,
        "<!DOCTYPE html><html><body><p>x</p><script>console.error('broken')</script></body></html>",
    )
    .unwrap();
    let run = chromium(dir.path(), &page, &["--dump-dom"]);
    assert_eq!(console_messages(&run).len(), 1, "{}", run.stderr);
    // and the XML check: a page that is HTML but not XML
    let bad = dir.path().join("bad.xhtml");
    std::fs::write(&bad, "<html xmlns=\"http://www.w3.org/1999/xhtml\"><body><p>a<br>b</p></body></html>")
        .unwrap();
    assert!(chromium(dir.path(), &bad, &["--dump-dom"]).stdout.contains("parsererror"));
}

#[test]
fn report_refuses_other_extensions() {
    let dir = tempfile::tempdir().unwrap();
    let run = motus()
        .arg("report")
        .arg(root().join("examples/damped-oscillator.toml"))
        .arg("-o")
        .arg(dir.path().join("r.pdf"))
        .output()
        .unwrap();
    assert_eq!(run.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&run.stderr).contains("must end in .html"));
    assert!(!dir.path().join("r.pdf").exists());
}

/// Every bundled example gives a report that Chromium's XML parser takes and that shows
/// MathML (the full checks run on the models above; this is the breadth).
#[test]
fn every_bundled_example_reports() {
    let dir = tempfile::tempdir().unwrap();
    let mut files: Vec<PathBuf> = std::fs::read_dir(root().join("examples"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    assert!(files.len() >= 30, "{} examples", files.len());
    for file in &files {
        let name = file.file_stem().unwrap().to_string_lossy().into_owned();
        let (_, html) = report(file, dir.path(), &name);
        assert!(html.contains("<math ") && html.contains("<svg"), "{name}: no MathML or no plot");
        let xhtml = dir.path().join(format!("{name}.xhtml"));
        std::fs::write(&xhtml, &html).unwrap();
        let parsed = chromium(dir.path(), &xhtml, &["--dump-dom"]);
        assert!(!parsed.stdout.contains("parsererror"), "{name}: not well-formed XML:\n{}", parsed.stdout);
        assert!(console_messages(&parsed).is_empty(), "{name}: console: {:?}", console_messages(&parsed));
    }
}
