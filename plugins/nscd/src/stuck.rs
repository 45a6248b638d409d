//! The contacts a solve left listed when it spent its cap, named for the error that
//! stops a run (`ContactSolver::unconverged`). The residual a run reports is the largest
//! over every contact, which may be a far contact that the sweeps never reached, since
//! the worklist never emptied; these are the contacts that kept the solve going.

use sablier_framework::model::Wall;
use sablier_framework::plugin::Unconverged;

use crate::contacts::{ContactSet, wall_of};

/// Contacts named in the message, by residual.
const NAMED: usize = 3;

#[derive(Default)]
pub struct Stuck {
    /// The contacts listed at the spent cap, by index in the set.
    listed: Vec<usize>,
    /// Sweeps of the solve, and whether its largest correction had reached a plateau
    /// (`Progress::plateau`): a few contacts kept correcting many tolerances for
    /// hundreds of sweeps or more.
    sweeps: u32,
    plateau: bool,
    /// The account of the last unconverged solve; empty after a converged one.
    detail: String,
}

impl Stuck {
    /// A new solve: nothing to report.
    pub fn clear(&mut self) {
        self.listed.clear();
        self.detail.clear();
    }

    /// The cap is spent after `sweeps` with `listed` contacts still listed.
    pub fn capture(&mut self, listed: impl Iterator<Item = usize>, sweeps: u32, plateau: bool) {
        self.listed.clear();
        self.listed.extend(listed);
        (self.sweeps, self.plateau) = (sweeps, plateau);
    }

    /// The solve is given up: names the captured contacts with the largest verified
    /// `residual`s (m).
    pub fn name(&mut self, set: &ContactSet, residual: &[f64], walls: &[Wall]) {
        let listed = &mut self.listed;
        listed.sort_by(|&a, &b| residual[b].total_cmp(&residual[a]).then(a.cmp(&b)));
        let named: Vec<String> = listed
            .iter()
            .take(NAMED)
            .map(|&k| {
                let c = &set.contacts[k];
                let with = match wall_of(set.key[k]) {
                    Some(wall) => format!(
                        "wall `{}`",
                        walls.get(wall).map_or("?", |w| w.name.as_str())
                    ),
                    None => format!("grain {}", c.j),
                };
                format!("grain {} and {with} {:.3e} m", c.i, residual[k])
            })
            .collect();
        let plateau = match self.plateau {
            true => ", no longer converging",
            false => "",
        };
        self.detail = format!(
            "{} of {} contacts still listed after {} sweeps{plateau} (largest residuals: {})",
            self.listed.len(),
            set.contacts.len(),
            self.sweeps,
            named.join(", ")
        );
    }

    /// The account of the last solve if it did not converge. More iterations may help
    /// a solve that was still converging, not one on a plateau: there a few contacts
    /// kept correcting many tolerances for thousands of sweeps, and a cap ten times
    /// larger gave the same failure bit for bit (the immersed channel at μ = 0.5,
    /// docs/validation.md), as the retries at smaller dt had already failed.
    pub fn unconverged(&self) -> Option<Unconverged> {
        (!self.detail.is_empty()).then(|| Unconverged {
            detail: self.detail.clone(),
            more_work_may_help: !self.plateau,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contacts::{Contact, WALL_FLAG};
    use sablier_framework::Vec2;
    use sablier_framework::model::{WallMotion, WallShape};

    #[test]
    fn names_the_listed_contacts_by_residual_and_hints_only_on_the_budget() {
        let mut set = ContactSet::default();
        for (i, j, key) in [
            (0, 1, 1u64),
            (1, 2, 1 << 32 | 2),
            (3, 5, WALL_FLAG | 3 << 32 | 1),
        ] {
            set.contacts.push(Contact {
                i,
                j,
                ..Contact::default()
            });
            set.key.push(key);
        }
        let walls: Vec<Wall> = ["floor", "left"]
            .iter()
            .map(|name| Wall {
                name: name.to_string(),
                shape: WallShape::Segment {
                    from: Vec2::zeros(),
                    to: Vec2::new(1.0, 0.0),
                },
                material: 0,
                motion: WallMotion {
                    velocity: Vec2::zeros(),
                    angular_velocity: 0.0,
                    pivot: Vec2::zeros(),
                },
            })
            .collect();
        let residual = [9e-6, 1e-7, 3.3e-6];
        let mut stuck = Stuck::default();
        assert!(stuck.unconverged().is_none());
        stuck.capture([1, 2].into_iter(), 8000, true);
        stuck.name(&set, &residual, &walls);
        let why = stuck.unconverged().expect("an account");
        assert_eq!(
            why.detail,
            "2 of 3 contacts still listed after 8000 sweeps, no longer converging (largest \
             residuals: grain 3 and wall `left` 3.300e-6 m, grain 1 and grain 2 1.000e-7 m)"
        );
        assert!(!why.more_work_may_help);
        stuck.capture([0].into_iter(), 4, false);
        stuck.name(&set, &residual, &walls);
        let why = stuck.unconverged().unwrap();
        assert!(
            why.detail
                .starts_with("1 of 3 contacts still listed after 4 sweeps (largest")
        );
        assert!(why.more_work_may_help);
        stuck.clear();
        assert!(stuck.unconverged().is_none());
    }
}
