//! Warm start: the impulses of the last accepted step, matched to the new contacts by
//! key. Persistent contacts carry forces, so impulses scale with dt.

use crate::contacts::ContactSet;

#[derive(Default)]
struct Impulses {
    /// (key, normal impulse, tangential impulse), sorted by key.
    by_key: Vec<(u64, f64, f64)>,
    dt: f64,
}

#[derive(Default)]
pub struct WarmStart {
    /// The impulses the next solve starts from.
    start: Impulses,
    /// The latest solve's, accepted when the next solve starts unless rejected.
    pending: Impulses,
    pending_valid: bool,
}

impl WarmStart {
    pub fn store(&mut self, set: &ContactSet, dt: f64) {
        let p = &mut self.pending;
        p.by_key.clear();
        p.by_key.extend(
            set.key
                .iter()
                .zip(&set.contacts)
                .map(|(&key, c)| (key, c.normal_impulse, c.tangent_impulse)),
        );
        p.by_key.sort_unstable_by_key(|entry| entry.0);
        p.dt = dt;
        self.pending_valid = true;
    }

    /// The latest solve belongs to a rejected step: its retry starts again from the
    /// last accepted step's impulses. (Starting the retry from the rejected attempt's
    /// impulses was 7 % faster on the 2d_mill drum, but a stalled attempt then handed
    /// its stall to every retry: a drum at Fr = 0.01 stopped unconverged.)
    pub fn reject(&mut self) {
        self.pending_valid = false;
    }

    pub fn load(&mut self, set: &mut ContactSet, dt: f64) {
        if self.pending_valid {
            std::mem::swap(&mut self.start, &mut self.pending);
            self.pending_valid = false;
        }
        let old = &self.start;
        if old.by_key.is_empty() || old.dt <= 0.0 {
            return;
        }
        let scale = dt / old.dt;
        for (contact, &key) in set.contacts.iter_mut().zip(&set.key) {
            if let Ok(a) = old.by_key.binary_search_by_key(&key, |entry| entry.0) {
                contact.normal_impulse = scale * old.by_key[a].1;
                contact.tangent_impulse = scale * old.by_key[a].2;
            }
        }
    }
}
