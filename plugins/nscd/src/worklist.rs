//! The Gauss–Seidel worklist: which contacts are still to be solved.
//!
//! A contact is listed while an update of a contact it shares a grain with (itself
//! included) corrected the relative displacement by more than the tolerance since it was
//! last solved. The listed contacts are bits in contact order, so a sweep visits only
//! them, in the set's (spatial) order, without touching the others. The contacts of each
//! grain come from an adjacency built once per solve, and each contact's neighbours are
//! kept as bit masks over a few words, so that relisting them costs no branch (5 % of
//! the 2d_mill's solve time, the masks' build included). (Testing every contact at every
//! sweep instead was 20 % slower on a resting pile, where few contacts stay listed; on
//! the `2d_mill` drum the two are level.)

use crate::contacts::Contact;

#[derive(Default)]
pub struct Worklist {
    /// Bit k of word k / 64: contact k is listed.
    listed: Vec<u64>,
    /// Bit k: contact k takes part in the sweeps (a far contact is left out until the
    /// check at convergence finds it closing, see `solver.rs`).
    near: Vec<u64>,
    /// The near contacts of body b are `adjacent[first[b]..first[b + 1]]` (the static
    /// body of the walls has none: it never moves, so it relists nothing).
    first: Vec<u32>,
    adjacent: Vec<u32>,
    /// Per near contact, the contacts that share a grain with it (itself included) as
    /// bits of a few consecutive words: relisting them is a fixed number of masked ORs,
    /// with no loop and no branch on whether the update corrected enough.
    neighbourhood: Vec<Neighbourhood>,
    /// The neighbourhood of each grain: its near contacts.
    of_grain: Vec<Neighbourhood>,
    body_count: usize,
    /// A far contact was taken in since the adjacency was built.
    adjacency_stale: bool,
}

pub const WORD: usize = u64::BITS as usize;

/// Words of a neighbourhood: contacts are ordered by cell, so the contacts of two
/// touching grains lie within about two rows of cells of each other.
const SPAN: usize = 4;

/// The contacts sharing a grain with one contact: bit b of `masks[w]` is contact
/// (`first_word` + w) · 64 + b. A contact with a neighbour beyond the span `spills` and
/// is relisted through the adjacency instead.
#[derive(Clone, Copy)]
struct Neighbourhood {
    first_word: u32,
    spills: bool,
    masks: [u64; SPAN],
}

impl Neighbourhood {
    /// No contact.
    const EMPTY: Neighbourhood = Neighbourhood {
        first_word: u32::MAX,
        spills: false,
        masks: [0; SPAN],
    };

    /// The neighbourhood of `contacts`, in increasing order.
    fn of_sorted(contacts: &[u32]) -> Self {
        let (Some(&low), Some(&high)) = (contacts.first(), contacts.last()) else {
            return Self::EMPTY;
        };
        let first_word = low as usize / WORD;
        let mut hood = Neighbourhood {
            first_word: first_word as u32,
            spills: high as usize / WORD - first_word >= SPAN,
            masks: [0; SPAN],
        };
        if !hood.spills {
            for &n in contacts {
                hood.masks[n as usize / WORD - first_word] |= 1 << (n as usize % WORD);
            }
        }
        hood
    }

    /// The union of two neighbourhoods.
    fn union(&self, other: &Neighbourhood) -> Self {
        let (low, high) = match self.first_word <= other.first_word {
            true => (self, other),
            false => (other, self),
        };
        if high.first_word == u32::MAX {
            return *low;
        }
        let shift = (high.first_word - low.first_word) as usize;
        let mut hood = *low;
        hood.spills |= high.spills;
        for (w, &mask) in high.masks.iter().enumerate() {
            match hood.masks.get_mut(w + shift) {
                Some(word) => *word |= mask,
                None => hood.spills |= mask != 0,
            }
        }
        hood
    }
}

#[inline(always)]
fn is_set(bits: &[u64], k: usize) -> bool {
    bits[k / WORD] & (1 << (k % WORD)) != 0
}

#[inline(always)]
fn set(bits: &mut [u64], k: usize) {
    bits[k / WORD] |= 1 << (k % WORD);
}

impl Worklist {
    /// Takes the contacts for which `near` holds into the sweeps, builds their adjacency
    /// over `body_count` bodies, the last one static, and lists them.
    pub fn build(&mut self, contacts: &[Contact], body_count: usize, near: impl Fn(usize) -> bool) {
        self.near.clear();
        self.near.resize(contacts.len().div_ceil(WORD), 0);
        for k in (0..contacts.len()).filter(|&k| near(k)) {
            set(&mut self.near, k);
        }
        self.body_count = body_count;
        self.build_adjacency(contacts);
        self.list_all();
    }

    pub fn is_near(&self, k: usize) -> bool {
        is_set(&self.near, k)
    }

    /// Lists contact `k`, taking it into the sweeps if it was far; `refresh_adjacency`
    /// must follow before the next relisting.
    pub fn take_in(&mut self, k: usize) {
        self.adjacency_stale |= !self.is_near(k);
        set(&mut self.near, k);
        self.list(k);
    }

    /// Rebuilds the adjacency if a far contact was taken in since it was built.
    pub fn refresh_adjacency(&mut self, contacts: &[Contact]) {
        if self.adjacency_stale {
            self.build_adjacency(contacts);
        }
    }

    /// The near contacts of every body, from the near bits.
    fn build_adjacency(&mut self, contacts: &[Contact]) {
        self.adjacency_stale = false;
        let body_count = self.body_count;
        let static_body = body_count - 1;
        let near = &self.near;
        self.first.clear();
        self.first.resize(body_count + 1, 0);
        let near_contacts = contacts
            .iter()
            .enumerate()
            .filter(|&(k, _)| is_set(near, k));
        for (_, c) in near_contacts {
            self.first[c.i as usize + 1] += 1;
            if c.j as usize != static_body {
                self.first[c.j as usize + 1] += 1;
            }
        }
        for b in 0..body_count {
            self.first[b + 1] += self.first[b];
        }
        self.adjacent.clear();
        self.adjacent.resize(self.first[body_count] as usize, 0);
        // Filled from the back of each body's range, so `first[b]` ends where it began.
        let near_rev = contacts.iter().enumerate().rev();
        for (k, c) in near_rev.filter(|&(k, _)| is_set(near, k)) {
            for body in [c.i as usize, c.j as usize] {
                if body != static_body {
                    self.first[body + 1] -= 1;
                    self.adjacent[self.first[body + 1] as usize] = k as u32;
                }
            }
        }
        // `first[b + 1]` now holds body b's start: shift back by one body.
        self.first.rotate_left(1);
        self.first[body_count] = self.adjacent.len() as u32;
        self.build_neighbourhoods(contacts);
    }

    /// The neighbourhood of every near contact: the union of its grains' near contacts,
    /// each grain's gathered once (the adjacency lists them in increasing order).
    fn build_neighbourhoods(&mut self, contacts: &[Contact]) {
        let grains = self.body_count - 1;
        let (first, adjacent) = (&self.first, &self.adjacent);
        self.of_grain.clear();
        self.of_grain.extend((0..grains).map(|b| {
            Neighbourhood::of_sorted(&adjacent[first[b] as usize..first[b + 1] as usize])
        }));
        self.neighbourhood.clear();
        self.neighbourhood
            .extend(contacts.iter().enumerate().map(|(k, c)| {
                if !is_set(&self.near, k) {
                    return Neighbourhood::EMPTY;
                }
                let of_i = &self.of_grain[c.i as usize];
                match self.of_grain.get(c.j as usize) {
                    Some(of_j) => of_i.union(of_j),
                    None => *of_i,
                }
            }));
    }

    /// Lists every near contact.
    pub fn list_all(&mut self) {
        self.listed.clone_from(&self.near);
        // Room for the last neighbourhoods' spans; these words stay empty.
        self.listed.resize(self.near.len() + SPAN, 0);
    }

    /// The listed contacts, in increasing order.
    pub fn listed_contacts(&self) -> impl Iterator<Item = usize> + '_ {
        self.listed.iter().enumerate().flat_map(|(w, &word)| {
            let mut bits = word;
            std::iter::from_fn(move || {
                (bits != 0).then(|| {
                    let bit = bits.trailing_zeros() as usize;
                    bits &= bits - 1;
                    w * WORD + bit
                })
            })
        })
    }

    /// How many contacts are listed.
    pub fn listed_count(&self) -> usize {
        self.listed.iter().map(|w| w.count_ones() as usize).sum()
    }

    /// The number of words that hold contacts.
    pub fn words(&self) -> usize {
        self.near.len()
    }

    /// The listed contacts of word `w`, as bits.
    #[inline(always)]
    pub fn word(&self, w: usize) -> u64 {
        self.listed[w]
    }

    /// Lists every contact that shares a grain with near contact `k` (its neighbourhood)
    /// if `corrected`.
    #[inline(always)]
    pub fn relist_neighbours(&mut self, k: usize, i: usize, j: usize, corrected: bool) {
        let hood = self.neighbourhood[k];
        if hood.spills {
            if corrected {
                // The static body's range is empty: it relists nothing.
                self.list_contacts_of(i);
                self.list_contacts_of(j);
            }
            return;
        }
        let select = 0u64.wrapping_sub(corrected as u64);
        let first = hood.first_word as usize;
        for (word, mask) in self.listed[first..first + SPAN].iter_mut().zip(hood.masks) {
            *word |= mask & select;
        }
    }

    #[inline(always)]
    pub fn list(&mut self, k: usize) {
        set(&mut self.listed, k);
    }

    #[inline(always)]
    pub fn unlist(&mut self, k: usize) {
        self.listed[k / WORD] &= !(1 << (k % WORD));
    }

    /// The near contacts of grain `body`.
    pub fn contacts_of(&self, body: usize) -> &[u32] {
        &self.adjacent[self.first[body] as usize..self.first[body + 1] as usize]
    }

    /// Lists every contact of grain `body`.
    #[inline(always)]
    pub fn list_contacts_of(&mut self, body: usize) {
        let (start, end) = (self.first[body] as usize, self.first[body + 1] as usize);
        for a in start..end {
            self.list(self.adjacent[a] as usize);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn contact(i: u32, j: u32) -> Contact {
        Contact {
            i,
            j,
            ..Contact::default()
        }
    }

    #[test]
    fn adjacency_lists_each_grains_contacts_and_skips_the_static_body() {
        // Bodies 0..3 are grains, 3 is static.
        let contacts = [contact(0, 1), contact(1, 2), contact(0, 3), contact(2, 3)];
        let mut w = Worklist::default();
        w.build(&contacts, 4, |_| true);
        let of = |b: usize| &w.adjacent[w.first[b] as usize..w.first[b + 1] as usize];
        assert_eq!(of(0), &[0, 2]);
        assert_eq!(of(1), &[0, 1]);
        assert_eq!(of(2), &[1, 3]);
        assert!(of(3).is_empty());
    }

    /// The listed contacts, in order.
    fn listed(w: &Worklist) -> Vec<usize> {
        (0..w.words() * WORD)
            .filter(|&k| is_set(&w.listed, k))
            .collect()
    }

    #[test]
    fn relists_the_contacts_of_both_grains_within_and_beyond_the_span() {
        // Grains 0..1000, body 1000 static. Contact 399 shares grain 1 with contact 0,
        // six words away: the neighbourhoods of contacts 0 and 1 spill, that of 2 fits.
        let static_body = 1000;
        let mut contacts: Vec<Contact> =
            (0..400).map(|k| contact(2 * k + 10, 2 * k + 11)).collect();
        contacts[0] = contact(0, 1);
        contacts[1] = contact(1, 2);
        contacts[2] = contact(0, static_body);
        contacts[399] = contact(1, 3);
        let mut w = Worklist::default();
        w.build(&contacts, static_body as usize + 1, |_| true);
        assert!(w.neighbourhood[0].spills && !w.neighbourhood[2].spills);
        let cases = [
            (0, vec![0, 1, 2, 399]),
            (1, vec![0, 1, 399]),
            (2, vec![0, 2]),
            (5, vec![5]),
        ];
        for (k, expected) in cases {
            let (i, j) = (contacts[k].i as usize, contacts[k].j as usize);
            for k in 0..contacts.len() {
                w.unlist(k);
            }
            w.relist_neighbours(k, i, j, false);
            assert!(listed(&w).is_empty(), "contact {k}: nothing relisted");
            w.relist_neighbours(k, i, j, true);
            assert_eq!(listed(&w), expected, "contact {k}");
        }
        w.list_all();
        assert_eq!(listed(&w).len(), 400);
    }
}
