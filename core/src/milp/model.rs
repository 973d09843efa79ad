//! A small modelling API for mixed-integer linear programs: variables with bounds and integrality,
//! sparse linear rows with lower and upper sides, a linear objective with a constant, and a sense.
//! It is deliberately plain data so that the MPS reader/writer, the branch-and-bound and the
//! structured week solver all share it.

use serde::{Deserialize, Serialize};
use thiserror::Error;

/// Whether the objective is minimised or maximised.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum Sense {
    #[default]
    Minimize,
    Maximize,
}

/// Index of a variable in a [`Model`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct VarId(pub usize);

/// Index of a row in a [`Model`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct RowId(pub usize);

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Variable {
    pub name: String,
    /// Lower bound; `f64::NEG_INFINITY` when free below.
    pub lower: f64,
    /// Upper bound; `f64::INFINITY` when free above.
    pub upper: f64,
    /// Objective coefficient (in the model's sense).
    pub obj: f64,
    pub integer: bool,
}

/// A row `lower ≤ Σ coef·x ≤ upper`; equality rows have `lower == upper`, one-sided rows an
/// infinite side.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Row {
    pub name: String,
    pub coefs: Vec<(VarId, f64)>,
    pub lower: f64,
    pub upper: f64,
}

#[derive(Debug, Error, PartialEq)]
pub enum ModelError {
    #[error("variable `{name}` has bounds [{lower}, {upper}]")]
    BadBounds {
        name: String,
        lower: f64,
        upper: f64,
    },
    #[error("row `{name}` has sides [{lower}, {upper}]")]
    BadSides {
        name: String,
        lower: f64,
        upper: f64,
    },
    #[error("row `{row}` refers to variable index {index}, but the model has {count} variables")]
    UnknownVariable {
        row: String,
        index: usize,
        count: usize,
    },
    #[error("row `{row}` names variable `{var}` twice")]
    DuplicateEntry { row: String, var: String },
    #[error("non-finite coefficient in `{0}`")]
    NotFinite(String),
}

/// A mixed-integer linear program.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, Default)]
pub struct Model {
    pub name: String,
    pub sense: Sense,
    /// Constant added to the objective.
    pub obj_offset: f64,
    pub vars: Vec<Variable>,
    pub rows: Vec<Row>,
}

impl Model {
    pub fn new(name: impl Into<String>, sense: Sense) -> Self {
        Self {
            name: name.into(),
            sense,
            ..Self::default()
        }
    }

    /// Adds a continuous variable.
    pub fn add_var(&mut self, name: impl Into<String>, lower: f64, upper: f64, obj: f64) -> VarId {
        self.vars.push(Variable {
            name: name.into(),
            lower,
            upper,
            obj,
            integer: false,
        });
        VarId(self.vars.len() - 1)
    }

    /// Adds an integer variable.
    pub fn add_int_var(
        &mut self,
        name: impl Into<String>,
        lower: f64,
        upper: f64,
        obj: f64,
    ) -> VarId {
        let id = self.add_var(name, lower, upper, obj);
        self.vars[id.0].integer = true;
        id
    }

    /// Adds a binary variable.
    pub fn add_binary(&mut self, name: impl Into<String>, obj: f64) -> VarId {
        self.add_int_var(name, 0.0, 1.0, obj)
    }

    /// Adds `lower ≤ Σ coef·x ≤ upper`.
    pub fn add_row(
        &mut self,
        name: impl Into<String>,
        coefs: impl IntoIterator<Item = (VarId, f64)>,
        lower: f64,
        upper: f64,
    ) -> RowId {
        self.rows.push(Row {
            name: name.into(),
            coefs: coefs.into_iter().collect(),
            lower,
            upper,
        });
        RowId(self.rows.len() - 1)
    }

    /// `Σ coef·x ≤ rhs`.
    pub fn add_le(
        &mut self,
        name: impl Into<String>,
        coefs: impl IntoIterator<Item = (VarId, f64)>,
        rhs: f64,
    ) -> RowId {
        self.add_row(name, coefs, f64::NEG_INFINITY, rhs)
    }

    /// `Σ coef·x ≥ rhs`.
    pub fn add_ge(
        &mut self,
        name: impl Into<String>,
        coefs: impl IntoIterator<Item = (VarId, f64)>,
        rhs: f64,
    ) -> RowId {
        self.add_row(name, coefs, rhs, f64::INFINITY)
    }

    /// `Σ coef·x = rhs`.
    pub fn add_eq(
        &mut self,
        name: impl Into<String>,
        coefs: impl IntoIterator<Item = (VarId, f64)>,
        rhs: f64,
    ) -> RowId {
        self.add_row(name, coefs, rhs, rhs)
    }

    pub fn num_integers(&self) -> usize {
        self.vars.iter().filter(|v| v.integer).count()
    }

    /// Checks bounds, sides and indices so that the solvers can rely on them.
    pub fn validate(&self) -> Result<(), ModelError> {
        for v in &self.vars {
            if v.lower.is_nan()
                || v.upper.is_nan()
                || v.lower > v.upper
                || v.lower == f64::INFINITY
                || v.upper == f64::NEG_INFINITY
            {
                return Err(ModelError::BadBounds {
                    name: v.name.clone(),
                    lower: v.lower,
                    upper: v.upper,
                });
            }
            if !v.obj.is_finite() {
                return Err(ModelError::NotFinite(v.name.clone()));
            }
        }
        if !self.obj_offset.is_finite() {
            return Err(ModelError::NotFinite("objective constant".into()));
        }
        let mut seen = vec![usize::MAX; self.vars.len()];
        for (r, row) in self.rows.iter().enumerate() {
            if row.lower.is_nan()
                || row.upper.is_nan()
                || row.lower > row.upper
                || row.lower == f64::INFINITY
                || row.upper == f64::NEG_INFINITY
            {
                return Err(ModelError::BadSides {
                    name: row.name.clone(),
                    lower: row.lower,
                    upper: row.upper,
                });
            }
            for &(VarId(j), c) in &row.coefs {
                if j >= self.vars.len() {
                    return Err(ModelError::UnknownVariable {
                        row: row.name.clone(),
                        index: j,
                        count: self.vars.len(),
                    });
                }
                if !c.is_finite() {
                    return Err(ModelError::NotFinite(row.name.clone()));
                }
                if seen[j] == r {
                    return Err(ModelError::DuplicateEntry {
                        row: row.name.clone(),
                        var: self.vars[j].name.clone(),
                    });
                }
                seen[j] = r;
            }
        }
        Ok(())
    }

    /// Objective value of a point, including the constant.
    pub fn objective_value(&self, x: &[f64]) -> f64 {
        self.obj_offset
            + self
                .vars
                .iter()
                .zip(x)
                .map(|(v, &xj)| v.obj * xj)
                .sum::<f64>()
    }

    /// Largest violation of a bound, a row or integrality at a point (0 for a feasible point).
    pub fn max_violation(&self, x: &[f64]) -> f64 {
        let mut worst: f64 = 0.0;
        for (v, &xj) in self.vars.iter().zip(x) {
            worst = worst.max(v.lower - xj).max(xj - v.upper);
            if v.integer {
                worst = worst.max((xj - xj.round()).abs());
            }
        }
        for row in &self.rows {
            let act: f64 = row.coefs.iter().map(|&(VarId(j), c)| c * x[j]).sum();
            worst = worst.max(row.lower - act).max(act - row.upper);
        }
        worst
    }
}
