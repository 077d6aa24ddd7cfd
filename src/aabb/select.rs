//! Finding the median for a split, two ways the slides name: "Sort (or
//! QuickSelect) and split on one axis". Both count their comparisons, so
//! that a lesson can show O(n log n) against O(n) per level; both leave the
//! same element at the median and the same elements before it.

use serde::{Deserialize, Serialize};

/// How a median split finds its median.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Select {
    /// Partition around a pivot, and go on only into the side that holds
    /// the median: about 3n comparisons for n elements.
    #[default]
    Quickselect,
    /// Sort the whole group (merge sort): about n log2 n comparisons.
    Sort,
}

/// Puts the element of rank `k` (by `less`, a strict total order) at `k`,
/// those before it in rank before it and the rest after; returns the
/// comparisons made.
#[inline]
pub fn select_nth<T: Copy>(v: &mut [T], k: usize, how: Select, less: impl Fn(&T, &T) -> bool) -> u64 {
    match how {
        Select::Sort => merge_sort(v, &less),
        Select::Quickselect => quickselect(v, k, &less),
    }
}

/// Quickselect with a median-of-three pivot and Lomuto's partition. After
/// 2 log2 n + 8 rounds (a run of bad pivots), what is left is sorted, so the
/// worst case stays O(n log n).
#[inline]
fn quickselect<T: Copy>(v: &mut [T], k: usize, less: &impl Fn(&T, &T) -> bool) -> u64 {
    let mut count = 0u64;
    let (mut lo, mut hi) = (0usize, v.len());
    let mut rounds = 2 * (usize::BITS - v.len().leading_zeros()) as usize + 8;
    let mut lt = |a: &T, b: &T| {
        count += 1;
        less(a, b)
    };
    while hi - lo > 1 {
        if rounds == 0 {
            let rest = merge_sort(&mut v[lo..hi], less);
            return count + rest;
        }
        rounds -= 1;
        // The median of the first, middle and last, moved to the end.
        let (a, b, c) = (lo, lo + (hi - lo) / 2, hi - 1);
        let m = if lt(&v[a], &v[b]) {
            if lt(&v[b], &v[c]) {
                b
            } else if lt(&v[a], &v[c]) {
                c
            } else {
                a
            }
        } else if lt(&v[a], &v[c]) {
            a
        } else if lt(&v[b], &v[c]) {
            c
        } else {
            b
        };
        v.swap(m, hi - 1);
        let pivot = v[hi - 1];
        let mut i = lo;
        for j in lo..hi - 1 {
            if lt(&v[j], &pivot) {
                v.swap(i, j);
                i += 1;
            }
        }
        v.swap(i, hi - 1);
        match k.cmp(&i) {
            std::cmp::Ordering::Equal => break,
            std::cmp::Ordering::Less => hi = i,
            std::cmp::Ordering::Greater => lo = i + 1,
        }
    }
    count
}

/// A top-down merge sort; returns the comparisons made.
fn merge_sort<T: Copy>(v: &mut [T], less: &impl Fn(&T, &T) -> bool) -> u64 {
    if v.len() < 2 {
        return 0;
    }
    let mut buf = v.to_vec();
    sort_into(&mut buf, v, less)
}

/// Sorts `src` into `dst` (equal slices), using `src` as the scratch.
fn sort_into<T: Copy>(src: &mut [T], dst: &mut [T], less: &impl Fn(&T, &T) -> bool) -> u64 {
    let n = src.len();
    if n < 2 {
        dst.copy_from_slice(src);
        return 0;
    }
    let mid = n / 2;
    // Sort each half of dst into src, then merge src's halves into dst.
    let (dl, dr) = dst.split_at_mut(mid);
    let (sl, sr) = src.split_at_mut(mid);
    let mut count = sort_into(dl, sl, less) + sort_into(dr, sr, less);
    let (mut i, mut j) = (0, 0);
    for slot in dst.iter_mut() {
        let take_left = if i == sl.len() {
            false
        } else if j == sr.len() {
            true
        } else {
            count += 1;
            !less(&sr[j], &sl[i])
        };
        if take_left {
            *slot = sl[i];
            i += 1;
        } else {
            *slot = sr[j];
            j += 1;
        }
    }
    count
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Both ways put each rank where a plain sort does, on seeded random
    /// data with many equal keys broken by index, and sorted and reversed
    /// runs (quickselect's bad cases); quickselect needs fewer comparisons.
    #[test]
    fn both_ways_find_the_median_a_sort_finds() {
        let mut r = crate::rng::SplitMix64::new(11);
        for n in [1usize, 2, 3, 5, 8, 64, 65, 500, 4096] {
            for kind in 0..4 {
                let v: Vec<(u32, u32)> = (0..n as u32)
                    .map(|i| match kind {
                        0 => ((r.unit() * 50.0) as u32, i),
                        1 => (i, i),
                        2 => (n as u32 - i, i),
                        _ => (7, i),
                    })
                    .collect();
                let mut want = v.clone();
                want.sort();
                let k = n / 2;
                let mut counts = [0u64; 2];
                for (w, how) in [Select::Quickselect, Select::Sort].into_iter().enumerate() {
                    let mut got = v.clone();
                    counts[w] = select_nth(&mut got, k, how, |a, b| a < b);
                    assert_eq!(got[k], want[k], "n {n} kind {kind} {how:?}");
                    let mut low: Vec<_> = got[..k].to_vec();
                    low.sort();
                    assert_eq!(low, want[..k], "n {n} kind {kind} {how:?}: the lower half");
                    if how == Select::Sort {
                        assert_eq!(got, want, "a sort sorts");
                    }
                }
                if n >= 64 {
                    assert!(counts[0] < counts[1], "n {n} kind {kind}: {counts:?}");
                    let lg = (n as f64).log2();
                    assert!((counts[1] as f64) <= n as f64 * lg, "sort: {counts:?}");
                    assert!((counts[0] as f64) <= 6.0 * n as f64, "quickselect: {counts:?}");
                }
            }
        }
    }
}
