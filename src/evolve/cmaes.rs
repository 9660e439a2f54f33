//! A (μ/μ_w, λ)-CMA-ES: the optimizer of the evolutionary engines.
//!
//! ## Algorithm
//! The search distribution is N(m, σ²C). Each generation samples λ
//! candidates x_k = m + σ B D z_k (C = B D² Bᵀ, z_k ~ N(0, I)) in
//! [`Cmaes::ask`]; [`Cmaes::tell`] sorts them by their values (lowest
//! first, ties in the order given) and updates, with y = m' − m:
//! - the mean, m' = Σ_{i≤μ} w_i x_{i:λ};
//! - the step-size path, p_σ ← (1 − c_σ) p_σ + √(c_σ(2 − c_σ)μ_eff) C^{−1/2} y / σ;
//! - h_σ = [‖p_σ‖² / n / (1 − (1 − c_σ)^{2g}) < 2 + 4/(n + 1)], g the
//!   generations told so far;
//! - the covariance path, p_c ← (1 − c_c) p_c + h_σ √(c_c(2 − c_c)μ_eff) y / σ;
//! - C ← (1 − c₁ₐ − c_μ Σw) C + c₁ p_c p_cᵀ + c_μ Σ_i w_i (x_{i:λ} − m)(x_{i:λ} − m)ᵀ / σ²,
//!   with c₁ₐ = c₁(1 − (1 − h_σ) c_c (2 − c_c));
//! - σ ← σ exp(min(1, c_σ/d_σ (‖p_σ‖²/n − 1)/2)).
//!
//! The parameters are Hansen's ([`Parameters::new`]): λ = 4 + ⌊3 ln n⌋,
//! μ = ⌊λ/2⌋, w_i ∝ ln(λ/2 + ½) − ln i, and c_c, c_σ, c₁, c_μ, d_σ as
//! in his `purecma`. C is decomposed lazily, as there: only when more
//! than ½ λ / (n (c₁ + c_μ)) evaluations were told since the last
//! decomposition; C^{−1/2} in the path is the last decomposition's.
//!
//! ## Interpretation
//! The step-size update is the squared-length form of `purecma`
//! (‖p_σ‖²/n − 1, halved), not the tutorial's ‖p_σ‖/E‖N(0, I)‖ − 1: the two
//! agree to first order, and the squared form is the one its author ships
//! as the minimal reference. Bounds are not this module's business: the
//! engines repair the candidates they evaluate (see the module docs of
//! [`super`]).
//!
//! ## Checked against
//! `tools/cmaes_golden.py` runs `purecma` (cma 4.6) on the sphere,
//! Rosenbrock, Rastrigin and an ellipsoid, in 2 to 8 dimensions; the test
//! feeds its candidates and values to [`Cmaes::tell`] and compares mean,
//! σ, C, p_c and p_σ after every generation to 1e-9 (relative), and the
//! parameters. Convergence on the sphere, Rosenbrock and Rastrigin is a
//! property test over seeds.
//!
//! ## References
//! - N. Hansen, "The CMA Evolution Strategy: A Tutorial",
//!   arXiv:1604.00772, 2016.
//! - N. Hansen, `purecma.py`, in the `cma` package (cma.more_algorithms).

use nalgebra::{DMatrix, DVector, SymmetricEigen};

use crate::error::{Error, Field, Result};
use crate::rng::Rng;

/// The strategy parameters, fixed once the dimension and λ are.
#[derive(Debug, Clone, PartialEq)]
pub struct Parameters {
    /// Population size λ.
    pub lambda: usize,
    /// Parents μ.
    pub mu: usize,
    /// Recombination weights, λ of them (0 past μ), summing to 1.
    pub weights: Vec<f64>,
    /// Variance-effective selection mass μ_eff.
    pub mueff: f64,
    /// Cumulation constant of p_c.
    pub cc: f64,
    /// Cumulation constant of p_σ.
    pub cs: f64,
    /// Rank-one learning rate.
    pub c1: f64,
    /// Rank-μ learning rate.
    pub cmu: f64,
    /// Damping of σ.
    pub damps: f64,
    /// E‖N(0, I)‖, approximated.
    pub chi_n: f64,
    /// Evaluations between two decompositions of C.
    pub lazy_gap_evals: f64,
}

impl Parameters {
    /// Hansen's defaults in `n` dimensions, with λ = 4 + ⌊3 ln n⌋ unless
    /// `lambda` is given.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for n = 0 or λ < 2.
    pub fn new(n: usize, lambda: Option<usize>) -> Result<Self> {
        if n == 0 {
            return Err(Error::InvalidParameter {
                field: Field::Engine,
                message: "CMA-ES needs at least one dimension".into(),
            });
        }
        let nf = n as f64;
        let lambda = lambda.unwrap_or(4 + (3.0 * nf.ln()).floor() as usize);
        if lambda < 2 {
            return Err(Error::InvalidParameter {
                field: Field::Engine,
                message: format!("CMA-ES needs a population of at least 2, got {lambda}"),
            });
        }
        let mu = lambda / 2;
        let raw: Vec<f64> = (0..lambda)
            .map(|i| {
                if i < mu {
                    (lambda as f64 / 2.0 + 0.5).ln() - ((i + 1) as f64).ln()
                } else {
                    0.0
                }
            })
            .collect();
        let sum: f64 = raw[..mu].iter().sum();
        let weights: Vec<f64> = raw.iter().map(|w| w / sum).collect();
        let mueff = weights[..mu].iter().sum::<f64>().powi(2)
            / weights[..mu].iter().map(|w| w * w).sum::<f64>();
        let cc = (4.0 + mueff / nf) / (nf + 4.0 + 2.0 * mueff / nf);
        let cs = (mueff + 2.0) / (nf + mueff + 5.0);
        let c1 = 2.0 / ((nf + 1.3).powi(2) + mueff);
        let cmu = (1.0 - c1).min(2.0 * (mueff - 2.0 + 1.0 / mueff) / ((nf + 2.0).powi(2) + mueff));
        let damps = 2.0 * mueff / lambda as f64 + 0.3 + cs;
        let chi_n = nf.sqrt() * (1.0 - 1.0 / (4.0 * nf) + 1.0 / (21.0 * nf * nf));
        let lazy_gap_evals = 0.5 * nf * lambda as f64 / (c1 + cmu) / (nf * nf);
        Ok(Self {
            lambda,
            mu,
            weights,
            mueff,
            cc,
            cs,
            c1,
            cmu,
            damps,
            chi_n,
            lazy_gap_evals,
        })
    }
}

/// Why a CMA-ES can go no further (`purecma`'s conditions).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stall {
    /// The values of one generation spread less than 1e-12.
    FlatFitness,
    /// σ times the largest standard deviation of C is below 1e-11.
    TinyStep,
    /// C's condition number passed 1e14.
    IllConditioned,
}

/// A CMA-ES's state (see the module docs).
#[derive(Debug, Clone)]
pub struct Cmaes {
    params: Parameters,
    mean: DVector<f64>,
    sigma: f64,
    c: DMatrix<f64>,
    pc: DVector<f64>,
    ps: DVector<f64>,
    basis: DMatrix<f64>,
    eigenvalues: DVector<f64>,
    invsqrt: DMatrix<f64>,
    evaluations: usize,
    decomposed_at: usize,
    spread: f64,
}

impl Cmaes {
    /// A CMA-ES from `mean` with step size `sigma` and C = I.
    ///
    /// # Errors
    /// As [`Parameters::new`]; [`Error::InvalidParameter`] for a σ that
    /// is not positive and finite or a mean that is not finite.
    pub fn new(mean: &[f64], sigma: f64, lambda: Option<usize>) -> Result<Self> {
        let n = mean.len();
        let params = Parameters::new(n, lambda)?;
        if !(sigma.is_finite() && sigma > 0.0) || mean.iter().any(|v| !v.is_finite()) {
            return Err(Error::InvalidParameter {
                field: Field::Engine,
                message: format!(
                    "CMA-ES needs a finite mean and a positive step size, got σ = {sigma}"
                ),
            });
        }
        Ok(Self {
            params,
            mean: DVector::from_column_slice(mean),
            sigma,
            c: DMatrix::identity(n, n),
            pc: DVector::zeros(n),
            ps: DVector::zeros(n),
            basis: DMatrix::identity(n, n),
            eigenvalues: DVector::from_element(n, 1.0),
            invsqrt: DMatrix::identity(n, n),
            evaluations: 0,
            decomposed_at: 0,
            spread: f64::INFINITY,
        })
    }

    /// The strategy parameters.
    #[must_use]
    pub fn params(&self) -> &Parameters {
        &self.params
    }

    /// The dimension n.
    #[must_use]
    pub fn dimension(&self) -> usize {
        self.mean.len()
    }

    /// The mean m.
    #[must_use]
    pub fn mean(&self) -> &[f64] {
        self.mean.as_slice()
    }

    /// The step size σ.
    #[must_use]
    pub fn sigma(&self) -> f64 {
        self.sigma
    }

    /// Entry (i, j) of the covariance matrix C (symmetric).
    #[must_use]
    pub fn covariance(&self, i: usize, j: usize) -> f64 {
        self.c[(i, j)]
    }

    /// The covariance path p_c.
    #[must_use]
    pub fn pc(&self) -> &[f64] {
        self.pc.as_slice()
    }

    /// The step-size path p_σ.
    #[must_use]
    pub fn ps(&self) -> &[f64] {
        self.ps.as_slice()
    }

    /// Evaluations told so far.
    #[must_use]
    pub fn evaluations(&self) -> usize {
        self.evaluations
    }

    /// Decomposes C if more than the lazy gap of evaluations were told
    /// since the last time (as `purecma` does before sampling). [`ask`]
    /// calls it.
    ///
    /// [`ask`]: Cmaes::ask
    pub fn update_eigensystem(&mut self) {
        if (self.evaluations as f64) <= self.decomposed_at as f64 + self.params.lazy_gap_evals {
            return;
        }
        let n = self.dimension();
        for i in 0..n {
            for j in 0..i {
                let v = f64::midpoint(self.c[(i, j)], self.c[(j, i)]);
                self.c[(i, j)] = v;
                self.c[(j, i)] = v;
            }
        }
        let eigen = SymmetricEigen::new(self.c.clone());
        // A covariance that lost positive definiteness to rounding keeps
        // its last decomposition (never seen on the tests).
        if eigen.eigenvalues.iter().all(|v| *v > 0.0 && v.is_finite()) {
            self.basis = eigen.eigenvectors;
            self.eigenvalues = eigen.eigenvalues;
            let inv = DVector::from_iterator(n, self.eigenvalues.iter().map(|v| 1.0 / v.sqrt()));
            self.invsqrt = &self.basis * DMatrix::from_diagonal(&inv) * self.basis.transpose();
        }
        self.decomposed_at = self.evaluations;
    }

    /// λ candidates m + σ B D z, z drawn from `rng` (n normals each, in
    /// order), into `out` (λ rows of n, resized).
    pub fn ask(&mut self, rng: &mut Rng, out: &mut Vec<Vec<f64>>) {
        self.update_eigensystem();
        let n = self.dimension();
        out.resize_with(self.params.lambda, Vec::new);
        let mut z = DVector::zeros(n);
        for x in out.iter_mut() {
            for (i, zi) in z.iter_mut().enumerate() {
                *zi = self.sigma * self.eigenvalues[i].sqrt() * rng.normal();
            }
            let y = &self.basis * &z;
            x.clear();
            x.extend(self.mean.iter().zip(y.iter()).map(|(m, d)| m + d));
        }
    }

    /// Updates the distribution from `candidates` and their `values`
    /// (lower is better; a NaN ranks last). See the module docs.
    ///
    /// # Panics
    /// If there are fewer than μ candidates, or a candidate has another
    /// dimension, or the two lists differ in length.
    pub fn tell(&mut self, candidates: &[Vec<f64>], values: &[f64]) {
        let n = self.dimension();
        let p = &self.params;
        assert_eq!(candidates.len(), values.len(), "one value per candidate");
        assert!(candidates.len() >= p.mu, "at least μ candidates");
        assert!(
            candidates.iter().all(|x| x.len() == n),
            "candidates of dimension n"
        );
        self.evaluations += values.len();
        let key = |v: f64| if v.is_nan() { f64::INFINITY } else { v };
        let mut order: Vec<usize> = (0..values.len()).collect();
        order.sort_by(|&a, &b| key(values[a]).total_cmp(&key(values[b])));
        let sorted_values: Vec<f64> = order.iter().map(|&i| key(values[i])).collect();
        self.spread = sorted_values[sorted_values.len() - 1] - sorted_values[0];
        let old = self.mean.clone();
        let mut mean = DVector::zeros(n);
        for (k, &i) in order.iter().take(p.mu).enumerate() {
            for (m, x) in mean.iter_mut().zip(&candidates[i]) {
                *m += p.weights[k] * x;
            }
        }
        self.mean = mean;
        let y = &self.mean - &old;
        let z = &self.invsqrt * &y;
        let csn = (p.cs * (2.0 - p.cs) * p.mueff).sqrt() / self.sigma;
        self.ps = &self.ps * (1.0 - p.cs) + z * csn;
        let nf = n as f64;
        let generations = self.evaluations as f64 / p.lambda as f64;
        let squared = self.ps.norm_squared();
        let hsig =
            squared / nf / (1.0 - (1.0 - p.cs).powf(2.0 * generations)) < 2.0 + 4.0 / (nf + 1.0);
        let h = if hsig { 1.0 } else { 0.0 };
        let ccn = (p.cc * (2.0 - p.cc) * p.mueff).sqrt() / self.sigma;
        self.pc = &self.pc * (1.0 - p.cc) + &y * (ccn * h);
        let c1a = p.c1 * (1.0 - (1.0 - h * h) * p.cc * (2.0 - p.cc));
        let total: f64 = p.weights.iter().sum();
        self.c *= 1.0 - c1a - p.cmu * total;
        self.c.ger(p.c1, &self.pc, &self.pc, 1.0);
        let mut d = DVector::zeros(n);
        for (k, &i) in order.iter().enumerate() {
            let w = p.weights[k];
            if w == 0.0 {
                continue;
            }
            for ((di, x), m) in d.iter_mut().zip(&candidates[i]).zip(old.iter()) {
                *di = x - m;
            }
            self.c
                .ger(w * p.cmu / (self.sigma * self.sigma), &d, &d, 1.0);
        }
        let cn = p.cs / p.damps;
        self.sigma *= (cn * (squared / nf - 1.0) / 2.0).min(1.0).exp();
    }

    /// Whether the search has stalled (`purecma`'s conditions, after the
    /// last [`tell`](Cmaes::tell)): the caller restarts or stops.
    #[must_use]
    pub fn stalled(&self) -> Option<Stall> {
        if self.evaluations == 0 {
            return None;
        }
        let largest = self.eigenvalues.max();
        let smallest = self.eigenvalues.min();
        if largest / smallest > 1e14 {
            return Some(Stall::IllConditioned);
        }
        if self.spread < 1e-12 {
            return Some(Stall::FlatFitness);
        }
        if self.sigma * largest.sqrt() < 1e-11 {
            return Some(Stall::TinyStep);
        }
        None
    }
}

#[cfg(test)]
mod tests;
