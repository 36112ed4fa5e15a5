//! The Zeno guard: an indicator chattering about zero cannot stall the integration.

use super::*;

/// Counts events in short windows of simulated time (see the module documentation).
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub(super) struct ZenoGuard {
    pub(super) window_start: f64,
    pub(super) count: u32,
    pub(super) suspend: bool,
    pub(super) triggered: u64,
}

impl ZenoGuard {
    pub(super) fn record(&mut self, t: f64) {
        if t - self.window_start > ZENO_WINDOW {
            self.window_start = t;
            self.count = 1;
            return;
        }
        self.count += 1;
        if self.count > ZENO_EVENTS {
            self.suspend = true;
            self.triggered += 1;
            self.count = 0;
            self.window_start = t;
        }
    }

    /// Whether this step skips state-event detection (true once per trigger).
    pub(super) fn suspended(&mut self) -> bool {
        std::mem::take(&mut self.suspend)
    }
}
