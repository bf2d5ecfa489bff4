//! Renders a field to a PNG file.
//!
//! ```text
//! cargo run --release --example render_png -- FILE tile Z X Y [SIZE] OUT.png [--ramp NAME]
//! cargo run --release --example render_png -- FILE area MINX MINY MAXX MAXY W H OUT.png [--planar] [--ramp NAME]
//! ```
//!
//! Rejected features are listed on standard error; the exit code is non-zero on any error.

use rgeofield::raster::Ramp;
use rgeofield::{load_str, Aabb, DVec2, LoadOptions};
use std::process::ExitCode;

fn num<T: std::str::FromStr>(args: &[String], k: usize, what: &str) -> Result<T, String> {
    let s = args.get(k).ok_or_else(|| format!("missing {what}"))?;
    s.parse()
        .map_err(|_| format!("{what} must be a number, found {s:?}"))
}

fn write_png(path: &str, w: usize, h: usize, rgba: &[u8]) -> Result<(), String> {
    let file = std::fs::File::create(path).map_err(|e| format!("{path}: {e}"))?;
    let mut enc = png::Encoder::new(std::io::BufWriter::new(file), w as u32, h as u32);
    enc.set_color(png::ColorType::Rgba);
    enc.set_depth(png::BitDepth::Eight);
    let mut writer = enc.write_header().map_err(|e| e.to_string())?;
    writer.write_image_data(rgba).map_err(|e| e.to_string())
}

fn run() -> Result<(), String> {
    let mut args: Vec<String> = std::env::args().skip(1).collect();
    let mut opts = LoadOptions::default();
    if let Some(k) = args.iter().position(|a| a == "--planar") {
        args.remove(k);
        opts = LoadOptions::planar();
    }
    let mut ramp = Ramp::prototype();
    if let Some(k) = args.iter().position(|a| a == "--ramp") {
        let name = args.get(k + 1).cloned().unwrap_or_default();
        ramp = Ramp::named(&name)
            .ok_or_else(|| format!("unknown ramp {name:?}: prototype, heat or viridis"))?;
        args.drain(k..(k + 2).min(args.len()));
    }
    let file = args.first().ok_or(
        "usage: FILE tile Z X Y [SIZE] OUT.png | FILE area MINX MINY MAXX MAXY W H OUT.png",
    )?;
    let text = std::fs::read_to_string(file).map_err(|e| format!("{file}: {e}"))?;
    let field = load_str(&text, &opts).map_err(|e| e.to_string())?;
    for issue in field.issues() {
        eprintln!("rejected {issue}");
    }
    match args.get(1).map(String::as_str) {
        Some("tile") => {
            let (z, x, y) = (
                num(&args, 2, "Z")?,
                num(&args, 3, "X")?,
                num(&args, 4, "Y")?,
            );
            let (size, out) = if args.len() > 6 {
                (num(&args, 5, "SIZE")?, &args[6])
            } else {
                (256, args.get(5).ok_or("missing OUT.png")?)
            };
            let rgba = field
                .render_tile(z, x, y, size, &ramp)
                .map_err(|e| e.to_string())?;
            write_png(out, size, size, &rgba)
        }
        Some("area") => {
            let b = Aabb {
                min: DVec2::new(num(&args, 2, "MINX")?, num(&args, 3, "MINY")?),
                max: DVec2::new(num(&args, 4, "MAXX")?, num(&args, 5, "MAXY")?),
            };
            let (w, h): (usize, usize) = (num(&args, 6, "W")?, num(&args, 7, "H")?);
            let rgba = field
                .render_area(b, w, h, &ramp)
                .map_err(|e| e.to_string())?;
            write_png(args.get(8).ok_or("missing OUT.png")?, w, h, &rgba)
        }
        _ => Err("the second argument must be `tile` or `area`".into()),
    }
}

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("render_png: {e}");
            ExitCode::FAILURE
        }
    }
}
