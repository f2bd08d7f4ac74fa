//! `antnav-fuzz`: feeds every reader (or one) seeded inputs and reports, per reader, the inputs
//! tried, the failures (panic, over the time limit, over the memory bound) and the peak memory
//! one input took. Failing inputs are written to `--save DIR/<reader>/`; a reader that does not
//! return within `--hang-s` ends the run (exit 3) after saving the input in flight. Exit 1 when
//! any input failed. Run by `cargo xtask fuzz [--inputs N]`.

use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use antnav_fuzz::alloc::CountingAlloc;
use antnav_fuzz::{Failure, READERS, Reader, run_reader};
use anyhow::{Context, Result, bail};
use clap::Parser;

#[global_allocator]
static ALLOC: CountingAlloc = CountingAlloc::new();

/// Fuzz antnav's file readers.
#[derive(Debug, Parser)]
struct Args {
    /// Inputs per reader.
    #[arg(long, default_value_t = 100_000)]
    inputs: u64,
    /// Seed of every input stream.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Only these readers (comma-separated names); default all.
    #[arg(long, value_delimiter = ',')]
    reader: Vec<String>,
    /// An input slower than this fails, ms (the slowest of 10^6 inputs took 0.57 s on a
    /// loaded 2-core machine: a URDF).
    #[arg(long, default_value_t = 2000)]
    time_limit_ms: u64,
    /// A reader that has not returned after this ends the run, s.
    #[arg(long, default_value_t = 20)]
    hang_s: u64,
    /// Where failing inputs are written, as DIR/<reader>/<seed>-<index>.bin.
    #[arg(long, default_value = "target/fuzz-failures")]
    save: PathBuf,
    /// Only write input INDEX of each reader to the save folder, without running it (to keep
    /// an input that ended the run: a refused allocation or a hang names its index).
    #[arg(long)]
    dump: Option<u64>,
}

fn main() -> Result<ExitCode> {
    let args = Args::parse();
    if args.inputs == 0 {
        bail!("--inputs must be at least 1");
    }
    let readers: Vec<Reader> = if args.reader.is_empty() {
        READERS.to_vec()
    } else {
        args.reader
            .iter()
            .map(|n| {
                Reader::from_name(n).with_context(|| {
                    let names: Vec<&str> = READERS.iter().map(|r| r.name()).collect();
                    format!(
                        "--reader: unknown reader {n:?}; known: {}",
                        names.join(", ")
                    )
                })
            })
            .collect::<Result<_>>()?
    };
    if let Some(index) = args.dump {
        for reader in &readers {
            let corpus = reader.corpus()?;
            let bytes =
                antnav_fuzz::input(antnav_fuzz::reader_seed(args.seed, *reader), index, &corpus);
            let dir = args.save.join(reader.name());
            std::fs::create_dir_all(&dir).with_context(|| format!("creating {}", dir.display()))?;
            let path = dir.join(format!("{}-{index}.bin", args.seed));
            std::fs::write(&path, bytes).with_context(|| format!("writing {}", path.display()))?;
            println!("{}", path.display());
        }
        return Ok(ExitCode::SUCCESS);
    }
    // No single request above 2 GiB: a reader asking for that is refused (the process ends,
    // naming the input) instead of exhausting the machine.
    ALLOC.set_refuse_above(2 << 30);
    // Panics are caught and reported per input; the default hook would print each one.
    std::panic::set_hook(Box::new(|_| {}));

    let in_flight: Arc<Mutex<(String, Vec<u8>)>> = Arc::default();
    let heartbeat = Arc::new(AtomicU64::new(0));
    spawn_watchdog(
        Arc::clone(&in_flight),
        Arc::clone(&heartbeat),
        Duration::from_secs(args.hang_s),
        args.save.clone(),
    );

    println!(
        "{:<14} {:>9} {:>7} {:>6} {:>6} {:>12} {:>11} {:>9}",
        "reader", "inputs", "panics", "slow", "memory", "peak/input", "slowest", "time"
    );
    let mut failed = 0;
    for reader in readers {
        let corpus = reader
            .corpus()
            .with_context(|| format!("reading the corpus of {}", reader.name()))?;
        let report = run_reader(
            reader,
            &corpus,
            args.seed,
            args.inputs,
            &Watched(&ALLOC, &heartbeat, &in_flight, reader),
            Duration::from_millis(args.time_limit_ms),
        );
        let count = |f: fn(&Failure) -> bool| report.failures.iter().filter(|x| f(&x.1)).count();
        println!(
            "{:<14} {:>9} {:>7} {:>6} {:>6} {:>10.1}kB {:>9.1}ms {:>8.1}s",
            reader.name(),
            report.inputs,
            count(|f| matches!(f, Failure::Panic(_))),
            count(|f| matches!(f, Failure::Slow(_))),
            count(|f| matches!(f, Failure::Memory { .. })),
            report.peak_bytes as f64 / 1024.0,
            report.slowest.as_secs_f64() * 1e3,
            report.elapsed.as_secs_f64()
        );
        for (index, failure, bytes) in report.failures.iter().take(20) {
            let dir = args.save.join(reader.name());
            std::fs::create_dir_all(&dir).with_context(|| format!("creating {}", dir.display()))?;
            let path = dir.join(format!("{}-{index}.bin", args.seed));
            std::fs::write(&path, bytes).with_context(|| format!("writing {}", path.display()))?;
            println!("  #{index}: {failure:?} -> {}", path.display());
        }
        failed += report.failures.len();
    }
    Ok(if failed == 0 {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

/// The allocator's probe, plus the heartbeat and the input in flight for the watchdog.
struct Watched<'a>(
    &'a CountingAlloc,
    &'a AtomicU64,
    &'a Mutex<(String, Vec<u8>)>,
    Reader,
);

impl antnav_fuzz::MemoryProbe for Watched<'_> {
    fn reset_peak(&self) -> usize {
        self.0.reset_peak()
    }
    fn peak_bytes(&self) -> usize {
        self.0.peak_bytes()
    }
    fn set_in_flight(&self, index: usize) {
        self.0.set_in_flight(index);
        self.1.fetch_add(1, Ordering::Relaxed);
        if let Ok(mut g) = self.2.lock() {
            g.0 = format!("{}-{index}", self.3.name());
        }
    }
}

/// Ends the process (exit 3) when no new input has started for `limit`, naming the input that
/// hangs. The input's bytes are regenerated from its name with `--reader` and the index.
fn spawn_watchdog(
    in_flight: Arc<Mutex<(String, Vec<u8>)>>,
    heartbeat: Arc<AtomicU64>,
    limit: Duration,
    save: PathBuf,
) {
    std::thread::spawn(move || {
        let mut last = (heartbeat.load(Ordering::Relaxed), Instant::now());
        loop {
            std::thread::sleep(Duration::from_millis(200));
            let beat = heartbeat.load(Ordering::Relaxed);
            if beat != last.0 {
                last = (beat, Instant::now());
            } else if last.1.elapsed() > limit {
                let name = in_flight.lock().map(|g| g.0.clone()).unwrap_or_default();
                eprintln!(
                    "antnav-fuzz: input {name} has not returned after {} s (hang); \
                     failing inputs go to {}",
                    limit.as_secs(),
                    save.display()
                );
                std::process::exit(3);
            }
        }
    });
}
