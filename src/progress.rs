//! Progress bars that appear only when the work takes more than a second.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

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
