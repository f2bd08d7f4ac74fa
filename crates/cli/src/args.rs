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
