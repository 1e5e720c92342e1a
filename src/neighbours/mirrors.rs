//! The mirror index of a neighbour list: for each entry (i, j) of a fluid
//! neighbour j < i, the index of the entry (j, i) in j's row, where the
//! symmetric force pass (`crate::symmetric_pass`) stores the pair's shared part.
//! Kept apart from the list and filled on demand, once per build, so that the
//! pass can fill it on one thread while the others start on the pairs (only the
//! pass's gather reads it).

use super::NeighbourList;
use crate::memory::vec_bytes;

/// [`Mirrors::index`] of an entry that has none.
pub const NO_MIRROR: u32 = u32::MAX;

/// The mirror index of one list build, and the buffers that make it.
#[derive(Debug, Clone, Default)]
pub struct Mirrors {
    index: Vec<u32>,
    /// Next unfilled entry (i, j < i) of each row.
    cursor: Vec<u32>,
    /// [`NeighbourList::build_id`] of the lists [`Self::index`] is for.
    of_build: Option<u64>,
}

impl Mirrors {
    /// Whether [`Self::index`] is that of `nl`'s present lists.
    pub fn is_current(&self, nl: &NeighbourList) -> bool {
        self.of_build == Some(nl.build_id())
    }

    /// Make [`Self::index`] that of `nl`'s present lists (nothing to do if it
    /// is), by one pass over the rows: the lists are symmetric (j is in i's
    /// list exactly when i is in j's, the test |r_i − r_j|² < radius² being
    /// exact under the swap) and each fluid part ascending, so visiting the rows
    /// j = 0, 1, … in turn, each from its first neighbour above j (by
    /// bisection), meets the entries (j, i), j < i, in the order in which i's
    /// list holds (i, j).
    pub fn update(&mut self, nl: &NeighbourList) {
        if self.is_current(nl) {
            return;
        }
        let (n, items) = (nl.len(), nl.items());
        self.index.clear();
        self.index.resize(items.len(), NO_MIRROR);
        self.cursor.clear();
        self.cursor.extend((0..n).map(|i| nl.offset(i) as u32));
        for j in 0..n {
            let (from, row) = (nl.offset(j), nl.fluid(j));
            let above = row.partition_point(|&i| i as usize <= j);
            for (k, &i) in (from + above..).zip(&row[above..]) {
                let c = &mut self.cursor[i as usize];
                debug_assert_eq!(items[*c as usize] as usize, j, "neighbour lists are symmetric");
                self.index[*c as usize] = k as u32;
                *c += 1;
            }
        }
        self.of_build = Some(nl.build_id());
    }

    /// Per entry of [`NeighbourList::items`] (as last [`Self::update`]d): for
    /// (i, j) with j a fluid neighbour below i, the index of (j, i);
    /// [`NO_MIRROR`] otherwise.
    pub fn index(&self) -> &[u32] {
        &self.index
    }

    pub fn heap_bytes(&self) -> usize {
        vec_bytes(&self.index) + vec_bytes(&self.cursor)
    }
}
