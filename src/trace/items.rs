//! Maps and sets keyed by item codes, as a replay keeps them.
//!
//! Item codes are mostly small and dense (node, fragment and point indices),
//! so the map is a vector indexed by code: a replay of a long trace does a few
//! lookups a step, and a vector slot costs far less than a hash. Codes may
//! set the top bit for a second kind of item (a quadtree's points), which get
//! a vector of their own. Codes too large for a vector (a grid's cells,
//! numbered `j · 65536 + i`) fall back to a hash map, so memory follows the
//! number of items, never the size of a code.

use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};

/// The hasher of the fallback map: one multiply. The codes come from the
/// structures, not from an adversary.
#[derive(Clone, Copy, Debug, Default)]
pub struct ItemHasher(u64);

impl Hasher for ItemHasher {
    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.0 = (self.0.rotate_left(8) ^ b as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15);
        }
    }

    fn write_u32(&mut self, n: u32) {
        self.0 = (self.0 ^ n as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15);
    }

    fn finish(&self) -> u64 {
        self.0
    }
}

const TOP: u32 = 1 << 31;
/// Codes (without the top bit) below this live in a vector. A vector grows
/// only as far as the largest code stored, and one that large means at
/// least that many items in the trace.
const DENSE: u32 = 1 << 22;

/// Which vector holds `code`, and where; None for a code kept in the hash map.
fn split(code: u32) -> Option<(bool, usize)> {
    let i = code & !TOP;
    (i < DENSE).then_some((code & TOP != 0, i as usize))
}

/// A map from item codes.
#[derive(Clone, Debug)]
pub struct ItemMap<V> {
    low: Vec<Option<V>>,
    high: Vec<Option<V>>,
    far: HashMap<u32, V, BuildHasherDefault<ItemHasher>>,
    len: usize,
}

impl<V> Default for ItemMap<V> {
    fn default() -> Self {
        ItemMap {
            low: Vec::new(),
            high: Vec::new(),
            far: HashMap::default(),
            len: 0,
        }
    }
}

impl<V> ItemMap<V> {
    /// The vector and index for `code`, or None for a code kept in the hash map.
    fn lane(&self, code: u32) -> Option<(&Vec<Option<V>>, usize)> {
        let (high, i) = split(code)?;
        Some((if high { &self.high } else { &self.low }, i))
    }

    fn lane_mut(&mut self, code: u32) -> Option<(&mut Vec<Option<V>>, usize)> {
        let (high, i) = split(code)?;
        Some((if high { &mut self.high } else { &mut self.low }, i))
    }

    pub fn get(&self, code: &u32) -> Option<&V> {
        match self.lane(*code) {
            Some((v, i)) => v.get(i).and_then(Option::as_ref),
            None => self.far.get(code),
        }
    }

    pub fn get_mut(&mut self, code: &u32) -> Option<&mut V> {
        if split(*code).is_none() {
            return self.far.get_mut(code);
        }
        let (v, i) = self.lane_mut(*code)?;
        v.get_mut(i).and_then(Option::as_mut)
    }

    pub fn contains_key(&self, code: &u32) -> bool {
        self.get(code).is_some()
    }

    /// Stores `value` at `code`, returning what was there.
    pub fn insert(&mut self, code: u32, value: V) -> Option<V> {
        let prev = match self.lane_mut(code) {
            Some((v, i)) => {
                if i >= v.len() {
                    v.resize_with(i + 1, || None);
                }
                v[i].replace(value)
            }
            None => self.far.insert(code, value),
        };
        self.len += prev.is_none() as usize;
        prev
    }

    pub fn remove(&mut self, code: &u32) -> Option<V> {
        let prev = match self.lane_mut(*code) {
            Some((v, i)) => v.get_mut(i).and_then(Option::take),
            None => self.far.remove(code),
        };
        self.len -= prev.is_some() as usize;
        prev
    }

    pub fn len(&self) -> usize {
        self.len
    }

    /// Empties the map, keeping its vectors' capacity.
    pub fn clear(&mut self) {
        self.low.clear();
        self.high.clear();
        self.far.clear();
        self.len = 0;
    }

    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The entries, in no particular order.
    pub fn iter(&self) -> impl Iterator<Item = (u32, &V)> {
        fn dense<V>(v: &[Option<V>], top: u32) -> impl Iterator<Item = (u32, &V)> {
            v.iter()
                .enumerate()
                .filter_map(move |(i, x)| x.as_ref().map(|x| (i as u32 | top, x)))
        }
        dense(&self.low, 0)
            .chain(dense(&self.high, TOP))
            .chain(self.far.iter().map(|(&k, v)| (k, v)))
    }
}

/// Equal when they hold the same entries, however their vectors have grown.
impl<V: PartialEq> PartialEq for ItemMap<V> {
    fn eq(&self, other: &Self) -> bool {
        self.len == other.len && self.iter().all(|(k, v)| other.get(&k) == Some(v))
    }
}

/// A set of item codes.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ItemSet(ItemMap<()>);

impl ItemSet {
    pub fn contains(&self, code: &u32) -> bool {
        self.0.contains_key(code)
    }

    /// Adds `code`; false if it was already there.
    pub fn insert(&mut self, code: u32) -> bool {
        self.0.insert(code, ()).is_none()
    }

    /// Removes `code`; false if it was not there.
    pub fn remove(&mut self, code: &u32) -> bool {
        self.0.remove(code).is_some()
    }

    pub fn len(&self) -> usize {
        self.0.len()
    }

    pub fn clear(&mut self) {
        self.0.clear()
    }

    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        /// The map behaves as a `HashMap` over codes from all three lanes.
        #[test]
        fn agrees_with_a_hash_map(ops in proptest::collection::vec((0u8..4, 0u32..40, any::<u8>()), 0..300)) {
            let mut m = ItemMap::default();
            let mut h = std::collections::HashMap::new();
            for (op, k, v) in ops {
                let code = match k % 3 {
                    0 => k,
                    1 => k | TOP,
                    _ => DENSE + k,
                };
                match op {
                    0 | 1 => prop_assert_eq!(m.insert(code, v), h.insert(code, v)),
                    2 => prop_assert_eq!(m.remove(&code), h.remove(&code)),
                    _ => prop_assert_eq!(m.get(&code), h.get(&code)),
                }
                prop_assert_eq!(m.len(), h.len());
            }
            let mut got: Vec<_> = m.iter().map(|(k, v)| (k, *v)).collect();
            let mut want: Vec<_> = h.into_iter().collect();
            got.sort();
            want.sort();
            prop_assert_eq!(got, want);
        }
    }

    #[test]
    fn equality_ignores_how_far_the_vectors_grew() {
        let mut a = ItemMap::default();
        let mut b = ItemMap::default();
        a.insert(3, 'x');
        b.insert(3, 'x');
        b.insert(900, 'y');
        assert_ne!(a, b);
        b.remove(&900);
        assert_eq!(a, b);
    }
}
