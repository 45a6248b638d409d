//! The Gauss–Seidel worklist: which contacts are still to be solved.
//!
//! A contact is listed while an update of a contact it shares a grain with (itself
//! included) corrected the relative displacement by more than the tolerance since it was
//! last solved. The listed contacts are bits in contact order, so a sweep visits only
//! them, in the set's (spatial) order, forward or backward, without touching the others;
//! the contacts of each grain come from an adjacency built once per solve. (Testing every
//! contact at every sweep instead was 20 % slower on a resting pile, where few contacts
//! stay listed; on the `2d_mill` drum the two are level.)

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
    body_count: usize,
    /// A far contact was taken in since the adjacency was built.
    adjacency_stale: bool,
}

const WORD: usize = u64::BITS as usize;

#[inline(always)]
fn is_set(bits: &[u64], k: usize) -> bool {
    bits[k / WORD] & (1 << (k % WORD)) != 0
}

impl Worklist {
    /// Takes the contacts for which `near` holds into the sweeps, builds their adjacency
    /// over `body_count` bodies, the last one static, and lists them.
    pub fn build(&mut self, contacts: &[Contact], body_count: usize, near: impl Fn(usize) -> bool) {
        self.near.clear();
        self.near.resize(contacts.len().div_ceil(WORD), 0);
        for k in (0..contacts.len()).filter(|&k| near(k)) {
            self.near[k / WORD] |= 1 << (k % WORD);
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
        self.near[k / WORD] |= 1 << (k % WORD);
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
    }

    /// Lists every near contact.
    pub fn list_all(&mut self) {
        self.listed.clone_from(&self.near);
    }

    #[inline(always)]
    pub fn list(&mut self, k: usize) {
        self.listed[k / WORD] |= 1 << (k % WORD);
    }

    #[inline(always)]
    pub fn unlist(&mut self, k: usize) {
        self.listed[k / WORD] &= !(1 << (k % WORD));
    }

    /// Lists every contact of grain `body`.
    #[inline(always)]
    pub fn list_contacts_of(&mut self, body: usize) {
        let (start, end) = (self.first[body] as usize, self.first[body + 1] as usize);
        for a in start..end {
            self.list(self.adjacent[a] as usize);
        }
    }

    /// The first listed contact at or after `k`.
    #[inline(always)]
    pub fn next_from(&self, k: usize) -> Option<usize> {
        let mut word = k / WORD;
        let mut bits = *self.listed.get(word)? & (u64::MAX << (k % WORD));
        while bits == 0 {
            word += 1;
            bits = *self.listed.get(word)?;
        }
        Some(word * WORD + bits.trailing_zeros() as usize)
    }

    /// The last listed contact before `k`.
    #[inline(always)]
    pub fn previous_before(&self, k: usize) -> Option<usize> {
        if k == 0 {
            return None;
        }
        let last = k - 1;
        let mut word = last / WORD;
        let mut bits = self.listed[word] & (u64::MAX >> (WORD - 1 - last % WORD));
        while bits == 0 {
            word = word.checked_sub(1)?;
            bits = self.listed[word];
        }
        Some(word * WORD + (WORD - 1 - bits.leading_zeros() as usize))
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

    #[test]
    fn scans_forward_and_backward_across_words() {
        let count = 200;
        let mut w = Worklist::default();
        w.build(&vec![contact(0, 1); count], 3, |_| true);
        for k in 0..count {
            w.unlist(k);
        }
        assert_eq!(w.next_from(0), None);
        assert_eq!(w.previous_before(count), None);
        for k in [0, 63, 64, 130, 199] {
            w.list(k);
        }
        let mut forward = Vec::new();
        let mut k = 0;
        while let Some(c) = w.next_from(k) {
            forward.push(c);
            k = c + 1;
        }
        assert_eq!(forward, [0, 63, 64, 130, 199]);
        let mut backward = Vec::new();
        let mut k = count;
        while let Some(c) = w.previous_before(k) {
            backward.push(c);
            k = c;
        }
        assert_eq!(backward, [199, 130, 64, 63, 0]);
        w.list_all();
        assert_eq!(w.next_from(199), Some(199));
        assert_eq!(w.next_from(200), None);
        assert_eq!(w.listed.iter().map(|b| b.count_ones()).sum::<u32>(), 200);
    }
}
