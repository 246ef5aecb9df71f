//! Quadrature rules on the reference point, line `[0,1]`, triangle and tetrahedron.
//!
//! Weights sum to the reference measure (1, 1/2, 1/6). Symmetric rules with positive
//! weights are used where known (Dunavant on triangles, Keast / Walkington on tetrahedra);
//! other degrees use collapsed (Duffy) Gauss-Legendre products, which exist for every
//! degree and also have positive weights.

use porofrac_mesh::CellKind;

/// A quadrature rule: points in reference coordinates (unused coordinates 0) and weights.
#[derive(Clone, Debug, PartialEq)]
pub struct QuadratureRule {
    /// Reference dimension (0 to 3).
    pub dim: usize,
    /// Polynomial degree integrated exactly.
    pub degree: usize,
    /// Points in reference coordinates.
    pub points: Vec<[f64; 3]>,
    /// Weights; they sum to the measure of the reference element.
    pub weights: Vec<f64>,
}

impl QuadratureRule {
    /// Number of points.
    pub fn len(&self) -> usize {
        self.weights.len()
    }

    /// True if the rule has no point (never for the constructors here).
    pub fn is_empty(&self) -> bool {
        self.weights.is_empty()
    }

    /// A rule on the reference element of `kind` exact for polynomials of `degree` (the
    /// single point with weight 1 for [`CellKind::Point1`]).
    pub fn for_kind(kind: CellKind, degree: usize) -> QuadratureRule {
        match kind.dim() {
            0 => QuadratureRule {
                dim: 0,
                degree,
                points: vec![[0.0; 3]],
                weights: vec![1.0],
            },
            1 => QuadratureRule::line(degree),
            2 => QuadratureRule::triangle(degree),
            _ => QuadratureRule::tetrahedron(degree),
        }
    }

    /// Gauss-Legendre on `[0, 1]` with `ceil((degree+1)/2)` points (any degree).
    pub fn line(degree: usize) -> QuadratureRule {
        let n = degree / 2 + 1;
        let (x, w) = gauss_legendre(n);
        QuadratureRule {
            dim: 1,
            degree: 2 * n - 1,
            points: x.iter().map(|&x| [x, 0.0, 0.0]).collect(),
            weights: w,
        }
    }

    /// Triangle rule exact for `degree`: Dunavant (1990) symmetric rules for degrees
    /// 1, 2, 4 (also used for 3), 5, 6 and 8 (also used for 7); collapsed Gauss beyond.
    pub fn triangle(degree: usize) -> QuadratureRule {
        let mut b = SymBuilder::new(2);
        let used = match degree {
            0 | 1 => {
                b.orbit(&[1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0], 1.0);
                1
            }
            2 => {
                b.orbit(&[2.0 / 3.0, 1.0 / 6.0, 1.0 / 6.0], 1.0 / 3.0);
                2
            }
            3 | 4 => {
                b.s21(0.445948490915965, 0.223381589678011);
                b.s21(0.091576213509771, 0.109951743655322);
                4
            }
            5 => {
                let s15 = 15f64.sqrt();
                b.orbit(&[1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0], 9.0 / 40.0);
                b.s21((6.0 + s15) / 21.0, (155.0 + s15) / 1200.0);
                b.s21((6.0 - s15) / 21.0, (155.0 - s15) / 1200.0);
                5
            }
            6 => {
                b.s21(0.249286745170910, 0.116786275726379);
                b.s21(0.063089014491502, 0.050844906370207);
                b.orbit(
                    &[0.053145049844817, 0.310352451033784, 0.636502499121399],
                    0.082851075618374,
                );
                6
            }
            7 | 8 => {
                b.orbit(&[1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0], 0.144315607677787);
                b.s21(0.459292588292723, 0.095091634267285);
                b.s21(0.170569307751760, 0.103217370534718);
                b.s21(0.050547228317031, 0.032458497623198);
                b.orbit(
                    &[0.008394777409958, 0.263112829634638, 0.728492392955404],
                    0.027230314174435,
                );
                8
            }
            _ => return collapsed(2, degree),
        };
        // Dunavant weights are normalised to 1: scale to the area 1/2.
        b.finish(used, 0.5)
    }

    /// Tetrahedron rule exact for `degree`: centroid (1), the 4-point rule (2), the
    /// 14-point positive rule of degree 5 (Walkington) for 3..=5; collapsed Gauss beyond.
    pub fn tetrahedron(degree: usize) -> QuadratureRule {
        let mut b = SymBuilder::new(3);
        let used = match degree {
            0 | 1 => {
                b.orbit(&[0.25; 4], 1.0);
                1
            }
            2 => {
                let a = (5.0 - 5f64.sqrt()) / 20.0;
                b.orbit(&[a, a, a, 1.0 - 3.0 * a], 0.25);
                2
            }
            3..=5 => {
                // Weights for the volume 1/6, rescaled to 1 here.
                let a = 0.0927352503108912;
                b.orbit(&[a, a, a, 1.0 - 3.0 * a], 6.0 * 0.01224884051939366);
                let c = 0.3108859192633006;
                b.orbit(&[c, c, c, 1.0 - 3.0 * c], 6.0 * 0.01878132095300264);
                let d = 0.4544962958743504;
                b.orbit(&[d, d, 0.5 - d, 0.5 - d], 6.0 * 0.007091003462846911);
                5
            }
            _ => return collapsed(3, degree),
        };
        b.finish(used, 1.0 / 6.0)
    }

    /// This rule (on the reference line or triangle) mapped onto the sub-simplex of the
    /// reference element with vertices `v` (2 for a line, 3 for a triangle), its weights
    /// scaled by the piece's measure.
    fn mapped(&self, v: &[[f64; 3]]) -> QuadratureRule {
        let e = |k: usize| [0, 1, 2].map(|i| v[k][i] - v[0][i]);
        let (jac, e1, e2) = match self.dim {
            1 => (e(1)[0].abs(), e(1), [0.0; 3]),
            _ => {
                let (a, b) = (e(1), e(2));
                ((a[0] * b[1] - a[1] * b[0]).abs(), a, b)
            }
        };
        QuadratureRule {
            dim: self.dim,
            degree: self.degree,
            points: self
                .points
                .iter()
                .map(|p| [0, 1, 2].map(|i| v[0][i] + p[0] * e1[i] + p[1] * e2[i]))
                .collect(),
            weights: self.weights.iter().map(|w| w * jac).collect(),
        }
    }

    /// A composite rule of the same degree on the reference line or triangle: this rule on
    /// each side of the zero set of `phi`, a function of the reference point that is linear on
    /// triangles and may be of any degree on lines (given through `vertices`, its values at the
    /// vertices), so that an integrand with a kink along phi = 0 is integrated as exactly as a
    /// smooth one. `None` if phi keeps its sign on the element (no split needed).
    pub fn split(
        &self,
        vertices: &[f64],
        phi: impl Fn(&[f64; 3]) -> f64,
    ) -> Option<QuadratureRule> {
        let (lo, hi) = vertices
            .iter()
            .fold((f64::MAX, f64::MIN), |(a, b), &x| (a.min(x), b.max(x)));
        if !(lo < 0.0 && hi > 0.0) {
            return None;
        }
        let pieces: Vec<Vec<[f64; 3]>> = match self.dim {
            1 => {
                // one sign change between the vertices: bisect phi along the line
                let (mut a, mut b) = (0.0, 1.0);
                let s0 = vertices[0] < 0.0;
                for _ in 0..60 {
                    let m = 0.5 * (a + b);
                    if (phi(&[m, 0.0, 0.0]) < 0.0) == s0 {
                        a = m;
                    } else {
                        b = m;
                    }
                }
                let c = [0.5 * (a + b), 0.0, 0.0];
                vec![vec![[0.0; 3], c], vec![c, [1.0, 0.0, 0.0]]]
            }
            2 => {
                let tri = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]];
                let mut out = Vec::new();
                for sign in [1.0, -1.0] {
                    let side = clip(&tri, &vertices.iter().map(|x| sign * x).collect::<Vec<_>>());
                    // a fan of triangles over the clipped polygon
                    for k in 1..side.len().saturating_sub(1) {
                        out.push(vec![side[0], side[k], side[k + 1]]);
                    }
                }
                out
            }
            _ => return None,
        };
        let mut rule = QuadratureRule {
            dim: self.dim,
            degree: self.degree,
            points: Vec::new(),
            weights: Vec::new(),
        };
        for piece in pieces {
            let m = self.mapped(&piece);
            rule.points.extend(m.points);
            rule.weights.extend(m.weights);
        }
        Some(rule)
    }
}

/// The part of the polygon `poly` where the linear function with values `f` at its corners is
/// non-negative (Sutherland-Hodgman against one half-plane).
fn clip(poly: &[[f64; 3]], f: &[f64]) -> Vec<[f64; 3]> {
    let mut out = Vec::new();
    for k in 0..poly.len() {
        let j = (k + 1) % poly.len();
        let (a, b, fa, fb) = (poly[k], poly[j], f[k], f[j]);
        if fa >= 0.0 {
            out.push(a);
        }
        if (fa < 0.0) != (fb < 0.0) && fa != fb {
            let t = fa / (fa - fb);
            out.push([0, 1, 2].map(|i| a[i] + t * (b[i] - a[i])));
        }
    }
    out
}

/// Builds symmetric simplex rules from barycentric orbits.
struct SymBuilder {
    dim: usize,
    points: Vec<[f64; 3]>,
    weights: Vec<f64>,
}

impl SymBuilder {
    fn new(dim: usize) -> Self {
        SymBuilder {
            dim,
            points: Vec::new(),
            weights: Vec::new(),
        }
    }

    /// Triangle orbit (a, a, 1-2a).
    fn s21(&mut self, a: f64, w: f64) {
        self.orbit(&[a, a, 1.0 - 2.0 * a], w);
    }

    /// All distinct permutations of the barycentric tuple `l` (length dim+1), each with
    /// weight `w` (normalised to a unit reference measure).
    fn orbit(&mut self, l: &[f64], w: f64) {
        let n = self.dim + 1;
        debug_assert_eq!(l.len(), n);
        let mut perms: Vec<Vec<f64>> = Vec::new();
        permute(&mut l.to_vec(), 0, &mut perms);
        let mut seen: Vec<[f64; 3]> = Vec::new();
        for p in perms {
            // Reference coordinates are the barycentrics 1..=dim.
            let mut x = [0.0; 3];
            x[..self.dim].copy_from_slice(&p[1..n]);
            if seen.iter().any(|s| s == &x) {
                continue;
            }
            seen.push(x);
            self.points.push(x);
            self.weights.push(w);
        }
    }

    fn finish(self, degree: usize, measure: f64) -> QuadratureRule {
        QuadratureRule {
            dim: self.dim,
            degree,
            points: self.points,
            weights: self.weights.into_iter().map(|w| w * measure).collect(),
        }
    }
}

fn permute(v: &mut Vec<f64>, k: usize, out: &mut Vec<Vec<f64>>) {
    if k == v.len() {
        out.push(v.clone());
        return;
    }
    for i in k..v.len() {
        v.swap(k, i);
        permute(v, k + 1, out);
        v.swap(k, i);
    }
}

/// Gauss-Legendre points and weights on `[0, 1]` (Newton iteration on P_n).
pub fn gauss_legendre(n: usize) -> (Vec<f64>, Vec<f64>) {
    let mut x = vec![0.0; n];
    let mut w = vec![0.0; n];
    for i in 0..n {
        // Initial guess (Tricomi), roots of P_n on [-1, 1] in decreasing order.
        let mut t = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        let mut dp = 1.0;
        for _ in 0..100 {
            let (p, d) = legendre(n, t);
            dp = d;
            let dt = p / d;
            t -= dt;
            if dt.abs() < 1e-16 {
                break;
            }
        }
        let (_, d) = legendre(n, t);
        if d != 0.0 {
            dp = d;
        }
        x[n - 1 - i] = 0.5 * (1.0 + t);
        w[n - 1 - i] = 1.0 / ((1.0 - t * t) * dp * dp);
    }
    (x, w)
}

/// Legendre polynomial P_n(t) and its derivative.
fn legendre(n: usize, t: f64) -> (f64, f64) {
    let (mut p0, mut p1) = (1.0, t);
    if n == 0 {
        return (1.0, 0.0);
    }
    for k in 2..=n {
        let k = k as f64;
        let p2 = ((2.0 * k - 1.0) * t * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
    }
    let d = n as f64 * (t * p1 - p0) / (t * t - 1.0);
    (p1, d)
}

/// Collapsed Gauss-Legendre product rule on the triangle (dim 2) or tetrahedron (dim 3)
/// exact for `degree`: x = a(1-b)(1-c), y = b(1-c), z = c, with the Jacobian
/// (1-b)(1-c)^2 raising the degree in b by 1 and in c by 2.
fn collapsed(dim: usize, degree: usize) -> QuadratureRule {
    let (ga, wa) = gauss_legendre(degree / 2 + 1);
    let (gb, wb) = gauss_legendre(degree.div_ceil(2) + 1);
    let mut points = Vec::new();
    let mut weights = Vec::new();
    if dim == 2 {
        for (&b, &wbj) in gb.iter().zip(&wb) {
            for (&a, &wai) in ga.iter().zip(&wa) {
                points.push([a * (1.0 - b), b, 0.0]);
                weights.push(wai * wbj * (1.0 - b));
            }
        }
    } else {
        let (gc, wc) = gauss_legendre((degree + 2) / 2 + 1);
        for (&c, &wck) in gc.iter().zip(&wc) {
            for (&b, &wbj) in gb.iter().zip(&wb) {
                for (&a, &wai) in ga.iter().zip(&wa) {
                    points.push([a * (1.0 - b) * (1.0 - c), b * (1.0 - c), c]);
                    weights.push(wai * wbj * wck * (1.0 - b) * (1.0 - c) * (1.0 - c));
                }
            }
        }
    }
    QuadratureRule {
        dim,
        degree,
        points,
        weights,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fact(n: usize) -> f64 {
        (1..=n).map(|k| k as f64).product()
    }

    /// Exact integral of x^i y^j z^k over the reference simplex of dimension `dim`:
    /// i! j! k! / (i+j+k+dim)!.
    fn exact(dim: usize, e: [usize; 3]) -> f64 {
        fact(e[0]) * fact(e[1]) * fact(e[2]) / fact(e[0] + e[1] + e[2] + dim)
    }

    fn check(rule: &QuadratureRule, degree: usize) {
        let dim = rule.dim;
        assert!(rule.weights.iter().all(|&w| w > 0.0), "negative weight");
        for i in 0..=degree {
            for j in 0..=(if dim >= 2 { degree - i } else { 0 }) {
                for k in 0..=(if dim == 3 { degree - i - j } else { 0 }) {
                    let q: f64 = rule
                        .points
                        .iter()
                        .zip(&rule.weights)
                        .map(|(p, w)| {
                            w * p[0].powi(i as i32) * p[1].powi(j as i32) * p[2].powi(k as i32)
                        })
                        .sum();
                    let ex = exact(dim, [i, j, k]);
                    assert!(
                        ((q - ex) / ex).abs() < 1e-12,
                        "dim {dim} degree {degree} ({} points): x^{i} y^{j} z^{k}: {q} vs {ex}",
                        rule.len()
                    );
                }
            }
        }
    }

    #[test]
    fn split_rules_integrate_kinks_exactly() {
        // Requirement (a load with a kink, such as water up to a level): the composite rule
        // integrates max(phi, 0) p exactly for polynomials p of the rule's degree less one.
        // Line: phi = xi - c (quadratic phi through a curved facet: the same root).
        let c: f64 = 0.3;
        let rule = QuadratureRule::line(4);
        assert!(rule.split(&[1.0, 2.0], |x| x[0] + 1.0).is_none());
        let split = rule.split(&[-c, 1.0 - c], |x| x[0] - c).unwrap();
        for i in 0..=3 {
            let q: f64 = split
                .points
                .iter()
                .zip(&split.weights)
                .map(|(p, w)| w * (p[0] - c).max(0.0) * p[0].powi(i))
                .sum();
            // int_c^1 (x - c) x^i dx
            let i = i as f64;
            let ex = (1.0 - c.powf(i + 2.0)) / (i + 2.0) - c * (1.0 - c.powf(i + 1.0)) / (i + 1.0);
            assert!((q - ex).abs() < 1e-14, "x^{i}: {q} against {ex}");
        }
        // The plain rule misses it by far more than round-off: the test can fail.
        let plain: f64 = rule
            .points
            .iter()
            .zip(&rule.weights)
            .map(|(p, w)| w * (p[0] - c).max(0.0))
            .sum();
        assert!((plain - (1.0 - c).powi(2) / 2.0).abs() > 1e-4);

        // Triangle: the line phi = a xi + b eta + d cutting off one corner, two corners, or
        // through a vertex; against a fine subdivision of the reference triangle (2e-6: its own
        // error on the kink, O(h^2) with 200 divisions).
        let rule = QuadratureRule::triangle(4);
        let fine = |f: &dyn Fn(f64, f64) -> f64| {
            let n = 200;
            let h = 1.0 / n as f64;
            let base = QuadratureRule::triangle(2);
            let mut s = 0.0;
            for i in 0..n {
                for j in 0..n - i {
                    let (x, y) = (i as f64 * h, j as f64 * h);
                    let mut tris = vec![[[x, y, 0.0], [x + h, y, 0.0], [x, y + h, 0.0]]];
                    if i + j + 1 < n {
                        tris.push([[x + h, y, 0.0], [x + h, y + h, 0.0], [x, y + h, 0.0]]);
                    }
                    for t in tris {
                        let m = base.mapped(&t);
                        for (p, w) in m.points.iter().zip(&m.weights) {
                            s += w * f(p[0], p[1]);
                        }
                    }
                }
            }
            s
        };
        for (a, b, d) in [
            (1.0, 0.7, -0.4),
            (-1.0, 0.2, 0.6),
            (1.0, -1.0, 0.0),
            (0.3, 1.0, -0.5),
        ] {
            let phi = |x: f64, y: f64| a * x + b * y + d;
            let vertices = [phi(0.0, 0.0), phi(1.0, 0.0), phi(0.0, 1.0)];
            let split = rule.split(&vertices, |x| phi(x[0], x[1])).unwrap();
            let area: f64 = split.weights.iter().sum();
            assert!((area - 0.5).abs() < 1e-14);
            for (i, j) in [(0, 0), (1, 0), (0, 1), (1, 2)] {
                let f = |x: f64, y: f64| phi(x, y).max(0.0) * x.powi(i) * y.powi(j);
                let q: f64 = split
                    .points
                    .iter()
                    .zip(&split.weights)
                    .map(|(p, w)| w * f(p[0], p[1]))
                    .sum();
                let ex = fine(&f);
                assert!(
                    (q - ex).abs() < 2e-6,
                    "({a}, {b}, {d}) x^{i} y^{j}: {q} against {ex}"
                );
            }
        }
    }

    #[test]
    fn line_rules_exact() {
        for d in 0..=15 {
            let r = QuadratureRule::line(d);
            assert!(r.degree >= d);
            check(&r, d);
        }
    }

    #[test]
    fn triangle_rules_exact() {
        for d in 0..=12 {
            let r = QuadratureRule::triangle(d);
            assert!(r.degree >= d);
            check(&r, d);
        }
        // Point counts of the Dunavant rules.
        let n: Vec<usize> = [1, 2, 4, 5, 6, 8]
            .iter()
            .map(|&d| QuadratureRule::triangle(d).len())
            .collect();
        assert_eq!(n, vec![1, 3, 6, 7, 12, 16]);
    }

    #[test]
    fn tetrahedron_rules_exact() {
        for d in 0..=9 {
            let r = QuadratureRule::tetrahedron(d);
            assert!(r.degree >= d);
            check(&r, d);
        }
        let n: Vec<usize> = [1, 2, 5]
            .iter()
            .map(|&d| QuadratureRule::tetrahedron(d).len())
            .collect();
        assert_eq!(n, vec![1, 4, 14]);
    }
}
