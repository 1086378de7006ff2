//! Progress of long commands on standard error: a bar on a terminal, plain lines in a log.
//!
//! - On a terminal (and without `--quiet`): an `indicatif` bar, redrawn in place.
//! - Not on a terminal (a Slurm log, a pipe, `nohup`): one plain line every
//!   `POLYORACLE_PROGRESS_SECONDS` seconds of wall time (default 60; 0 turns the lines off), e.g.
//!   `progress: oedometer load f0-500: step 12000/126331 (9.5 %), t = 0.0633 s, 11.2 steps/s,
//!   ETA 2 h 50 min, 18 min elapsed`, and a last line when the work ends.
//! - With `--quiet`: nothing.
//!
//! The rate, and the ETA shown on both, follow the recent cost per unit: an exponentially
//! weighted mean of the rate with a time constant of [`RATE_WINDOW`], so that a run whose steps
//! slow down (contacts multiplying, crushed pieces with long coordinates) is not promised the
//! speed of its first minutes. Progress output never changes any result file.

use indicatif::{ProgressBar, ProgressStyle};
use std::io::{IsTerminal, Write};
use std::sync::Mutex;
use std::time::{Duration, Instant};

/// The time constant of the rate's moving mean.
pub const RATE_WINDOW: Duration = Duration::from_secs(30);

/// Default interval of the plain progress lines.
pub const DEFAULT_LOG_INTERVAL: Duration = Duration::from_secs(60);

/// A progress display (module documentation).
pub struct Progress {
    bar: ProgressBar,
    state: Mutex<State>,
}

struct State {
    /// What is counted ("step", "grains", "pairs").
    unit: String,
    /// Plain lines every this often; `None` on a terminal, with `--quiet`, or when turned off.
    log_every: Option<Duration>,
    prefix: String,
    message: String,
    len: u64,
    pos: u64,
    started: Instant,
    last_logged: Instant,
    /// Where the current stage (prefix) started: when, at which position.
    stage_start: (Instant, u64),
    /// The last rate sample: when, at which position.
    sampled: (Instant, u64),
    /// Units per second (moving mean), once measured.
    rate: Option<f64>,
    /// The stage changed: the next position starts its rate.
    restart: bool,
}

/// The log interval from `POLYORACLE_PROGRESS_SECONDS` (seconds, a non-negative number; 0 turns
/// the lines off), or the default.
fn log_interval() -> Option<Duration> {
    match std::env::var("POLYORACLE_PROGRESS_SECONDS") {
        Ok(v) => match v.trim().parse::<f64>() {
            Ok(0.0) => None,
            Ok(s) if s.is_finite() && s > 0.0 => Some(Duration::from_secs_f64(s.min(1e9))),
            _ => Some(DEFAULT_LOG_INTERVAL),
        },
        Err(_) => Some(DEFAULT_LOG_INTERVAL),
    }
}

/// A duration for people: "45 s", "12 min", "2 h 50 min".
pub fn human(seconds: f64) -> String {
    if !seconds.is_finite() {
        return "?".into();
    }
    let s = seconds.max(0.0).round() as u64;
    if s < 90 {
        format!("{s} s")
    } else if s < 5400 {
        format!("{} min", (s + 30) / 60)
    } else {
        let m = (s + 30) / 60;
        format!("{} h {} min", m / 60, m % 60)
    }
}

impl Progress {
    /// A display of `len` units named `unit`; `template` is the terminal bar's (indicatif keys;
    /// `{msg}` receives the message, then the rate and the ETA).
    pub fn new(len: u64, unit: &str, quiet: bool, template: &str) -> Result<Progress, String> {
        let terminal = std::io::stderr().is_terminal();
        let bar = if quiet || !terminal {
            ProgressBar::hidden()
        } else {
            ProgressBar::new(len)
        };
        bar.set_style(
            ProgressStyle::with_template(template)
                .map_err(|e| e.to_string())?
                .progress_chars("=> "),
        );
        let now = Instant::now();
        Ok(Progress {
            bar,
            state: Mutex::new(State {
                unit: unit.to_string(),
                log_every: if quiet || terminal {
                    None
                } else {
                    log_interval()
                },
                prefix: String::new(),
                message: String::new(),
                len,
                pos: 0,
                started: now,
                last_logged: now,
                stage_start: (now, 0),
                sampled: (now, 0),
                rate: None,
                restart: false,
            }),
        })
    }

    /// Applies `f`; `position` when it set the position (which starts a new stage's rate), `log`
    /// when a progress line may follow.
    fn update(&self, position: bool, log: bool, f: impl FnOnce(&mut State)) {
        let mut s = self.state.lock().unwrap_or_else(|e| e.into_inner());
        f(&mut s);
        let now = Instant::now();
        if s.restart && position {
            // The first position of a new stage.
            s.restart = false;
            s.stage_start = (now, s.pos);
            s.sampled = (now, s.pos);
        }
        let dt = now.duration_since(s.sampled.0).as_secs_f64();
        if dt >= 1.0 {
            // The mean since the stage started for its first RATE_WINDOW, then a moving mean.
            let since = now.duration_since(s.stage_start.0).as_secs_f64();
            s.rate = Some(if since <= RATE_WINDOW.as_secs_f64() {
                s.pos.saturating_sub(s.stage_start.1) as f64 / since
            } else {
                let inst = s.pos.saturating_sub(s.sampled.1) as f64 / dt;
                let a = 1.0 - (-dt / RATE_WINDOW.as_secs_f64()).exp();
                let r = s.rate.unwrap_or(inst);
                r + a * (inst - r)
            });
            s.sampled = (now, s.pos);
        }
        self.bar.set_length(s.len.max(1));
        self.bar.set_position(s.pos);
        self.bar.set_prefix(s.prefix.clone());
        self.bar.set_message(s.tail());
        if let Some(every) = s.log_every
            && log
            && now.duration_since(s.last_logged) >= every
        {
            s.last_logged = now;
            let line = s.line();
            let _ = writeln!(std::io::stderr(), "{line}");
        }
    }

    /// Sets the position.
    pub fn set_position(&self, pos: u64) {
        self.update(true, true, |s| s.pos = pos);
    }

    /// Advances the position.
    pub fn inc(&self, n: u64) {
        self.update(true, true, |s| s.pos += n);
    }

    /// Sets the total.
    pub fn set_length(&self, len: u64) {
        self.update(false, false, |s| s.len = len);
    }

    /// Sets the message (shown after the count).
    pub fn set_message(&self, message: String) {
        self.update(false, false, |s| s.message = message);
    }

    /// Sets the prefix (the stage), restarting the rate when it changes (counted from the next
    /// position set).
    pub fn set_prefix(&self, prefix: String) {
        self.update(false, false, |s| {
            if s.prefix != prefix {
                s.prefix = prefix;
                s.rate = None;
                s.restart = true;
            }
        });
    }

    /// Clears the bar; in a log, writes a last line.
    pub fn finish_and_clear(&self) {
        self.bar.finish_and_clear();
        let s = self.state.lock().unwrap_or_else(|e| e.into_inner());
        if s.log_every.is_some() {
            let _ = writeln!(
                std::io::stderr(),
                "progress: {}done, {} {}/{} in {}",
                if s.prefix.is_empty() {
                    String::new()
                } else {
                    format!("{}: ", s.prefix)
                },
                s.unit,
                s.pos,
                s.len,
                human(s.started.elapsed().as_secs_f64())
            );
        }
    }
}

impl State {
    /// The message, the rate and the ETA.
    fn tail(&self) -> String {
        let mut parts = Vec::new();
        if !self.message.is_empty() {
            parts.push(self.message.clone());
        }
        if let Some(r) = self.rate {
            parts.push(format!("{r:.3} {}/s", self.unit));
            if r > 0.0 && self.len > self.pos {
                parts.push(format!("ETA {}", human((self.len - self.pos) as f64 / r)));
            }
        }
        parts.join(", ")
    }

    fn line(&self) -> String {
        let pct = if self.len > 0 {
            format!(" ({:.1} %)", 100.0 * self.pos as f64 / self.len as f64)
        } else {
            String::new()
        };
        let prefix = if self.prefix.is_empty() {
            String::new()
        } else {
            format!("{}: ", self.prefix)
        };
        let tail = self.tail();
        format!(
            "progress: {prefix}{} {}/{}{pct}{}{tail}, {} elapsed",
            self.unit,
            self.pos,
            self.len,
            if tail.is_empty() { "" } else { ", " },
            human(self.started.elapsed().as_secs_f64())
        )
    }
}

#[cfg(test)]
mod tests {
    use super::human;

    #[test]
    fn durations_read_as_people_say_them() {
        assert_eq!(human(0.4), "0 s");
        assert_eq!(human(45.0), "45 s");
        assert_eq!(human(600.0), "10 min");
        assert_eq!(human(10_200.0), "2 h 50 min");
        assert_eq!(human(f64::INFINITY), "?");
    }
}
