//! The audit's statistics in bounded memory: log-scale histograms, counts, groups by a flag, the
//! worst and the listed contacts, and the checks that fail.

use super::measure::{Kind, Measured, QUANTITIES};
use super::thresholds::{Thresholds, exceeds};
use serde_json::Value;
use std::collections::BTreeMap;

/// Log-scale histogram bins: [`BINS_PER_DECADE`] per decade from 10^[`LOWEST_EXPONENT`] to
/// 10^[`HIGHEST_EXPONENT`]; values below (0 included) and above are counted apart.
pub const BINS_PER_DECADE: i32 = 10;
/// Lower end of the histograms.
pub const LOWEST_EXPONENT: i32 = -18;
/// Upper end of the histograms.
pub const HIGHEST_EXPONENT: i32 = 3;
const NBINS: usize = ((HIGHEST_EXPONENT - LOWEST_EXPONENT) * BINS_PER_DECADE) as usize;

/// The distribution of one quantity in fixed memory.
#[derive(Clone, Debug, PartialEq)]
pub struct Distribution {
    /// Values seen.
    pub count: u64,
    /// Values exactly 0.
    pub zeros: u64,
    /// Smallest and largest value (when count > 0).
    pub min: f64,
    /// Largest value.
    pub max: f64,
    /// Sum (for the mean).
    pub sum: f64,
    /// Values in (0, 10^LOWEST).
    pub below: u64,
    /// Values >= 10^HIGHEST.
    pub above: u64,
    /// Values beyond the f64 range (among `above`; not in `min`, `max`, `sum`).
    pub beyond_f64: u64,
    /// Log bins.
    pub bins: Vec<u64>,
}

impl Default for Distribution {
    fn default() -> Self {
        Distribution {
            count: 0,
            zeros: 0,
            min: f64::INFINITY,
            max: f64::NEG_INFINITY,
            sum: 0.0,
            below: 0,
            above: 0,
            beyond_f64: 0,
            bins: vec![0; NBINS],
        }
    }
}

impl Distribution {
    /// The lower edge of bin k.
    pub fn edge(k: usize) -> f64 {
        10f64.powf(f64::from(LOWEST_EXPONENT) + k as f64 / f64::from(BINS_PER_DECADE))
    }

    /// Adds a value (>= 0).
    pub fn add(&mut self, x: f64) {
        if x.is_infinite() {
            // Beyond the f64 range (the text is in the contact's row): counted, and above the
            // histogram, but kept out of the minimum, maximum and mean.
            self.count += 1;
            self.beyond_f64 += 1;
            self.above += 1;
            return;
        }
        self.count += 1;
        self.min = self.min.min(x);
        self.max = self.max.max(x);
        self.sum += x;
        if x == 0.0 {
            self.zeros += 1;
        } else if x < Self::edge(0) {
            self.below += 1;
        } else if x >= Self::edge(NBINS) {
            self.above += 1;
        } else {
            let k = ((x.log10() - f64::from(LOWEST_EXPONENT)) * f64::from(BINS_PER_DECADE)).floor();
            let mut k = (k.max(0.0) as usize).min(NBINS - 1);
            // The f64 log may land one bin off at an edge: settle by comparing with the edges.
            while k > 0 && x < Self::edge(k) {
                k -= 1;
            }
            while k + 1 < NBINS && x >= Self::edge(k + 1) {
                k += 1;
            }
            self.bins[k] += 1;
        }
    }

    /// An upper bound of the q-quantile (0 < q <= 1): the upper edge of the bin that holds it
    /// (0 when it falls on an exact zero, 10^LOWEST below the bins, the maximum above them).
    pub fn quantile_bound(&self, q: f64) -> Option<f64> {
        if self.count == 0 {
            return None;
        }
        let rank = ((q * self.count as f64).ceil() as u64).clamp(1, self.count);
        let mut seen = self.zeros;
        if seen >= rank {
            return Some(0.0);
        }
        seen += self.below;
        if seen >= rank {
            return Some(Self::edge(0).min(self.max));
        }
        for (k, n) in self.bins.iter().enumerate() {
            seen += n;
            if seen >= rank {
                return Some(Self::edge(k + 1).min(self.max));
            }
        }
        Some(self.max)
    }
}

/// Counts of an audit.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Counts {
    /// Bodies.
    pub bodies: u64,
    /// Contacts the engine reports.
    pub engine_contacts: u64,
    /// Broad-phase candidate pairs (boxes touch).
    pub candidate_pairs: u64,
    /// Candidate pairs of two fixed bodies not reported (not audited).
    pub skipped_fixed_pairs: u64,
    /// Pairs evaluated exactly.
    pub pairs_evaluated: u64,
    /// Exact overlaps.
    pub exact_overlaps: u64,
    /// Exactly touching pairs (zero volume).
    pub exact_touching: u64,
    /// Matched contacts.
    pub matched: u64,
    /// Missed contacts.
    pub missed: u64,
    /// Missed contacts above the floor (counted against the limit).
    pub missed_checked: u64,
    /// Ghost contacts.
    pub ghost: u64,
    /// Flipped normals (matched contacts).
    pub flipped_normals: u64,
    /// Matched contacts whose exact normal is a fallback (angle not checked).
    pub normal_undetermined: u64,
    /// Matched contacts at or below the floor (measured, not checked).
    pub below_floor: u64,
    /// Matched contacts whose force could not be checked (no force or no k_n).
    pub force_unchecked: u64,
}

/// The statistics of a group of reported contacts (all of them, or one value of a flag).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Group {
    /// Matched contacts.
    pub matched: u64,
    /// Ghost contacts.
    pub ghost: u64,
    /// Flipped normals.
    pub flipped_normals: u64,
    /// The distributions of [`QUANTITIES`] over its matched contacts.
    pub dists: [Distribution; 4],
    /// Per quantity, checked contacts above the limit.
    pub exceeding: [u64; 4],
}

/// The ranking key of [`Top`]: (primary, secondary, pair), larger first, then the smaller pair.
pub type RankKey = (f64, f64, (usize, usize));

/// The largest items by a key, at most `cap` of them, deterministic on ties.
#[derive(Clone, Debug)]
pub struct Top {
    cap: usize,
    /// (primary, secondary, pair) and the item, best first.
    pub items: Vec<(RankKey, Measured)>,
}

impl Top {
    fn new(cap: usize) -> Top {
        Top {
            cap,
            items: Vec::new(),
        }
    }

    fn better(
        a: &(f64, f64, (usize, usize)),
        b: &(f64, f64, (usize, usize)),
    ) -> std::cmp::Ordering {
        b.0.total_cmp(&a.0)
            .then(b.1.total_cmp(&a.1))
            .then(a.2.cmp(&b.2))
    }

    fn offer(&mut self, key: RankKey, m: &Measured) {
        if self.items.len() == self.cap
            && Self::better(&key, &self.items[self.cap - 1].0) != std::cmp::Ordering::Less
        {
            return;
        }
        let at = self
            .items
            .partition_point(|(k, _)| Self::better(k, &key) == std::cmp::Ordering::Less);
        self.items.insert(at, (key, m.clone()));
        self.items.truncate(self.cap);
    }
}

/// Up to this many contacts are listed per finding (missed, ghost, flipped) in the report.
pub const LISTED: usize = 100;
/// Contacts in the worst list (each written as a case file).
pub const WORST: usize = 20;
/// Groups of a `--by` flag; further values are pooled as `(other)`.
pub const MAX_GROUPS: usize = 16;

/// Everything the report needs, in bounded memory.
#[derive(Clone, Debug)]
pub struct Summary {
    /// Counts.
    pub counts: Counts,
    /// All reported contacts.
    pub all: Group,
    /// By the value of the `--by` flag.
    pub groups: BTreeMap<String, Group>,
    /// V / V_s of the missed contacts.
    pub missed_volume: Distribution,
    /// The worst contacts: by severity (largest error / limit; a missed or ghost contact counts
    /// as a relative volume error of 1), then V / V_s, then the pair.
    pub worst: Top,
    /// Missed contacts, largest V / V_s first.
    pub missed: Top,
    /// Ghost contacts, largest reported V / V_s first.
    pub ghost: Top,
    /// Flipped normals, largest angle first.
    pub flipped: Top,
}

fn group_key(flags: Option<&str>, key: &str) -> String {
    let v: Option<Value> = flags.and_then(|f| serde_json::from_str(f).ok());
    match v.as_ref().and_then(|v| v.get(key)) {
        None => "(absent)".into(),
        Some(Value::String(s)) => s.clone(),
        Some(other) => other.to_string(),
    }
}

impl Summary {
    pub(super) fn new() -> Summary {
        Summary {
            counts: Counts::default(),
            all: Group::default(),
            groups: BTreeMap::new(),
            missed_volume: Distribution::default(),
            worst: Top::new(WORST),
            missed: Top::new(LISTED),
            ghost: Top::new(LISTED),
            flipped: Top::new(LISTED),
        }
    }

    pub(super) fn record(&mut self, m: &Measured, t: &Thresholds, by: Option<&str>) {
        let c = &mut self.counts;
        match m.kind {
            Kind::Missed => {
                c.missed += 1;
                if m.checked {
                    c.missed_checked += 1;
                }
                self.missed_volume.add(m.relative_volume);
                self.missed.offer((m.relative_volume, 0.0, m.pair), m);
            }
            Kind::Ghost => {
                c.ghost += 1;
                self.ghost.offer((m.relative_volume, 0.0, m.pair), m);
            }
            Kind::Matched => {
                c.matched += 1;
                if m.flipped {
                    c.flipped_normals += 1;
                    self.flipped
                        .offer((m.errors[2].unwrap_or(180.0), m.relative_volume, m.pair), m);
                }
                if m.errors[2].is_none() {
                    c.normal_undetermined += 1;
                }
                if !m.checked {
                    c.below_floor += 1;
                }
                if m.errors[3].is_none() {
                    c.force_unchecked += 1;
                }
            }
        }
        if m.kind != Kind::Missed {
            let key = by.map(|k| {
                let g = group_key(m.engine.as_ref().and_then(|c| c.flags.as_deref()), k);
                if self.groups.contains_key(&g) || self.groups.len() < MAX_GROUPS {
                    g
                } else {
                    "(other)".into()
                }
            });
            let mut targets: Vec<&mut Group> = vec![&mut self.all];
            if let Some(k) = key {
                targets.push(self.groups.entry(k).or_default());
            }
            for g in targets {
                match m.kind {
                    Kind::Ghost => g.ghost += 1,
                    _ => {
                        g.matched += 1;
                        if m.flipped {
                            g.flipped_normals += 1;
                        }
                        for (k, x) in m.errors.iter().enumerate() {
                            if let Some(x) = x {
                                g.dists[k].add(*x);
                                if m.checked && exceeds(*x, t.max[k]) {
                                    g.exceeding[k] += 1;
                                }
                            }
                        }
                    }
                }
            }
        }
        if m.severity > 0.0 {
            self.worst.offer((m.severity, m.relative_volume, m.pair), m);
        }
    }

    /// The checks that fail: (check, limit, observed, contacts above the limit).
    pub fn exceeded(&self, t: &Thresholds) -> Vec<(&'static str, f64, f64, u64)> {
        let mut out = Vec::new();
        for (k, q) in QUANTITIES.iter().enumerate() {
            if let (Some(l), true) = (t.max[k], self.all.exceeding[k] > 0) {
                out.push((q.0, l, self.all.dists[k].max, self.all.exceeding[k]));
            }
        }
        let c = &self.counts;
        for (name, limit, n) in [
            ("missed", t.missed, c.missed_checked),
            ("ghost", t.ghost, c.ghost),
            ("flipped_normals", t.flipped_normals, c.flipped_normals),
        ] {
            if limit.is_some_and(|l| n > l) {
                out.push((name, limit.unwrap_or(0) as f64, n as f64, n));
            }
        }
        out
    }
}

/// One line for an exceeded check of [`Summary::exceeded`].
pub fn exceeded_text(check: &str, limit: f64, observed: f64, n: u64) -> String {
    if QUANTITIES.iter().any(|q| q.0 == check) {
        format!("`{check}`: {n} contacts above the limit {limit:e} (largest {observed:e})")
    } else {
        format!("`{check}`: {n} (at most {limit} allowed)")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn histogram_bins_hold_their_values_and_quantiles_are_upper_bounds() {
        let mut d = Distribution::default();
        let xs = [0.0, 1e-20, 1e-6, 2.5e-6, 0.01, 0.5, 180.0, 1e4];
        for &x in &xs {
            d.add(x);
        }
        assert_eq!((d.count, d.zeros, d.below, d.above), (8, 1, 1, 1));
        assert_eq!((d.min, d.max), (0.0, 1e4));
        for &x in &xs[2..7] {
            let k = (0..d.bins.len())
                .find(|&k| Distribution::edge(k) <= x && x < Distribution::edge(k + 1))
                .unwrap();
            assert!(d.bins[k] >= 1, "{x} not in bin {k}");
        }
        let mut sorted = xs.to_vec();
        sorted.sort_by(f64::total_cmp);
        for q in [0.1, 0.5, 0.9, 1.0] {
            let exact = sorted[(q * 8.0_f64).ceil() as usize - 1];
            let bound = d.quantile_bound(q).unwrap();
            assert!(bound >= exact, "q {q}: {bound} < {exact}");
        }
        assert_eq!(Distribution::default().quantile_bound(0.5), None);
    }
}
