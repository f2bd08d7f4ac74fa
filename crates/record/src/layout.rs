//! The Foxglove layout of a recording: the layout of `layouts/antnav.foxglove-layout.json`
//! (3D map, paths and robot; colony and pheromone; plots) with each 3D panel's camera on the
//! recording's map, so a map of any size and origin opens whole and centred.

/// The layout file, as shipped (its camera frames the 10 m x 8 m office).
pub const FOXGLOVE_LAYOUT: &str = include_str!("../layouts/antnav.foxglove-layout.json");

/// How far the camera stands per metre of the map's larger side: the shipped layout's 14 for
/// the office's 10 m.
const DISTANCE_PER_M: f64 = 1.4;

/// [`FOXGLOVE_LAYOUT`] with every 3D panel looking down on the centre of the map spanning
/// `min_m`..`max_m` (world frame, m) from a distance that shows all of it.
pub fn foxglove_layout_for_map(min_m: [f64; 2], max_m: [f64; 2]) -> String {
    let mut layout: serde_json::Value =
        serde_json::from_str(FOXGLOVE_LAYOUT).unwrap_or(serde_json::Value::Null);
    let centre = [(min_m[0] + max_m[0]) / 2.0, (min_m[1] + max_m[1]) / 2.0];
    let span = (max_m[0] - min_m[0]).max(max_m[1] - min_m[1]).max(1.0);
    if let Some(panels) = layout.get_mut("configById").and_then(|c| c.as_object_mut()) {
        for (id, panel) in panels.iter_mut() {
            if !id.starts_with("3D!") {
                continue;
            }
            if let Some(camera) = panel.get_mut("cameraState") {
                camera["targetOffset"] = serde_json::json!([centre[0], centre[1], 0.0]);
                camera["distance"] = serde_json::json!(DISTANCE_PER_M * span);
            }
        }
    }
    serde_json::to_string_pretty(&layout).unwrap_or_else(|_| FOXGLOVE_LAYOUT.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_camera_frames_the_map_it_is_given() {
        // The shipped layout frames the office: the same numbers come back for it.
        let office: serde_json::Value =
            serde_json::from_str(&foxglove_layout_for_map([0.0, 0.0], [10.0, 8.0]))
                .unwrap_or_default();
        let shipped: serde_json::Value = serde_json::from_str(FOXGLOVE_LAYOUT).unwrap_or_default();
        let cam = |v: &serde_json::Value| v["configById"]["3D!antnav-world"]["cameraState"].clone();
        assert_eq!(
            cam(&office)["targetOffset"],
            serde_json::json!([5.0, 4.0, 0.0])
        );
        let d = |v: &serde_json::Value| cam(v)["distance"].as_f64().unwrap_or(f64::NAN);
        assert!((d(&office) - d(&shipped)).abs() < 1e-9);
        // A 19.2 m map whose origin is at (-10, -10): centred on it, from further away.
        let ros: serde_json::Value =
            serde_json::from_str(&foxglove_layout_for_map([-10.0, -10.0], [9.2, 9.2]))
                .unwrap_or_default();
        for panel in ["3D!antnav-world", "3D!antnav-colony"] {
            let c = &ros["configById"][panel]["cameraState"];
            let t: Vec<f64> = (0..3)
                .map(|i| c["targetOffset"][i].as_f64().unwrap_or(f64::NAN))
                .collect();
            assert!(
                (t[0] + 0.4).abs() < 1e-9 && (t[1] + 0.4).abs() < 1e-9 && t[2] == 0.0,
                "{panel}: {t:?}"
            );
            assert!((c["distance"].as_f64().unwrap_or(0.0) - 1.4 * 19.2).abs() < 1e-9);
        }
        // Everything else is the shipped layout's.
        assert_eq!(ros["layout"], shipped["layout"]);
        assert_eq!(
            ros["configById"]["3D!antnav-world"]["followTf"],
            serde_json::json!("map")
        );
    }
}
