//! P1 triangle geometry: area, shape-function gradients, element size.

use sablier_framework::Vec2;

/// Barycentric coordinates of the 3-point rule exact for quadratics; each weighs area/3.
pub const QUADRATURE: [[f64; 3]; 3] = [
    [2.0 / 3.0, 1.0 / 6.0, 1.0 / 6.0],
    [1.0 / 6.0, 2.0 / 3.0, 1.0 / 6.0],
    [1.0 / 6.0, 1.0 / 6.0, 2.0 / 3.0],
];

/// One counter-clockwise P1 triangle.
#[derive(Clone, Copy, Debug)]
pub struct P1Triangle {
    pub nodes: [usize; 3],
    pub area: f64,
    /// ∇N_a, constant over the triangle.
    pub grad: [Vec2; 3],
    /// h = 2 √(area / π), the diameter of the disk of the same area.
    pub h: f64,
}

impl P1Triangle {
    pub fn new(points: &[Vec2], nodes: [usize; 3]) -> Self {
        let [x0, x1, x2] = nodes.map(|n| points[n]);
        let twice_area = (x1 - x0).perp(&(x2 - x0));
        let grad = [
            Vec2::new(x1.y - x2.y, x2.x - x1.x) / twice_area,
            Vec2::new(x2.y - x0.y, x0.x - x2.x) / twice_area,
            Vec2::new(x0.y - x1.y, x1.x - x0.x) / twice_area,
        ];
        let area = 0.5 * twice_area;
        P1Triangle {
            nodes,
            area,
            grad,
            h: 2.0 * (area / std::f64::consts::PI).sqrt(),
        }
    }

    /// Barycentric coordinates of `point`; all in [0, 1] when it lies inside.
    pub fn barycentric(&self, points: &[Vec2], point: Vec2) -> [f64; 3] {
        let x0 = points[self.nodes[0]];
        let (l1, l2) = (
            self.grad[1].dot(&(point - x0)),
            self.grad[2].dot(&(point - x0)),
        );
        [1.0 - l1 - l2, l1, l2]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gradients_reproduce_linear_fields() {
        let points = [
            Vec2::new(0.1, 0.2),
            Vec2::new(1.3, 0.0),
            Vec2::new(0.4, 0.9),
        ];
        let tri = P1Triangle::new(&points, [0, 1, 2]);
        let field = |p: Vec2| 2.0 * p.x - 3.0 * p.y + 0.5;
        let gradient: Vec2 = (0..3).map(|a| field(points[a]) * tri.grad[a]).sum();
        assert!((gradient - Vec2::new(2.0, -3.0)).norm() < 1e-14);
        let centre = (points[0] + points[1] + points[2]) / 3.0;
        let bary = tri.barycentric(&points, centre);
        assert!(bary.iter().all(|b| (b - 1.0 / 3.0).abs() < 1e-14));
        assert!(tri.area > 0.0);
    }
}
