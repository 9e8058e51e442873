//! How long a long run takes: [`evaluate`] times the first candidates on one thread and prints
//! the count and an estimate on standard error (one line, `explore: N candidates, about T ...`);
//! when the run will take more than [`LONG_RUN_SECONDS`] (or always with `--progress`) it then
//! evaluates the rest in slices and shows the progress: an `indicatif` bar when standard error
//! is a terminal, else a line at each quarter.

use super::{Failure, Io};
use crate::explore::{Candidate, Explorer};
use std::ops::Range;
use std::time::{Duration, Instant};

/// A run estimated to take longer than this says how long, seconds.
pub const LONG_RUN_SECONDS: f64 = 3.0;

/// How long the first candidates are timed for the estimate (they are part of the run).
const SAMPLE: Duration = Duration::from_millis(50);

/// Slices of a reported run (the bar moves at most this many times).
const SLICES: u64 = 100;

/// Seconds in words: "0.4 s", "3 min 20 s", "5.2 h", "41 days".
pub fn duration(seconds: f64) -> String {
    let s = seconds.max(0.0);
    if s < 10.0 {
        format!("{s:.1} s")
    } else if s < 120.0 {
        format!("{s:.0} s")
    } else if s < 3600.0 {
        format!("{} min {} s", (s / 60.0).floor(), (s % 60.0).floor())
    } else if s < 2.0 * 86_400.0 {
        format!("{:.1} h", s / 3600.0)
    } else if s < 1e3 * 365.25 * 86_400.0 {
        format!("{:.0} days", s / 86_400.0)
    } else {
        format!("{:.1e} years", s / (365.25 * 86_400.0))
    }
}

/// The candidates of `range`, in order, as `explorer.evaluate_range` would give them: the
/// first ones on this thread (timed), the rest on `pool`'s threads.
pub fn evaluate(
    explorer: &Explorer,
    range: Range<u64>,
    pool: &rayon::ThreadPool,
    always: bool,
    io: &mut Io<'_>,
) -> Result<Vec<Candidate>, Failure> {
    let total = range.end - range.start;
    let t0 = Instant::now();
    let mut all = Vec::new();
    let (mut at, mut chunk) = (range.start, 8u64);
    while at < range.end && t0.elapsed() < SAMPLE {
        let end = range.end.min(at + chunk);
        all.extend(explorer.evaluate_range(at..end));
        at = end;
        chunk *= 2;
    }
    let sampled = at - range.start;
    let threads = pool.current_num_threads().max(1);
    let per = t0.elapsed().as_secs_f64() / sampled.max(1) as f64;
    let estimate = per * (range.end - at) as f64 / threads as f64;
    writeln!(
        io.stderr,
        "explore: {total} candidates, about {} on {threads} thread{} (timed on the first \
         {sampled})",
        duration(estimate + t0.elapsed().as_secs_f64()),
        if threads == 1 { "" } else { "s" }
    )
    .map_err(Failure::Output)?;
    if !(always || estimate > LONG_RUN_SECONDS) {
        all.extend(pool.install(|| explorer.evaluate_range_parallel(at..range.end)));
        return Ok(all);
    }
    let mut shown = Shown::new(total, sampled, io.stderr_is_terminal);
    let step = (range.end - at).div_ceil(SLICES).max(1);
    while at < range.end {
        let end = range.end.min(at + step);
        all.extend(pool.install(|| explorer.evaluate_range_parallel(at..end)));
        at = end;
        shown.update(at - range.start, t0.elapsed(), io)?;
    }
    shown.finish(t0.elapsed(), io).map_err(Failure::Output)?;
    Ok(all)
}

/// The progress shown so far.
struct Shown {
    total: u64,
    bar: Option<indicatif::ProgressBar>,
    /// The next quarter (1 to 3) a plain line is written at.
    quarter: u64,
}

impl Shown {
    fn new(total: u64, done: u64, terminal: bool) -> Shown {
        let bar = terminal.then(|| {
            let bar = indicatif::ProgressBar::with_draw_target(
                Some(total),
                indicatif::ProgressDrawTarget::stderr(),
            );
            if let Ok(style) = indicatif::ProgressStyle::with_template(
                "explore: {wide_bar} {pos}/{len} candidates, {eta} left",
            ) {
                bar.set_style(style);
            }
            bar.set_position(done);
            bar
        });
        Shown {
            total,
            bar,
            quarter: 1,
        }
    }

    fn update(&mut self, done: u64, elapsed: Duration, io: &mut Io<'_>) -> Result<(), Failure> {
        if let Some(bar) = &self.bar {
            bar.set_position(done);
            return Ok(());
        }
        let mut line = None;
        while self.quarter < 4 && done * 4 >= self.quarter * self.total && done < self.total {
            let t = elapsed.as_secs_f64();
            let left = t * (self.total - done) as f64 / done.max(1) as f64;
            line = Some(format!(
                "explore: {}% ({done} of {}), {} so far, about {} left",
                25 * self.quarter,
                self.total,
                duration(t),
                duration(left)
            ));
            self.quarter += 1;
        }
        match line {
            Some(l) => writeln!(io.stderr, "{l}").map_err(Failure::Output),
            None => Ok(()),
        }
    }

    fn finish(self, elapsed: Duration, io: &mut Io<'_>) -> std::io::Result<()> {
        if let Some(bar) = self.bar {
            bar.finish_and_clear();
        }
        writeln!(
            io.stderr,
            "explore: {} candidates in {}",
            self.total,
            duration(elapsed.as_secs_f64())
        )
    }
}

#[cfg(test)]
mod tests {
    use super::duration;

    #[test]
    fn durations_in_words() {
        assert_eq!(duration(0.42), "0.4 s");
        assert_eq!(duration(42.0), "42 s");
        assert_eq!(duration(200.0), "3 min 20 s");
        assert_eq!(duration(5.0 * 3600.0), "5.0 h");
        assert_eq!(duration(41.0 * 86_400.0), "41 days");
    }
}
