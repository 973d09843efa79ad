//! Piecewise-linear, lower semicontinuous functions of one variable with +∞ outside their domain:
//! the value functions of the week dynamic program. Only the operations the recursion needs: lower
//! envelope of two functions, sliding-window minimum, shifts, restriction and adding lines.

/// A closed piece `[x0, x1]` with `f(x) = v0 + slope·(x − x0)`; `x0 == x1` is a single point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Piece {
    pub x0: f64,
    pub x1: f64,
    pub v0: f64,
    pub slope: f64,
}

impl Piece {
    /// A constant `v` on `[x0, x1]`.
    pub fn flat(x0: f64, x1: f64, v: f64) -> Piece {
        Piece {
            x0,
            x1,
            v0: v,
            slope: 0.0,
        }
    }

    pub fn value(&self, x: f64) -> f64 {
        self.v0 + self.slope * (x - self.x0)
    }

    pub fn v1(&self) -> f64 {
        self.value(self.x1)
    }

    fn is_point(&self) -> bool {
        self.x1 - self.x0 <= EPS_X
    }

    /// The same line on a sub-interval.
    fn cut(&self, a: f64, b: f64) -> Piece {
        Piece {
            x0: a,
            x1: b,
            v0: self.value(a),
            slope: self.slope,
        }
    }
}

/// Two breakpoints closer than this are the same point (temperatures in K).
pub const EPS_X: f64 = 1e-11;
/// Values that differ by less than this (relative to their size) are equal.
const EPS_V: f64 = 1e-12;
/// Evaluation accepts points this far outside a piece (K), to absorb rounding in the forward pass.
pub const EVAL_TOL: f64 = 1e-9;

/// A function given by sorted pieces with disjoint interiors; where pieces touch, the smaller
/// value counts. Empty means +∞ everywhere.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Pwl {
    pub pieces: Vec<Piece>,
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= EPS_V * (1.0 + a.abs().max(b.abs()))
}

impl Pwl {
    pub fn empty() -> Self {
        Self { pieces: Vec::new() }
    }

    /// A constant on `[a, b]` (empty if `a > b`).
    pub fn constant(a: f64, b: f64, value: f64) -> Self {
        if a > b + EPS_X {
            return Self::empty();
        }
        Self {
            pieces: vec![Piece::flat(a, b.max(a), value)],
        }
    }

    pub fn is_empty(&self) -> bool {
        self.pieces.is_empty()
    }

    pub fn len(&self) -> usize {
        self.pieces.len()
    }

    /// Value at `x` (+∞ outside the domain), accepting `EVAL_TOL` outside a piece.
    pub fn eval(&self, x: f64) -> f64 {
        self.eval_tol(x, EVAL_TOL)
    }

    pub fn eval_tol(&self, x: f64, tol: f64) -> f64 {
        let p = &self.pieces;
        // First piece that ends at or after x − tol.
        let mut i = p.partition_point(|q| q.x1 < x - tol);
        let mut best = f64::INFINITY;
        while i < p.len() && p[i].x0 <= x + tol {
            let xc = x.clamp(p[i].x0, p[i].x1);
            best = best.min(p[i].value(xc));
            i += 1;
        }
        best
    }

    /// In place: `g(x) = f(x − delta) + c0 + c1·x` on `[a, b]` only. One pass instead of three
    /// for the hot path of the dynamic program.
    pub fn shift_add_restrict(mut self, delta: f64, c0: f64, c1: f64, a: f64, b: f64) -> Pwl {
        for q in &mut self.pieces {
            q.x0 += delta;
            q.x1 += delta;
            q.v0 += c0 + c1 * q.x0;
            q.slope += c1;
        }
        self.restrict_in_place(a, b);
        self
    }

    /// In place: the function on `[a, b]` only.
    pub fn restrict_in_place(&mut self, a: f64, b: f64) {
        let mut keep = 0;
        for i in 0..self.pieces.len() {
            let q = self.pieces[i];
            if q.x1 < a - EPS_X || q.x0 > b + EPS_X {
                continue;
            }
            let lo = q.x0.max(a);
            let hi = q.x1.min(b);
            self.pieces[keep] = if hi < lo {
                // Touches the boundary within EPS_X: keep the boundary point.
                let x = if q.x1 < a { a } else { b };
                Piece::flat(x, x, q.value(x.clamp(q.x0, q.x1)))
            } else if lo == q.x0 && hi == q.x1 {
                q
            } else {
                q.cut(lo, hi)
            };
            keep += 1;
        }
        self.pieces.truncate(keep);
    }

    /// `g(x) = f(x) + c0 + c1·x`.
    pub fn plus_line(&self, c0: f64, c1: f64) -> Self {
        Self {
            pieces: self
                .pieces
                .iter()
                .map(|q| Piece {
                    x0: q.x0,
                    x1: q.x1,
                    v0: q.v0 + c0 + c1 * q.x0,
                    slope: q.slope + c1,
                })
                .collect(),
        }
    }

    /// `g(x) = f(x) + k·max(0, at − x)`: a penalty below `at`.
    pub fn plus_hinge_below(&self, at: f64, k: f64) -> Self {
        let mut out = Vec::with_capacity(self.pieces.len() + 1);
        for q in &self.pieces {
            let parts: [Option<Piece>; 2] = if q.x1 <= at {
                [Some(*q), None]
            } else if q.x0 >= at {
                [None, Some(*q)]
            } else {
                [Some(q.cut(q.x0, at)), Some(q.cut(at, q.x1))]
            };
            if let Some(lo) = parts[0] {
                out.push(Piece {
                    x0: lo.x0,
                    x1: lo.x1,
                    v0: lo.v0 + k * (at - lo.x0),
                    slope: lo.slope - k,
                });
            }
            if let Some(hi) = parts[1] {
                out.push(hi);
            }
        }
        Self { pieces: out }
    }

    /// Lower envelope `min(self, other)`.
    pub fn min(&self, other: &Pwl) -> Pwl {
        if self.is_empty() {
            return other.clone();
        }
        if other.is_empty() {
            return self.clone();
        }
        merge_min(&self.pieces, &other.pieces)
    }

    /// `M(z) = min over y in [z, z + w] of f(y)`, for `w ≥ 0`, in linear time: with blocks of
    /// width `w` (van Herk / Gil–Werman), `M(z) = min(S(z), P(z + w))` where `S` is the minimum from
    /// `z` to the end of its block and `P` the minimum from the start of its block to `z`.
    pub fn window_min(&self, w: f64) -> Pwl {
        let (Some(first), Some(last)) = (self.pieces.first(), self.pieces.last()) else {
            return Pwl::empty();
        };
        if w <= EPS_X {
            return self.clone();
        }
        let lo = first.x0;
        let hi = last.x1;
        let nblocks = ((hi - lo) / w).floor() as usize + 1;
        let bound = |j: usize| lo + j as f64 * w;
        let block_of = |x: f64| (((x - lo) / w).floor().max(0.0) as usize).min(nblocks - 1);
        // Pieces cut at the block boundaries, tagged with their block (in order).
        let mut tagged: Vec<(usize, Piece)> = Vec::with_capacity(self.pieces.len() + 8);
        for q in &self.pieces {
            if q.is_point() {
                tagged.push((block_of(q.x0), *q));
                continue;
            }
            let mut a = q.x0;
            let jb = block_of(q.x0);
            let je = block_of(q.x1);
            for j in jb..=je {
                let b = if j == je {
                    q.x1
                } else {
                    bound(j + 1).min(q.x1)
                };
                if b - a > EPS_X || (j == je && b >= a) {
                    tagged.push((block_of(0.5 * (a + b)), q.cut(a, b.max(a))));
                }
                a = b.max(a);
            }
        }
        let mut prefix: Vec<Piece> = Vec::with_capacity(2 * tagged.len() + 4);
        let mut suffix: Vec<Piece> = Vec::with_capacity(2 * tagged.len() + 4);
        let mut block: Vec<Piece> = Vec::new();
        for run in tagged.chunk_by(|u, v| u.0 == v.0) {
            let j = run[0].0;
            block.clear();
            block.extend(run.iter().map(|e| e.1));
            let (s, e) = (bound(j), bound(j + 1));
            Sweep::Right.running_min(&block, e, &mut prefix);
            Sweep::Left.running_min(&block, s, &mut suffix);
        }
        for q in &mut prefix {
            q.x0 -= w;
            q.x1 -= w;
        }
        let mut out = merge_min(&suffix, &prefix);
        out.restrict_in_place(lo - w, hi);
        out.simplify();
        out
    }

    /// The same minimum by an envelope of two pieces per input piece (O(n log n)); the reference
    /// for [`Self::window_min`] in tests.
    #[cfg(test)]
    pub fn window_min_by_envelope(&self, w: f64) -> Pwl {
        let mut leaves: Vec<Vec<Piece>> = Vec::with_capacity(self.pieces.len());
        for q in &self.pieces {
            let mut leaf = Vec::with_capacity(2);
            if q.slope >= 0.0 {
                // Minimum at y = max(z, x0).
                leaf.push(Piece::flat(q.x0 - w, q.x0, q.v0));
                if !q.is_point() {
                    leaf.push(*q);
                }
            } else {
                // Minimum at y = min(z + w, x1).
                if !q.is_point() {
                    leaf.push(Piece {
                        x0: q.x0 - w,
                        x1: q.x1 - w,
                        v0: q.v0,
                        slope: q.slope,
                    });
                }
                leaf.push(Piece::flat(q.x1 - w, q.x1, q.v1()));
            }
            if leaf.len() == 2 && leaf[0].is_point() {
                leaf.remove(0);
            }
            leaves.push(leaf);
        }
        envelope(leaves)
    }

    /// Merges neighbouring pieces that lie on one line.
    pub fn simplify(&mut self) {
        let mut out: Vec<Piece> = Vec::with_capacity(self.pieces.len());
        for &q in &self.pieces {
            if let Some(last) = out.last_mut() {
                let touching = (q.x0 - last.x1).abs() <= EPS_X;
                if touching && close(last.v1(), q.v0) {
                    if q.is_point() {
                        continue;
                    }
                    if last.is_point() {
                        *last = q;
                        continue;
                    }
                    let len = q.x1 - last.x0;
                    let end_on_line = close(last.value(q.x1), q.v1());
                    if end_on_line && len > 0.0 {
                        let v1 = q.v1();
                        last.x1 = q.x1;
                        last.slope = (v1 - last.v0) / len;
                        continue;
                    }
                }
            }
            out.push(q);
        }
        self.pieces = out;
    }
}

/// The direction of a running minimum over one block of [`Pwl::window_min`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Sweep {
    /// Left to right: the prefix minimum, from the block's start to `x`.
    Right,
    /// Right to left: the suffix minimum, from `x` to the block's end.
    Left,
}

impl Sweep {
    /// The interval between `a` and `b`, where the sweep meets `a` first, as (left, right) end.
    fn ordered(self, a: f64, b: f64) -> (f64, f64) {
        match self {
            Self::Right => (a, b),
            Self::Left => (b, a),
        }
    }

    /// Appends to `out`, as sorted pieces, the running minimum of `block` (the sorted pieces of
    /// one block) in this direction, up to `end`, the block boundary the sweep runs to.
    fn running_min(self, block: &[Piece], end: f64, out: &mut Vec<Piece>) {
        let start = out.len();
        let n = block.len();
        let nth = |k: usize| match self {
            Self::Right => &block[k],
            Self::Left => &block[n - 1 - k],
        };
        let mut m = f64::INFINITY;
        let mut cursor = match self {
            Self::Right => block[0].x0,
            Self::Left => block[n - 1].x1,
        };
        for q in (0..n).map(nth) {
            let (v0, v1) = (q.v0, q.v1());
            // The ends of `q` in the order the sweep meets them, with their values.
            let ((near, v_near), (far, v_far)) = match self {
                Self::Right => ((q.x0, v0), (q.x1, v1)),
                Self::Left => ((q.x1, v1), (q.x0, v0)),
            };
            let gap = match self {
                Self::Right => near > cursor + EPS_X,
                Self::Left => near < cursor - EPS_X,
            };
            if m.is_finite() && gap {
                // The minimum so far holds across a gap in the domain.
                let (a, b) = self.ordered(cursor, near);
                out.push(Piece::flat(a, b, m));
            }
            let not_falling = match self {
                Self::Right => q.slope >= 0.0,
                Self::Left => q.slope <= 0.0,
            };
            if not_falling || q.is_point() {
                let v = m.min(v_near);
                out.push(Piece::flat(q.x0, q.x1, v));
                m = v;
            } else if v_near <= m {
                out.push(*q);
                m = v_far;
            } else if v_far >= m {
                out.push(Piece::flat(q.x0, q.x1, m));
            } else {
                // Falls below the minimum so far at `x`: flat up to there, `q` after.
                let x = (q.x0 + (m - v0) / q.slope).clamp(q.x0, q.x1);
                let (a, b) = self.ordered(near, x);
                out.push(Piece::flat(a, b, m));
                let (a, b) = self.ordered(x, far);
                out.push(q.cut(a, b));
                m = v_far;
            }
            cursor = match self {
                Self::Right => cursor.max(far),
                Self::Left => cursor.min(far),
            };
        }
        let (a, b) = self.ordered(cursor, end);
        if b > a + EPS_X {
            out.push(Piece::flat(a, b, m));
        }
        if self == Self::Left {
            // Collected right to left.
            out[start..].reverse();
        }
    }
}

/// Pairwise merges until one envelope is left.
#[cfg(test)]
fn envelope(mut lists: Vec<Vec<Piece>>) -> Pwl {
    if lists.is_empty() {
        return Pwl::empty();
    }
    while lists.len() > 1 {
        let mut next = Vec::with_capacity(lists.len().div_ceil(2));
        let mut it = lists.into_iter();
        while let Some(a) = it.next() {
            match it.next() {
                Some(b) => next.push(merge_min(&a, &b).pieces),
                None => next.push(a),
            }
        }
        lists = next;
    }
    let mut f = Pwl {
        pieces: lists.pop().unwrap_or_default(),
    };
    f.simplify();
    f
}

/// The lower envelope of two sorted piece lists with disjoint interiors.
fn merge_min(a: &[Piece], b: &[Piece]) -> Pwl {
    let mut out: Vec<Piece> = Vec::with_capacity(a.len() + b.len() + 4);
    // Source of the last emitted piece (list, index), so that one line over several elementary
    // intervals stays one piece without a collinearity test.
    let mut last_src: Option<(u8, usize)> = None;
    let mut emit = |out: &mut Vec<Piece>, src: (u8, usize), p: &Piece, lo: f64, hi: f64| {
        if last_src == Some(src)
            && let Some(last) = out.last_mut()
            && (lo - last.x1).abs() <= EPS_X
        {
            last.x1 = hi;
            return;
        }
        out.push(p.cut(lo, hi));
        last_src = Some(src);
    };
    // A sweep over both lists: at x, the pieces that cover (x, next event) are compared.
    let (mut i, mut j) = (0usize, 0usize);
    let mut x = f64::NEG_INFINITY;
    loop {
        while i < a.len() && (a[i].is_point() || a[i].x1 <= x + EPS_X) {
            i += 1;
        }
        while j < b.len() && (b[j].is_point() || b[j].x1 <= x + EPS_X) {
            j += 1;
        }
        let (pa, pb) = (a.get(i), b.get(j));
        let act_a = pa.filter(|p| p.x0 <= x + EPS_X);
        let act_b = pb.filter(|p| p.x0 <= x + EPS_X);
        if act_a.is_none() && act_b.is_none() {
            match (pa, pb) {
                (None, None) => break,
                (Some(p), None) | (None, Some(p)) => x = p.x0,
                (Some(p), Some(q)) => x = p.x0.min(q.x0),
            }
            continue;
        }
        let mut e = f64::INFINITY;
        if let Some(p) = pa {
            e = e.min(if act_a.is_some() { p.x1 } else { p.x0 });
        }
        if let Some(q) = pb {
            e = e.min(if act_b.is_some() { q.x1 } else { q.x0 });
        }
        let (lo, hi) = (x, e);
        match (act_a, act_b) {
            (None, None) => unreachable!("handled above"),
            (Some(p), None) => emit(&mut out, (0, i), p, lo, hi),
            (None, Some(q)) => emit(&mut out, (1, j), q, lo, hi),
            (Some(p), Some(q)) => {
                let d0 = p.value(lo) - q.value(lo);
                let d1 = p.value(hi) - q.value(hi);
                if d0 <= 0.0 && d1 <= 0.0 {
                    emit(&mut out, (0, i), p, lo, hi);
                } else if d0 >= 0.0 && d1 >= 0.0 {
                    emit(&mut out, (1, j), q, lo, hi);
                } else {
                    let xc = lo + (hi - lo) * d0 / (d0 - d1);
                    let (first, second) = if d0 < 0.0 {
                        (((0, i), p), ((1, j), q))
                    } else {
                        (((1, j), q), ((0, i), p))
                    };
                    if xc - lo > EPS_X && hi - xc > EPS_X {
                        emit(&mut out, first.0, first.1, lo, xc);
                        emit(&mut out, second.0, second.1, xc, hi);
                    } else if xc - lo <= EPS_X {
                        emit(&mut out, second.0, second.1, lo, hi);
                    } else {
                        emit(&mut out, first.0, first.1, lo, hi);
                    }
                }
            }
        }
        x = e;
    }
    let mut f = Pwl { pieces: out };
    // Isolated points of either input that lie below the envelope.
    for q in a.iter().chain(b).filter(|q| q.is_point()) {
        let here = f.eval_tol(q.x0, EPS_X);
        if q.v0 < here - EPS_V * (1.0 + q.v0.abs()) {
            insert_point(&mut f.pieces, q.x0, q.v0);
        }
    }
    f.simplify();
    f
}

/// Inserts a point value, splitting a piece whose interior holds the point.
fn insert_point(pieces: &mut Vec<Piece>, x: f64, v: f64) {
    let point = Piece::flat(x, x, v);
    let i = pieces.partition_point(|q| q.x1 < x);
    if i < pieces.len() && pieces[i].x0 < x - EPS_X && pieces[i].x1 > x + EPS_X {
        let q = pieces[i];
        pieces[i] = q.cut(q.x0, x);
        pieces.insert(i + 1, point);
        pieces.insert(i + 2, q.cut(x, q.x1));
    } else {
        let j = pieces.partition_point(|q| q.x0 < x);
        pieces.insert(j, point);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn line(x0: f64, x1: f64, v0: f64, slope: f64) -> Pwl {
        Pwl {
            pieces: vec![Piece { x0, x1, v0, slope }],
        }
    }

    #[test]
    fn min_of_crossing_lines() {
        let f = line(0.0, 2.0, 0.0, 1.0);
        let g = line(0.0, 2.0, 1.0, 0.0);
        let h = f.min(&g);
        assert_eq!(h.len(), 2);
        assert!((h.eval(0.5) - 0.5).abs() < 1e-12);
        assert!((h.eval(1.5) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn min_keeps_gaps_and_jumps() {
        let f = line(0.0, 1.0, 5.0, 0.0);
        let g = line(1.0, 2.0, 3.0, 0.0);
        let h = f.min(&g);
        assert_eq!(h.eval(0.5), 5.0);
        assert_eq!(
            h.eval(1.0),
            3.0,
            "where pieces touch the smaller value counts"
        );
        assert_eq!(h.eval(3.0), f64::INFINITY);
    }

    #[test]
    fn window_min_matches_brute_force() {
        // A non-convex function with a gap.
        let mut f = line(0.0, 1.0, 2.0, -1.5);
        f.pieces.push(Piece {
            x0: 1.0,
            x1: 2.0,
            v0: 0.5,
            slope: 2.0,
        });
        f.pieces.push(Piece {
            x0: 2.5,
            x1: 4.0,
            v0: 1.0,
            slope: -0.5,
        });
        let w = 0.7;
        let m = f.window_min(w);
        for i in 0..=500 {
            let z = -1.0 + 5.5 * f64::from(i) / 500.0;
            let mut best = f64::INFINITY;
            for k in 0..=7000 {
                let y = z + w * f64::from(k) / 7000.0;
                best = best.min(f.eval_tol(y, 0.0));
            }
            let got = m.eval_tol(z, 0.0);
            if best.is_finite() {
                assert!((got - best).abs() < 1e-3, "z={z}: {got} vs {best}");
                assert!(got <= best + 1e-12);
            } else {
                let near_edge = (z + w).abs() < 0.02 || (z - 4.0).abs() < 0.02;
                assert!(
                    got.is_infinite() || near_edge,
                    "z={z}: {got} outside the domain"
                );
            }
        }
    }

    /// A random function with jumps, gaps, isolated points and pieces of every slope sign.
    fn random_pwl(rng: &mut rand_chacha::ChaCha8Rng) -> Pwl {
        use rand::Rng;
        let mut pieces = Vec::new();
        let mut x = rng.random_range(-1.0..1.0);
        for _ in 0..rng.random_range(1..25) {
            let len = if rng.random_bool(0.1) {
                0.0
            } else {
                rng.random_range(0.01..0.6)
            };
            pieces.push(Piece {
                x0: x,
                x1: x + len,
                v0: rng.random_range(-3.0..3.0),
                slope: rng.random_range(-4.0..4.0),
            });
            x += len;
            if rng.random_bool(0.3) {
                x += rng.random_range(0.01..0.8);
            } else if len == 0.0 {
                x += 0.05;
            }
        }
        Pwl { pieces }
    }

    #[test]
    fn linear_window_min_equals_the_envelope_construction() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        for case in 0..400 {
            let f = random_pwl(&mut rng);
            let w = if case % 7 == 0 {
                1e-3
            } else {
                rng.random_range(0.05..2.5)
            };
            let fast = f.window_min(w);
            let slow = f.window_min_by_envelope(w);
            let (a, b) = (f.pieces[0].x0 - w - 0.2, f.pieces.last().unwrap().x1 + 0.2);
            for i in 0..=400 {
                let z = a + (b - a) * f64::from(i) / 400.0;
                let (u, v) = (fast.eval_tol(z, 1e-12), slow.eval_tol(z, 1e-12));
                assert!(
                    (u == v) || (u - v).abs() < 1e-9,
                    "case {case} z={z} w={w}: {u} vs {v}"
                );
            }
        }
    }

    #[test]
    fn hinge_adds_penalty_below() {
        let f = line(0.0, 4.0, 1.0, 0.0).plus_hinge_below(2.0, 3.0);
        assert!((f.eval(0.0) - 7.0).abs() < 1e-12);
        assert!((f.eval(3.0) - 1.0).abs() < 1e-12);
    }
}
