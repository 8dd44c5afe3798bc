//! The 11 parameters of the CPG network (the GA's chromosome), their bounds
//! (paper Table 3) and the values the paper's GA found (Table 4).

use crate::{CpgError, Real};
use core::fmt;

/// How many genes a chromosome has.
pub const GENE_COUNT: usize = 11;

/// One gene of the chromosome, in chromosome order: `k_f`, GAIN1..GAIN6,
/// BIAS1..BIAS4.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Gene {
    /// `k_f`, the frequency gain of eq. 5 shared by all oscillators.
    Kf,
    /// Hip pitch amplitude.
    Gain1,
    /// Ankle pitch amplitude.
    Gain2,
    /// Knee pitch amplitude.
    Gain3,
    /// Hip roll amplitude.
    Gain4,
    /// Ankle roll amplitude.
    Gain5,
    /// Shoulder pitch amplitude.
    Gain6,
    /// Hip pitch offset, rad (the pose controller's handle, eq. 7).
    Bias1,
    /// Knee pitch offset, rad.
    Bias2,
    /// Ankle pitch offset, rad.
    Bias3,
    /// Shoulder pitch offset, rad.
    Bias4,
}

impl Gene {
    /// Every gene in chromosome order.
    pub const ALL: [Gene; GENE_COUNT] = [
        Gene::Kf,
        Gene::Gain1,
        Gene::Gain2,
        Gene::Gain3,
        Gene::Gain4,
        Gene::Gain5,
        Gene::Gain6,
        Gene::Bias1,
        Gene::Bias2,
        Gene::Bias3,
        Gene::Bias4,
    ];

    /// The paper's name, e.g. `"GAIN1"`, `"kf"`.
    pub const fn name(self) -> &'static str {
        match self {
            Gene::Kf => "kf",
            Gene::Gain1 => "GAIN1",
            Gene::Gain2 => "GAIN2",
            Gene::Gain3 => "GAIN3",
            Gene::Gain4 => "GAIN4",
            Gene::Gain5 => "GAIN5",
            Gene::Gain6 => "GAIN6",
            Gene::Bias1 => "BIAS1",
            Gene::Bias2 => "BIAS2",
            Gene::Bias3 => "BIAS3",
            Gene::Bias4 => "BIAS4",
        }
    }

    /// The gene with a name, as [`Gene::name`] writes it (case-insensitive).
    pub fn from_name(name: &str) -> Result<Self, CpgError> {
        Self::ALL
            .into_iter()
            .find(|g| g.name().eq_ignore_ascii_case(name))
            .ok_or(CpgError::UnknownGene)
    }

    /// The gene's position in the chromosome.
    #[inline]
    pub const fn index(self) -> usize {
        self as usize
    }

    /// The search bounds of Table 3, `(lower, upper)`, inclusive.
    pub const fn bounds(self) -> (Real, Real) {
        match self {
            Gene::Kf => (0.2, 0.5),
            Gene::Gain1 => (0.01, 1.00),
            Gene::Gain2 => (0.01, 1.00),
            Gene::Gain3 => (0.01, 0.50),
            Gene::Gain4 => (0.01, 0.50),
            Gene::Gain5 => (0.01, 0.50),
            Gene::Gain6 => (0.01, 1.00),
            Gene::Bias1 => (-0.90, 0.00),
            Gene::Bias2 => (0.5, 1.2),
            Gene::Bias3 => (-0.70, 0.00),
            Gene::Bias4 => (1.0, 2.0),
        }
    }

    /// Checks one value against this gene's bounds.
    pub fn check(self, value: Real) -> Result<Real, CpgError> {
        if !value.is_finite() {
            return Err(CpgError::GeneNotFinite { gene: self, value });
        }
        let (lower, upper) = self.bounds();
        if value < lower || value > upper {
            return Err(CpgError::GeneOutOfBounds {
                gene: self,
                value,
                lower,
                upper,
            });
        }
        Ok(value)
    }
}

impl fmt::Display for Gene {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// The CPG network's parameters: seven gains and four offsets (paper §2.2),
/// each within Table 3's bounds. Built only through [`CpgParams::new`] (or
/// deserialisation, which validates the same way), so a value of this type is
/// always valid.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(try_from = "RawCpgParams", into = "RawCpgParams")
)]
pub struct CpgParams {
    genes: [Real; GENE_COUNT],
}

impl CpgParams {
    /// The values the paper's GA found for Webots' NAO (Table 4).
    pub const TABLE_4: Self = Self {
        genes: [
            0.462, 0.24555, 0.18665, 0.11685, 0.40850, 0.43000, 1.00000, -0.60598, 0.70700,
            -0.30590, 1.4797,
        ],
    };

    /// Parameters from a chromosome in [`Gene::ALL`] order; every gene is
    /// checked against its bounds, and the first that fails is named.
    pub fn new(genes: [Real; GENE_COUNT]) -> Result<Self, CpgError> {
        for gene in Gene::ALL {
            gene.check(genes[gene.index()])?;
        }
        Ok(Self { genes })
    }

    /// The chromosome in [`Gene::ALL`] order.
    pub fn genes(&self) -> [Real; GENE_COUNT] {
        self.genes
    }

    /// One gene's value.
    #[inline]
    pub fn get(&self, gene: Gene) -> Real {
        self.genes[gene.index()]
    }

    /// A copy with one gene changed, checked against its bounds.
    pub fn with(mut self, gene: Gene, value: Real) -> Result<Self, CpgError> {
        self.genes[gene.index()] = gene.check(value)?;
        Ok(self)
    }

    /// `k_f`, the frequency gain shared by all oscillators (eq. 5).
    #[inline]
    pub fn kf(&self) -> Real {
        self.get(Gene::Kf)
    }
}

impl Default for CpgParams {
    fn default() -> Self {
        Self::TABLE_4
    }
}

/// The serialised form: one named field per gene, as in the paper.
#[cfg(feature = "serde")]
#[derive(serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(non_snake_case)]
struct RawCpgParams {
    kf: Real,
    GAIN1: Real,
    GAIN2: Real,
    GAIN3: Real,
    GAIN4: Real,
    GAIN5: Real,
    GAIN6: Real,
    BIAS1: Real,
    BIAS2: Real,
    BIAS3: Real,
    BIAS4: Real,
}

#[cfg(feature = "serde")]
impl TryFrom<RawCpgParams> for CpgParams {
    type Error = CpgError;
    fn try_from(r: RawCpgParams) -> Result<Self, CpgError> {
        CpgParams::new([
            r.kf, r.GAIN1, r.GAIN2, r.GAIN3, r.GAIN4, r.GAIN5, r.GAIN6, r.BIAS1, r.BIAS2, r.BIAS3,
            r.BIAS4,
        ])
    }
}

#[cfg(feature = "serde")]
impl From<CpgParams> for RawCpgParams {
    fn from(p: CpgParams) -> Self {
        let [kf, g1, g2, g3, g4, g5, g6, b1, b2, b3, b4] = p.genes;
        RawCpgParams {
            kf,
            GAIN1: g1,
            GAIN2: g2,
            GAIN3: g3,
            GAIN4: g4,
            GAIN5: g5,
            GAIN6: g6,
            BIAS1: b1,
            BIAS2: b2,
            BIAS3: b3,
            BIAS4: b4,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_4_lies_within_table_3() {
        assert_eq!(
            CpgParams::new(CpgParams::TABLE_4.genes()),
            Ok(CpgParams::TABLE_4)
        );
    }

    #[test]
    fn out_of_bounds_and_nan_genes_are_named() {
        let mut g = CpgParams::TABLE_4.genes();
        g[Gene::Gain3.index()] = 0.6;
        assert_eq!(
            CpgParams::new(g),
            Err(CpgError::GeneOutOfBounds {
                gene: Gene::Gain3,
                value: 0.6,
                lower: 0.01,
                upper: 0.5
            })
        );
        g[Gene::Kf.index()] = Real::NAN;
        assert!(matches!(
            CpgParams::new(g),
            Err(CpgError::GeneNotFinite { gene: Gene::Kf, .. })
        ));
    }
}
