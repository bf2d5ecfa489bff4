//! Benchmark scenes shared by the native benchmark programs: N units uniform over the 3×3
//! tiles around z14 tile 4236/6177 (Lafayette, Indiana), generated from a fixed seed.

#![allow(dead_code)]

use rgeofield::geo::mercator_lat;

/// The benchmark tile.
pub const TILE: (u32, u32, u32) = (14, 4236, 6177);

/// mulberry32: the same sequence as the Node benchmark's generator.
pub struct Rng(u32);

impl Rng {
    pub fn new(seed: u32) -> Rng {
        Rng(seed)
    }

    pub fn uniform(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x6d2b79f5);
        let mut t = self.0;
        t = (t ^ (t >> 15)).wrapping_mul(t | 1);
        t ^= t.wrapping_add((t ^ (t >> 7)).wrapping_mul(t | 61));
        f64::from(t ^ (t >> 14)) / 4_294_967_296.0
    }
}

/// A uniform position (lon, lat) over the 3×3 tiles around [`TILE`] (uniform in Mercator).
pub fn position(rng: &mut Rng) -> (f64, f64) {
    let (z, x, y) = TILE;
    let n = f64::from(1u32 << z);
    let u = (f64::from(x) - 1.0 + 3.0 * rng.uniform()) / n;
    let v = (f64::from(y) - 1.0 + 3.0 * rng.uniform()) / n;
    (u * 360.0 - 180.0, mercator_lat(v))
}

/// Scene kinds of the renderer benchmark.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// Points, A = 250²·I m².
    Points,
    /// Points, anisotropic A: axes 100–400 m, rotated.
    Anisotropic,
    /// Two-vertex lines of 100–600 m, 100 m kernels.
    Lines,
    /// Rectangles of 50–300 m, 100 m kernels.
    Rectangles,
    /// Ellipses of 50–250 m semi-axes, rotated, 100 m kernels.
    Ellipses,
    /// Pentagons of 50–250 m radius, 100 m kernels.
    Polygons,
    /// A mix of the six above, in equal shares.
    Mixed,
    /// Building footprints: quadrilaterals of ≈ 100 m (sides 60–140 m, rotated, corners
    /// moved by up to 10 m), 100 m kernels.
    Footprints,
}

pub const KINDS: [Kind; 8] = [
    Kind::Points,
    Kind::Anisotropic,
    Kind::Lines,
    Kind::Rectangles,
    Kind::Ellipses,
    Kind::Polygons,
    Kind::Mixed,
    Kind::Footprints,
];

fn offset(lon: f64, lat: f64, de: f64, dn: f64) -> [f64; 2] {
    let m = rgeofield::EARTH_RADIUS * std::f64::consts::PI / 180.0;
    [lon + de / (m * lat.to_radians().cos()), lat + dn / m]
}

fn rotated(a: f64, b: f64, th: f64) -> [[f64; 2]; 2] {
    let (s, c) = th.sin_cos();
    let (a2, b2) = (a * a, b * b);
    let xy = (a2 - b2) * c * s;
    [[a2 * c * c + b2 * s * s, xy], [xy, a2 * s * s + b2 * c * c]]
}

/// One unit of a scene as an RGeoJSON geometry.
fn geometry(kind: Kind, i: usize, rng: &mut Rng) -> String {
    let (lon, lat) = position(rng);
    let k100 = "[[10000, 0], [0, 10000]]";
    match kind {
        Kind::Points => format!(
            r#"{{"type":"Point","coordinates":[{lon},{lat}],"repulsion":[[62500,0],[0,62500]]}}"#
        ),
        Kind::Anisotropic => {
            let a = rotated(
                100.0 + 300.0 * rng.uniform(),
                100.0 + 300.0 * rng.uniform(),
                std::f64::consts::PI * rng.uniform(),
            );
            format!(r#"{{"type":"Point","coordinates":[{lon},{lat}],"repulsion":{a:?}}}"#)
        }
        Kind::Lines => {
            let (len, th) = (
                100.0 + 500.0 * rng.uniform(),
                std::f64::consts::TAU * rng.uniform(),
            );
            let b = offset(lon, lat, len * th.cos(), len * th.sin());
            format!(
                r#"{{"type":"LineString","coordinates":[[{lon},{lat}],{b:?}],"repulsion":{k100}}}"#
            )
        }
        Kind::Rectangles => {
            let b = offset(
                lon,
                lat,
                50.0 + 250.0 * rng.uniform(),
                50.0 + 250.0 * rng.uniform(),
            );
            format!(
                r#"{{"type":"Rectangle","coordinates":[[{lon},{lat}],{b:?}],"repulsion":{k100}}}"#
            )
        }
        Kind::Ellipses => {
            let (a, b, th) = (
                50.0 + 200.0 * rng.uniform(),
                50.0 + 200.0 * rng.uniform(),
                std::f64::consts::PI * rng.uniform(),
            );
            let (s, c) = f64::sin_cos(th);
            let shape = [[a * c, -b * s], [a * s, b * c]];
            format!(
                r#"{{"type":"Ellipse","coordinates":[{lon},{lat}],"shape":{shape:?},"repulsion":{k100}}}"#
            )
        }
        Kind::Polygons => {
            let r = 50.0 + 200.0 * rng.uniform();
            let ring: Vec<[f64; 2]> = (0..=5)
                .map(|k| {
                    let th = std::f64::consts::TAU * (k % 5) as f64 / 5.0;
                    offset(lon, lat, r * th.cos(), r * th.sin())
                })
                .collect();
            format!(r#"{{"type":"Polygon","coordinates":[{ring:?}],"repulsion":{k100}}}"#)
        }
        Kind::Mixed => {
            let k = KINDS[i % 6];
            geometry(k, i, rng)
        }
        Kind::Footprints => footprint(lon, lat, rng),
    }
}

/// A building-sized quadrilateral at (lon, lat): a rotated rectangle of sides 60–140 m whose
/// corners move by up to 10 m each way.
fn footprint(lon: f64, lat: f64, rng: &mut Rng) -> String {
    let (a, b, th) = (
        60.0 + 80.0 * rng.uniform(),
        60.0 + 80.0 * rng.uniform(),
        std::f64::consts::PI * rng.uniform(),
    );
    let (s, c) = th.sin_cos();
    let mut ring: Vec<[f64; 2]> = [(0.0, 0.0), (a, 0.0), (a, b), (0.0, b)]
        .iter()
        .map(|&(u, v)| {
            let (du, dv) = (20.0 * rng.uniform() - 10.0, 20.0 * rng.uniform() - 10.0);
            let (u, v) = (u + du, v + dv);
            offset(lon, lat, u * c - v * s, u * s + v * c)
        })
        .collect();
    ring.push(ring[0]);
    format!(r#"{{"type":"Polygon","coordinates":[{ring:?}],"repulsion":[[10000,0],[0,10000]]}}"#)
}

/// The street scene's viewport: 1920×1080 at z15, centred on the centre of [`TILE`].
pub const STREETS_ZOOM: u32 = 15;

/// A city's road network and facilities: 1 500 street segments (a 28 × 28 grid of crossings
/// 120 m apart, each moved by up to 15 m; its first 1 500 edges, 50 m kernels) and 100
/// facilities (points with 250 m kernels, uniform over the grid), centred on [`TILE`]'s centre.
pub fn streets() -> String {
    let mut rng = Rng::new(1500);
    let (z, x, y) = TILE;
    let n = f64::from(1u32 << z);
    let lon = (f64::from(x) + 0.5) / n * 360.0 - 180.0;
    let lat = mercator_lat((f64::from(y) + 0.5) / n);
    let side = 27.0 * 120.0;
    let nodes: Vec<[f64; 2]> = (0..28 * 28)
        .map(|k| {
            let (i, j) = ((k % 28) as f64, (k / 28) as f64);
            let (de, dn) = (30.0 * rng.uniform() - 15.0, 30.0 * rng.uniform() - 15.0);
            offset(
                lon,
                lat,
                i * 120.0 - side / 2.0 + de,
                j * 120.0 - side / 2.0 + dn,
            )
        })
        .collect();
    let edges = (0..28 * 28).flat_map(|k| {
        let right = (k % 28 < 27).then(|| (k, k + 1));
        let up = (k / 28 < 27).then(|| (k, k + 28));
        right.into_iter().chain(up)
    });
    let mut feats: Vec<String> = edges
        .take(1500)
        .map(|(a, b)| {
            let (a, b) = (nodes[a], nodes[b]);
            format!(r#"{{"type":"LineString","coordinates":[{a:?},{b:?}],"repulsion":[[2500,0],[0,2500]]}}"#)
        })
        .collect();
    feats.extend((0..100).map(|_| {
        let (de, dn) = (side * (rng.uniform() - 0.5), side * (rng.uniform() - 0.5));
        let c = offset(lon, lat, de, dn);
        format!(r#"{{"type":"Point","coordinates":{c:?},"repulsion":[[62500,0],[0,62500]]}}"#)
    }));
    let feats: Vec<String> = feats
        .into_iter()
        .map(|g| format!(r#"{{"type":"Feature","properties":{{}},"geometry":{g}}}"#))
        .collect();
    format!(
        r#"{{"type":"FeatureCollection","features":[{}]}}"#,
        feats.join(",")
    )
}

/// The tiles at `z` covering a 1920×1080 viewport centred on the centre of [`TILE`].
pub fn viewport_tiles_at(z: u32) -> Vec<(u32, u32, u32)> {
    let (z0, x, y) = TILE;
    let k = f64::from(1u32 << (z - z0));
    let (cx, cy) = (
        (f64::from(x) + 0.5) * 256.0 * k,
        (f64::from(y) + 0.5) * 256.0 * k,
    );
    let (x0, x1) = (
        ((cx - 960.0) / 256.0).floor() as u32,
        ((cx + 960.0) / 256.0).ceil() as u32,
    );
    let (y0, y1) = (
        ((cy - 540.0) / 256.0).floor() as u32,
        ((cy + 540.0) / 256.0).ceil() as u32,
    );
    (y0..y1)
        .flat_map(|ty| (x0..x1).map(move |tx| (z, tx, ty)))
        .collect()
}

/// A FeatureCollection of `n` units of `kind` (seeded by `n` and the kind).
pub fn scene(kind: Kind, n: usize) -> String {
    let mut rng = Rng::new(n as u32 * 7 + kind as u32);
    let feats: Vec<String> = (0..n)
        .map(|i| {
            format!(
                r#"{{"type":"Feature","properties":{{}},"geometry":{}}}"#,
                geometry(kind, i, &mut rng)
            )
        })
        .collect();
    format!(
        r#"{{"type":"FeatureCollection","features":[{}]}}"#,
        feats.join(",")
    )
}

/// The z14 tiles covering a 1920×1080 viewport centred on [`TILE`]'s centre.
pub fn viewport_tiles() -> Vec<(u32, u32, u32)> {
    viewport_tiles_at(TILE.0)
}

/// A FeatureCollection of `n` units of `kind` at constant density: uniform over a square of
/// side `√n · 300 m` centred on Lafayette (about 11 units per km², like a city's facilities).
pub fn spread_scene(kind: Kind, n: usize) -> String {
    let mut rng = Rng::new(n as u32 * 13 + kind as u32);
    let side = (n as f64).sqrt() * 300.0;
    let (lon0, lat0) = (-86.92, 40.42);
    let feats: Vec<String> = (0..n)
        .map(|i| {
            let [lon, lat] = offset(
                lon0,
                lat0,
                side * (rng.uniform() - 0.5),
                side * (rng.uniform() - 0.5),
            );
            let g = geometry(kind, i, &mut rng);
            // Move the unit from its scene position to (lon, lat): rewrite only its first position.
            relocate(&g, lon, lat)
        })
        .map(|g| format!(r#"{{"type":"Feature","properties":{{}},"geometry":{g}}}"#))
        .collect();
    format!(
        r#"{{"type":"FeatureCollection","features":[{}]}}"#,
        feats.join(",")
    )
}

/// Shifts every position of a geometry so that its first position lands on (lon, lat).
fn relocate(geometry: &str, lon: f64, lat: f64) -> String {
    let mut v: serde_json::Value = match serde_json::from_str(geometry) {
        Ok(v) => v,
        Err(_) => return geometry.to_string(),
    };
    fn first(c: &serde_json::Value) -> Option<(f64, f64)> {
        match c.get(0)? {
            serde_json::Value::Number(x) => Some((x.as_f64()?, c.get(1)?.as_f64()?)),
            inner => first(inner),
        }
    }
    fn shift(c: &mut serde_json::Value, d: (f64, f64)) {
        if let Some(a) = c.as_array_mut() {
            if a.first().is_some_and(|x| x.is_number()) {
                if let (Some(x), Some(y)) = (a[0].as_f64(), a[1].as_f64()) {
                    a[0] = (x + d.0).into();
                    a[1] = (y + d.1).into();
                }
            } else {
                a.iter_mut().for_each(|x| shift(x, d));
            }
        }
    }
    if let Some(c) = v.get_mut("coordinates") {
        if let Some((x, y)) = first(c) {
            shift(c, (lon - x, lat - y));
        }
    }
    v.to_string()
}

/// `n` query positions uniform over the square of [`spread_scene`] with `n_units` units.
pub fn spread_queries(n_units: usize, n: usize) -> Vec<f64> {
    let mut rng = Rng::new(99);
    let side = (n_units as f64).sqrt() * 300.0;
    (0..n)
        .flat_map(|_| {
            let [lon, lat] = offset(
                -86.92,
                40.42,
                side * (rng.uniform() - 0.5),
                side * (rng.uniform() - 0.5),
            );
            [lon, lat]
        })
        .collect()
}
