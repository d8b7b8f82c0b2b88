//! Hostile inputs: every file under `tests/corpus/<kind>/` (written by `corpus/gen_corpus.py`,
//! plus crashes the fuzzers in `fuzz/` found) goes through the loader its folder names, and
//! must give an `Err` that names the file, quickly, without panicking. Inputs too large to
//! commit (deep nesting, include chains) are generated into a temporary folder.
//!
//! `cargo test --test hostile_inputs -- --nocapture` prints what a user would see for each.

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};
use std::sync::mpsc;
use std::time::{Duration, Instant};

use lightcuts::scene::{self, LoadOptions};
use lightcuts::textures::bitmap::Image;
use lightcuts::Diagnostics;

/// Longest any single hostile input may take.
const TIME_LIMIT: Duration = Duration::from_secs(20);

fn corpus_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/corpus")
}

/// Runs the loader for `kind` on `path`; `Ok(())` means the input was (wrongly) accepted.
fn load(kind: &str, path: &Path) -> Result<(), String> {
    let diag = Diagnostics::new(false);
    let e = |r: lightcuts::Result<()>| r.map_err(|e| e.to_string());
    match kind {
        "xml" => e(scene::load(path, &LoadOptions::default(), &diag).map(|_| ())),
        "ply" => e(lightcuts::shapes::read_ply(path).map(|_| ())),
        "obj" => e(lightcuts::shapes::read_obj(path, true).map(|_| ())),
        "serialized" => {
            // Meshes 0 to 2 are all read (none may panic); the first error is the message.
            let _ = lightcuts::shapes::serialized_shape_count(path);
            let errs: Vec<String> = (0..3)
                .filter_map(|i| lightcuts::shapes::read_serialized(path, i).err())
                .map(|e| e.to_string())
                .collect();
            errs.into_iter().next().map_or(Ok(()), Err)
        }
        "image" => {
            // The texture loader must refuse it; the film reader (references) must not panic
            // (some inputs, e.g. a tiny data window in a huge display window, it may accept).
            let _ = lightcuts::film::read_image(path);
            e(Image::load(path, false, &diag).map(|_| ()))
        }
        other => panic!("no loader for corpus folder {other:?}"),
    }
}

struct Outcome {
    kind: String,
    file: String,
    message: String,
    problem: Option<String>,
}

/// Runs one input on its own thread (8 MiB of stack, as a main thread has) with a time
/// limit, catching panics.
fn run_case(kind: &str, path: &Path) -> Outcome {
    let file = path.file_name().unwrap().to_string_lossy().into_owned();
    // Generated include chains fail in a file deep in the chain, which the message names.
    let named = match file.as_str() {
        "chain0.xml" => "chain".to_string(),
        "fan0.xml" => "fan".to_string(),
        _ => file.clone(),
    };
    let (tx, rx) = mpsc::channel();
    let (k, p) = (kind.to_string(), path.to_path_buf());
    let start = Instant::now();
    std::thread::Builder::new()
        .stack_size(8 << 20)
        .spawn(move || {
            let r = catch_unwind(AssertUnwindSafe(|| load(&k, &p)));
            let _ = tx.send(r);
        })
        .expect("spawn");
    let (message, problem) = match rx.recv_timeout(TIME_LIMIT) {
        Err(_) => (
            String::new(),
            Some(format!("did not return within {TIME_LIMIT:?}")),
        ),
        Ok(Err(panic)) => {
            let what = panic
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_default();
            (String::new(), Some(format!("panicked: {what}")))
        }
        Ok(Ok(Ok(()))) => (String::new(), Some("was accepted".to_string())),
        Ok(Ok(Err(msg))) => {
            let problem = (!msg.contains(&named)).then(|| "error does not name the file".into());
            (msg, problem)
        }
    };
    let took = start.elapsed();
    let problem = problem.or_else(|| {
        (took > Duration::from_secs(5)).then(|| format!("took {took:?} (more than 5 s)"))
    });
    Outcome {
        kind: kind.to_string(),
        file,
        message,
        problem,
    }
}

/// Inputs generated at test time: too big to commit, or needing many files.
fn generated(dir: &Path) -> Vec<(&'static str, PathBuf)> {
    let cam = r#"<sensor type="perspective"><film type="hdrfilm"><integer name="width" value="4"/><integer name="height" value="4"/></film></sensor>"#;
    let mut out = Vec::new();
    // 100k-deep nesting of objects and of a plain element.
    for (name, open, close) in [
        (
            "deep_nesting_shapes.xml",
            "<shape type=\"sphere\">",
            "</shape>",
        ),
        (
            "deep_nesting_transform.xml",
            "<transform name=\"to_world\">",
            "</transform>",
        ),
    ] {
        let n = 100_000;
        let xml = format!(
            "<scene version=\"3.0.0\">{cam}{}{}</scene>",
            open.repeat(n),
            close.repeat(n)
        );
        let p = dir.join(name);
        std::fs::write(&p, xml).unwrap();
        out.push(("xml", p));
    }
    // 500k substitutions in one attribute (quadratic if each one shifts the string's tail).
    let xml = format!(
        "<scene version=\"3.0.0\"><default name=\"a\" value=\"1\"/>{cam}<string name=\"s\" value=\"{}\"/><shap/></scene>",
        "$a ".repeat(500_000)
    );
    let p = dir.join("many_substitutions.xml");
    std::fs::write(&p, xml).unwrap();
    out.push(("xml", p));
    // A chain of 40 includes: deeper than the limit.
    for i in 0..40 {
        let body = if i < 39 {
            format!("<include filename=\"chain{}.xml\"/>", i + 1)
        } else {
            "<shape type=\"sphere\"/>".to_string()
        };
        let xml = format!(
            "<scene version=\"3.0.0\">{}{body}</scene>",
            if i == 0 { cam } else { "" }
        );
        std::fs::write(dir.join(format!("chain{i}.xml")), xml).unwrap();
    }
    out.push(("xml", dir.join("chain0.xml")));
    // An include fan-out bomb: each level includes the next twice, 30 levels deep (2^30
    // parses if nothing stops it).
    for i in 0..30 {
        let body = if i < 29 {
            format!(
                "<include filename=\"fan{j}.xml\"/><include filename=\"fan{j}.xml\"/>",
                j = i + 1
            )
        } else {
            "<emitter type=\"point\"/>".to_string()
        };
        let xml = format!(
            "<scene version=\"3.0.0\">{}{body}</scene>",
            if i == 0 { cam } else { "" }
        );
        std::fs::write(dir.join(format!("fan{i}.xml")), xml).unwrap();
    }
    let p = dir.join("fan0.xml");
    // Ends with an error so that an accepted (but finished) load is also visible.
    let text = std::fs::read_to_string(&p).unwrap();
    std::fs::write(&p, text.replace("</scene>", "<shap/></scene>")).unwrap();
    out.push(("xml", p));
    out
}

#[test]
fn hostile_inputs_fail_cleanly() {
    let mut cases: Vec<(String, PathBuf)> = Vec::new();
    for kind in std::fs::read_dir(corpus_dir()).expect("tests/corpus") {
        let kind = kind.unwrap().path();
        if !kind.is_dir() {
            continue;
        }
        let name = kind.file_name().unwrap().to_string_lossy().into_owned();
        let mut files: Vec<PathBuf> = std::fs::read_dir(&kind)
            .unwrap()
            .map(|f| f.unwrap().path())
            .filter(|p| p.is_file())
            .collect();
        files.sort();
        cases.extend(files.into_iter().map(|f| (name.clone(), f)));
    }
    cases.sort();
    let dir = std::env::temp_dir().join(format!("lightcuts-hostile-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    cases.extend(generated(&dir).into_iter().map(|(k, p)| (k.to_string(), p)));
    assert!(cases.len() >= 25, "only {} hostile inputs", cases.len());

    let outcomes: Vec<Outcome> = cases.iter().map(|(k, p)| run_case(k, p)).collect();
    println!("\n| kind | file | message a user sees |\n|---|---|---|");
    for o in &outcomes {
        let mut msg = o
            .message
            .replace(&*corpus_dir().to_string_lossy(), "corpus");
        msg = msg
            .replace(&*dir.to_string_lossy(), "$TMP")
            .replace('|', "\\|")
            .replace('\n', " ");
        if msg.chars().count() > 220 {
            msg = msg.chars().take(220).collect::<String>() + "…";
        }
        let flag = o
            .problem
            .as_deref()
            .map(|p| format!(" **FAIL: {p}**"))
            .unwrap_or_default();
        println!("| {} | {} | {msg}{flag} |", o.kind, o.file);
    }
    std::fs::remove_dir_all(&dir).ok();
    let bad: Vec<String> = outcomes
        .iter()
        .filter_map(|o| {
            o.problem
                .as_ref()
                .map(|p| format!("{}/{}: {p}", o.kind, o.file))
        })
        .collect();
    assert!(
        bad.is_empty(),
        "{} hostile input(s) misbehaved:\n{}",
        bad.len(),
        bad.join("\n")
    );
}
