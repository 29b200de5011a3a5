//! The command line's progress bar (indicatif, on stderr with a time estimate): what the headless
//! layers report through their progress traits ([`crate::ensemble::Progress`] for ensembles,
//! [`crate::protocol::TrainProgress`] for training) is drawn here. Hidden when asked, and by indicatif
//! itself when stderr is not a terminal.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// A progress bar with a label.
#[derive(Debug, Clone)]
pub(super) struct Bar(ProgressBar);

impl Bar {
    /// A bar labelled `label`; drawn only when `show` is true.
    pub(super) fn new(label: &str, show: bool) -> Bar {
        let target = if show {
            ProgressDrawTarget::stderr()
        } else {
            ProgressDrawTarget::hidden()
        };
        let pb = ProgressBar::with_draw_target(Some(0), target);
        if let Ok(style) = ProgressStyle::with_template(
            "{msg} [{elapsed_precise}] {wide_bar} {pos}/{len} (ETA {eta_precise})",
        ) {
            pb.set_style(style);
        }
        pb.set_message(label.to_string());
        Bar(pb)
    }
}

impl crate::ensemble::Progress for Bar {
    fn start(&self, total: u64, done: u64) {
        self.0.reset();
        self.0.set_length(total);
        self.0.set_position(done);
    }

    fn finished_one(&self) {
        self.0.inc(1);
    }

    fn end(&self) {
        self.0.finish_and_clear();
    }
}

impl crate::protocol::TrainProgress for Bar {
    fn cycles(&mut self, cycles: usize, budget: usize) {
        self.0.set_length(budget as u64);
        self.0.set_position(cycles as u64);
    }
}
