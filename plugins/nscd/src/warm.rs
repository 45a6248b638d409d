//! Warm start: the impulses of the last accepted step, matched to the new contacts by
//! key. Persistent contacts carry forces, so impulses scale with dt.

use crate::contacts::ContactSet;

#[derive(Default)]
struct Impulses {
    /// Sorted, as the contact set is.
    key: Vec<u64>,
    normal: Vec<f64>,
    tangent: Vec<f64>,
    dt: f64,
}

#[derive(Default)]
pub struct WarmStart {
    accepted: Impulses,
    /// The latest solve's, accepted when the next solve starts unless rejected.
    pending: Impulses,
    pending_valid: bool,
}

impl WarmStart {
    pub fn store(&mut self, set: &ContactSet, dt: f64) {
        let p = &mut self.pending;
        p.key.clone_from(&set.key);
        p.normal.clear();
        p.normal
            .extend(set.contacts.iter().map(|c| c.normal_impulse));
        p.tangent.clear();
        p.tangent
            .extend(set.contacts.iter().map(|c| c.tangent_impulse));
        p.dt = dt;
        self.pending_valid = true;
    }

    /// The latest solve belongs to a rejected step: keep the accepted impulses.
    pub fn reject(&mut self) {
        self.pending_valid = false;
    }

    /// Sets the initial impulses of `set` from the last accepted step.
    pub fn load(&mut self, set: &mut ContactSet, dt: f64) {
        if self.pending_valid {
            std::mem::swap(&mut self.accepted, &mut self.pending);
            self.pending_valid = false;
        }
        let old = &self.accepted;
        if old.key.is_empty() || old.dt <= 0.0 {
            return;
        }
        let scale = dt / old.dt;
        let mut a = 0;
        for (contact, &key) in set.contacts.iter_mut().zip(&set.key) {
            while a < old.key.len() && old.key[a] < key {
                a += 1;
            }
            if a < old.key.len() && old.key[a] == key {
                contact.normal_impulse = scale * old.normal[a];
                contact.tangent_impulse = scale * old.tangent[a];
            }
        }
    }
}
