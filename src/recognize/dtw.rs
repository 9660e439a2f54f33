//! Dynamic Time Warping between two multivariate sequences.
//!
//! ## Algorithm
//! Let a_1..a_n and b_1..b_m be sequences of F-dimensional samples and
//! c(i, j) a per-sample cost. The accumulated cost is
//!
//! ```text
//! D(0, 0) = 0,   D(i, 0) = D(0, j) = ∞   (i, j ≥ 1),
//! D(i, j) = c(i, j) + min(D(i−1, j−1), D(i−1, j), D(i, j−1)),
//! ```
//!
//! and the DTW distance is D(n, m): the least total cost of a warping path
//! from (1, 1) to (n, m) in steps (1, 1), (1, 0) and (0, 1) (Sakoe and
//! Chiba's symmetric form without slope weights). Two costs are offered
//! ([`Cost`]):
//!
//! - [`Cost::Euclidean`] (the default): c = ‖a_i − b_j‖₂ and the distance is
//!   D(n, m), the sum of the Euclidean distances along the best path. This
//!   is the definition of the lab's recognizer (`CgdaRecognitionLib`, which
//!   calls Aquila's `Dtw` with its Euclidean distance), and of
//!   `dtaidistance`'s `inner_dist="euclidean"` and `tslearn`'s
//!   `dtw_path_from_metric(metric="euclidean")`.
//! - [`Cost::SquaredEuclidean`]: c = ‖a_i − b_j‖₂² and the distance is
//!   √D(n, m), the definition of `dtaidistance`'s default and of
//!   `tslearn.metrics.dtw`. The best path under it can differ from the
//!   Euclidean one.
//!
//! **Sakoe–Chiba band.** With a radius w (in samples), cell (i, j) is
//! allowed only if −w − max(0, n − m) ≤ j − i ≤ w + max(0, m − n): for
//! equal lengths |i − j| ≤ w, and for unequal lengths the band is widened
//! on the side of the longer sequence so that (n, m) stays reachable. This
//! is `tslearn`'s `sakoe_chiba_radius = w` and `dtaidistance`'s
//! `window = w + 1`.
//!
//! **Memory.** Only two rows of D are kept, each m + 1 values: [`Dtw`]
//! owns them and reuses them from call to call, so repeated distances
//! allocate nothing once the rows are as long as the longest `b`.
//!
//! ## References
//! - H. Sakoe, S. Chiba, "Dynamic programming algorithm optimization for
//!   spoken word recognition", IEEE Transactions on Acoustics, Speech, and
//!   Signal Processing 26(1), 1978.
//! - S. Morante, J. G. Victores, A. Jardón, C. Balaguer, "Action effect
//!   generalization, recognition and execution through Continuous
//!   Goal-Directed Actions", ICRA 2014 (recognition by DTW).
//! - `dtaidistance` (`dtw_ndim.distance`) and `tslearn`
//!   (`metrics.dtw`, `metrics.dtw_path_from_metric`): the references of
//!   the golden tests (`tools/dtw_golden.py`).

use crate::error::{Error, Result};

/// The per-sample cost of a DTW (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Cost {
    /// ‖a_i − b_j‖₂, summed along the path.
    #[default]
    Euclidean,
    /// ‖a_i − b_j‖₂², summed along the path; the distance is the sum's
    /// square root.
    SquaredEuclidean,
}

/// A DTW calculator: the cost, the band and the two rows it reuses.
#[derive(Debug, Clone, Default)]
pub struct Dtw {
    cost: Cost,
    window: Option<usize>,
    previous: Vec<f64>,
    current: Vec<f64>,
}

impl Dtw {
    /// A calculator with `cost` and an optional Sakoe–Chiba radius in
    /// samples (`None`: no band).
    #[must_use]
    pub fn new(cost: Cost, window: Option<usize>) -> Self {
        Self {
            cost,
            window,
            previous: Vec::new(),
            current: Vec::new(),
        }
    }

    /// The per-sample cost.
    #[must_use]
    pub fn cost(&self) -> Cost {
        self.cost
    }

    /// The Sakoe–Chiba radius in samples, if any.
    #[must_use]
    pub fn window(&self) -> Option<usize> {
        self.window
    }

    /// The DTW distance between `a` and `b`, each row-major with `width`
    /// values per sample (see the module docs).
    ///
    /// # Errors
    /// [`Error::InvalidValue`] for a zero width, an empty sequence, or a
    /// length that is not a whole number of samples.
    pub fn distance(&mut self, a: &[f64], b: &[f64], width: usize) -> Result<f64> {
        let n = samples(a, width, "the first DTW sequence")?;
        let m = samples(b, width, "the second DTW sequence")?;
        if self.previous.len() < m + 1 {
            self.previous.resize(m + 1, f64::INFINITY);
            self.current.resize(m + 1, f64::INFINITY);
        }
        // Band limits on j − i, 0-based: [−below, above].
        let (below, above) = match self.window {
            Some(w) => (w + n.saturating_sub(m), w + m.saturating_sub(n)),
            None => (n, m),
        };
        let (mut prev, mut cur) = (&mut self.previous[..=m], &mut self.current[..=m]);
        prev.fill(f64::INFINITY);
        prev[0] = 0.0;
        for i in 0..n {
            cur.fill(f64::INFINITY);
            let ai = &a[i * width..(i + 1) * width];
            let lo = i.saturating_sub(below);
            let hi = (i + above).min(m - 1);
            for j in lo..=hi {
                let bj = &b[j * width..(j + 1) * width];
                let squared: f64 = ai.iter().zip(bj).map(|(x, y)| (x - y) * (x - y)).sum();
                let c = match self.cost {
                    Cost::Euclidean => squared.sqrt(),
                    Cost::SquaredEuclidean => squared,
                };
                // cur[j + 1] is D(i + 1, j + 1); prev is row i.
                cur[j + 1] = c + prev[j].min(prev[j + 1]).min(cur[j]);
            }
            std::mem::swap(&mut prev, &mut cur);
        }
        let total = prev[m];
        Ok(match self.cost {
            Cost::Euclidean => total,
            Cost::SquaredEuclidean => total.sqrt(),
        })
    }
}

/// The DTW distance between `a` and `b` (row-major, `width` values per
/// sample) with a fresh [`Dtw`]; for many distances keep one [`Dtw`].
///
/// # Errors
/// As [`Dtw::distance`].
pub fn distance(
    a: &[f64],
    b: &[f64],
    width: usize,
    cost: Cost,
    window: Option<usize>,
) -> Result<f64> {
    Dtw::new(cost, window).distance(a, b, width)
}

fn samples(values: &[f64], width: usize, what: &str) -> Result<usize> {
    if width == 0 {
        return Err(Error::InvalidValue {
            name: what.into(),
            message: "has zero values per sample".into(),
        });
    }
    if values.is_empty() || !values.len().is_multiple_of(width) {
        return Err(Error::InvalidValue {
            name: what.into(),
            message: format!(
                "has {} values, which is not a positive whole number of samples of {width}",
                values.len()
            ),
        });
    }
    Ok(values.len() / width)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::Rng;
    use proptest::prelude::*;

    /// Golden values from `dtaidistance` and `tslearn` (which agree on
    /// each case): see `tools/dtw_golden.py`.
    #[test]
    fn matches_dtaidistance_and_tslearn() {
        let golden: serde_json::Value = serde_json::from_str(include_str!(
            "../../tests/fixtures/recognize/dtw_golden.json"
        ))
        .unwrap();
        let cases = golden["cases"].as_array().unwrap();
        assert!(cases.len() >= 20, "{} cases", cases.len());
        let mut dtw = Dtw::default();
        for case in cases {
            let width = case["width"].as_u64().unwrap() as usize;
            let a: Vec<f64> = serde_json::from_value(case["a"].clone()).unwrap();
            let b: Vec<f64> = serde_json::from_value(case["b"].clone()).unwrap();
            let window = case["window"].as_u64().map(|w| w as usize);
            for (cost, key) in [
                (Cost::Euclidean, "euclidean"),
                (Cost::SquaredEuclidean, "squared_euclidean"),
            ] {
                let expected = case[key].as_f64().unwrap();
                dtw = Dtw::new(cost, window).reuse(dtw);
                let got = dtw.distance(&a, &b, width).unwrap();
                assert!(
                    (got - expected).abs() <= 1e-9 * expected.abs().max(1.0),
                    "{} {key}: {got} vs {expected}",
                    case["name"]
                );
            }
        }
    }

    impl Dtw {
        /// This calculator's settings with `other`'s rows (the rows'
        /// contents never carry over between distances).
        fn reuse(mut self, other: Self) -> Self {
            self.previous = other.previous;
            self.current = other.current;
            self
        }
    }

    #[test]
    fn hand_computed_one_dimensional() {
        // a = 0 1 2, b = 0 2: the path (1,1) (2,1)|(2,2) (3,2) costs
        // 0 + 1 + 0 = 1 (|1−0| or |1−2|).
        let d = distance(&[0.0, 1.0, 2.0], &[0.0, 2.0], 1, Cost::Euclidean, None).unwrap();
        assert_eq!(d, 1.0);
        let d = distance(
            &[0.0, 1.0, 2.0],
            &[0.0, 2.0],
            1,
            Cost::SquaredEuclidean,
            None,
        )
        .unwrap();
        assert_eq!(d, 1.0);
    }

    #[test]
    fn a_zero_band_is_the_sample_by_sample_sum() {
        let mut rng = Rng::new(7);
        let a: Vec<f64> = (0..30).map(|_| rng.normal()).collect();
        let b: Vec<f64> = (0..30).map(|_| rng.normal()).collect();
        let lockstep: f64 = a
            .chunks(3)
            .zip(b.chunks(3))
            .map(|(x, y)| {
                x.iter()
                    .zip(y)
                    .map(|(p, q)| (p - q) * (p - q))
                    .sum::<f64>()
                    .sqrt()
            })
            .sum();
        let d = distance(&a, &b, 3, Cost::Euclidean, Some(0)).unwrap();
        assert!((d - lockstep).abs() < 1e-12, "{d} vs {lockstep}");
        // Unconstrained warping can only do better.
        assert!(distance(&a, &b, 3, Cost::Euclidean, None).unwrap() < d);
    }

    #[test]
    fn bad_shapes_are_errors() {
        for (a, b, width) in [
            (&[][..], &[1.0][..], 1),
            (&[1.0][..], &[][..], 1),
            (&[1.0, 2.0, 3.0][..], &[1.0, 2.0][..], 2),
            (&[1.0][..], &[1.0][..], 0),
        ] {
            let e = distance(a, b, width, Cost::Euclidean, None).unwrap_err();
            assert!(matches!(e, Error::InvalidValue { .. }), "{e}");
        }
    }

    fn sequence() -> impl Strategy<Value = Vec<f64>> {
        (1usize..25).prop_flat_map(|n| prop::collection::vec(-100.0f64..100.0, n * 2))
    }

    proptest! {
        #[test]
        fn symmetric_zero_on_itself_and_narrowing_never_helps(
            a in sequence(), b in sequence(), w in 0usize..6
        ) {
            let mut dtw = Dtw::new(Cost::Euclidean, None);
            let ab = dtw.distance(&a, &b, 2).unwrap();
            let ba = dtw.distance(&b, &a, 2).unwrap();
            prop_assert!((ab - ba).abs() <= 1e-9 * ab.max(1.0), "{} vs {}", ab, ba);
            prop_assert_eq!(dtw.distance(&a, &a, 2).unwrap(), 0.0);
            let banded = distance(&a, &b, 2, Cost::Euclidean, Some(w)).unwrap();
            prop_assert!(banded.is_finite());
            prop_assert!(banded >= ab - 1e-9 * ab.max(1.0), "{} < {}", banded, ab);
        }
    }
}
