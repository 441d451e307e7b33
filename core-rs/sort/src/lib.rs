//! Sorts that stay small in wasm (see the README): the standard library's are faster on
//! large inputs, but every element type gets 5–10 KB of their code.

/// Sorts `items` by `key`, keeping the order of equal keys.
pub fn sort_by_key<T: Copy, K: Ord>(items: &mut [T], key: impl Fn(&T) -> K) {
    let n = items.len();
    let mut from = items.to_vec();
    let mut to = items.to_vec();
    let mut width = 1;
    while width < n {
        // Merge each pair of sorted runs of `width` from `from` into `to`.
        for start in (0..n).step_by(2 * width) {
            let middle = (start + width).min(n);
            let end = (start + 2 * width).min(n);
            let (mut left, mut right) = (start, middle);
            for slot in &mut to[start..end] {
                // Ties take the left run: equal keys keep their order.
                let take_left = right == end || (left < middle && key(&from[left]) <= key(&from[right]));
                let pick = if take_left { &mut left } else { &mut right };
                *slot = from[*pick];
                *pick += 1;
            }
        }
        std::mem::swap(&mut from, &mut to);
        width *= 2;
    }
    items.copy_from_slice(&from);
}

/// Sorts `items` in their own order, in place and without allocating (a heapsort: equal
/// items may trade places, which no one can tell when the order is the items' own).
pub fn sort<T: Ord>(items: &mut [T]) {
    for node in (0..items.len() / 2).rev() {
        sift_down(items, node);
    }
    for end in (1..items.len()).rev() {
        items.swap(0, end);
        sift_down(&mut items[..end], 0);
    }
}

/// Moves `node` down the heap in `heap` until neither child is greater.
fn sift_down<T: Ord>(heap: &mut [T], mut node: usize) {
    loop {
        let mut child = 2 * node + 1;
        if child >= heap.len() {
            return;
        }
        if child + 1 < heap.len() && heap[child] < heap[child + 1] {
            child += 1;
        }
        if heap[node] >= heap[child] {
            return;
        }
        heap.swap(node, child);
        node = child;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn it_sorts_as_the_standard_stable_sort(items in proptest::collection::vec((0u8..8, any::<u16>()), 0..300)) {
            let mut ours = items.clone();
            sort_by_key(&mut ours, |&(k, _)| k);
            let mut theirs = items;
            theirs.sort_by_key(|&(k, _)| k);
            prop_assert_eq!(ours, theirs);
        }

        #[test]
        fn heapsort_sorts_as_the_standard_sort(items in proptest::collection::vec((0u8..8, any::<u16>()), 0..300)) {
            let mut ours = items.clone();
            sort(&mut ours);
            let mut theirs = items;
            theirs.sort();
            prop_assert_eq!(ours, theirs);
        }
    }

    #[test]
    fn empty_and_single_slices_stay_as_they_are() {
        let mut empty: [u32; 0] = [];
        sort(&mut empty);
        let mut one = [7];
        sort(&mut one);
        assert_eq!(one, [7]);
    }
}
