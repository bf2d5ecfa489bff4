//! Temporary features → units: [`Field::upsert`] reads one feature (or a predicted track, one
//! point unit per vertex) with the reader the load left in the field, and hands the units to
//! the field (format §8).

use super::feature::Inherited;
use super::path::Path;
use super::{container, describe, feature, geometry, read, repeats};
use crate::error::{quoted, Issue};
use crate::field::{check_expiry, Field, LiveReader, LiveUnits, Metric, Touched, Track, UnitInfo};
use crate::time::{parse_rfc3339, TimeWindow};
use glam::DVec2;
use serde_json::Value;

impl Field {
    /// Adds temporary unit(s) `id` from one RGeoJSON feature, replacing what `id` held before;
    /// the rest of the field is not read again. From `expires` on (seconds since the epoch)
    /// the units are inactive at any time asked (and [`Field::expire`] drops them).
    ///
    /// A feature whose `properties.times` lists one RFC 3339 time per vertex of its LineString
    /// (increasing) is a predicted track: it becomes one point unit per vertex, each active from
    /// half-way to the previous vertex's time to half-way to the next one's.
    ///
    /// A rejected feature leaves the field as it was; the issue's path is within the feature.
    pub fn upsert(
        &mut self,
        id: &str,
        feature: &Value,
        expires: Option<f64>,
    ) -> Result<Touched, Issue> {
        let Some(&reader) = self.live_reader() else {
            return Err(Issue::error(
                String::new(),
                "this field takes no temporary units",
            ));
        };
        check_expiry(expires)?;
        let read = read_live(feature, &format!("upsert[{}]", quoted(id)), &reader)?;
        Ok(self.upsert_units(id, read, expires))
    }

    /// [`Field::upsert`] of a feature given as JSON text. A key twice in one object is judged
    /// as in a load (format §1.7): in a member that defines the restriction it rejects the
    /// feature; elsewhere the last value is kept.
    pub fn upsert_text(
        &mut self,
        id: &str,
        text: &str,
        expires: Option<f64>,
    ) -> Result<Touched, Issue> {
        let root = format!("upsert[{}]", quoted(id));
        let parsed = crate::strict_json::parse(text)
            .map_err(|e| Issue::error(root.clone(), format!("the feature is not JSON: {e}")))?;
        let rejecting = parsed.repeats.iter().map(|r| repeats::issue(r, &r.path));
        if let Some(e) = rejecting.into_iter().find(Issue::is_error) {
            return Err(Issue::error(format!("{root}.{}", e.path), e.message));
        }
        self.upsert(id, &parsed.value, expires)
    }
}

/// One temporary feature (`Field::upsert`) → its units, each with its parts; `root` names it in
/// paths. A predicted track (`properties.times`) becomes one point unit per vertex.
fn read_live(v: &Value, root: &str, r: &LiveReader) -> Result<LiveUnits, Issue> {
    let reader = geometry::Reader {
        mode: r.mode,
        max_depth: r.max_depth,
    };
    // The unit takes what it keeps out of its candidate's value; `v` is read again for a track.
    let mut owned = v.clone();
    let mut cand = container::Candidate {
        path: root.to_string(),
        value: &mut owned,
        collection: None,
    };
    let times = v.get("properties").and_then(|p| p.get("times"));
    let mut parts = Vec::new();
    // A temporary feature's warnings (format §1.7) have no list to go to: an upsert reports
    // only what rejects it, and what loads is the repaired feature.
    let mut warnings = Vec::new();
    let budget = (0, r.max_positions);
    let inherited = Inherited {
        metric: r.metric,
        matrix: None,
    };
    let (mut info, _) = feature(
        &reader,
        &mut cand,
        inherited,
        budget,
        &mut parts,
        &mut warnings,
    )?;
    // A temporary unit is not part of the document: an export leaves it out.
    info.geometry = None;
    match times.filter(|t| !t.is_null()) {
        None => Ok(vec![(info, parts)]),
        // Every segment part carries the line's repulsion.
        Some(times) => {
            let metric = parts.first().map_or(r.metric, |p| p.metric);
            track(v, root, r, info, metric, times)
        }
    }
}

/// A LineString feature read as `info`, with `properties.times`: one point unit of `metric`
/// per vertex, active around the vertex's time.
fn track(
    v: &Value,
    root: &str,
    r: &LiveReader,
    info: UnitInfo,
    metric: Metric,
    times: &Value,
) -> Result<LiveUnits, Issue> {
    let path = Path::root(root);
    let props = path.key("properties");
    let times_path = props.key("times");
    if info.time.is_some() {
        return Err(times_path.issue(
            "a track's vertices carry their own times: give properties.times or properties.time, not both",
        ));
    }
    let geometry = v.get("geometry").unwrap_or(v);
    let coords = match (
        geometry.get("type").and_then(Value::as_str),
        geometry.get("coordinates"),
    ) {
        (Some("LineString"), Some(Value::Array(c))) => c,
        _ => {
            return Err(times_path.issue(format!(
            "properties.times gives the times of a LineString's vertices, but the geometry is a {}",
            info.kind
        )))
        }
    };
    let at = track_times(times, coords.len(), &times_path)?;
    let geometry_path = path.key("geometry");
    let coords_path = geometry_path.key("coordinates");
    let mut positions = Vec::with_capacity(coords.len());
    for (i, c) in coords.iter().enumerate() {
        positions.push(read::position(c, &coords_path.index(i), r.mode)?);
    }
    Ok(track_units(
        info,
        root,
        (r.mode, metric),
        (&positions, &at),
        true,
    ))
}

/// The point units of a track: vertex `i` at `positions[i]` with `metric`, active in its
/// [`vertex_window`] of `at` (`beyond`: as far out at the ends as their neighbours); each
/// keeps `info` but its path, kind and time.
fn track_units(
    info: UnitInfo,
    root: &str,
    (mode, metric): (crate::geo::CoordMode, Metric),
    (positions, at): (&[DVec2], &[f64]),
    beyond: bool,
) -> LiveUnits {
    // Each vertex's unit keeps the feature's properties but the track's times (ten copies of
    // ten times would be most of an agent's update).
    let mut info = info;
    if let Value::Object(m) = &*info.properties {
        let kept = super::read::without(m, &|k| k == "times");
        info.properties = std::sync::Arc::new(Value::Object(kept));
    }
    let mut out = Vec::with_capacity(positions.len());
    for (i, &vertex) in positions.iter().enumerate() {
        let vparts = vec![geometry::point_part(vertex, mode, metric)];
        let (start, end) = vertex_window(at, i, beyond);
        let mut vinfo = info.clone();
        // As coords_path.index(i).render(), without walking the path for every vertex.
        vinfo.path = format!("{root}.geometry.coordinates[{i}]");
        vinfo.kind = "Point".into();
        vinfo.time = Some(
            TimeWindow {
                start: Some(start),
                end: Some(end),
                weekly: None,
            }
            .into(),
        );
        out.push((vinfo, vparts));
    }
    out
}

impl Field {
    /// Files flight `id`: a predicted track through `positions` (input coordinates, checked by
    /// the caller), reached at `times` (seconds since the epoch, increasing), each vertex a
    /// point unit of repulsion `metric`, as an upsert of the LineString feature with
    /// `properties.times` would hold it, and recorded as a flight ([`Field::flights`]).
    /// Replaces what `id` held before. `reader` is the field's ([`Field::live_reader`]); the
    /// caller keeps the vertices within its `maxPositions`.
    pub(crate) fn file_track(
        &mut self,
        id: &str,
        (positions, times): (&[DVec2], &[f64]),
        metric: Metric,
        reader: &LiveReader,
    ) -> Touched {
        let root = format!("fileFlight[{}]", quoted(id));
        let info = UnitInfo {
            path: root.clone(),
            kind: "LineString".into(),
            id: Some(Value::String(id.to_string())),
            properties: std::sync::Arc::new(Value::Object(Default::default())),
            ..UnitInfo::default()
        };
        let read = track_units(
            info,
            &root,
            (reader.mode, metric),
            (positions, times),
            false,
        );
        self.upsert_flight(id, read, filed_track(positions, times))
    }
}

/// The track of a flight filed through `positions` at `times` (increasing): each vertex held
/// in its [`vertex_window`], from the flight's departure to its arrival (format §8.4).
pub(crate) fn filed_track(positions: &[DVec2], times: &[f64]) -> Track {
    Track {
        positions: positions.to_vec(),
        times: times.to_vec(),
        windows: (0..times.len())
            .map(|i| vertex_window(times, i, false))
            .collect(),
    }
}

/// `properties.times` of a track of `vertices` vertices: one RFC 3339 time per vertex,
/// increasing, as seconds since the epoch.
fn track_times(times: &Value, vertices: usize, times_path: &Path) -> Result<Vec<f64>, Issue> {
    let Value::Array(list) = times else {
        return Err(times_path.issue(format!(
            "expected an array of RFC 3339 times, one per vertex, found {}",
            describe(times)
        )));
    };
    if list.len() != vertices {
        return Err(times_path.issue(format!(
            "{} times for {} vertices: give one time per vertex",
            list.len(),
            vertices
        )));
    }
    let mut at = Vec::with_capacity(list.len());
    for (i, t) in list.iter().enumerate() {
        let p = times_path.index(i);
        let s = t
            .as_str()
            .ok_or_else(|| p.issue(format!("expected an RFC 3339 time, found {}", describe(t))))?;
        let secs = parse_rfc3339(s).map_err(|e| p.issue(e.to_string()))?;
        if at.last().is_some_and(|&prev| secs <= prev) {
            return Err(p.issue("a track's times must increase from vertex to vertex"));
        }
        at.push(secs);
    }
    Ok(at)
}

/// The window `[start, end)` of vertex `i` of a track whose vertices are at times `at`:
/// half-way to the neighbours' times. The ends reach as far out as their one neighbour when
/// `beyond` (a predicted track, format §8.2); otherwise (a filed flight, §8.4) the first starts
/// at its own time and the last ends at its own.
fn vertex_window(at: &[f64], i: usize, beyond: bool) -> (f64, f64) {
    let t = at.get(i).copied().unwrap_or(0.0);
    let (prev, next) = (i.checked_sub(1).and_then(|k| at.get(k)), at.get(i + 1));
    // The instant half-way between two vertices is computed once, from the earlier one, for
    // both windows: they meet exactly (no instant where neither vertex is active).
    let mid = |a: f64, b: f64| a + 0.5 * (b - a);
    let start = prev.map(|&p| mid(p, t));
    let end = next.map(|&n| mid(t, n));
    match (start, end) {
        (Some(s), Some(e)) => (s, e),
        (None, Some(e)) if beyond => (t - (e - t), e),
        (Some(s), None) if beyond => (s, t + (t - s)),
        (None, Some(e)) => (t, e),
        (Some(s), None) => (s, t),
        (None, None) => (t, t),
    }
}

#[cfg(test)]
mod tests {
    use crate::{load_str, Field, LoadOptions};
    use glam::DVec2;
    use serde_json::json;

    fn field() -> Field {
        load_str(
            r#"{"type": "Point", "coordinates": [-100, 0], "repulsion": [[4, 0], [0, 4]]}"#,
            &LoadOptions::planar(),
        )
        .unwrap()
    }

    fn point(x: f64, y: f64) -> serde_json::Value {
        json!({"type": "Feature", "properties": {"who": "a"},
               "geometry": {"type": "Point", "coordinates": [x, y], "repulsion": [[1, 0], [0, 1]]}})
    }

    #[test]
    fn upsert_moves_and_remove_clears() {
        let mut f = field();
        let t = f.upsert("a", &point(10.0, 0.0), None).unwrap();
        assert_eq!(f.unit_count(), 2);
        assert_eq!(f.value_at(DVec2::new(10.0, 0.0)), 1.0);
        assert!(t.boxes.iter().any(|b| b.contains(DVec2::new(10.0, 0.0))));
        let moved = f.upsert("a", &point(20.0, 0.0), None).unwrap();
        assert_eq!(f.unit_count(), 2, "the slot is reused");
        assert!(f.value_at(DVec2::new(10.0, 0.0)) < 1e-12);
        assert_eq!(f.value_at(DVec2::new(20.0, 0.0)), 1.0);
        // The move touches where it was and where it is.
        assert!(moved
            .boxes
            .iter()
            .any(|b| b.contains(DVec2::new(10.0, 0.0))));
        assert!(moved
            .boxes
            .iter()
            .any(|b| b.contains(DVec2::new(20.0, 0.0))));
        assert!(f.remove("a").is_some());
        assert!(f.remove("a").is_none());
        assert_eq!(f.unit_count(), 1);
        assert!(f.value_at(DVec2::new(20.0, 0.0)) < 1e-12);
        assert!(f.is_static());
    }

    #[test]
    fn a_rejected_feature_changes_nothing() {
        let mut f = field();
        f.upsert("a", &point(10.0, 0.0), None).unwrap();
        let bad = json!({"type": "Feature", "properties": {},
                         "geometry": {"type": "Point", "coordinates": [1]}});
        let e = f.upsert("a", &bad, None).unwrap_err();
        assert_eq!(e.path, "upsert[\"a\"].geometry.coordinates");
        assert_eq!(f.value_at(DVec2::new(10.0, 0.0)), 1.0, "the old unit stays");
    }

    #[test]
    fn expiry_deactivates_then_drops() {
        let mut f = field();
        f.upsert("a", &point(10.0, 0.0), Some(100.0)).unwrap();
        f.upsert("b", &point(30.0, 0.0), Some(200.0)).unwrap();
        let x = DVec2::new(10.0, 0.0);
        assert_eq!(f.at(Some(99.0), None).value_at(x), 1.0);
        assert!(
            f.at(Some(100.0), None).value_at(x) < 1e-12,
            "expired at its instant"
        );
        assert_eq!(f.changes_between(0.0, 300.0, 10), vec![100.0, 200.0]);
        let (gone, touched) = f.expire(150.0);
        assert_eq!(gone, vec!["a".to_string()]);
        assert!(touched.boxes.iter().any(|b| b.contains(x)));
        assert!(f.value_at(x) < 1e-12);
        assert_eq!(f.live_ids().collect::<Vec<_>>(), vec!["b"]);
    }

    // Field::switched_between, on units read from a document (the field's own module reads none).
    mod switched {
        use crate::field::{Touched, NEAR_Q};
        use crate::{load_str, LoadOptions};
        use glam::DVec2;
        use serde_json::json;

        fn point(x: f64, time: serde_json::Value) -> serde_json::Value {
            let properties = match time {
                serde_json::Value::Null => json!({}),
                time => json!({ "time": time }),
            };
            json!({"type": "Feature", "properties": properties,
                   "geometry": {"type": "Point", "coordinates": [x, 0], "repulsion": [[1, 0], [0, 1]]}})
        }

        #[test]
        fn switched_units_are_the_ones_whose_activity_differs() {
            let doc = json!({"type": "FeatureCollection", "features": [
                point(0.0, json!({"start": "2026-01-01T00:00:00Z", "end": "2026-01-01T01:00:00Z"})),
                point(100.0, serde_json::Value::Null),
            ]});
            let mut f = load_str(&doc.to_string(), &LoadOptions::planar()).unwrap();
            let start = crate::time::parse_rfc3339("2026-01-01T00:00:00Z").unwrap();
            f.upsert(
                "a",
                &point(200.0, serde_json::Value::Null),
                Some(start + 7200.0),
            )
            .unwrap();
            let inside =
                |t: &Touched, x: f64| t.boxes.iter().any(|b| b.contains(DVec2::new(x, 0.0)));
            // Before the window to inside it: only the first unit.
            let t = f.switched_between(start - 1.0, start + 1.0, 256).unwrap();
            assert_eq!(t.boxes.len(), 1);
            assert!(inside(&t, 0.0) && !inside(&t, 100.0));
            assert_eq!(t.boxes[0], f.unit_parts(0)[0].reach(NEAR_Q));
            // Inside the window to past the expiry: the first unit and the temporary one.
            let t = f
                .switched_between(start + 1.0, start + 9000.0, 256)
                .unwrap();
            assert!(inside(&t, 0.0) && inside(&t, 200.0) && !inside(&t, 100.0));
            // Two instants inside the window: nothing switched; either order alike.
            assert_eq!(
                f.switched_between(start + 1.0, start + 2.0, 256)
                    .unwrap()
                    .boxes
                    .len(),
                0
            );
            assert_eq!(
                f.switched_between(start + 9000.0, start + 1.0, 256)
                    .unwrap()
                    .boxes
                    .len(),
                2
            );
            // More boxes than the cap: everything.
            assert!(f.switched_between(start + 1.0, start + 9000.0, 1).is_none());
        }

        #[test]
        fn the_time_span_runs_from_the_first_edge_to_the_last() {
            let t = |s: &str| crate::time::parse_rfc3339(s).unwrap();
            let doc = json!({"type": "FeatureCollection", "features": [
                point(0.0, json!({"start": "2026-01-01T00:00:00Z", "end": "2026-01-01T01:00:00Z"})),
                point(50.0, json!({"end": "2026-01-02T00:00:00Z"})),
                point(100.0, serde_json::Value::Null),
            ]});
            let mut f = load_str(&doc.to_string(), &LoadOptions::planar()).unwrap();
            let day = (t("2026-01-01T00:00:00Z"), t("2026-01-02T00:00:00Z"));
            assert_eq!(f.time_span(), Some(day));
            // Temporary units (a track's vertex windows, an expiry) leave it as it is.
            let track = json!({"type": "Feature",
                "properties": {"times": ["2025-12-31T23:00:00Z", "2025-12-31T23:00:10Z"]},
                "geometry": {"type": "LineString", "coordinates": [[0, 0], [1, 0]]}});
            f.upsert("track", &track, Some(t("2026-01-03T00:00:00Z")))
                .unwrap();
            assert_eq!(f.time_span(), Some(day));
            // Nothing bounded: no span.
            let plain = load_str(
                &point(0.0, serde_json::Value::Null).to_string(),
                &LoadOptions::planar(),
            )
            .unwrap();
            assert_eq!(plain.time_span(), None);
        }
    }
}
