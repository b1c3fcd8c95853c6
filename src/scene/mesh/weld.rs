//! Welding corners into shared vertices in linear time: open-addressing hash tables of
//! vertex indices, keyed by the vertices' bits (`-0.0` taken as `+0.0`), so no key is
//! stored twice. One key and one hash for every weld: [`Welder`] as a loader reads,
//! [`weld_positions`] over a whole mesh (the closed-mesh test, smooth normals by position),
//! [`RecentWelder`] for vertices that carry a normal.

use glam::Vec3;

/// The bits of `v` as a key: equal keys exactly when the coordinates are equal (`-0.0` is
/// `+0.0`; NaN never reaches here, the loaders refuse it first).
pub(crate) fn key(v: Vec3) -> [u32; 3] {
    (v + Vec3::ZERO).to_array().map(f32::to_bits)
}

/// A 64-bit mix of the key's words (a multiply-xorshift, as FxHash and wyhash do).
fn hash(words: &[u32]) -> u64 {
    let mut h: u64 = 0x9E37_79B9_7F4A_7C15;
    for pair in words.chunks(2) {
        let w = u64::from(pair[0]) | (u64::from(pair.get(1).copied().unwrap_or(0)) << 32);
        h = (h ^ w).wrapping_mul(0xD6E8_FEB8_6659_FD93);
        h ^= h >> 32;
    }
    h
}

/// An exact welder: [`Welder::index`] gives every distinct key one vertex index, the first
/// corner's, in the order first seen.
pub(super) struct Welder {
    /// `(hash >> 32, index + 1)` per slot; index 0 is an empty slot.
    slots: Vec<(u32, u32)>,
    keys: Vec<[u32; 3]>,
}

impl Welder {
    /// A welder sized for about `expected` distinct keys (it grows past that).
    pub(super) fn with_capacity(expected: usize) -> Self {
        let slots = (expected.max(8) * 2).next_power_of_two();
        Welder {
            slots: vec![(0, 0); slots],
            keys: Vec::with_capacity(expected),
        }
    }

    /// How many distinct keys were seen.
    #[cfg(test)]
    pub(super) fn len(&self) -> usize {
        self.keys.len()
    }

    /// The index of `k`: the one it got when first seen, else the next free one; and
    /// whether it is new.
    pub(super) fn index(&mut self, k: [u32; 3]) -> (u32, bool) {
        let h = hash(&k);
        let mask = self.slots.len() - 1;
        let mut s = h as usize & mask;
        let tag = (h >> 32) as u32;
        loop {
            let (t, i) = self.slots[s];
            if i == 0 {
                break;
            }
            if t == tag && self.keys[i as usize - 1] == k {
                return (i - 1, false);
            }
            s = (s + 1) & mask;
        }
        let i = self.keys.len() as u32;
        self.keys.push(k);
        self.slots[s] = (tag, i + 1);
        if self.keys.len() * 2 > self.slots.len() {
            self.grow();
        }
        (i, true)
    }

    fn grow(&mut self) {
        let mut slots = vec![(0u32, 0u32); self.slots.len() * 2];
        let mask = slots.len() - 1;
        for (i, k) in self.keys.iter().enumerate() {
            let h = hash(k);
            let mut s = h as usize & mask;
            while slots[s].1 != 0 {
                s = (s + 1) & mask;
            }
            slots[s] = ((h >> 32) as u32, i as u32 + 1);
        }
        self.slots = slots;
    }
}

/// A lossy welder for vertices that carry a normal: a small direct-mapped cache of recent
/// vertices, so that corners equal in position and normal that come close together in the
/// file (the triangles of one flat face, as exporters write them) share a vertex. Never
/// merges two vertices that differ, so the picture is the unwelded one; misses only cost
/// a duplicate vertex. Its memory is fixed and fits in cache. When its first
/// [`RECENT_TRIAL`] lookups find less than one in sixteen, it stops looking (a curved mesh
/// whose facets all differ), so that such a file costs only the pushes.
pub(super) struct RecentWelder {
    slots: Vec<u32>,
    lookups: usize,
    hits: usize,
}

/// The lookups after which a [`RecentWelder`] judges whether looking pays.
const RECENT_TRIAL: usize = 1 << 16;

/// The slots of a [`RecentWelder`] (a power of two).
const RECENT_SLOTS: usize = 1 << 14;

impl RecentWelder {
    pub(super) fn new() -> Self {
        RecentWelder {
            slots: vec![u32::MAX; RECENT_SLOTS],
            lookups: 0,
            hits: 0,
        }
    }

    /// The index of the vertex `(p, n)`: one already in `positions`/`normals` when the
    /// cache remembers an equal one, else a new one pushed onto both.
    pub(super) fn index(
        &mut self,
        p: Vec3,
        n: Vec3,
        positions: &mut Vec<Vec3>,
        normals: &mut Vec<Vec3>,
    ) -> u32 {
        if self.lookups >= RECENT_TRIAL && self.hits * 16 < self.lookups {
            positions.push(p);
            normals.push(n);
            return positions.len() as u32 - 1;
        }
        self.lookups += 1;
        let (kp, kn) = (key(p), key(n));
        let words = [kp[0], kp[1], kp[2], kn[0], kn[1], kn[2]];
        let s = hash(&words) as usize & (RECENT_SLOTS - 1);
        let i = self.slots[s];
        if let (Some(&q), Some(&m)) = (positions.get(i as usize), normals.get(i as usize))
            && key(q) == kp
            && key(m) == kn
        {
            self.hits += 1;
            return i;
        }
        let i = positions.len() as u32;
        positions.push(p);
        normals.push(n);
        self.slots[s] = i;
        i
    }
}

/// Per position, the id of its distinct position (ids in first-seen order), and how many
/// there are. An open-addressing table (linear probing, load at most 1/2) of slots
/// `tag << 32 | id + 1` (0 is empty), sized for `expected` distinct positions and grown
/// past them; the keys apart, by id, so a slot is 8 bytes and a key is read only when its
/// 32-bit tag matches.
pub(crate) fn weld_positions(positions: &[Vec3], expected: usize) -> (Vec<u32>, usize) {
    let mut slots = vec![0u64; (expected.max(8) * 2).next_power_of_two()];
    let mut mask = slots.len() - 1;
    let mut keys: Vec<[u32; 3]> = Vec::with_capacity(expected);
    let mut ids = Vec::with_capacity(positions.len());
    // The last key seen per front slot (other hash bits than the table's), with its id:
    // a cache of the recent keys (corners of one position come close together) that
    // stays in the core's cache, where the table's slots are spread over many pages.
    let mut front = vec![([0u32; 3], u32::MAX); FRONT];
    // A block's keys, hashes and cache hits first, and a read of each key's first slot,
    // all at once: the table's cache misses overlap instead of coming one after the other
    // (reading only the slots of the keys the cache lacks measured no better).
    let mut touched = 0u64;
    for block in positions.chunks(BLOCK) {
        let mut hashed = [([0u32; 3], 0u64, u32::MAX); BLOCK];
        for (khf, &p) in hashed.iter_mut().zip(block) {
            let k = key(p);
            let h = hash(&k);
            let f = front[(h >> 40) as usize & (FRONT - 1)];
            let hit = if f.0 == k { f.1 } else { u32::MAX };
            touched ^= slots[h as usize & mask];
            *khf = (k, h, hit);
        }
        for &(k, h, hit) in &hashed[..block.len()] {
            if hit != u32::MAX {
                ids.push(hit);
                continue;
            }
            let f = &mut front[(h >> 40) as usize & (FRONT - 1)];
            if f.1 != u32::MAX && f.0 == k {
                ids.push(f.1);
                continue;
            }
            let tag = h >> 32;
            let mut s = h as usize & mask;
            let id = loop {
                let slot = slots[s];
                if slot == 0 {
                    let id = keys.len() as u32;
                    keys.push(k);
                    slots[s] = tag << 32 | u64::from(id + 1);
                    if keys.len() * 2 > slots.len() {
                        slots = vec![0u64; slots.len() * 2];
                        mask = slots.len() - 1;
                        for (i, &k) in keys.iter().enumerate() {
                            let h = hash(&k);
                            let mut s = h as usize & mask;
                            while slots[s] != 0 {
                                s = (s + 1) & mask;
                            }
                            slots[s] = (h >> 32) << 32 | (i as u64 + 1);
                        }
                    }
                    break id;
                }
                if slot >> 32 == tag && keys[(slot as u32 - 1) as usize] == k {
                    break slot as u32 - 1;
                }
                s = (s + 1) & mask;
            };
            *f = (k, id);
            ids.push(id);
        }
    }
    std::hint::black_box(touched);
    (ids, keys.len())
}

/// The positions [`weld_positions`] hashes ahead of looking them up.
const BLOCK: usize = 16;

/// The slots of [`weld_positions`]'s cache of recent keys (a power of two; 512 KiB).
const FRONT: usize = 1 << 15;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn equal_keys_share_an_index_in_first_seen_order() {
        let mut w = Welder::with_capacity(2);
        let pts = [
            Vec3::X,
            Vec3::Y,
            Vec3::X,
            Vec3::new(0.0, -0.0, 1.0),
            Vec3::Z,
            Vec3::Y,
        ];
        let got: Vec<(u32, bool)> = pts.iter().map(|&p| w.index(key(p))).collect();
        assert_eq!(
            got,
            [
                (0, true),
                (1, true),
                (0, false),
                (2, true),
                (2, false),
                (1, false)
            ]
        );
        assert_eq!(w.len(), 3);
    }

    #[test]
    fn growing_keeps_every_index() {
        let mut w = Welder::with_capacity(1);
        for i in 0..10_000 {
            assert_eq!(w.index(key(Vec3::new(i as f32, 0.5, -1.0))), (i, true));
        }
        for i in (0..10_000).rev() {
            assert_eq!(w.index(key(Vec3::new(i as f32, 0.5, -1.0))), (i, false));
        }
    }

    #[test]
    fn recent_welder_merges_only_equal_vertices() {
        let mut w = RecentWelder::new();
        let (mut p, mut n) = (Vec::new(), Vec::new());
        let a = w.index(Vec3::X, Vec3::Z, &mut p, &mut n);
        let b = w.index(Vec3::X, Vec3::Y, &mut p, &mut n);
        let c = w.index(Vec3::X, Vec3::Z, &mut p, &mut n);
        let d = w.index(Vec3::X, Vec3::Y, &mut p, &mut n);
        assert_eq!([a, b, c, d], [0, 1, 0, 1]);
        assert_eq!(p.len(), 2);
    }
}
