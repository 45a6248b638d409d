//! The residual's progress over the sweeps of one solve: when it has stalled, for the
//! block solve of a wedged grain (`block.rs`), and when it has reached a plateau, for
//! the error that stops a run (`stuck.rs`).

/// A solve has stalled when its largest correction has not fallen below this fraction
/// of its lowest mark over the last `STALL_WINDOW` sweeps, or a quarter of its sweeps if
/// more: a bed of 4000 grains converging at its usual rate halves its residual every
/// 300 sweeps or so, 4000 sweeps into the solve.
const STALL_FACTOR: f64 = 0.5;
const STALL_WINDOW: u32 = 50;

/// A plateau: the lowest mark has not halved over the last `PLATEAU_WINDOW` sweeps, or
/// half the solve's sweeps if more. It does not end the solve: on the drums and the
/// resting pile it also fires on solves that converge later (the rule on all of them
/// killed 424 of the 2894 that converge on the drum at Fr 2).
const PLATEAU_WINDOW: u32 = 400;

pub struct Progress {
    sweeps: u32,
    mark: f64,
    mark_sweep: u32,
    /// The window: at least `window` sweeps, or the solve's sweeps over `share`.
    window: u32,
    share: u32,
}

impl Progress {
    /// The stall of `stalled` (for the block solve of a wedged grain).
    pub fn new() -> Self {
        Self::with_window(STALL_WINDOW, 4)
    }

    /// The plateau of `stalled`.
    pub fn plateau() -> Self {
        Self::with_window(PLATEAU_WINDOW, 2)
    }

    fn with_window(window: u32, share: u32) -> Self {
        Progress {
            sweeps: 0,
            mark: f64::INFINITY,
            mark_sweep: 0,
            window,
            share,
        }
    }

    /// Records a sweep's largest correction; true if the solve has stalled there,
    /// which then starts a new window.
    pub fn stalled(&mut self, largest: f64) -> bool {
        self.sweeps += 1;
        let sweep = self.sweeps;
        if largest < STALL_FACTOR * self.mark {
            (self.mark, self.mark_sweep) = (largest, sweep);
            return false;
        }
        if sweep - self.mark_sweep < (sweep / self.share).max(self.window) {
            return false;
        }
        (self.mark, self.mark_sweep) = (largest, sweep);
        true
    }
}
