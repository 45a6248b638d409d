//! The residual's progress over the sweeps of one solve: when it has stalled, for the
//! block solve of `block.rs`.

/// A solve has stalled when its largest correction has not fallen below this fraction
/// of its lowest mark over the last `STALL_WINDOW` sweeps, or a quarter of its sweeps if
/// more: a bed of 4000 grains converging at its usual rate halves its residual every
/// 300 sweeps or so, 4000 sweeps into the solve.
const STALL_FACTOR: f64 = 0.5;
const STALL_WINDOW: u32 = 50;

pub struct Progress {
    sweeps: u32,
    mark: f64,
    mark_sweep: u32,
}

impl Progress {
    pub fn new() -> Self {
        Progress {
            sweeps: 0,
            mark: f64::INFINITY,
            mark_sweep: 0,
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
        if sweep - self.mark_sweep < (sweep / 4).max(STALL_WINDOW) {
            return false;
        }
        (self.mark, self.mark_sweep) = (largest, sweep);
        true
    }
}
