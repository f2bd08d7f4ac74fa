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

/// Parses a yaw with its unit: `90deg` or `1.5708rad` (a bare number is refused, since 90 rad
/// and 90° are both plausible).
pub fn parse_yaw(flag: &str, text: &str, yaw: &str) -> Result<f64> {
    let yaw = yaw.trim();
    let (number, degrees) = if let Some(n) = yaw.strip_suffix("deg") {
        (n, true)
    } else if let Some(n) = yaw.strip_suffix("rad") {
        (n, false)
    } else {
        bail!("--{flag} `{text}`: give the yaw `{yaw}` with its unit, `{yaw}deg` or `{yaw}rad`");
    };
    let value = number
        .trim()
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
        assert!(parse_pose("start", "1,2,3,4").is_err());
        assert!(parse_pose("start", "1,2,xdeg").is_err());
    }
}
