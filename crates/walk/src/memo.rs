//! The walks a fitness made lately, so that the checks after a generation's walks (the keep
//! check's nominal walk, a second engine's comparison with Rapier's distance) reuse them: a walk
//! is a pure function of its genes, course, perturbed run and physics step, so a stored one is
//! the walk made again, bit for bit.

use std::collections::{HashMap, VecDeque};
use std::sync::Mutex;

use cpg_core::{CpgParams, GENE_COUNT};
use nao_sim::WalkMetrics;

/// How many walks are kept: a few generations of a paper-sized population, with their checks.
pub const MEMO_CAPACITY: usize = 4096;

/// Which walk: the CPG's parameters (their bits), the course's index, the perturbed run (0:
/// nominal) and the physics step's bits if it is not the search's own (the keep check's finer
/// step).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct WalkKey {
    genes: [u32; GENE_COUNT],
    course: usize,
    run: usize,
    dt: Option<u32>,
}

impl WalkKey {
    /// The key of run `run` of `params` on course `course`, at the physics step `dt` if it is
    /// not the search's.
    pub fn new(params: CpgParams, course: usize, run: usize, dt: Option<f32>) -> Self {
        Self {
            genes: params.genes().map(f32::to_bits),
            course,
            run,
            dt: dt.map(f32::to_bits),
        }
    }
}

#[derive(Debug, Default)]
struct Walks {
    metrics: HashMap<WalkKey, WalkMetrics>,
    /// Oldest first, to forget the oldest beyond [`MEMO_CAPACITY`].
    order: VecDeque<WalkKey>,
}

/// The last [`MEMO_CAPACITY`] walks' metrics (without their torso path, which is most of a
/// walk's memory), shared by the threads that evaluate one fitness. A clone starts empty, as
/// the clone of a fitness may be changed to walk otherwise.
#[derive(Debug, Default)]
pub struct WalkMemo(Mutex<Walks>);

impl Clone for WalkMemo {
    fn clone(&self) -> Self {
        Self::default()
    }
}

impl WalkMemo {
    /// The metrics of the walk `key`, if it was made lately.
    pub fn get(&self, key: &WalkKey) -> Option<WalkMetrics> {
        self.0.lock().ok()?.metrics.get(key).cloned()
    }

    /// Keeps the metrics of the walk `key`, but its torso path.
    pub fn insert(&self, key: WalkKey, mut metrics: WalkMetrics) {
        metrics.torso_path = Vec::new();
        let Ok(mut walks) = self.0.lock() else {
            return;
        };
        if walks.metrics.insert(key, metrics).is_none() {
            walks.order.push_back(key);
        }
        while walks.order.len() > MEMO_CAPACITY {
            if let Some(old) = walks.order.pop_front() {
                walks.metrics.remove(&old);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn metrics(distance_m: f64) -> WalkMetrics {
        WalkMetrics {
            distance_m,
            torso_path: vec![[0.0; 4]; 1600],
            ..crate::fitness::tests::metrics(0.0, 0)
        }
    }

    #[test]
    fn a_walk_is_found_by_its_genes_course_run_and_step_and_the_oldest_are_forgotten() {
        let memo = WalkMemo::default();
        let params = CpgParams::TABLE_4;
        let key = |run, dt| WalkKey::new(params, 0, run, dt);
        memo.insert(key(0, None), metrics(1.0));
        memo.insert(key(0, Some(0.001)), metrics(2.0));
        let found = memo.get(&key(0, None)).unwrap();
        assert_eq!(found.distance_m, 1.0);
        assert!(found.torso_path.is_empty(), "the path is not kept");
        assert_eq!(memo.get(&key(0, Some(0.001))).unwrap().distance_m, 2.0);
        assert!(memo.get(&key(1, None)).is_none());
        assert!(memo.get(&WalkKey::new(params, 1, 0, None)).is_none());
        let mut genes = params.genes();
        genes[3] = f32::from_bits(genes[3].to_bits() + 1);
        let other = CpgParams::new(genes).unwrap();
        assert!(memo.get(&WalkKey::new(other, 0, 0, None)).is_none());
        for run in 1..=MEMO_CAPACITY {
            memo.insert(key(run, None), metrics(run as f64));
        }
        assert!(memo.get(&key(0, None)).is_none(), "the oldest is forgotten");
        assert!(memo.get(&key(0, Some(0.001))).is_none());
        assert_eq!(
            memo.get(&key(MEMO_CAPACITY, None)).unwrap().distance_m,
            MEMO_CAPACITY as f64
        );
        assert_eq!(memo.0.lock().unwrap().order.len(), MEMO_CAPACITY);
        assert!(
            memo.clone().get(&key(MEMO_CAPACITY, None)).is_none(),
            "a clone starts empty"
        );
    }
}
