//! Converts a document (RGeoJSON, plain GeoJSON, a LAR-backend answer) into one FeatureCollection
//! of its loaded features, in the standard-GeoJSON encoding (RFC 7946 geometries, format §1.10)
//! or in RGeoJSON form — for OGC API servers such as pygeoapi, or PostGIS and MongoDB.
//!
//! ```text
//! cargo run --example to_geojson -- IN OUT [--encoding standard|rgeojson] [--coordinates lonlat|planar] [--ids]
//! ```
//!
//! `--encoding` defaults to `standard`, `--coordinates` to `lonlat`. `--ids` gives each feature
//! without an `id` its index in the output (servers such as pygeoapi address items by id).
//! Issues (rejected features, warnings) are listed on standard error; the exit code is non-zero
//! on any error, or when a feature was rejected.

use rgeofield::{load_str, Encoding, LoadOptions};
use std::process::ExitCode;

struct Args {
    input: String,
    output: String,
    encoding: Encoding,
    options: LoadOptions,
    ids: bool,
}

fn args() -> Result<Args, String> {
    let mut files = Vec::new();
    let mut encoding = Encoding::Standard;
    let mut options = LoadOptions::default();
    let mut ids = false;
    let mut it = std::env::args().skip(1);
    while let Some(a) = it.next() {
        let mut value = |name: &str| it.next().ok_or_else(|| format!("{name} needs a value"));
        match a.as_str() {
            "--encoding" => {
                encoding = value("--encoding")?
                    .parse()
                    .map_err(|e| format!("--encoding {e}"))?
            }
            "--coordinates" => {
                options.coordinates = value("--coordinates")?
                    .parse()
                    .map_err(|e| format!("--coordinates {e}"))?
            }
            "--ids" => ids = true,
            flag if flag.starts_with("--") => return Err(format!("unknown flag {flag}")),
            _ => files.push(a),
        }
    }
    let [input, output] = <[String; 2]>::try_from(files)
        .map_err(|f| format!("expected IN and OUT, found {} file arguments", f.len()))?;
    Ok(Args {
        input,
        output,
        encoding,
        options,
        ids,
    })
}

/// Each feature without an `id` gets its index.
fn numbered(text: &str) -> Result<String, String> {
    let mut fc: serde_json::Value = serde_json::from_str(text).map_err(|e| e.to_string())?;
    if let Some(features) = fc.get_mut("features").and_then(|f| f.as_array_mut()) {
        for (i, f) in features.iter_mut().enumerate() {
            if let Some(obj) = f.as_object_mut() {
                obj.entry("id").or_insert_with(|| i.into());
            }
        }
    }
    Ok(fc.to_string())
}

fn run() -> Result<bool, String> {
    let a = args()?;
    let text = std::fs::read_to_string(&a.input).map_err(|e| format!("{}: {e}", a.input))?;
    let field = load_str(&text, &a.options).map_err(|e| format!("{}: {e}", a.input))?;
    for issue in field.issues() {
        eprintln!("{}: {}: {issue}", a.input, issue.severity.name());
    }
    let mut out = field
        .to_geojson(a.encoding)
        .map_err(|e| format!("{}: {e}", a.input))?;
    if a.ids {
        out = numbered(&out)?;
    }
    std::fs::write(&a.output, out).map_err(|e| format!("{}: {e}", a.output))?;
    eprintln!("{}: {} features written", a.output, field.unit_count());
    Ok(field.issues().iter().all(|i| !i.is_error()))
}

fn main() -> ExitCode {
    match run() {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::from(2),
        Err(e) => {
            eprintln!("to_geojson: {e}");
            ExitCode::FAILURE
        }
    }
}
