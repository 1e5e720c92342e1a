//! Brute-force O(N²) neighbour search: the oracle for the cell list.

/// Indices j ≠ i with |r_i − r_j|² < radius², ascending.
pub fn neighbours(i: usize, x: &[f64], z: &[f64], radius: f64) -> Vec<u32> {
    let r2 = radius * radius;
    (0..x.len())
        .filter(|&j| j != i)
        .filter(|&j| {
            let dx = x[i] - x[j];
            let dz = z[i] - z[j];
            dx * dx + dz * dz < r2
        })
        .map(|j| j as u32)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::neighbours::NeighbourList;
    use crate::particles::{Particles, Phase};

    /// Deterministic LCG for test layouts (no external RNG needed).
    struct Lcg(u64);
    impl Lcg {
        fn next(&mut self) -> f64 {
            self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (self.0 >> 11) as f64 / (1u64 << 53) as f64
        }
    }

    fn check(p: &Particles, range: f64, skin: f64) {
        let mut nl = NeighbourList::new(range, skin);
        nl.build(p);
        for i in 0..p.n_fluid {
            let bf = neighbours(i, &p.x, &p.z, range + skin);
            assert_eq!(nl.list(i), &bf[..], "particle {i}");
            let nf = nl.fluid(i).len();
            assert!(nl.fluid(i).iter().all(|&j| (j as usize) < p.n_fluid));
            assert!(nl.walls(i).iter().all(|&j| (j as usize) >= p.n_fluid));
            assert_eq!(nf + nl.walls(i).len(), bf.len());
        }
        // every fluid pair (i, j), j < i, knows where (j, i) is
        let mut index = crate::neighbours::Mirrors::default();
        assert!(!index.is_current(&nl));
        index.update(&nl);
        assert!(index.is_current(&nl));
        let (items, mirrors) = (nl.items(), index.index());
        let owners: Vec<u32> = (0..p.n_fluid).flat_map(|i| std::iter::repeat_n(i as u32, nl.list(i).len())).collect();
        let mut mirrored = 0;
        for k in 0..items.len() {
            let (i, j) = (owners[k], items[k]);
            if (j as usize) < p.n_fluid && j < i {
                let m = mirrors[k] as usize;
                assert_eq!((owners[m], items[m]), (j, i), "entry {k}");
                mirrored += 1;
            } else {
                assert_eq!(mirrors[k], crate::neighbours::NO_MIRROR, "entry {k}");
            }
        }
        let fluid: usize = (0..p.n_fluid).map(|i| nl.fluid(i).len()).sum();
        assert_eq!(2 * mirrored, fluid, "half the fluid entries are mirrors");
        // per-entry buffers cut into tasks of 3 rows: each task's slots are its rows'
        // entries, in order; an empty buffer stays empty
        let (mut a, mut b) = (vec![0u8; items.len()], Vec::<u8>::new());
        let tasks = nl.row_tasks(3, &mut a, &mut b);
        assert_eq!(tasks.len(), p.n_fluid.div_ceil(3));
        let mut at = 0;
        for (first, ta, tb) in &tasks {
            assert_eq!((nl.offset(*first), ta.len()), (at, nl.offset((first + 3).min(p.n_fluid)) - at));
            assert!(tb.is_empty());
            at += ta.len();
        }
        assert_eq!(at, items.len());
        // a new build (a clone's too) makes the index stale; updated, it is that build's
        let mut late = nl.clone();
        assert!(index.is_current(&late));
        late.build(p);
        assert!(!index.is_current(&late) && !index.is_current(&NeighbourList::new(range, skin)));
        let before = index.index().to_vec();
        index.update(&late);
        assert!(index.is_current(&late) && !index.is_current(&nl));
        assert_eq!(index.index(), &before[..]);
    }

    #[test]
    fn random_layout_matches_brute_force() {
        let mut rng = Lcg(42);
        let mut p = Particles::default();
        for _ in 0..600 {
            p.push_fluid(rng.next(), rng.next() * 0.7, 1000.0, 1.0, Phase::Water);
        }
        for k in 0..50 {
            p.push_wall(k as f64 * 0.02, -0.01, 0.0, 1.0);
        }
        check(&p, 0.052, 0.0);
        check(&p, 0.052, 0.013);
        check(&p, 0.2, 0.0);
    }

    #[test]
    fn lattice_with_points_on_cell_edges_matches_brute_force() {
        // Spacing = range/2 exactly: many pairs sit exactly at the cutoff and many
        // points exactly on cell edges (x = k·size).
        let range = 0.04;
        let mut p = Particles::default();
        for i in 0..30 {
            for j in 0..20 {
                p.push_fluid(i as f64 * 0.02, j as f64 * 0.02, 1000.0, 1.0, Phase::Water);
            }
        }
        for k in 0..30 {
            p.push_wall(k as f64 * 0.02, -0.02, 0.0, 1.0);
        }
        check(&p, range, 0.0);
        check(&p, 0.02, 0.0);
        check(&p, 0.0285, 0.0);
    }

    #[test]
    fn skin_rebuild_is_triggered_by_motion() {
        let mut p = Particles::default();
        for i in 0..10 {
            p.push_fluid(i as f64 * 0.01, 0.0, 1000.0, 1.0, Phase::Water);
        }
        let mut nl = NeighbourList::new(0.026, 0.004);
        nl.build(&p);
        assert!(!nl.update(&p));
        p.x[3] += 0.0019;
        assert!(!nl.update(&p));
        p.x[3] += 0.0002;
        assert!(nl.update(&p));
        assert_eq!(nl.builds, 2);
    }
}
