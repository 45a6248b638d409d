//! Walls as kinematic rapier bodies. Each body's origin is the wall's reference point
//! (a segment's `from`, a circle's centre) with the wall's shape fixed in that frame, so
//! that the body's pose is (reference point, accumulated rotation) and its velocity is the
//! wall's prescribed rigid motion.

use rapier2d_f64::geometry::ColliderBuilder;
use rapier2d_f64::math::Vector;

use sablier_framework::Vec2;
use sablier_framework::model::{CircleSide, Wall, WallShape};

/// Segments of the ring that stands for a drum (a circle with grains inside): rapier has
/// no concave circle. The vertices lie at R_v = 2R / (1 + cos(π/N)), so that the chords'
/// midpoints (R_v cos(π/N)) and the vertices straddle the circle: the radial error is at
/// most R (1 − cos(π/N)) / (1 + cos(π/N)) ≈ R π² / (4 N²). N is chosen so that this is at
/// most `RING_ERROR_FRACTION` of the smallest grain radius: for the seed's drum
/// (R = 0.11 m, r ≥ 1.275 mm) that is N = 1460 segments and an error of 1.27e-7 m.
pub const RING_ERROR_FRACTION: f64 = 1e-4;

/// Fewest and most segments of a drum ring.
const RING_SEGMENTS: (usize, usize) = (64, 1 << 16);

/// Number of ring segments for a drum of radius `radius` and grains of radius ≥ `min_radius`.
pub fn ring_segments(radius: f64, min_radius: f64) -> usize {
    let error = RING_ERROR_FRACTION * min_radius;
    let n = (std::f64::consts::PI * (radius / (4.0 * error)).sqrt()).ceil();
    (n as usize).clamp(RING_SEGMENTS.0, RING_SEGMENTS.1)
}

/// Largest radial distance between the ring of `n` segments and the circle of `radius`.
pub fn ring_error(radius: f64, n: usize) -> f64 {
    let c = (std::f64::consts::PI / n as f64).cos();
    radius * (1.0 - c) / (1.0 + c)
}

pub fn vector(v: Vec2) -> Vector {
    Vector::new(v.x, v.y)
}

pub fn vec2(v: Vector) -> Vec2 {
    Vec2::new(v.x, v.y)
}

/// The wall's reference point in world coordinates.
pub fn reference_point(wall: &Wall) -> Vec2 {
    match wall.shape {
        WallShape::Segment { from, .. } => from,
        WallShape::Circle { centre, .. } => centre,
    }
}

/// The wall's collider in its body's frame (origin at the reference point, angle 0 at
/// the wall's current orientation).
pub fn wall_collider(wall: &Wall, min_radius: f64) -> ColliderBuilder {
    match wall.shape {
        WallShape::Segment { from, to } => {
            ColliderBuilder::segment(Vector::ZERO, vector(to - from))
        }
        WallShape::Circle {
            radius,
            side: CircleSide::Outside,
            ..
        } => ColliderBuilder::ball(radius),
        WallShape::Circle {
            radius,
            side: CircleSide::Inside,
            ..
        } => {
            let n = ring_segments(radius, min_radius);
            let vertex_radius = 2.0 * radius / (1.0 + (std::f64::consts::PI / n as f64).cos());
            // Clockwise winding: the oriented polyline is solid outside, so a grain pushed
            // against the drum is only ever pushed back inwards.
            let vertices = (0..n)
                .map(|k| {
                    let angle = -2.0 * std::f64::consts::PI * k as f64 / n as f64;
                    Vector::new(vertex_radius * angle.cos(), vertex_radius * angle.sin())
                })
                .collect();
            let indices = (0..n as u32).map(|k| [k, (k + 1) % n as u32]).collect();
            ColliderBuilder::oriented_polyline(vertices, Some(indices))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seed_drum_ring_is_far_finer_than_a_grain() {
        let (radius, min_radius) = (0.11, 1.275e-3);
        let n = ring_segments(radius, min_radius);
        assert_eq!(n, 1460);
        assert!(ring_error(radius, n) <= RING_ERROR_FRACTION * min_radius);
        assert!(ring_error(radius, n - 1) > 0.99 * RING_ERROR_FRACTION * min_radius);
    }
}
