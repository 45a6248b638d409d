//! Warm start: the impulses of the last accepted step, matched to the new contacts by
//! key. Persistent contacts carry forces, so impulses scale with dt. A step retried
//! after a rejected attempt starts from that attempt's impulses (with or without warm
//! start), scaled to the retry's dt: they hold what the attempt learnt of this step's
//! impacts and active set.

use sablier_framework::checkpoint::codec::{Decoded, Decoder, Encoder};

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
    /// The last accepted step's impulses.
    start: Impulses,
    /// The latest solve's.
    pending: Impulses,
    latest: Latest,
    /// The solve under way started from a rejected attempt's impulses.
    retrying: bool,
}

/// What the latest solve's impulses are to the next solve.
#[derive(Default, PartialEq)]
enum Latest {
    /// Nothing to use (none yet, or a retry that was rejected again).
    #[default]
    Unused,
    /// An accepted step's, unless `reject` comes first.
    Accepted,
    /// A rejected attempt's: its retry starts from them.
    Rejected,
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
        self.latest = Latest::Accepted;
    }

    /// The latest solve belongs to a rejected attempt: its retry starts from its
    /// impulses, unless it was itself such a retry, which then starts as a first
    /// attempt would. (A stalled attempt can hand its stall on: always retrying from
    /// the last attempt stopped a drum at Fr = 0.01 unconverged, in session 1.)
    pub fn reject(&mut self) {
        self.latest = match self.retrying {
            true => Latest::Unused,
            false => Latest::Rejected,
        };
    }

    /// Sets the starting impulses of `set` for a solve over `dt`: a rejected attempt's,
    /// or with `warm` the last accepted step's, scaled to `dt`.
    pub fn load(&mut self, set: &mut ContactSet, dt: f64, warm: bool) {
        if self.latest == Latest::Accepted {
            std::mem::swap(&mut self.start, &mut self.pending);
        }
        self.retrying = self.latest == Latest::Rejected;
        self.latest = Latest::Unused;
        let old = match (self.retrying, warm) {
            (true, _) => &self.pending,
            (false, true) => &self.start,
            (false, false) => return,
        };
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

impl Impulses {
    fn encode(&self, e: &mut Encoder) {
        e.u64(self.first.len() as u64);
        for &first in &self.first {
            e.u64(first as u64);
        }
        e.u64(self.kept.len() as u64);
        for kept in &self.kept {
            e.u64(kept.key);
            e.f64(kept.normal_impulse);
            e.f64(kept.tangent_impulse);
        }
        e.f64(self.dt);
    }

    fn decode(d: &mut Decoder) -> Decoded<Self> {
        let count = d.u64()? as usize;
        let first = (0..count)
            .map(|_| d.u64().map(|x| x as u32))
            .collect::<Decoded<Vec<u32>>>()?;
        let count = d.u64()? as usize;
        let kept = (0..count)
            .map(|_| {
                Ok(Kept {
                    key: d.u64()?,
                    normal_impulse: d.f64()?,
                    tangent_impulse: d.f64()?,
                })
            })
            .collect::<Decoded<Vec<Kept>>>()?;
        let valid = first.windows(2).all(|w| w[0] <= w[1])
            && first.last().is_none_or(|&end| end as usize == kept.len());
        if !valid {
            return Err("warm-start impulses: inconsistent grouping".into());
        }
        Ok(Impulses {
            first,
            kept,
            order: Vec::new(),
            dt: d.f64()?,
        })
    }
}

impl WarmStart {
    /// Writes what the next solves start from, for a checkpoint.
    pub fn encode(&self, e: &mut Encoder) {
        self.start.encode(e);
        self.pending.encode(e);
        e.u64(match self.latest {
            Latest::Unused => 0,
            Latest::Accepted => 1,
            Latest::Rejected => 2,
        });
        e.bool(self.retrying);
    }

    pub fn decode(d: &mut Decoder) -> Decoded<Self> {
        let (start, pending) = (Impulses::decode(d)?, Impulses::decode(d)?);
        let latest = match d.u64()? {
            0 => Latest::Unused,
            1 => Latest::Accepted,
            2 => Latest::Rejected,
            other => return Err(format!("warm start: unknown state {other}")),
        };
        Ok(WarmStart {
            start,
            pending,
            latest,
            retrying: d.bool()?,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contacts::Contact;

    /// A set of one contact between grains 0 and 1 with normal impulse `pn`.
    fn one_contact(pn: f64) -> ContactSet {
        let mut set = ContactSet::default();
        set.contacts.push(Contact {
            i: 0,
            j: 1,
            normal_impulse: pn,
            tangent_impulse: 0.5 * pn,
            ..Contact::default()
        });
        set.key.push(1);
        set
    }

    fn loaded(warm: &mut WarmStart, dt: f64, warm_start: bool) -> (f64, f64) {
        let mut set = one_contact(0.0);
        warm.load(&mut set, dt, warm_start);
        (
            set.contacts[0].normal_impulse,
            set.contacts[0].tangent_impulse,
        )
    }

    #[test]
    fn a_retry_starts_from_the_rejected_attempt_scaled_to_its_dt() {
        for warm_start in [false, true] {
            let mut warm = WarmStart::default();
            // An accepted step at dt = 1 ms carried 2 N s.
            warm.load(&mut one_contact(0.0), 1e-3, warm_start);
            warm.store(&one_contact(2.0), 1e-3, 2);
            let expected = if warm_start { (2.0, 1.0) } else { (0.0, 0.0) };
            assert_eq!(loaded(&mut warm, 1e-3, warm_start), expected);
            // The next step's attempt at 1 ms reached 4 N s and was rejected: the retry
            // at 0.5 ms starts from half of it, with or without warm start.
            warm.store(&one_contact(4.0), 1e-3, 2);
            warm.reject();
            assert_eq!(loaded(&mut warm, 5e-4, warm_start), (2.0, 1.0));
            // That retry was rejected too: the next one starts as a first attempt, from
            // the accepted step's impulses (warm start) or from nothing.
            warm.store(&one_contact(3.0), 5e-4, 2);
            warm.reject();
            let expected = if warm_start { (0.5, 0.25) } else { (0.0, 0.0) };
            assert_eq!(loaded(&mut warm, 2.5e-4, warm_start), expected);
            // Accepted: the next step starts from it.
            warm.store(&one_contact(1.0), 2.5e-4, 2);
            let expected = if warm_start { (2.0, 1.0) } else { (0.0, 0.0) };
            assert_eq!(loaded(&mut warm, 5e-4, warm_start), expected);
        }
    }
}
