//! antnav's own protobuf messages for the MCAP channels that have no Foxglove well-known schema.
//!
//! Each derives `foxglove::Encode`, which writes a protobuf `FileDescriptorSet` as the channel's
//! schema, so any protobuf-aware reader (Foxglove, the Python `mcap-protobuf-support` decoder)
//! decodes them without antnav's code. The schema name is `<lowercase name>.<Name>` (for example
//! `cmdvel.CmdVel`), as the derive makes it. Field numbers follow field order: append new
//! fields at the end only.

use foxglove::messages::Timestamp;

/// A velocity command (`/cmd_vel`).
#[derive(Debug, Clone, PartialEq, foxglove::Encode)]
pub struct CmdVel {
    /// Log time of the command.
    pub timestamp: Timestamp,
    /// Simulated time, s.
    pub time_s: f64,
    /// Commanded forward speed, m/s.
    pub linear_mps: f64,
    /// Commanded yaw rate, rad/s.
    pub angular_radps: f64,
}

/// One wheel's motor state (`/wheels/left`, `/wheels/right`).
#[derive(Debug, Clone, PartialEq, foxglove::Encode)]
pub struct WheelState {
    /// Log time of the sample.
    pub timestamp: Timestamp,
    /// Simulated time, s.
    pub time_s: f64,
    /// Wheel angular speed, rad/s.
    pub speed_radps: f64,
    /// Motor torque at the wheel, N m.
    pub torque_nm: f64,
    /// Motor current, A.
    pub current_a: f64,
    /// Motor voltage, V.
    pub voltage_v: f64,
    /// Electrical power, W.
    pub power_w: f64,
}

/// The robot's total electrical power and energy, and its speeds (`/power`).
#[derive(Debug, Clone, PartialEq, foxglove::Encode)]
pub struct RobotPower {
    /// Log time of the sample.
    pub timestamp: Timestamp,
    /// Simulated time, s.
    pub time_s: f64,
    /// Total electrical power, W.
    pub power_w: f64,
    /// Energy used since the start, J.
    pub energy_j: f64,
    /// Forward speed, m/s.
    pub linear_mps: f64,
    /// Yaw rate, rad/s.
    pub angular_radps: f64,
}

/// One contact in [`Contacts`].
#[derive(Debug, Clone, PartialEq, foxglove::Encode)]
pub struct Contact {
    /// Contact point x in the world frame, m.
    pub x_m: f64,
    /// Contact point y in the world frame, m.
    pub y_m: f64,
    /// Normal x (from the obstacle to the robot).
    pub normal_x: f64,
    /// Normal y.
    pub normal_y: f64,
    /// Penetration depth, m.
    pub depth_m: f64,
    /// The obstacle's name.
    pub obstacle: String,
}

/// The robot's contacts at one instant (`/contacts`); an empty list marks the end of a contact.
#[derive(Debug, Clone, PartialEq, foxglove::Encode)]
pub struct Contacts {
    /// Log time of the sample.
    pub timestamp: Timestamp,
    /// Simulated time, s.
    pub time_s: f64,
    /// Number of contacts (also the length of `contacts`, for plotting).
    pub count: u32,
    /// The contacts.
    pub contacts: Vec<Contact>,
}

/// The colony's statistics at one iteration (`/colony/stats`). Absent values are NaN.
#[derive(Debug, Clone, PartialEq, foxglove::Encode)]
pub struct ColonyStats {
    /// Log time of the iteration.
    pub timestamp: Timestamp,
    /// Iteration number, 0-based.
    pub iteration: u64,
    /// Best length so far, m.
    pub best_length_m: f64,
    /// This iteration's best length, m.
    pub iteration_best_length_m: f64,
    /// Mean length of this iteration's successful ants, m.
    pub mean_length_m: f64,
}

/// One numeric leaf of the metrics JSON, by its dotted path.
#[derive(Debug, Clone, PartialEq, foxglove::Encode)]
pub struct MetricValue {
    /// Dotted path of the leaf, for example `executed.length_m` or `runs.0.energy_j`.
    pub key: String,
    /// Its value (booleans as 0 or 1).
    pub value: f64,
}

/// The run's result (`/metrics`): the JSON as given, and its numeric leaves for plotting.
#[derive(Debug, Clone, PartialEq, foxglove::Encode)]
pub struct RunMetrics {
    /// Log time of the result.
    pub timestamp: Timestamp,
    /// Simulated time, s.
    pub time_s: f64,
    /// The result as compact JSON.
    pub json: String,
    /// Every numeric (and boolean) leaf, in `serde_json::Value` iteration order.
    pub values: Vec<MetricValue>,
}

/// Flattens the numeric and boolean leaves of `value` into dotted paths, in `serde_json::Value`
/// iteration order (object keys sorted, array items in order).
pub fn numeric_leaves(value: &serde_json::Value) -> Vec<MetricValue> {
    let mut out = Vec::new();
    walk(value, &mut String::new(), &mut out);
    out
}

fn walk(value: &serde_json::Value, prefix: &mut String, out: &mut Vec<MetricValue>) {
    let push_key = |prefix: &mut String, key: &str| {
        let len = prefix.len();
        if !prefix.is_empty() {
            prefix.push('.');
        }
        prefix.push_str(key);
        len
    };
    match value {
        serde_json::Value::Number(n) => {
            if let Some(v) = n.as_f64() {
                out.push(MetricValue {
                    key: prefix.clone(),
                    value: v,
                });
            }
        }
        serde_json::Value::Bool(b) => out.push(MetricValue {
            key: prefix.clone(),
            value: if *b { 1.0 } else { 0.0 },
        }),
        serde_json::Value::Array(items) => {
            for (i, item) in items.iter().enumerate() {
                let len = push_key(prefix, &i.to_string());
                walk(item, prefix, out);
                prefix.truncate(len);
            }
        }
        serde_json::Value::Object(map) => {
            for (k, item) in map {
                let len = push_key(prefix, k);
                walk(item, prefix, out);
                prefix.truncate(len);
            }
        }
        serde_json::Value::Null | serde_json::Value::String(_) => {}
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn leaves_are_dotted_paths_in_value_order() {
        let v = serde_json::json!({"a": 1, "b": {"c": true, "d": [2.5, "x", null]}, "e": "s"});
        let leaves = numeric_leaves(&v);
        let got: Vec<(&str, f64)> = leaves.iter().map(|m| (m.key.as_str(), m.value)).collect();
        assert_eq!(got, vec![("a", 1.0), ("b.c", 1.0), ("b.d.0", 2.5)]);
    }
}
