//! Imports go one way: every `crate::…` path in `src/` (in `use` lines and in expressions) names
//! a module of the same layer or a lower one.
//!
//! Layers, lowest first: leaf utilities (numbers, errors, option values, strict JSON, geometry
//! with Web Mercator, time windows) → `field` → `rgeojson` → `scan` → `raster` | `route`
//! (neither imports the other) → the binding (`wasm`, which may import everything). `lib.rs`
//! declares and re-exports every module; `crate::Name` of a re-exported item counts as an import
//! of the module it comes from.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// One layer: its rank (higher may import lower), its top-level modules, and whether those
/// modules may import each other.
struct Layer {
    rank: u32,
    modules: &'static [&'static str],
    siblings_may_import: bool,
}

const LAYERS: &[Layer] = &[
    Layer {
        rank: 1,
        modules: &[
            "math",
            "error",
            "options",
            "strict_json",
            "geo",
            "time",
            "altitude",
        ],
        siblings_may_import: true,
    },
    Layer {
        rank: 2,
        modules: &["field"],
        siblings_may_import: false,
    },
    Layer {
        rank: 3,
        modules: &["rgeojson"],
        siblings_may_import: false,
    },
    Layer {
        rank: 4,
        modules: &["scan"],
        siblings_may_import: false,
    },
    Layer {
        rank: 5,
        modules: &["raster", "route"],
        siblings_may_import: false,
    },
    Layer {
        rank: 6,
        modules: &["wasm", "call_options"],
        siblings_may_import: true,
    },
];

fn layer_of(module: &str) -> Option<&'static Layer> {
    LAYERS.iter().find(|l| l.modules.contains(&module))
}

/// The top-level module a file of `src/` belongs to (`None` for `lib.rs`).
fn module_of(relative: &Path) -> Option<String> {
    let first = relative.components().next()?.as_os_str().to_str()?;
    if first == "lib.rs" {
        return None;
    }
    Some(first.strip_suffix(".rs").unwrap_or(first).to_string())
}

/// `crate::Name` → the module `Name` is re-exported from, read from `lib.rs`'s `pub use`
/// lines (`pub use m::{A, B};` and `pub use m::A;`); external re-exports (`glam::…`) map to
/// the external crate's name.
fn reexports(lib: &str) -> BTreeMap<String, String> {
    let mut map = BTreeMap::new();
    let text = strip_comments(lib);
    for stmt in text.split(';') {
        let Some(rest) = stmt.trim().strip_prefix("pub use ") else {
            continue;
        };
        let Some((module, items)) = rest.split_once("::") else {
            continue;
        };
        let items = items.trim().trim_start_matches('{').trim_end_matches('}');
        for item in items.split(',') {
            let name = item.rsplit("::").next().unwrap_or("").trim();
            let name = name.rsplit(" as ").next().unwrap_or(name).trim();
            if !name.is_empty() {
                map.insert(name.to_string(), module.trim().to_string());
            }
        }
    }
    map
}

/// The text without `//` comments (doc comments included), lines kept in place.
fn strip_comments(text: &str) -> String {
    text.lines()
        .map(|l| l.find("//").map_or(l, |i| &l[..i]))
        .collect::<Vec<_>>()
        .join("\n")
}

/// Every `crate::` path in `text`, as (line, the first name after `crate::`, the path as
/// written): `crate::{a::x, b}` gives one entry per item.
fn crate_paths(text: &str) -> Vec<(usize, String, String)> {
    let code = strip_comments(text);
    let mut out = Vec::new();
    let mut from = 0;
    while let Some(at) = code[from..].find("crate::") {
        let start = from + at;
        from = start + "crate::".len();
        let before = code[..start].chars().next_back();
        if before.is_some_and(|c| c.is_alphanumeric() || c == '_') {
            continue; // e.g. `foocrate::`
        }
        let line = code[..start].matches('\n').count() + 1;
        let rest = &code[from..];
        if let Some(group) = rest.strip_prefix('{') {
            // A brace group: the first name of each top-level item.
            let mut depth = 0;
            let mut item = String::new();
            let mut end = group.len();
            for (i, c) in group.char_indices() {
                match c {
                    '{' => depth += 1,
                    '}' if depth == 0 => {
                        end = i;
                        break;
                    }
                    '}' => depth -= 1,
                    _ => {}
                }
                if c == ',' && depth == 0 {
                    item.push('\u{0}');
                } else {
                    item.push(c);
                }
            }
            let written = format!("crate::{{{}}}", words(&group[..end]));
            for part in item.split('\u{0}') {
                let name = first_name(part.trim());
                if !name.is_empty() {
                    out.push((line, name, written.clone()));
                }
            }
        } else {
            let name = first_name(rest);
            let path: String = rest
                .chars()
                .take_while(|c| c.is_alphanumeric() || *c == '_' || *c == ':')
                .collect();
            // A trailing group (`crate::m::{A, B}`) is shown as written.
            let group = rest[path.len()..]
                .strip_prefix('{')
                .and_then(|g| g.split_once('}'))
                .map(|(g, _)| format!("{{{}}}", words(g)))
                .unwrap_or_default();
            let path = if group.is_empty() {
                path.trim_end_matches(':')
            } else {
                &path
            };
            out.push((line, name, format!("crate::{path}{group}")));
        }
    }
    out
}

/// `s` with every run of white space as one space.
fn words(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}

fn first_name(s: &str) -> String {
    s.chars()
        .take_while(|c| c.is_alphanumeric() || *c == '_')
        .collect()
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let mut entries: Vec<_> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("cannot list {}: {e}", dir.display()))
        .filter_map(Result::ok)
        .map(|e| e.path())
        .collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

/// The wrong-way imports of one file (`module` is the file's top-level module), as messages.
fn violations(
    file: &str,
    module: &str,
    text: &str,
    reexported: &BTreeMap<String, String>,
) -> Vec<String> {
    let Some(own) = layer_of(module) else {
        return vec![format!(
            "{file}: module `{module}` is in no layer; add it to LAYERS in tests/layering.rs"
        )];
    };
    let mut out = Vec::new();
    for (line, name, written) in crate_paths(text) {
        let target = if layer_of(&name).is_some() {
            name.clone()
        } else if let Some(m) = reexported.get(&name) {
            m.clone()
        } else {
            out.push(format!(
                "{file}:{line}: `{written}`: `{name}` is neither a module nor a re-export of lib.rs"
            ));
            continue;
        };
        if target == module {
            continue;
        }
        let Some(theirs) = layer_of(&target) else {
            continue; // an external crate re-exported by lib.rs (glam)
        };
        let wrong = theirs.rank > own.rank || (theirs.rank == own.rank && !own.siblings_may_import);
        if wrong {
            out.push(format!(
                "{file}:{line}: `{written}`: `{module}` (layer {}) imports `{target}` (layer {}){}",
                own.rank,
                theirs.rank,
                if theirs.rank == own.rank {
                    ", a sibling it must not use"
                } else {
                    ", a higher layer"
                }
            ));
        }
    }
    // `crate::{a, b}` with both from one wrong module: once.
    out.dedup();
    out
}

#[test]
fn imports_go_one_way() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let src = root.join("src");
    let lib = std::fs::read_to_string(src.join("lib.rs")).expect("src/lib.rs");
    let reexported = reexports(&lib);
    assert!(
        reexported.get("load_str").map(String::as_str) == Some("rgeojson")
            && reexported.get("Field").map(String::as_str) == Some("field"),
        "lib.rs's re-exports were not read: {reexported:?}"
    );
    let mut files = Vec::new();
    rust_files(&src, &mut files);
    let mut checked = 0;
    let mut wrong = Vec::new();
    for path in &files {
        let relative = path.strip_prefix(&src).unwrap_or(path);
        let Some(module) = module_of(relative) else {
            continue; // lib.rs declares and re-exports every module
        };
        let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path:?}: {e}"));
        checked += crate_paths(&text).len();
        let file = format!("src/{}", relative.display());
        wrong.extend(violations(&file, &module, &text, &reexported));
    }
    // The crate has a few hundred such paths: far fewer means the scan is broken.
    assert!(checked > 100, "only {checked} crate:: paths found in src/");
    assert!(
        wrong.is_empty(),
        "{} import(s) against the layer order:\n{}",
        wrong.len(),
        wrong.join("\n")
    );
}

#[test]
fn a_wrong_way_import_is_named_with_its_line() {
    let reexported = BTreeMap::from([("load_str".to_string(), "rgeojson".to_string())]);
    let text = "//! crate::raster in a comment is no import\nuse crate::geo::Aabb;\n\
                use crate::{\n    math::num,\n    load_str,\n};\nfn f() { crate::raster::x(); }\n";
    let v = violations("src/field/x.rs", "field", text, &reexported);
    assert_eq!(v.len(), 2, "{v:?}");
    assert!(
        v[0].starts_with("src/field/x.rs:3: ") && v[0].contains("imports `rgeojson`"),
        "{v:?}"
    );
    assert!(
        v[1].starts_with("src/field/x.rs:7: `crate::raster::x`"),
        "{v:?}"
    );
    // Siblings of the raster | route layer must not import each other; leaves may.
    let v = violations(
        "src/route/y.rs",
        "route",
        "use crate::raster::Ramp;",
        &reexported,
    );
    assert!(v.len() == 1 && v[0].contains("a sibling"), "{v:?}");
    assert!(violations("src/geo.rs", "geo", "use crate::math;", &reexported).is_empty());
    // The binding may import everything; an unknown module is reported.
    assert!(violations("src/wasm.rs", "wasm", "use crate::route::X;", &reexported).is_empty());
    assert_eq!(violations("src/new.rs", "new", "", &reexported).len(), 1);
}
