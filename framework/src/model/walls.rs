//! Walls: rigid boundaries of infinite mass, each with a material and a prescribed
//! motion. Segments are two-sided; circles hold grains inside (a drum) or outside
//! (an obstacle).

use crate::Vec2;

#[derive(Clone, Copy, Debug, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum CircleSide {
    /// Grains live inside the circle (a drum).
    Inside,
    /// Grains live outside the circle (an obstacle).
    Outside,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum WallShape {
    Segment {
        from: Vec2,
        to: Vec2,
    },
    Circle {
        centre: Vec2,
        radius: f64,
        side: CircleSide,
    },
}

/// Prescribed rigid motion: translation `velocity` plus rotation `angular_velocity`
/// (rad/s, counter-clockwise) about `pivot` (a circle's centre when not given).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WallMotion {
    pub velocity: Vec2,
    pub angular_velocity: f64,
    pub pivot: Vec2,
}

#[derive(Clone, Debug)]
pub struct Wall {
    pub name: String,
    pub shape: WallShape,
    pub material: u16,
    pub motion: WallMotion,
}

/// The closest approach of a grain to a wall.
#[derive(Clone, Copy, Debug)]
pub struct WallProximity {
    /// Distance between the grain's surface and the wall; negative when they overlap.
    pub gap: f64,
    /// Unit vector from the grain's centre towards the wall.
    pub normal: Vec2,
    /// The point of the wall closest to the grain.
    pub point: Vec2,
}

/// Perpendicular of `n` rotated by +90°: the tangent of the contact frame (n, t).
#[inline]
pub fn perp(n: Vec2) -> Vec2 {
    Vec2::new(-n.y, n.x)
}

impl Wall {
    /// Velocity of the wall's material point at `point`: V + Ω ẑ × (point − pivot).
    #[inline]
    pub fn surface_velocity(&self, point: Vec2) -> Vec2 {
        self.motion.velocity + self.motion.angular_velocity * perp(point - self.motion.pivot)
    }

    /// Closest approach of a grain of centre `x` and radius `r`.
    #[inline]
    pub fn proximity(&self, x: Vec2, r: f64) -> WallProximity {
        self.shape.proximity(x, r)
    }

    /// Speed bound of the wall's geometry (not of its surface): a circle spinning
    /// about its centre does not move, a segment rotating about a pivot does.
    pub fn geometry_speed(&self) -> f64 {
        let translation = self.motion.velocity.norm();
        match self.shape {
            WallShape::Circle { centre, .. } if centre == self.motion.pivot => translation,
            WallShape::Circle { centre, radius, .. } => {
                translation
                    + self.motion.angular_velocity.abs()
                        * ((centre - self.motion.pivot).norm() + radius)
            }
            WallShape::Segment { from, to } => {
                let arm = (from - self.motion.pivot)
                    .norm()
                    .max((to - self.motion.pivot).norm());
                translation + self.motion.angular_velocity.abs() * arm
            }
        }
    }

    /// Advances the prescribed motion by `dt`: rotation about the pivot, then translation.
    pub fn advance(&mut self, dt: f64) {
        let motion = self.motion;
        let (sin, cos) = (motion.angular_velocity * dt).sin_cos();
        let rotate = |p: Vec2| {
            let d = p - motion.pivot;
            motion.pivot + Vec2::new(cos * d.x - sin * d.y, sin * d.x + cos * d.y)
        };
        let shift = motion.velocity * dt;
        self.shape = match self.shape {
            WallShape::Segment { from, to } => WallShape::Segment {
                from: rotate(from) + shift,
                to: rotate(to) + shift,
            },
            WallShape::Circle {
                centre,
                radius,
                side,
            } => WallShape::Circle {
                centre: rotate(centre) + shift,
                radius,
                side,
            },
        };
        self.motion.pivot += shift;
    }

    /// Axis-aligned bounding box of the wall.
    pub fn bounds(&self) -> (Vec2, Vec2) {
        match self.shape {
            WallShape::Segment { from, to } => (from.inf(&to), from.sup(&to)),
            WallShape::Circle { centre, radius, .. } => {
                let extent = Vec2::repeat(radius);
                (centre - extent, centre + extent)
            }
        }
    }
}

impl WallShape {
    /// Closest approach of a grain of centre `x` and radius `r`.
    pub fn proximity(&self, x: Vec2, r: f64) -> WallProximity {
        match *self {
            WallShape::Segment { from, to } => segment_proximity(from, to, x, r),
            WallShape::Circle {
                centre,
                radius,
                side,
            } => {
                let offset = x - centre;
                let distance = offset.norm();
                // A grain at the exact centre has no preferred direction: pick +x.
                let outward = if distance > 0.0 {
                    offset / distance
                } else {
                    Vec2::x()
                };
                match side {
                    CircleSide::Inside => WallProximity {
                        gap: radius - distance - r,
                        normal: outward,
                        point: centre + radius * outward,
                    },
                    CircleSide::Outside => WallProximity {
                        gap: distance - radius - r,
                        normal: -outward,
                        point: centre + radius * outward,
                    },
                }
            }
        }
    }
}

fn segment_proximity(from: Vec2, to: Vec2, x: Vec2, r: f64) -> WallProximity {
    let axis = to - from;
    let length_sq = axis.norm_squared();
    let s = if length_sq > 0.0 {
        ((x - from).dot(&axis) / length_sq).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let point = from + s * axis;
    let towards = point - x;
    let distance = towards.norm();
    let normal = if distance > 0.0 {
        towards / distance
    } else {
        // Centre on the segment: push along the segment's left normal.
        let n = perp(axis);
        -n / n.norm()
    };
    WallProximity {
        gap: distance - r,
        normal,
        point,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn wall(shape: WallShape, pivot: Vec2, angular_velocity: f64) -> Wall {
        Wall {
            name: "w".into(),
            shape,
            material: 0,
            motion: WallMotion {
                velocity: Vec2::zeros(),
                angular_velocity,
                pivot,
            },
        }
    }

    #[test]
    fn drum_normal_points_outward_and_surface_moves_tangentially() {
        let drum = wall(
            WallShape::Circle {
                centre: Vec2::zeros(),
                radius: 1.0,
                side: CircleSide::Inside,
            },
            Vec2::zeros(),
            2.0,
        );
        let p = drum.proximity(Vec2::new(0.0, -0.8), 0.1);
        assert!((p.gap - 0.1).abs() < 1e-15);
        assert_eq!(p.normal, Vec2::new(0.0, -1.0));
        // Counter-clockwise rotation moves the bottom point towards +x at ω R.
        assert!((drum.surface_velocity(p.point) - Vec2::new(2.0, 0.0)).norm() < 1e-15);
        assert_eq!(drum.geometry_speed(), 0.0);
    }

    #[test]
    fn segment_endpoint_and_rotation() {
        let mut seg = wall(
            WallShape::Segment {
                from: Vec2::new(0.0, 0.0),
                to: Vec2::new(1.0, 0.0),
            },
            Vec2::zeros(),
            std::f64::consts::FRAC_PI_2,
        );
        let p = seg.proximity(Vec2::new(2.0, 0.0), 0.5);
        assert!((p.gap - 0.5).abs() < 1e-15);
        assert_eq!(p.normal, Vec2::new(-1.0, 0.0));
        seg.advance(1.0);
        let WallShape::Segment { to, .. } = seg.shape else {
            unreachable!()
        };
        assert!((to - Vec2::new(0.0, 1.0)).norm() < 1e-15);
    }
}
