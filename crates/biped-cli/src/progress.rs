//! How the program shows a run's progress ([`biped_lab::Progress`]): a bar on stderr for
//! studies and sweeps (hidden when stderr is not a terminal), notes as `note: …` lines.

use biped_lab::Progress;

/// A progress bar of a run's walks or points, with its notes printed above it.
pub(crate) struct Bar(indicatif::ProgressBar);

impl Bar {
    /// A bar of `len` `unit`s.
    pub(crate) fn new(len: u64, unit: &str) -> Self {
        let bar = indicatif::ProgressBar::new(len);
        if !std::io::IsTerminal::is_terminal(&std::io::stderr()) {
            bar.set_draw_target(indicatif::ProgressDrawTarget::hidden());
        }
        bar.set_style(
            indicatif::ProgressStyle::with_template(&format!(
                "{{bar:40}} {{pos}}/{{len}} {unit}, {{elapsed}} elapsed, ~{{eta}} left"
            ))
            .expect("valid template"),
        );
        Bar(bar)
    }

    /// Remove the bar.
    pub(crate) fn finish(&self) {
        self.0.finish_and_clear();
    }
}

impl Progress for Bar {
    fn note(&self, message: &str) {
        self.0.suspend(|| eprintln!("note: {message}"));
    }

    fn advance(&self) {
        self.0.inc(1);
    }
}

/// Notes only (`biped merge`).
pub(crate) struct Notes;

impl Progress for Notes {
    fn note(&self, message: &str) {
        eprintln!("note: {message}");
    }
}

/// Each note as a line of its own (`biped gait design`: a line per gait designed).
pub(crate) struct Lines;

impl Progress for Lines {
    fn note(&self, message: &str) {
        eprintln!("{message}");
    }
}
