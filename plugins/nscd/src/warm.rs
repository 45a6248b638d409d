//! Warm start: the impulses of the last accepted step, matched to the new contacts by
//! key. Persistent contacts carry forces, so impulses scale with dt.

use crate::contacts::ContactSet;
use crate::grouping;

/// A contact's impulses, kept by key.
#[derive(Clone, Copy, Default)]
struct Kept {
    key: u64,
    normal_impulse: f64,
    tangent_impulse: f64,
}

/// The impulses of one solve, grouped by grain i: grain i's are
/// `kept[first[i]..first[i + 1]]`, so a new contact is matched among a handful.
#[derive(Default)]
struct Impulses {
    first: Vec<u32>,
    kept: Vec<Kept>,
    /// The counting sort's permutation.
    order: Vec<u32>,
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
    /// Keeps the impulses of `set`, whose grains are below `grain_count`.
    pub fn store(&mut self, set: &ContactSet, dt: f64, grain_count: usize) {
        let p = &mut self.pending;
        let grain = |k: usize| set.contacts[k].i as usize;
        grouping::group(set.len(), grain_count, grain, &mut p.first, &mut p.order);
        p.kept.clear();
        p.kept.extend(p.order.iter().map(|&k| {
            let c = &set.contacts[k as usize];
            Kept {
                key: set.key[k as usize],
                normal_impulse: c.normal_impulse,
                tangent_impulse: c.tangent_impulse,
            }
        }));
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
        if old.kept.is_empty() || old.dt <= 0.0 {
            return;
        }
        let scale = dt / old.dt;
        for (contact, &key) in set.contacts.iter_mut().zip(&set.key) {
            let i = contact.i as usize;
            let Some(range) = old.first.get(i..i + 2) else {
                continue;
            };
            let of_grain = &old.kept[range[0] as usize..range[1] as usize];
            if let Some(kept) = of_grain.iter().find(|kept| kept.key == key) {
                contact.normal_impulse = scale * kept.normal_impulse;
                contact.tangent_impulse = scale * kept.tangent_impulse;
            }
        }
    }
}
