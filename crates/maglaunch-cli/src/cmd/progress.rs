//! Progress on stderr: a bar for multi-step commands (silent when stderr is not a
//! terminal), and a ticker that reports on long work from a thread of its own.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::sync::mpsc::{channel, RecvTimeoutError};
use std::time::Duration;

pub fn bar(steps: u64, what: &str) -> ProgressBar {
    let target = if std::io::stderr().is_terminal() {
        ProgressDrawTarget::stderr()
    } else {
        ProgressDrawTarget::hidden()
    };
    let bar = ProgressBar::with_draw_target(Some(steps), target);
    if let Ok(style) = ProgressStyle::with_template("{prefix} [{bar:30}] {pos}/{len} {msg}") {
        bar.set_style(style.progress_chars("=> "));
    }
    bar.set_prefix(what.to_owned());
    bar
}

/// Runs `work` on this thread while another calls `tick` every `period`, and returns as soon
/// as `work` does: the ticker waits on a channel, not in a sleep, so it stops at once (a
/// 50 ms sleep made every `maglaunch run` wait for the ticker's next wake-up, a third of a
/// default takeoff's wall time).
pub fn with_ticks<T>(period: Duration, mut tick: impl FnMut() + Send, work: impl FnOnce() -> T) -> T {
    let (stop, stopped) = channel::<()>();
    std::thread::scope(|s| {
        s.spawn(move || {
            while let Err(RecvTimeoutError::Timeout) = stopped.recv_timeout(period) {
                tick();
            }
        });
        let out = work();
        drop(stop);
        out
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::{AtomicU32, Ordering};
    use std::time::Instant;

    /// The ticker ticks while the work runs (the work waits for three ticks) and is gone as
    /// soon as the work ends, not a period later (a 30 s period: a ticker that slept would
    /// hold the caller for 30 s).
    #[test]
    fn regress_the_ticker_ticks_during_the_work_and_stops_with_it() {
        let ticks = AtomicU32::new(0);
        let seen = with_ticks(
            Duration::from_millis(5),
            || _ = ticks.fetch_add(1, Ordering::Relaxed),
            || {
                let waiting = Instant::now();
                while ticks.load(Ordering::Relaxed) < 3 && waiting.elapsed() < Duration::from_secs(20) {
                    std::thread::sleep(Duration::from_millis(1));
                }
                ticks.load(Ordering::Relaxed)
            },
        );
        assert!(seen >= 3, "{seen} ticks in 20 s at a 5 ms period");
        let started = Instant::now();
        with_ticks(Duration::from_secs(30), || {}, || ());
        assert!(started.elapsed() < Duration::from_secs(10), "waited {:?} for the ticker", started.elapsed());
    }
}
