//! The repository stands on its own: no file of `src/`, `tests/`, `scripts/`, `benches/` or
//! `www/` names a machine-specific absolute path (a home or work folder, a temporary folder,
//! a Windows drive) or a path that climbs out of the crate (more parent steps than the file is
//! deep, or into the sibling folder `shared`). System tools (`/usr/bin/chromium`) are allowed.
//!
//! Skipped: `node_modules`, `target`, `pkg` and `artifacts` folders, symbolic links, and
//! binary files (a NUL byte, or not UTF-8). The patterns are assembled at run time so that
//! this file does not match itself.

use std::path::{Path, PathBuf};

/// The folders scanned, relative to the crate root.
const ROOTS: [&str; 5] = ["src", "tests", "scripts", "benches", "www"];
/// Folder names never entered (dependencies, build output, test output).
const SKIPPED: [&str; 4] = ["node_modules", "target", "pkg", "artifacts"];

/// Absolute folders that exist on one machine only.
fn machine_folders() -> Vec<String> {
    ["work", "home", "root", "Users", "tmp"]
        .iter()
        .map(|d| format!("/{d}/"))
        .collect()
}

/// What is wrong with one line, if anything. `depth` is how many folders below the crate
/// root the file is (`src/lib.rs`: 1).
fn problem(line: &str, depth: usize) -> Option<String> {
    let up = format!("..{}", '/');
    let sibling = format!("{up}shared");
    let separators = |c: char| c.is_whitespace() || "\"'`()[]{},;<>=".contains(c);
    for token in line.split(separators).filter(|t| !t.is_empty()) {
        let url = token.contains("://") && !token.contains("file://");
        if !url {
            if let Some(d) = machine_folders()
                .iter()
                .find(|d| token.contains(d.as_str()))
            {
                return Some(format!("machine-specific path {d} in {token:?}"));
            }
        }
        if token.contains(&sibling) {
            return Some(format!("a folder beside the crate in {token:?}"));
        }
        if let Some(at) = token.find(&up) {
            let climbs = token[at..].matches(&up).count();
            if token[at..].starts_with(&up.repeat(climbs)) && climbs > depth {
                return Some(format!(
                    "{token:?} climbs {climbs} folders from a file {depth} deep"
                ));
            }
        }
    }
    windows_drive(line).map(|d| format!("Windows path {d}"))
}

/// A drive path: an upper-case letter after a non-letter, then a colon and a backslash.
fn windows_drive(line: &str) -> Option<String> {
    let b = line.as_bytes();
    (1..b.len().saturating_sub(1)).find_map(|i| {
        let drive = b[i - 1].is_ascii_uppercase()
            && b[i] == b':'
            && b[i + 1] == b'\\'
            && (i < 2 || !b[i - 2].is_ascii_alphanumeric());
        drive.then(|| format!("{}:{}", char::from(b[i - 1]), '\\'))
    })
}

/// Every problem of a text, as `FILE:LINE: what`.
fn scan_text(name: &str, text: &str, depth: usize) -> Vec<String> {
    text.lines()
        .enumerate()
        .filter_map(|(k, line)| problem(line, depth).map(|p| format!("{name}:{}: {p}", k + 1)))
        .collect()
}

/// The text files under `dir`, sorted, skipping [`SKIPPED`] folders and symbolic links.
fn files(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    let mut paths: Vec<PathBuf> = entries.filter_map(|e| e.ok().map(|e| e.path())).collect();
    paths.sort();
    for path in paths {
        let Ok(meta) = std::fs::symlink_metadata(&path) else {
            continue;
        };
        let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("");
        if meta.file_type().is_symlink() || SKIPPED.contains(&name) {
            continue;
        }
        if meta.is_dir() {
            files(&path, out);
        } else {
            out.push(path);
        }
    }
}

#[test]
fn no_machine_specific_or_outside_paths() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut found = Vec::new();
    let mut scanned = 0;
    for dir in ROOTS {
        let mut list = Vec::new();
        files(&root.join(dir), &mut list);
        for path in list {
            let Ok(bytes) = std::fs::read(&path) else {
                continue;
            };
            let Ok(text) = String::from_utf8(bytes) else {
                continue; // binary
            };
            if text.contains('\0') {
                continue;
            }
            let rel = path.strip_prefix(root).unwrap_or(&path);
            let depth = rel.components().count() - 1;
            found.extend(scan_text(&rel.display().to_string(), &text, depth));
            scanned += 1;
        }
    }
    assert!(scanned > 100, "only {scanned} files scanned");
    assert!(
        found.is_empty(),
        "paths that tie the repository to one machine or to folders beside it:\n{}",
        found.join("\n")
    );
}

/// The scanner on planted lines: each bad one is reported with its file and line, the good
/// ones are not.
#[test]
fn the_scanner_reports_planted_paths() {
    let up = format!("..{}", '/');
    let bad = [
        format!("let t = read_to_string(\"/{}/shared/x.rgj\");", "work"),
        format!("    # see /{}/me/notes", "home"),
        format!("cd /{}/out", "tmp"),
        format!("const P = \"C:{}Users{}me\";", '\\', '\\'),
        format!("include_str!(\"{up}{up}shared/data.rgj\")"),
        format!("open(\"{up}shared/larp\")"),
        format!("import x from \"{}\";", up.repeat(3) + "lib.js"),
    ];
    let good = [
        "CHROME=/usr/bin/chromium".to_string(),
        format!("import x from \"{}www/app.js\";", up.repeat(2)),
        format!("see https://example.org/{}/page", "home"),
        "let s = \"ERROR:\\n\";".to_string(),
    ];
    let text = [bad.as_slice(), good.as_slice()].concat().join("\n");
    let found = scan_text("tests/e2e/planted.mjs", &text, 2);
    let expected: Vec<String> = (1..=bad.len())
        .map(|k| format!("tests/e2e/planted.mjs:{k}:"))
        .collect();
    let lines: Vec<String> = found
        .iter()
        .map(|f| f.split_inclusive(':').take(2).collect())
        .collect();
    assert_eq!(lines, expected, "{found:#?}");
}
