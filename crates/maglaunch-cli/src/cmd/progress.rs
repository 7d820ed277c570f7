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

    /// The ticker ticks while the work runs and is gone as soon as it ends, not a period
    /// later (the period here is far longer than the work).
    #[test]
    fn regress_the_ticker_ticks_during_the_work_and_stops_with_it() {
        let ticks = AtomicU32::new(0);
        let fast = with_ticks(
            Duration::from_millis(5),
            || _ = ticks.fetch_add(1, Ordering::Relaxed),
            || {
                std::thread::sleep(Duration::from_millis(60));
                7
            },
        );
        assert_eq!(fast, 7);
        assert!(
            ticks.load(Ordering::Relaxed) >= 3,
            "{} ticks in 60 ms at 5 ms",
            ticks.load(Ordering::Relaxed)
        );
        let started = Instant::now();
        with_ticks(Duration::from_secs(30), || {}, || ());
        assert!(started.elapsed() < Duration::from_secs(5), "waited {:?} for the ticker", started.elapsed());
    }
}
