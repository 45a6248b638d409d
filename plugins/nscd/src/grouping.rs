//! Stable counting sort: items grouped by a small integer key in O(n), with no
//! comparison sort in the step.

/// Fills `order` with the indices `0..len` grouped by `group_of` (each below `groups`),
/// stable within a group, and `first` so that group g's items are
/// `order[first[g]..first[g + 1]]`.
pub fn group(
    len: usize,
    groups: usize,
    group_of: impl Fn(usize) -> usize,
    first: &mut Vec<u32>,
    order: &mut Vec<u32>,
) {
    first.clear();
    first.resize(groups + 1, 0);
    for k in 0..len {
        first[group_of(k) + 1] += 1;
    }
    for g in 1..=groups {
        first[g] += first[g - 1];
    }
    order.clear();
    order.resize(len, 0);
    // Filled from the back of each group's range, so `first[g + 1]` ends at g's start.
    for k in (0..len).rev() {
        let end = &mut first[group_of(k) + 1];
        *end -= 1;
        order[*end as usize] = k as u32;
    }
    first.rotate_left(1);
    first[groups] = len as u32;
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn groups_are_contiguous_stable_and_complete() {
        let keys = [2, 0, 2, 1, 0, 2];
        let (mut first, mut order) = (Vec::new(), Vec::new());
        group(keys.len(), 4, |k| keys[k], &mut first, &mut order);
        assert_eq!(order, [1, 4, 3, 0, 2, 5]);
        assert_eq!(first, [0, 2, 3, 6, 6]);
    }
}
