//! What one solve hands the next, for a checkpoint: the warm-start impulses, the
//! polish back-off and the Newton solve's round-off floor. A resumed run then solves its next step exactly as the
//! uninterrupted one (`tests/resume.rs`).

use sablier_framework::checkpoint::codec::{Decoder, Encoder};

use super::Nscd;
use crate::warm::WarmStart;

impl Nscd {
    pub(super) fn encode_state(&self) -> Vec<u8> {
        let mut e = Encoder::default();
        self.warm.encode(&mut e);
        e.u64(self.polish_wait as u64);
        e.u64(self.steps_to_polish as u64);
        e.bool(self.newton_first);
        e.u64(self.polished_solves);
        e.f64(self.newton.floor);
        e.bytes
    }

    pub(super) fn decode_state(&mut self, bytes: &[u8]) -> Result<(), String> {
        let mut d = Decoder::new(bytes);
        let warm = WarmStart::decode(&mut d)?;
        let counter = |x: u64| u32::try_from(x).map_err(|_| format!("polish back-off {x}"));
        let polish_wait = counter(d.u64()?)?;
        let steps_to_polish = counter(d.u64()?)?;
        let newton_first = d.bool()?;
        let polished_solves = d.u64()?;
        let floor = d.f64()?;
        if !(floor >= 0.0 && floor.is_finite()) {
            return Err(format!("Newton round-off floor {floor}"));
        }
        d.finish()?;
        self.warm = warm;
        self.polish_wait = polish_wait;
        self.steps_to_polish = steps_to_polish;
        self.newton_first = newton_first;
        self.polished_solves = polished_solves;
        self.newton.floor = floor;
        Ok(())
    }
}
