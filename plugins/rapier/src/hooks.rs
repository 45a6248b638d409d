//! Exact friction per material pair. rapier combines one coefficient per collider with a
//! combine rule, which cannot express an arbitrary table of μ per pair; its contact
//! modification hook can: every collider carries its material in `user_data` and the hook
//! writes the case's μ for the pair into each manifold before the solve.

use rapier2d_f64::pipeline::{ContactModificationContext, PhysicsHooks};

use sablier_framework::model::Materials;

/// What a collider stands for, packed in its `user_data`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Tag {
    pub material: u16,
    /// Grain index, or wall index when `wall`.
    pub index: usize,
    pub wall: bool,
}

const WALL_BIT: u128 = 1 << 127;

impl Tag {
    pub fn pack(self) -> u128 {
        self.material as u128 | ((self.index as u128) << 16) | if self.wall { WALL_BIT } else { 0 }
    }

    pub fn unpack(data: u128) -> Tag {
        Tag {
            material: (data & 0xffff) as u16,
            index: ((data >> 16) as u64) as usize,
            wall: data & WALL_BIT != 0,
        }
    }
}

/// Sets μ of the case's material pair and zero restitution on every manifold.
pub struct PairFriction<'a> {
    pub materials: &'a Materials,
}

impl PhysicsHooks for PairFriction<'_> {
    fn modify_solver_contacts(&self, context: &mut ContactModificationContext) {
        let a = Tag::unpack(context.colliders[context.collider1].user_data);
        let b = Tag::unpack(context.colliders[context.collider2].user_data);
        // Case validation requires μ for every pair of materials that can meet.
        let mu = self.materials.friction(a.material, b.material);
        if let Some(rigid) = context.rigid_mut() {
            *rigid.friction = if mu.is_nan() { 0.0 } else { mu };
            *rigid.restitution = 0.0;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tags_round_trip() {
        for tag in [
            Tag {
                material: 3,
                index: 123_456,
                wall: false,
            },
            Tag {
                material: u16::MAX,
                index: 7,
                wall: true,
            },
        ] {
            assert_eq!(Tag::unpack(tag.pack()), tag);
        }
    }
}
