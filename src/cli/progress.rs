//! Progress: a bar with ETA on a terminal, plain periodic lines otherwise.

use std::io::IsTerminal;
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressStyle};
use sablier_framework::run::Progress;

/// Seconds between plain progress lines.
const LINE_INTERVAL: Duration = Duration::from_secs(10);

pub enum Display {
    Quiet,
    Bar(ProgressBar),
    Lines { started: Instant, last: Instant },
}

impl Display {
    pub fn new(quiet: bool, end_time: f64) -> Self {
        if quiet {
            return Display::Quiet;
        }
        if std::io::stderr().is_terminal() {
            let bar = ProgressBar::new(1000);
            bar.set_style(
                ProgressStyle::with_template(
                    "{bar:40} {percent:>3}% t = {msg} elapsed {elapsed} ETA {eta}",
                )
                .expect("valid template"),
            );
            bar.set_message(format!("0 / {end_time} s"));
            Display::Bar(bar)
        } else {
            let now = Instant::now();
            Display::Lines {
                started: now,
                last: now,
            }
        }
    }

    pub fn update(&mut self, p: Progress) {
        let fraction = (p.time / p.end_time).clamp(0.0, 1.0);
        match self {
            Display::Quiet => {}
            Display::Bar(bar) => {
                bar.set_position((fraction * 1000.0) as u64);
                bar.set_message(format!(
                    "{:.4} / {} s, {} steps",
                    p.time, p.end_time, p.steps
                ));
            }
            Display::Lines { started, last } => {
                if last.elapsed() >= LINE_INTERVAL || fraction >= 1.0 {
                    *last = Instant::now();
                    let elapsed = started.elapsed().as_secs_f64();
                    let eta = if fraction > 0.0 {
                        elapsed * (1.0 - fraction) / fraction
                    } else {
                        f64::NAN
                    };
                    eprintln!(
                        "t = {:.4} / {} s ({:.1} %), {} steps, elapsed {:.1} s, ETA {:.1} s",
                        p.time,
                        p.end_time,
                        100.0 * fraction,
                        p.steps,
                        elapsed,
                        eta
                    );
                }
            }
        }
    }

    pub fn finish(&self) {
        if let Display::Bar(bar) = self {
            bar.finish_and_clear();
        }
    }
}
