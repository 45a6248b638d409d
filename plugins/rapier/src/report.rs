//! What a rapier step reports, read from its contact pairs after the solve.

use rapier2d_f64::geometry::ContactPair;
use rapier2d_f64::math::Vector;

use sablier_framework::{ContactReport, Vec2};

use crate::hooks::Tag;
use crate::params::RapierSettings;
use crate::solver::World;
use crate::walls::vec2;

/// Fills `report` from the step just solved.
///
/// - `contacts`: collider pairs with at least one solver contact (touching or within the
///   prediction distance); `active_contacts`: those with a positive normal impulse; a
///   grain on the drum ring is one pair however many ring segments it touches.
/// - `iterations`: iterations × substeps (rapier runs a fixed number, no convergence
///   test); `updates`: solver contact points × substeps × (iterations + stabilisation
///   iterations).
/// - `converged` is always true and `residual` and `tolerance` are absent: rapier
///   measures no residual.
/// - `wall_impulse`: impulse of the grains on each wall over the step, the sum over the
///   substeps of the normal and friction impulses of its contacts.
pub(crate) fn fill_report(
    world: &World,
    settings: &RapierSettings,
    grains: usize,
    walls: usize,
    report: &mut ContactReport,
) {
    report.reset(grains, walls);
    report.iterations = (settings.iterations * settings.substeps) as f64;
    report.residual = None;
    report.converged = true;
    let physics = world.physics();
    let mut points = 0u64;
    for pair in physics.narrow_phase.contact_pairs() {
        let Some(impulse) = pair_impulse(pair, &mut points) else {
            continue;
        };
        report.contacts += 1;
        let a = Tag::unpack(physics.colliders[pair.collider1].user_data);
        let b = Tag::unpack(physics.colliders[pair.collider2].user_data);
        if impulse.normal > 0.0 {
            report.active_contacts += 1;
            for tag in [a, b] {
                if !tag.wall {
                    let count = &mut report.contacts_per_grain[tag.index];
                    *count = count.saturating_add(1);
                }
            }
        }
        // `on_first` acts on collider 1; the wall receives it, or its opposite.
        if a.wall {
            report.wall_impulse[a.index] += impulse.on_first;
        }
        if b.wall {
            report.wall_impulse[b.index] -= impulse.on_first;
        }
    }
    report.updates = points
        * settings.substeps as u64
        * (settings.iterations + settings.stabilization_iterations) as u64;
}

struct PairImpulse {
    /// Sum of the normal impulses (N s per unit depth).
    normal: f64,
    /// Impulse on collider 1's body over the step.
    on_first: Vec2,
}

/// The pair's impulse, or `None` when the solver saw no contact point of it.
fn pair_impulse(pair: &ContactPair, points: &mut u64) -> Option<PairImpulse> {
    let rigid = pair.rigid()?;
    let mut seen = false;
    let mut normal = 0.0;
    let mut on_first = Vector::ZERO;
    for manifold in rigid.solver_manifolds() {
        // rapier pushes body 1 along −n, its friction acts along the perpendicular of −n
        // (parry's orthonormal basis in 2D, (−y, x)).
        let push = -manifold.data.normal;
        let tangent = Vector::new(-push.y, push.x);
        for contact in &manifold.data.solver_contacts {
            seen = true;
            *points += 1;
            let k = contact.contact_indices()[0] as usize;
            let data = &manifold.points[k].data;
            normal += data.impulse;
            on_first += data.impulse * push + data.tangent_impulse[0] * tangent;
        }
    }
    seen.then(|| PairImpulse {
        normal,
        on_first: vec2(on_first),
    })
}
