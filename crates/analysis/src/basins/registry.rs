//! The attractors found so far, with an index from cells to attractors.

use crate::basins::attractor::{Attractor, Cell};
use crate::basins::cells::{CellSet, cells_of, features, neighbours, recurrent, same_attractor};
use crate::basins::options::FeatureMatching;
use std::collections::HashMap;

/// The attractors found so far, with an index from cells to attractors.
pub(crate) struct Registry<const N: usize> {
    pub(crate) attractors: Vec<Attractor<N>>,
    pub(crate) sets: Vec<CellSet<N>>,
    pub(crate) owners: HashMap<Cell<N>, Vec<usize>>,
    pub(crate) matching: Option<FeatureMatching>,
}

impl<const N: usize> Registry<N> {
    pub(crate) fn new(matching: Option<FeatureMatching>) -> Self {
        Self {
            attractors: Vec::new(),
            sets: Vec::new(),
            owners: HashMap::new(),
            matching,
        }
    }

    /// A discovery sample: by features if matching is on and it is not
    /// recurrent, else by cells.
    pub(crate) fn merge_sample(
        &mut self,
        points: Vec<[f64; N]>,
        x0: [f64; N],
        side: f64,
        discovered: bool,
    ) -> usize {
        if self.matching.is_some() && !recurrent(&points, side) {
            let f = features(&points);
            self.merge_features(f, points, x0, side, discovered)
        } else {
            self.merge_cells(points, x0, side, discovered)
        }
    }

    /// The first feature attractor (lowest id) within the tolerance of `f`
    /// in every feature.
    pub(crate) fn find_features(&self, f: &[f64]) -> Option<usize> {
        let tol = self.matching.map_or(0.0, |m| m.tolerance);
        self.attractors
            .iter()
            .find(|a| {
                a.features.as_ref().is_some_and(|g| {
                    g.len() == f.len() && g.iter().zip(f).all(|(a, b)| (a - b).abs() <= tol)
                })
            })
            .map(|a| a.id)
    }

    /// Group a feature vector with the first feature attractor (lowest id)
    /// within the tolerance in every feature ([`find_features`](Self::find_features)), or start a new one.
    pub(crate) fn merge_features(
        &mut self,
        f: Vec<f64>,
        points: Vec<[f64; N]>,
        x0: [f64; N],
        side: f64,
        discovered: bool,
    ) -> usize {
        if let Some(id) = self.find_features(&f) {
            return id;
        }
        let id = self.attractors.len();
        self.attractors.push(Attractor {
            id,
            cells: cells_of(&points, side),
            sample: points,
            found_from: x0,
            discovered,
            features: Some(f),
        });
        self.sets.push(CellSet::new(Vec::new(), 0));
        id
    }

    /// Merge a sample (section points, from `x0`) by the rule of step 1
    /// ([`same_attractor`]);
    /// returns its id. Only attractors with a cell near the sample's are
    /// compared, lowest id first.
    pub(crate) fn merge_cells(
        &mut self,
        points: Vec<[f64; N]>,
        x0: [f64; N],
        side: f64,
        discovered: bool,
    ) -> usize {
        let sample = CellSet::new(cells_of(&points, side), points.len());
        let mut candidates: Vec<usize> = sample
            .cells
            .iter()
            .flat_map(neighbours)
            .filter_map(|n| self.owners.get(&n))
            .flatten()
            .copied()
            .collect();
        candidates.sort_unstable();
        candidates.dedup();
        let id = match candidates
            .into_iter()
            .find(|&id| same_attractor(&self.sets[id], &sample))
        {
            Some(id) => {
                let set = &mut self.sets[id];
                for c in &sample.cells {
                    if set.set.insert(*c) {
                        set.cells.push(*c);
                        self.owners.entry(*c).or_default().push(id);
                    }
                }
                set.cells.sort_unstable();
                set.points += sample.points;
                self.attractors[id].cells = set.cells.clone();
                return id;
            }
            None => self.attractors.len(),
        };
        for c in &sample.cells {
            self.owners.entry(*c).or_default().push(id);
        }
        self.attractors.push(Attractor {
            id,
            cells: sample.cells.clone(),
            sample: points,
            found_from: x0,
            discovered,
            features: None,
        });
        self.sets.push(sample);
        id
    }
}
