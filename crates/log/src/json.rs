//! The JSON channels' messages — Foxglove's `foxglove.FrameTransform`, `foxglove.SceneUpdate`
//! and `foxglove.Log`, and padsim's run report — written straight into a reused buffer, with
//! their schemas (Foxglove's copied verbatim from the foxglove-sdk repository, `schemas/`).

use std::fmt::Write as _;

/// `foxglove.FrameTransform`'s JSON Schema (foxglove-sdk `schemas/jsonschema/FrameTransform.json`).
pub const FRAME_TRANSFORM_SCHEMA: &str = include_str!("../schemas/foxglove.FrameTransform.json");
/// `foxglove.SceneUpdate`'s JSON Schema (foxglove-sdk `schemas/jsonschema/SceneUpdate.json`).
pub const SCENE_UPDATE_SCHEMA: &str = include_str!("../schemas/foxglove.SceneUpdate.json");
/// `foxglove.Log`'s JSON Schema (foxglove-sdk `schemas/jsonschema/Log.json`).
pub const LOG_SCHEMA: &str = include_str!("../schemas/foxglove.Log.json");
/// The schema of padsim's `/run/report` message (the run's metrics, once, at its end).
pub const REPORT_SCHEMA: &str = include_str!("../schemas/padsim.RunReport.json");

/// A number as JSON: shortest round-trip form; `null` if not finite.
pub fn num(out: &mut String, x: f64) {
    if x.is_finite() {
        let _ = write!(out, "{x:?}");
    } else {
        out.push_str("null");
    }
}

/// A string as JSON.
pub fn string(out: &mut String, s: &str) {
    out.push('"');
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\r' => out.push_str("\\r"),
            '\t' => out.push_str("\\t"),
            c if (c as u32) < 0x20 => {
                let _ = write!(out, "\\u{:04x}", c as u32);
            }
            c => out.push(c),
        }
    }
    out.push('"');
}

/// `{"sec":…,"nsec":…}` of `t_ns`.
pub fn time(out: &mut String, t_ns: u64) {
    let _ = write!(
        out,
        "{{\"sec\":{},\"nsec\":{}}}",
        t_ns / 1_000_000_000,
        t_ns % 1_000_000_000
    );
}

/// A unit quaternion `[x, y, z, w]`.
pub type Quat = [f64; 4];

/// The rotation of rotation vector `v` (rad) as a quaternion.
pub fn quat_of(v: [f64; 3]) -> Quat {
    let a = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    // sin(a/2)/a, exact to rounding for small a by its series.
    let k = if a < 1e-4 {
        0.5 - a * a / 48.0
    } else {
        (0.5 * a).sin() / a
    };
    [v[0] * k, v[1] * k, v[2] * k, (0.5 * a).cos()]
}

/// `conj(p) ⊗ q`: the rotation `q` seen from a frame rotated by `p`.
pub fn relative(p: Quat, q: Quat) -> Quat {
    let [px, py, pz, pw] = [-p[0], -p[1], -p[2], p[3]];
    let [qx, qy, qz, qw] = q;
    [
        pw * qx + px * qw + py * qz - pz * qy,
        pw * qy - px * qz + py * qw + pz * qx,
        pw * qz + px * qy - py * qx + pz * qw,
        pw * qw - px * qx - py * qy - pz * qz,
    ]
}

fn vec3(out: &mut String, v: [f64; 3]) {
    out.push_str("{\"x\":");
    num(out, v[0]);
    out.push_str(",\"y\":");
    num(out, v[1]);
    out.push_str(",\"z\":");
    num(out, v[2]);
    out.push('}');
}

fn quat(out: &mut String, q: Quat) {
    out.push_str("{\"x\":");
    num(out, q[0]);
    out.push_str(",\"y\":");
    num(out, q[1]);
    out.push_str(",\"z\":");
    num(out, q[2]);
    out.push_str(",\"w\":");
    num(out, q[3]);
    out.push('}');
}

/// A `foxglove.FrameTransform`.
pub fn frame_transform(
    out: &mut String,
    t_ns: u64,
    parent: &str,
    child: &str,
    translation: [f64; 3],
    rotation: Quat,
) {
    out.clear();
    out.push_str("{\"timestamp\":");
    time(out, t_ns);
    out.push_str(",\"parent_frame_id\":");
    string(out, parent);
    out.push_str(",\"child_frame_id\":");
    string(out, child);
    out.push_str(",\"translation\":");
    vec3(out, translation);
    out.push_str(",\"rotation\":");
    quat(out, rotation);
    out.push('}');
}

/// A cube of a scene: its entity's frame, id, size (m), centre in the frame (m) and colour.
#[derive(Clone, Debug, PartialEq)]
pub struct Cube {
    /// The frame it is drawn in.
    pub frame_id: String,
    /// The entity's id.
    pub id: String,
    /// Edge lengths (m).
    pub size_m: [f64; 3],
    /// Centre (m).
    pub centre_m: [f64; 3],
    /// RGBA in [0, 1].
    pub color: [f64; 4],
}

/// A `foxglove.SceneUpdate` of `cubes`, each an entity of its own, frame-locked, forever.
pub fn scene_update(out: &mut String, t_ns: u64, cubes: &[Cube]) {
    out.clear();
    out.push_str("{\"deletions\":[],\"entities\":[");
    for (i, c) in cubes.iter().enumerate() {
        if i > 0 {
            out.push(',');
        }
        out.push_str("{\"timestamp\":");
        time(out, t_ns);
        out.push_str(",\"frame_id\":");
        string(out, &c.frame_id);
        out.push_str(",\"id\":");
        string(out, &c.id);
        out.push_str(
            ",\"lifetime\":{\"sec\":0,\"nsec\":0},\"frame_locked\":true,\"metadata\":[],\
             \"arrows\":[],\"cubes\":[{\"pose\":{\"position\":",
        );
        vec3(out, c.centre_m);
        out.push_str(",\"orientation\":{\"x\":0,\"y\":0,\"z\":0,\"w\":1}},\"size\":");
        vec3(out, c.size_m);
        out.push_str(",\"color\":{\"r\":");
        num(out, c.color[0]);
        out.push_str(",\"g\":");
        num(out, c.color[1]);
        out.push_str(",\"b\":");
        num(out, c.color[2]);
        out.push_str(",\"a\":");
        num(out, c.color[3]);
        out.push_str(
            "}}],\"spheres\":[],\"cylinders\":[],\"lines\":[],\"triangles\":[],\"texts\":[],\
             \"models\":[]}",
        );
    }
    out.push_str("]}");
}

/// `foxglove.Log` levels.
pub mod level {
    /// INFO.
    pub const INFO: u8 = 2;
    /// WARNING.
    pub const WARNING: u8 = 3;
    /// ERROR.
    pub const ERROR: u8 = 4;
}

/// A `foxglove.Log` from `name`.
pub fn log(out: &mut String, t_ns: u64, level: u8, name: &str, message: &str) {
    out.clear();
    out.push_str("{\"timestamp\":");
    time(out, t_ns);
    let _ = write!(out, ",\"level\":{level},\"message\":");
    string(out, message);
    out.push_str(",\"name\":");
    string(out, name);
    out.push_str(",\"file\":\"\",\"line\":0}");
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn well_known_schemas_are_foxgloves_names() {
        for (text, title) in [
            (FRAME_TRANSFORM_SCHEMA, "foxglove.FrameTransform"),
            (SCENE_UPDATE_SCHEMA, "foxglove.SceneUpdate"),
            (LOG_SCHEMA, "foxglove.Log"),
        ] {
            let v: serde_json::Value = serde_json::from_str(text).unwrap();
            assert_eq!(v["title"], title);
            assert!(!text.contains("$ref"), "{title} must be inline");
        }
    }

    #[test]
    fn messages_are_json_with_the_required_fields() {
        let mut s = String::new();
        frame_transform(
            &mut s,
            1_500_000_000,
            "a",
            "b\"c",
            [0.0, 1.0, -0.5],
            quat_of([1e-6, 0.0, 0.0]),
        );
        let v: serde_json::Value = serde_json::from_str(&s).unwrap();
        assert_eq!(v["timestamp"]["sec"], 1);
        assert_eq!(v["timestamp"]["nsec"], 500_000_000);
        assert_eq!(v["child_frame_id"], "b\"c");
        let schema: serde_json::Value = serde_json::from_str(FRAME_TRANSFORM_SCHEMA).unwrap();
        for k in schema["required"].as_array().unwrap() {
            assert!(v.get(k.as_str().unwrap()).is_some(), "{k}");
        }
        let cube = Cube {
            frame_id: "platform".into(),
            id: "plate".into(),
            size_m: [1.0, 1.0, 0.05],
            centre_m: [0.0; 3],
            color: [0.2, 0.4, 0.8, 1.0],
        };
        scene_update(&mut s, 0, &[cube.clone(), cube]);
        let v: serde_json::Value = serde_json::from_str(&s).unwrap();
        let schema: serde_json::Value = serde_json::from_str(SCENE_UPDATE_SCHEMA).unwrap();
        let req = schema["properties"]["entities"]["items"]["required"]
            .as_array()
            .unwrap();
        for e in v["entities"].as_array().unwrap() {
            for k in req {
                assert!(e.get(k.as_str().unwrap()).is_some(), "{k}");
            }
        }
        log(&mut s, 7, level::WARNING, "padsim", "line\nbreak");
        let v: serde_json::Value = serde_json::from_str(&s).unwrap();
        assert_eq!(v["message"], "line\nbreak");
        assert_eq!(v["level"], 3);
    }

    #[test]
    fn quaternions_compose() {
        // A rotation seen from itself is the identity; small rotations add to first order.
        let p = quat_of([1e-3, -2e-3, 5e-4]);
        let r = relative(p, p);
        assert!((r[3] - 1.0).abs() < 1e-15 && r[..3].iter().all(|x| x.abs() < 1e-15));
        let q = quat_of([0.3, 0.0, 0.0]);
        assert!((q[0] - (0.15f64).sin()).abs() < 1e-15 && (q[3] - (0.15f64).cos()).abs() < 1e-15);
        let n: f64 = quat_of([2e-5, 1e-5, 0.0]).iter().map(|x| x * x).sum();
        assert!((n - 1.0).abs() < 1e-15);
    }
}
