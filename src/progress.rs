//! Long work made visible, and stopped cleanly on an interrupt.
//!
//! * [`DelayedProgress`]: a bar that appears only when the work takes more than a second.
//! * [`Progress`]: what `simulate` and `sweep` report — a bar on a terminal, lines on stderr
//!   (`pfaff: progress: …`) with `--progress` when stderr is not a terminal, else nothing.
//! * The interrupt flag: [`install_interrupt_handler`] (the CLI's `simulate`, `sweep` and
//!   `paper`) turns the first SIGINT or SIGTERM into a flag that the run loop reads every few
//!   hundred steps ([`run_tick`]), so a run stops between steps and nothing half-done is
//!   written; a second signal ends the process at once.

use std::cell::RefCell;
use std::io::IsTerminal;
use std::sync::Arc;
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// A progress bar of `len` steps that stays hidden unless the work is still running after 1 s.
#[derive(Debug)]
pub struct DelayedProgress {
    bar: ProgressBar,
    done: Arc<AtomicBool>,
}

impl DelayedProgress {
    /// A bar labelled `message`.
    pub fn new(len: u64, message: &str) -> Self {
        let bar = ProgressBar::with_draw_target(Some(len), ProgressDrawTarget::hidden());
        if let Ok(style) =
            ProgressStyle::with_template("{msg} [{bar:40}] {pos}/{len} ({elapsed}, eta {eta})")
        {
            bar.set_style(style.progress_chars("=> "));
        }
        bar.set_message(message.to_string());
        let done = Arc::new(AtomicBool::new(false));
        let (b, d) = (bar.clone(), done.clone());
        std::thread::spawn(move || {
            std::thread::sleep(Duration::from_secs(1));
            if !d.load(Ordering::SeqCst) {
                b.set_draw_target(ProgressDrawTarget::stderr());
            }
        });
        Self { bar, done }
    }

    /// The bar, to tick from worker threads.
    pub fn bar(&self) -> &ProgressBar {
        &self.bar
    }

    /// Ends the bar.
    pub fn finish(self) {
        self.done.store(true, Ordering::SeqCst);
        self.bar.finish_and_clear();
    }
}

/// How a long piece of work reports its progress.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ProgressMode {
    /// Nothing.
    #[default]
    Off,
    /// A bar on stderr when stderr is a terminal, nothing otherwise.
    Terminal,
    /// A bar on a terminal, otherwise one line on stderr every two seconds and one at the end
    /// (`pfaff: progress: …`, the CLI's `--progress`).
    Lines,
}

impl From<bool> for ProgressMode {
    /// `true`: [`ProgressMode::Terminal`], `false`: [`ProgressMode::Off`].
    fn from(on: bool) -> Self {
        if on { Self::Terminal } else { Self::Off }
    }
}

/// How often [`Progress`] prints a line in [`ProgressMode::Lines`].
pub const LINE_INTERVAL: Duration = Duration::from_secs(2);

#[derive(Debug)]
enum Sink {
    Hidden,
    Bar(DelayedProgress),
    Lines(Mutex<Instant>),
}

/// A counter of `total` units of work, shown as [`ProgressMode`] says. Safe to advance from
/// many threads.
#[derive(Debug)]
pub struct Progress {
    label: String,
    unit: &'static str,
    total: u64,
    scale: f64,
    pos: AtomicU64,
    start: Instant,
    sink: Sink,
}

impl Progress {
    /// Progress over `total` units named `unit` ("seeds"), labelled `label`.
    pub fn new(label: &str, total: u64, unit: &'static str, mode: ProgressMode) -> Self {
        Self::scaled(label, total, unit, 1.0, mode)
    }

    /// Progress over `total` steps, each `scale` units (a run's controller periods, reported
    /// in simulated seconds).
    pub fn scaled(
        label: &str,
        total: u64,
        unit: &'static str,
        scale: f64,
        mode: ProgressMode,
    ) -> Self {
        let terminal = std::io::stderr().is_terminal();
        let sink = match mode {
            ProgressMode::Off => Sink::Hidden,
            ProgressMode::Terminal | ProgressMode::Lines if terminal => {
                Sink::Bar(DelayedProgress::new(total, label))
            }
            ProgressMode::Terminal => Sink::Hidden,
            ProgressMode::Lines => Sink::Lines(Mutex::new(Instant::now())),
        };
        Self {
            label: label.to_string(),
            unit,
            total,
            scale,
            pos: AtomicU64::new(0),
            start: Instant::now(),
            sink,
        }
    }

    /// The line [`ProgressMode::Lines`] prints at position `pos`.
    fn line(&self, pos: u64) -> String {
        let elapsed = self.start.elapsed().as_secs_f64();
        let frac = if self.total == 0 {
            1.0
        } else {
            pos as f64 / self.total as f64
        };
        let left = if pos > 0 && pos < self.total {
            format!(", about {:.0} s left", elapsed * (1.0 - frac) / frac)
        } else {
            String::new()
        };
        let (p, t) = (pos as f64 * self.scale, self.total as f64 * self.scale);
        format!(
            "pfaff: progress: {}: {} / {} {} ({:.0} %), {elapsed:.1} s elapsed{left}",
            self.label,
            fmt_amount(p),
            fmt_amount(t),
            self.unit,
            100.0 * frac
        )
    }

    /// Moves to `pos` (of `total`).
    pub fn set(&self, pos: u64) {
        self.pos.store(pos, Ordering::Relaxed);
        self.show(pos);
    }

    /// Advances by `n`.
    pub fn inc(&self, n: u64) {
        let pos = self.pos.fetch_add(n, Ordering::Relaxed) + n;
        self.show(pos);
    }

    fn show(&self, pos: u64) {
        match &self.sink {
            Sink::Hidden => {}
            Sink::Bar(b) => b.bar().set_position(pos),
            Sink::Lines(last) => {
                let Ok(mut last) = last.lock() else { return };
                if last.elapsed() >= LINE_INTERVAL && pos < self.total {
                    *last = Instant::now();
                    eprintln!("{}", self.line(pos));
                }
            }
        }
    }

    /// Ends the report (the last line says how far the work got).
    pub fn finish(self) {
        if matches!(self.sink, Sink::Lines(_)) {
            eprintln!("{}", self.line(self.pos.load(Ordering::Relaxed)));
        }
        if let Sink::Bar(b) = self.sink {
            b.finish();
        }
    }
}

fn fmt_amount(v: f64) -> String {
    if v.fract() == 0.0 && v.abs() < 1e15 {
        format!("{v:.0}")
    } else {
        format!("{v:.1}")
    }
}

static INTERRUPTED: AtomicBool = AtomicBool::new(false);

/// Whether an interrupt (SIGINT, SIGTERM) arrived since [`install_interrupt_handler`].
pub fn interrupted() -> bool {
    INTERRUPTED.load(Ordering::SeqCst)
}

/// Makes the first SIGINT or SIGTERM set the flag of [`interrupted`] instead of ending the
/// process (a second one ends it at once, exit code 130). Runs stop at their next
/// [`run_tick`]; the command then writes nothing and says so. Unix only; elsewhere a no-op.
pub fn install_interrupt_handler() {
    #[cfg(unix)]
    {
        extern "C" fn on_signal(_: libc::c_int) {
            if INTERRUPTED.swap(true, Ordering::SeqCst) {
                // SAFETY: `_exit` is async-signal-safe.
                unsafe { libc::_exit(130) };
            }
            const NOTE: &[u8] = b"pfaff: interrupted: stopping; nothing half-written is kept \
                (interrupt again to quit at once)\n";
            // SAFETY: `write` is async-signal-safe; the buffer is valid for its length.
            let _ = unsafe { libc::write(2, NOTE.as_ptr().cast(), NOTE.len()) };
        }
        let handler = on_signal as extern "C" fn(libc::c_int) as libc::sighandler_t;
        // SAFETY: the handler only touches an atomic and calls `_exit`, both
        // async-signal-safe; `signal` is called with valid signal numbers.
        unsafe {
            libc::signal(libc::SIGINT, handler);
            libc::signal(libc::SIGTERM, handler);
        }
    }
}

type RunReport = Box<dyn FnMut(f64)>;

thread_local! {
    static RUN_REPORT: RefCell<Option<RunReport>> = const { RefCell::new(None) };
}

/// Runs `f` with `report(t)` called from the run loop of this thread (every few hundred
/// controller periods, with the simulated time `t`).
pub fn with_run_report<R>(report: impl FnMut(f64) + 'static, f: impl FnOnce() -> R) -> R {
    let old = RUN_REPORT.with(|r| r.replace(Some(Box::new(report))));
    let out = f();
    RUN_REPORT.with(|r| *r.borrow_mut() = old);
    out
}

/// Called by the run loop at simulated time `t`: reports progress (see [`with_run_report`])
/// and returns `true` when the run must stop because of an interrupt.
pub fn run_tick(t: f64) -> bool {
    RUN_REPORT.with(|r| {
        if let Ok(mut r) = r.try_borrow_mut()
            && let Some(report) = r.as_mut()
        {
            report(t);
        }
    });
    interrupted()
}
