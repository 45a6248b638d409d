//! Warm start: the impulses of the last accepted step, matched to the new contacts by
//! key. Persistent contacts carry forces, so impulses scale with dt.

use crate::contacts::ContactSet;

#[derive(Default)]
pub struct WarmStart {
    /// Keys, normal and tangential impulses of the last accepted solve, sorted by key.
    accepted: (Vec<u64>, Vec<f64>, Vec<f64>, f64),
    /// Those of the latest solve, accepted when the next solve starts.
    pending: (Vec<u64>, Vec<f64>, Vec<f64>, f64),
    pending_valid: bool,
}

impl WarmStart {
    /// Records the latest solve's impulses (sorted by key, as the contact set is).
    pub fn store(&mut self, contacts: &ContactSet, dt: f64) {
        let p = &mut self.pending;
        p.0.clone_from(&contacts.key);
        p.1.clone_from(&contacts.normal_impulse);
        p.2.clone_from(&contacts.tangent_impulse);
        p.3 = dt;
        self.pending_valid = true;
    }

    /// The latest solve belongs to a rejected step: keep the accepted impulses.
    pub fn reject(&mut self) {
        self.pending_valid = false;
    }

    /// Sets the initial impulses of `contacts` from the last accepted step.
    pub fn load(&mut self, contacts: &mut ContactSet, dt: f64) {
        if self.pending_valid {
            std::mem::swap(&mut self.accepted, &mut self.pending);
            self.pending_valid = false;
        }
        let (keys, pn, pt, old_dt) = &self.accepted;
        if keys.is_empty() || *old_dt <= 0.0 {
            return;
        }
        let scale = dt / old_dt;
        let mut a = 0;
        for k in 0..contacts.len() {
            let key = contacts.key[k];
            while a < keys.len() && keys[a] < key {
                a += 1;
            }
            if a < keys.len() && keys[a] == key {
                contacts.normal_impulse[k] = scale * pn[a];
                contacts.tangent_impulse[k] = scale * pt[a];
            }
        }
    }
}
