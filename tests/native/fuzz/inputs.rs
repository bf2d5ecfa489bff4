//! The fuzzer's inputs: valid seed documents of every container and geometry type, and the
//! mutations applied to them.

use crate::common::rng::Rng;

/// Valid documents: every geometry type, every container, lonlat-sized and planar-sized.
pub(super) fn seeds() -> Vec<String> {
    let geometries = [
        r#"{"type": "Point", "coordinates": [-86.91, 40.42]}"#,
        r#"{"type": "Point", "coordinates": [-86.91, 40.42, 120], "repulsion": [[40000, 5000], [5000, 90000]]}"#,
        r#"{"type": "MultiPoint", "coordinates": [[-86.91, 40.42], [-86.92, 40.43]]}"#,
        r#"{"type": "LineString", "coordinates": [[-86.91, 40.42], [-86.90, 40.43], [-86.89, 40.41]]}"#,
        r#"{"type": "MultiLineString", "coordinates": [[[-86.91, 40.42], [-86.90, 40.43]], [[-86.95, 40.40], [-86.94, 40.40]]]}"#,
        r#"{"type": "Rectangle", "coordinates": [[-86.92, 40.41], [-86.91, 40.42]]}"#,
        r#"{"type": "MultiRectangle", "coordinates": [[[-86.92, 40.41], [-86.91, 40.42]], [[-86.90, 40.40], [-86.89, 40.41]]]}"#,
        r#"{"type": "Ellipse", "coordinates": [-86.91, 40.42], "shape": [[300, 100], [0, 150]]}"#,
        r#"{"type": "MultiEllipse", "coordinates": [[-86.91, 40.42], [-86.90, 40.41]], "shape": [[200, 0], [0, 100]]}"#,
        r#"{"type": "Polygon", "coordinates": [[[-86.92, 40.41], [-86.90, 40.41], [-86.91, 40.43], [-86.92, 40.41]]]}"#,
        r#"{"type": "Polygon", "coordinates": [[[-86.92, 40.41], [-86.90, 40.41], [-86.90, 40.43], [-86.92, 40.43]], [[-86.915, 40.415], [-86.905, 40.415], [-86.91, 40.42]]]}"#,
        r#"{"type": "MultiPolygon", "coordinates": [[[[-86.92, 40.41], [-86.90, 40.41], [-86.91, 40.43]]]]}"#,
        r#"{"type": "GeometryCollection", "repulsion": [[10000, 0], [0, 10000]], "geometries": [{"type": "Point", "coordinates": [-86.91, 40.42]}, {"type": "GeometryCollection", "geometries": [{"type": "LineString", "coordinates": [[-86.91, 40.42], [-86.9, 40.4]]}]}]}"#,
    ];
    let feature = |g: &str, name: &str| {
        format!(
            r#"{{"type": "Feature", "id": 7, "properties": {{"name": "{name}", "n": 1.5}}, "geometry": {g}}}"#
        )
    };
    let mut out: Vec<String> = geometries.iter().map(|g| g.to_string()).collect();
    out.extend(geometries.iter().map(|g| feature(g, "a <b>&amp;")));
    let all: Vec<String> = geometries.iter().map(|g| feature(g, "x")).collect();
    out.push(format!(
        r#"{{"type": "FeatureCollection", "features": [{}]}}"#,
        all.join(",")
    ));
    out.push(format!("[{}]", all[..4].join(",")));
    out.push(format!(
        r#"{{"search": {{"longitude": -86.9, "latitude": 40.4, "radius": 10}}, "dbs": {{"HOSPITALS": [{}], "AIRPORTS": [{}]}}}}"#,
        all[..3].join(","),
        all[5..8].join(",")
    ));
    // Planar, Larp-sized.
    out.push(r#"{"type": "FeatureCollection", "features": [{"type": "Feature", "properties": {}, "geometry": {"type": "Point", "coordinates": [30, 40], "repulsion": [[25, 0], [0, 25]]}}, {"type": "Feature", "properties": {}, "geometry": {"type": "Rectangle", "coordinates": [[50, 50], [60, 58]], "repulsion": [[4, 0], [0, 9]]}}, {"type": "Feature", "properties": {}, "geometry": {"type": "Polygon", "coordinates": [[10, 10], [20, 12], [15, 25]]}}]}"#.to_string());
    out
}

const NUMBERS: &[&str] = &[
    "0",
    "-0",
    "1",
    "-1",
    "2",
    "1e308",
    "-1e308",
    "1.7976931348623157e308",
    "5e-324",
    "1e-320",
    "1e400",
    "-1e400",
    "123456789012345678901234567890",
    "0.1",
    "180",
    "-180",
    "90.000001",
    "85.06",
    "NaN",
    "Infinity",
    "-Infinity",
    "1e",
    "--1",
    "0x10",
    "1_000",
];
const STRINGS: &[&str] = &[
    "\"Point\"",
    "\"MultiPoint\"",
    "\"LineString\"",
    "\"Rectangle\"",
    "\"Ellipse\"",
    "\"Polygon\"",
    "\"MultiPolygon\"",
    "\"GeometryCollection\"",
    "\"Feature\"",
    "\"FeatureCollection\"",
    "\"Circle\"",
    "\"\"",
    "\"\\u0000\"",
    "\"\\ud800\"",
    "null",
    "[]",
    "{}",
    "true",
    "[[1, 2], [3, 4]]",
    "[[0, 0], [0, 0]]",
    "[[-1, 0], [0, 1]]",
];

/// Byte ranges `[start, end)` of tokens.
type Ranges = Vec<(usize, usize)>;

/// Byte ranges of number tokens and string tokens in `s`.
fn tokens(s: &[u8]) -> (Ranges, Ranges) {
    let (mut nums, mut strs) = (Vec::new(), Vec::new());
    let mut i = 0;
    while i < s.len() {
        match s[i] {
            b'"' => {
                let start = i;
                i += 1;
                while i < s.len() && s[i] != b'"' {
                    i += if s[i] == b'\\' { 2 } else { 1 };
                }
                strs.push((start, (i + 1).min(s.len())));
            }
            b'-' | b'0'..=b'9' => {
                let start = i;
                while i < s.len() && matches!(s[i], b'-' | b'+' | b'.' | b'e' | b'E' | b'0'..=b'9')
                {
                    i += 1;
                }
                nums.push((start, i));
                continue;
            }
            _ => {}
        }
        i += 1;
    }
    (nums, strs)
}

fn replace(s: &mut Vec<u8>, (a, b): (usize, usize), with: &[u8]) {
    s.splice(a..b, with.iter().copied());
}

/// One random mutation of `s` (`other` is a second seed for splices).
pub(super) fn mutate(r: &mut Rng, s: &mut Vec<u8>, other: &[u8]) {
    let n = s.len().max(1);
    // Half the mutations keep the text JSON (numbers, strings, repeated members, big arrays),
    // so that most inputs reach the loader's checks rather than the parser's.
    let kind = if r.below(2) == 0 {
        *r.pick(&[4, 5, 6, 7, 10, 11])
    } else {
        r.below(12)
    };
    match kind {
        0 => {
            let i = r.below(n);
            if let Some(b) = s.get_mut(i) {
                *b ^= 1 << r.below(8);
            }
        }
        1 => {
            // Bytes that are not UTF-8, or control characters.
            let i = r.below(n);
            const JUNK: [&[u8]; 5] = [b"\xff", b"\xc3", b"\xed\xa0\x80", b"\x00", b"\xef\xbb\xbf"];
            let junk = *r.pick(&JUNK);
            s.splice(i.min(s.len())..i.min(s.len()), junk.iter().copied());
        }
        2 => {
            let a = r.below(n);
            let b = (a + r.below(64)).min(s.len());
            s.drain(a.min(b)..b);
        }
        3 => {
            // Repeat a range (repeated keys, members, features).
            let a = r.below(n);
            let b = (a + r.below(200)).min(s.len());
            let piece: Vec<u8> = s[a.min(b)..b].to_vec();
            let at = r.below(n).min(s.len());
            s.splice(at..at, piece);
        }
        4 | 5 => {
            let (nums, _) = tokens(s);
            if !nums.is_empty() {
                let t = *r.pick(&nums);
                replace(s, t, r.pick(NUMBERS).as_bytes());
            }
        }
        6 | 7 => {
            let (_, strs) = tokens(s);
            if !strs.is_empty() {
                let t = *r.pick(&strs);
                replace(s, t, r.pick(STRINGS).as_bytes());
            }
        }
        8 => {
            // Splice: the start of one document and the end of another.
            let a = r.below(n).min(s.len());
            let b = r.below(other.len().max(1)).min(other.len());
            s.truncate(a);
            s.extend_from_slice(&other[b..]);
        }
        9 => {
            // Deep nesting around the document or inside it.
            let depth = *r.pick(&[3usize, 31, 33, 127, 129, 10_000]);
            let at = r.below(n).min(s.len());
            let open = if r.below(2) == 0 { "[" } else { "{\"a\":" };
            let close = if open == "[" { "]" } else { "}" };
            let mut mid = open.repeat(depth).into_bytes();
            mid.extend(close.repeat(depth).into_bytes());
            s.splice(at..at, mid);
        }
        10 => {
            // A repeated key right after an opening brace.
            let braces: Vec<usize> = (0..s.len()).filter(|&i| s[i] == b'{').collect();
            if !braces.is_empty() {
                let at = *r.pick(&braces) + 1;
                let key = r.pick(&[
                    "\"type\": \"Point\",",
                    "\"coordinates\": [1, 2],",
                    "\"geometry\": null,",
                ]);
                s.splice(at..at, key.bytes());
            }
        }
        _ => {
            // A large coordinate array in place of a number.
            let (nums, _) = tokens(s);
            if !nums.is_empty() {
                let t = *r.pick(&nums);
                let k = *r.pick(&[10usize, 1000, 20_000]);
                let mut big = String::from("[");
                for j in 0..k {
                    if j > 0 {
                        big.push(',');
                    }
                    big.push_str(&format!("[{}, {}]", r.f(-1.0, 1.0), j % 7));
                }
                big.push(']');
                replace(s, t, big.as_bytes());
            }
        }
    }
}
