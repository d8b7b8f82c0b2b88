//! Piecewise-constant distributions (pbrt's `PiecewiseConstant1D/2D`), for picking cells of
//! a grid in proportion to their weights. Sums in f64: maps have millions of cells.

/// A discrete distribution over `n` cells with the given non-negative weights.
#[derive(Clone, Debug)]
pub struct Distribution1D {
    /// cdf[i] = sum of the first i weights; n + 1 entries.
    cdf: Vec<f64>,
    /// The last cell with weight, the fallback when rounding lands past the end.
    last: usize,
}

impl Distribution1D {
    /// `None` when no weight is positive and finite (negative and NaN weights count as 0).
    pub fn new(weights: &[f64]) -> Option<Self> {
        let mut cdf = Vec::with_capacity(weights.len() + 1);
        let mut acc = 0.0;
        let mut last = None;
        cdf.push(0.0);
        for (i, &w) in weights.iter().enumerate() {
            if w > 0.0 && w.is_finite() {
                acc += w;
                last = Some(i);
            }
            cdf.push(acc);
        }
        (acc > 0.0 && acc.is_finite()).then_some(Distribution1D { cdf, last: last? })
    }

    pub fn total(&self) -> f64 {
        self.cdf[self.cdf.len() - 1]
    }

    pub fn len(&self) -> usize {
        self.cdf.len() - 1
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Probability of cell `i`.
    pub fn pmf(&self, i: usize) -> f64 {
        (self.cdf[i + 1] - self.cdf[i]) / self.total()
    }

    /// The cell that `u` ∈ [0, 1) falls in, and `u` remapped to [0, 1) within that cell (so
    /// stratified inputs stay stratified inside cells).
    pub fn sample(&self, u: f64) -> (usize, f64) {
        let x = u.clamp(0.0, 1.0) * self.total();
        // The first cell whose upper end exceeds x; it has weight, since its cdf rises.
        let i = self.cdf[1..].partition_point(|&c| c <= x).min(self.last);
        let (lo, hi) = (self.cdf[i], self.cdf[i + 1]);
        let r = if hi > lo { (x - lo) / (hi - lo) } else { 0.5 };
        (i, r.clamp(0.0, 1.0 - f64::EPSILON))
    }
}

/// A distribution over a `cols × rows` grid: a marginal over rows, then a conditional over
/// the columns of the chosen row.
#[derive(Clone, Debug)]
pub struct Distribution2D {
    rows: Distribution1D,
    /// One per row; `None` for rows without weight (never chosen).
    cols: Vec<Option<Distribution1D>>,
}

impl Distribution2D {
    /// `weights` row-major, `cols` per row. `None` when nothing has weight.
    pub fn new(weights: &[f64], cols: usize) -> Option<Self> {
        if cols == 0 || weights.len() % cols != 0 {
            return None;
        }
        let conditionals: Vec<Option<Distribution1D>> = weights
            .chunks_exact(cols)
            .map(Distribution1D::new)
            .collect();
        let row_weights: Vec<f64> = conditionals
            .iter()
            .map(|c| c.as_ref().map_or(0.0, |d| d.total()))
            .collect();
        Some(Distribution2D {
            rows: Distribution1D::new(&row_weights)?,
            cols: conditionals,
        })
    }

    /// (column, row) and the two coordinates remapped within the cell.
    pub fn sample(&self, u_row: f64, u_col: f64) -> ((usize, usize), (f64, f64)) {
        let (row, r_row) = self.rows.sample(u_row);
        let cond = self.cols[row]
            .as_ref()
            .expect("the marginal only picks rows with weight");
        let (col, r_col) = cond.sample(u_col);
        ((col, row), (r_col, r_row))
    }

    /// Probability of cell (col, row).
    pub fn pmf(&self, col: usize, row: usize) -> f64 {
        self.cols[row]
            .as_ref()
            .map_or(0.0, |c| self.rows.pmf(row) * c.pmf(col))
    }

    pub fn total(&self) -> f64 {
        self.rows.total()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_d_picks_cells_by_weight_and_skips_empty_ones() {
        let d = Distribution1D::new(&[1.0, 0.0, 3.0]).unwrap();
        assert_eq!(d.pmf(0), 0.25);
        assert_eq!(d.pmf(1), 0.0);
        assert_eq!(d.sample(0.0).0, 0);
        assert_eq!(d.sample(0.2499).0, 0);
        assert_eq!(d.sample(0.25).0, 2);
        assert_eq!(d.sample(1.0).0, 2);
        let (_, r) = d.sample(0.625);
        assert!((r - 0.5).abs() < 1e-12);
        assert!(Distribution1D::new(&[0.0, -1.0, f64::NAN]).is_none());
    }

    #[test]
    fn two_d_frequencies_match_the_pmf() {
        let w = [1.0, 2.0, 0.0, 4.0, 0.0, 0.0, 5.0, 3.0, 1.0];
        let d = Distribution2D::new(&w, 3).unwrap();
        let n = 200;
        let mut counts = [0usize; 9];
        for i in 0..n {
            for j in 0..n {
                let ((c, r), _) =
                    d.sample((i as f64 + 0.5) / n as f64, (j as f64 + 0.5) / n as f64);
                counts[r * 3 + c] += 1;
            }
        }
        for k in 0..9 {
            let want = w[k] / 16.0;
            let got = counts[k] as f64 / (n * n) as f64;
            assert!((got - want).abs() < 0.01, "cell {k}: {got} vs {want}");
            assert!((d.pmf(k % 3, k / 3) - want).abs() < 1e-12);
        }
    }
}
