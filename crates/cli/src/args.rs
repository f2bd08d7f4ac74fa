//! Flag values shared by the subcommands.

use anyhow::{Context, Result, bail};

/// Parses `A,B,...` into exactly `N` finite numbers.
pub fn parse_numbers<const N: usize>(flag: &str, text: &str, shape: &str) -> Result<[f64; N]> {
    let parts: Vec<&str> = text.split(',').map(str::trim).collect();
    if parts.len() != N {
        bail!("--{flag} `{text}`: expected {shape}");
    }
    let mut values = [0.0; N];
    for (value, part) in values.iter_mut().zip(&parts) {
        *value = part
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .with_context(|| {
                format!("--{flag} `{text}`: `{part}` is not a finite number (expected {shape})")
            })?;
    }
    Ok(values)
}

/// Parses a yaw with its unit: `90deg` (or `90degrees`, `90°`) or `1.5708rad` (or
/// `radians`); a bare number is refused, since 90 rad and 90° are both plausible.
pub fn parse_yaw(flag: &str, text: &str, yaw: &str) -> Result<f64> {
    let yaw = yaw.trim();
    // The unit is what follows the number's last digit (so `1.5e2deg` keeps its exponent).
    let split = yaw
        .rfind(|c: char| c.is_ascii_digit() || c == '.')
        .map_or(0, |i| i + 1);
    let (number, unit) = (yaw[..split].trim(), yaw[split..].trim());
    let degrees = match unit.to_ascii_lowercase().as_str() {
        "deg" | "degree" | "degrees" | "°" => true,
        "rad" | "radian" | "radians" => false,
        "" => {
            bail!("--{flag} `{text}`: give the yaw `{yaw}` with its unit, `{yaw}deg` or `{yaw}rad`")
        }
        other => bail!(
            "--{flag} `{text}`: `{other}` is not a unit of yaw; write `{number}deg` or `{number}rad`"
        ),
    };
    let value = number
        .parse::<f64>()
        .ok()
        .filter(|v| v.is_finite())
        .with_context(|| {
            format!(
                "--{flag} `{text}`: yaw `{yaw}` is not a number with a unit (`90deg`, `1.57rad`)"
            )
        })?;
    Ok(if degrees { value.to_radians() } else { value })
}

/// Parses `X,Y[,YAW]`: world frame, m, and an optional yaw with its unit (see [`parse_yaw`]).
pub fn parse_pose(flag: &str, text: &str) -> Result<([f64; 2], Option<f64>)> {
    let parts: Vec<&str> = text.split(',').map(str::trim).collect();
    match parts.len() {
        2 => Ok((parse_numbers::<2>(flag, text, "X,Y[,YAW] in m")?, None)),
        3 => {
            let xy = parse_numbers::<2>(flag, &parts[..2].join(","), "X,Y[,YAW] in m")?;
            Ok((xy, Some(parse_yaw(flag, text, parts[2])?)))
        }
        _ => bail!("--{flag} `{text}`: expected X,Y or X,Y,YAW (m, m, `90deg` or `1.57rad`)"),
    }
}

/// Checks, before anything runs, that the output file `path` of `--{flag}` can be written:
/// its folder exists and its extension is `extension` (so `--record run.rrd` does not write
/// MCAP under a Rerun name). `hint` is said when the extension is wrong.
pub fn check_output(flag: &str, path: &std::path::Path, extension: &str, hint: &str) -> Result<()> {
    if let Some(parent) = path.parent()
        && !parent.as_os_str().is_empty()
        && !parent.is_dir()
    {
        bail!(
            "--{flag} {}: the folder {} does not exist",
            path.display(),
            parent.display()
        );
    }
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
        .unwrap_or_default();
    if ext != extension {
        bail!(
            "--{flag} {}: expected a .{extension} file{}",
            path.display(),
            if hint.is_empty() {
                String::new()
            } else {
                format!(" ({hint})")
            }
        );
    }
    Ok(())
}

/// Writes `bytes` to `path` through a temporary file beside it, renamed when complete, so a
/// failure leaves nothing half-written.
pub fn write_whole(path: &std::path::Path, bytes: &[u8]) -> Result<()> {
    let name = path
        .file_name()
        .with_context(|| format!("{}: not a file name", path.display()))?;
    let tmp = path.with_file_name(format!(".{}.partial", name.to_string_lossy()));
    std::fs::write(&tmp, bytes).with_context(|| format!("writing {}", path.display()))?;
    std::fs::rename(&tmp, path).with_context(|| format!("writing {}", path.display()))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn outputs_are_checked_before_anything_runs() {
        let dir = std::env::temp_dir();
        assert!(check_output("svg", &dir.join("a.svg"), "svg", "").is_ok());
        let missing = dir.join("antnav-no-such-folder").join("a.svg");
        let e = check_output("svg", &missing, "svg", "")
            .err()
            .map(|e| e.to_string())
            .unwrap_or_default();
        assert!(e.contains("does not exist"), "{e}");
        let e = check_output(
            "record",
            &dir.join("x.rrd"),
            "mcap",
            "a Rerun recording is --rerun x.rrd",
        )
        .err()
        .map(|e| e.to_string())
        .unwrap_or_default();
        assert!(
            e.contains("expected a .mcap file") && e.contains("--rerun"),
            "{e}"
        );
    }

    #[test]
    fn poses_take_an_optional_yaw_with_its_unit() {
        assert_eq!(parse_pose("start", "1,2").ok(), Some(([1.0, 2.0], None)));
        let (_, yaw) = parse_pose("start", "1,2,90deg").unwrap_or_default();
        assert!((yaw.unwrap_or(0.0) - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
        assert_eq!(
            parse_pose("start", "1,2,0.5rad").ok(),
            Some(([1.0, 2.0], Some(0.5)))
        );
        let err = parse_pose("start", "1,2,90")
            .err()
            .map(|e| e.to_string())
            .unwrap_or_default();
        assert_eq!(
            err,
            "--start `1,2,90`: give the yaw `90` with its unit, `90deg` or `90rad`"
        );
        let (_, yaw) = parse_pose("start", "1,2,90degrees").unwrap_or_default();
        assert!((yaw.unwrap_or(0.0) - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
        let (_, yaw) = parse_pose("start", "1,2,-45°").unwrap_or_default();
        assert!((yaw.unwrap_or(0.0) + std::f64::consts::FRAC_PI_4).abs() < 1e-12);
        let err = parse_pose("start", "1,2,90grad")
            .err()
            .map(|e| e.to_string())
            .unwrap_or_default();
        assert_eq!(
            err,
            "--start `1,2,90grad`: `grad` is not a unit of yaw; write `90deg` or `90rad`"
        );
        assert!(!err.contains("degreesdeg"));
        assert!(parse_pose("start", "1,2,3,4").is_err());
        assert!(parse_pose("start", "1,2,xdeg").is_err());
    }
}
