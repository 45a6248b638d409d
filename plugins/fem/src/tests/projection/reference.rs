//! An independent computation of ∫_{disk ∩ T} φ_a, the reference of the projection tests.
//!
//! The reference integrates over each triangle T ∩ disk by horizontal chords: at height
//! y = c_y + r sin θ the disk's chord is [c_x − r cos θ, c_x + r cos θ]; cut by T's span
//! at y it is [x₁, x₂], over which φ_a is linear, so ∫ φ_a dx = (x₂ − x₁) φ_a(midpoint)
//! exactly. The outer integral over θ (dy = r cos θ dθ, which removes the square-root
//! ends of the chords) is adaptive Gauss–Kronrod (7/15), split at the heights of the
//! vertices and of the circle's crossings of the edges' lines, and bisected until the
//! embedded error estimate is below 1e-15 r² per interval.
//! Nothing of it is shared with the projection's Green's-theorem cut.

use sablier_framework::Vec2;
use sablier_mesh::Mesh;

/// Kronrod 15-point nodes (positive half) and weights, and the embedded Gauss 7-point
/// weights at the odd nodes (QUADPACK's qk15), digits as published.
#[allow(clippy::excessive_precision)]
const KRONROD_NODES: [f64; 8] = [
    0.991455371120812639206854697526329,
    0.949107912342758524526189684047851,
    0.864864423359769072789712788640926,
    0.741531185599394439863864773280788,
    0.586087235467691130294144845693013,
    0.405845151377397166906606412076961,
    0.207784955007898467600689403773245,
    0.0,
];
#[allow(clippy::excessive_precision)]
const KRONROD_WEIGHTS: [f64; 8] = [
    0.022935322010529224963732008058970,
    0.063092092629978553290700663189204,
    0.104790010322250183839876322541518,
    0.140653259715525918745189590510238,
    0.169004726639267902826583426598550,
    0.190350578064785409913256402421014,
    0.204432940075298892414161999234649,
    0.209482141084727828012999174891714,
];
#[allow(clippy::excessive_precision)]
const GAUSS_WEIGHTS: [f64; 4] = [
    0.129484966168869693270611432679082,
    0.279705391489276667901467771423780,
    0.381830050505118944950369775488975,
    0.417959183673469387755102040816327,
];

pub type Moments = [f64; 4]; // ∫ 1, ∫ φ_0, ∫ φ_1, ∫ φ_2

fn axpy(acc: &mut Moments, w: f64, x: &Moments) {
    acc.iter_mut().zip(x).for_each(|(a, x)| *a += w * x);
}

/// Kronrod and Gauss estimates of ∫_a^b f.
pub fn gauss_kronrod(f: &impl Fn(f64) -> Moments, a: f64, b: f64) -> (Moments, Moments) {
    let (mid, half) = (0.5 * (a + b), 0.5 * (b - a));
    let (mut kronrod, mut gauss) = ([0.0; 4], [0.0; 4]);
    for (k, (&x, &w)) in KRONROD_NODES.iter().zip(&KRONROD_WEIGHTS).enumerate() {
        let points: &[f64] = if x == 0.0 {
            &[mid]
        } else {
            &[mid - half * x, mid + half * x]
        };
        for &p in points {
            let value = f(p);
            axpy(&mut kronrod, w * half, &value);
            if k % 2 == 1 {
                axpy(&mut gauss, GAUSS_WEIGHTS[k / 2] * half, &value);
            }
        }
    }
    (kronrod, gauss)
}

fn adaptive(f: &impl Fn(f64) -> Moments, a: f64, b: f64, tol: f64, depth: u32) -> Moments {
    let (kronrod, gauss) = gauss_kronrod(f, a, b);
    let error = (0..4)
        .map(|k| (kronrod[k] - gauss[k]).abs())
        .fold(0.0, f64::max);
    if error <= tol || depth == 0 {
        return kronrod;
    }
    let m = 0.5 * (a + b);
    let (left, right) = (
        adaptive(f, a, m, tol, depth - 1),
        adaptive(f, m, b, tol, depth - 1),
    );
    std::array::from_fn(|k| left[k] + right[k])
}

/// φ_a(p) for the triangle `t` = (a, b, c): area(p, b, c) / area(a, b, c), rotated.
fn hat(t: [Vec2; 3], a: usize, p: Vec2) -> f64 {
    let (b, c) = (t[(a + 1) % 3], t[(a + 2) % 3]);
    (b - p).perp(&(c - p)) / (b - t[a]).perp(&(c - t[a]))
}

/// The x-range of triangle `t` on the line at height y, if it meets it.
fn span_at(t: [Vec2; 3], y: f64) -> Option<(f64, f64)> {
    let mut range: Option<(f64, f64)> = None;
    let mut add = |x: f64| range = Some(range.map_or((x, x), |(lo, hi)| (lo.min(x), hi.max(x))));
    for k in 0..3 {
        let (p, q) = (t[k], t[(k + 1) % 3]);
        if p.y == q.y {
            if p.y == y {
                add(p.x);
                add(q.x);
            }
        } else if p.y.min(q.y) <= y && y <= p.y.max(q.y) {
            add(p.x + (y - p.y) * (q.x - p.x) / (q.y - p.y));
        }
    }
    range
}

/// The heights where the circle (c, r) meets the lines through the triangle's edges.
fn circle_line_heights(t: [Vec2; 3], c: Vec2, r: f64) -> Vec<f64> {
    let mut heights = Vec::new();
    for k in 0..3 {
        // |p + s d − c|² = r²: s² |d|² + 2 s d·(p − c) + |p − c|² − r² = 0.
        let (p, d) = (t[k], t[(k + 1) % 3] - t[k]);
        let (a, b, e) = (d.dot(&d), d.dot(&(p - c)), (p - c).dot(&(p - c)) - r * r);
        let disc = b * b - a * e;
        if disc >= 0.0 {
            for s in [(-b - disc.sqrt()) / a, (-b + disc.sqrt()) / a] {
                heights.push(p.y + s * d.y);
            }
        }
    }
    heights
}

/// [∫ 1, ∫ φ_0, ∫ φ_1, ∫ φ_2] over T ∩ disk(c, r) by chords (see the module comment).
pub fn reference_moments(t: [Vec2; 3], c: Vec2, r: f64) -> Moments {
    let (lo, hi) = t
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
            (lo.min(p.y), hi.max(p.y))
        });
    let (y0, y1) = (lo.max(c.y - r), hi.min(c.y + r));
    if y0 >= y1 {
        return [0.0; 4];
    }
    let angle = |y: f64| ((y - c.y) / r).clamp(-1.0, 1.0).asin();
    // The integrand is smooth between the heights of the vertices and of the points
    // where the circle crosses an edge's line: break there, so that no kink (and no
    // sliver narrower than the Kronrod nodes' spacing) is left to the error estimate.
    let mut breaks: Vec<f64> = t
        .iter()
        .map(|p| p.y)
        .chain(circle_line_heights(t, c, r))
        .collect();
    breaks.retain(|&y| y0 < y && y < y1);
    breaks.extend([y0, y1]);
    let mut breaks: Vec<f64> = breaks.into_iter().map(angle).collect();
    breaks.sort_by(f64::total_cmp);
    let chord = |theta: f64| -> Moments {
        let (y, w) = (c.y + r * theta.sin(), r * theta.cos());
        let Some((xl, xr)) = span_at(t, y) else {
            return [0.0; 4];
        };
        let (x1, x2) = (xl.max(c.x - w), xr.min(c.x + w));
        if x2 <= x1 {
            return [0.0; 4];
        }
        let (length, mid) = ((x2 - x1) * w, Vec2::new(0.5 * (x1 + x2), y)); // × dy/dθ = w
        [
            length,
            length * hat(t, 0, mid),
            length * hat(t, 1, mid),
            length * hat(t, 2, mid),
        ]
    };
    let mut total = [0.0; 4];
    for pair in breaks.windows(2) {
        axpy(
            &mut total,
            1.0,
            &adaptive(&chord, pair[0], pair[1], 1e-15 * r * r, 60),
        );
    }
    total
}

/// The reference ∫_disk φ_n for every node, and the disk's area inside the mesh.
pub fn reference_nodal(mesh: &Mesh, c: Vec2, r: f64) -> (Vec<f64>, f64) {
    let mut nodal = vec![0.0; mesh.nodes().len()];
    let mut area = 0.0;
    for tri in mesh.triangles() {
        let m = reference_moments(tri.map(|n| mesh.nodes()[n]), c, r);
        area += m[0];
        for a in 0..3 {
            nodal[tri[a]] += m[a + 1];
        }
    }
    (nodal, area)
}
