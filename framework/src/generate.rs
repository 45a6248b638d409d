//! Grain generation: hexagonal lattices and random sequential addition, deterministic
//! for a given seed.

use crate::check;
use crate::config::{GenerateEntry, Packing};
use crate::model::GrainSpec;
use crate::rng::SplitMix64;
use crate::{InputError, Vec2};

/// The most grains a run holds: about 10 GB of state in 2D. A generator that would
/// place more (a region or a drum many orders too large for its grains) is refused
/// before it allocates or loops over them.
pub const MAX_GRAINS: usize = 100_000_000;

/// How many sites a hexagonal lattice of `spacing` in [lo, hi] visits (an upper bound
/// of the sites it returns, whatever `inside` keeps): compare with [`MAX_GRAINS`]
/// before calling [`hex_lattice`].
pub fn lattice_candidates(lo: Vec2, hi: Vec2, spacing: f64) -> f64 {
    let row_height = spacing * 3f64.sqrt() / 2.0;
    let rows = ((hi.y - lo.y) / row_height).max(0.0) + 1.0;
    let columns = ((hi.x - lo.x) / spacing).max(0.0) + 1.0;
    rows * columns
}

/// Sites of a hexagonal lattice of `spacing` in [lo, hi] for which `inside` holds,
/// row by row from the bottom, at most `limit` of them.
pub fn hex_lattice(
    lo: Vec2,
    hi: Vec2,
    spacing: f64,
    inside: impl Fn(Vec2) -> bool,
    limit: usize,
) -> Vec<Vec2> {
    let mut sites = Vec::new();
    let row_height = spacing * 3f64.sqrt() / 2.0;
    let mut row = 0usize;
    loop {
        let y = lo.y + row as f64 * row_height;
        if y > hi.y || sites.len() >= limit {
            break;
        }
        let shift = if row % 2 == 1 { spacing / 2.0 } else { 0.0 };
        let mut x = lo.x + shift;
        while x <= hi.x && sites.len() < limit {
            let p = Vec2::new(x, y);
            if inside(p) {
                sites.push(p);
            }
            x += spacing;
        }
        row += 1;
    }
    sites
}

/// Moves each site by a random offset of length at most `amplitude`, in place. Lattice
/// sites `amplitude` apart from overlap stay disjoint; the jitter breaks the crystal
/// whose simultaneous impacts make Gauss–Seidel converge slowly.
pub fn jitter(sites: &mut [Vec2], amplitude: f64, rng: &mut SplitMix64) {
    for site in sites {
        let length = amplitude * rng.uniform();
        let angle = std::f64::consts::TAU * rng.uniform();
        *site += length * Vec2::new(angle.cos(), angle.sin());
    }
}

/// The grains of one `[[generate]]` entry; `key` is its path for errors.
pub fn generate(entry: &GenerateEntry, key: &str) -> Result<Vec<GrainSpec>, InputError> {
    let err = |field: &str, m: String| InputError::at(format!("{key}.{field}"), m);
    let field = |name: &str| format!("{key}.{name}");
    check::positive(&field("radius_mean"), entry.radius_mean)?;
    if !(entry.radius_std >= 0.0 && 3.0 * entry.radius_std < entry.radius_mean) {
        return Err(err(
            "radius_std",
            format!("must be in [0, radius_mean/3), got {}", entry.radius_std),
        ));
    }
    check::positive(&field("density"), entry.density)?;
    check::non_negative(&field("gap"), entry.gap)?;
    let (min, max) = (Vec2::from(entry.min), Vec2::from(entry.max));
    if !(min.x < max.x && min.y < max.y) {
        return Err(err(
            "max",
            "the region must have min < max in both directions".into(),
        ));
    }
    let r_bound = entry.radius_mean + 3.0 * entry.radius_std;
    let mut rng = SplitMix64::new(entry.seed);
    let sites = match entry.packing {
        Packing::Lattice => {
            let spacing = 2.0 * r_bound * (1.0 + entry.gap);
            let margin = Vec2::repeat(r_bound * (1.0 + entry.gap));
            let candidates = lattice_candidates(min + margin, max - margin, spacing);
            if candidates.is_nan() || candidates > MAX_GRAINS as f64 {
                return Err(err(
                    "max",
                    format!(
                        "the region holds about {candidates:.2e} lattice sites, more than the {MAX_GRAINS} grains a run can hold"
                    ),
                ));
            }
            let mut sites = hex_lattice(
                min + margin,
                max - margin,
                spacing,
                |_| true,
                entry.count.unwrap_or(usize::MAX),
            );
            if let Some(count) = entry.count
                && sites.len() < count
            {
                return Err(err(
                    "count",
                    format!(
                        "the region holds {} lattice sites, {count} were asked",
                        sites.len()
                    ),
                ));
            }
            // Half the clearance each way keeps neighbours apart and inside the region.
            jitter(&mut sites, 0.5 * (spacing - 2.0 * r_bound), &mut rng);
            sites
        }
        Packing::Random => {
            let count = entry
                .count
                .ok_or_else(|| err("count", "random packing needs a count".into()))?;
            if count > MAX_GRAINS {
                return Err(err(
                    "count",
                    format!("{count} grains: a run holds at most {MAX_GRAINS}"),
                ));
            }
            random_sites(&mut rng, min, max, r_bound, count).map_err(|placed| {
                err(
                    "count",
                    format!(
                        "random packing placed only {placed} of {count} grains; enlarge the region"
                    ),
                )
            })?
        }
    };
    Ok(sites
        .into_iter()
        .map(|position| GrainSpec {
            position,
            velocity: Vec2::from(entry.velocity),
            omega: 0.0,
            radius: rng.truncated_normal(entry.radius_mean, entry.radius_std),
            density: entry.density,
            material: entry.material.clone(),
            fixed: false,
        })
        .collect())
}

/// Random sequential addition of `count` disks of radius `r` (an upper bound of the
/// drawn radii) in [min, max]; Err(placed) when it cannot place them all.
fn random_sites(
    rng: &mut SplitMix64,
    min: Vec2,
    max: Vec2,
    r: f64,
    count: usize,
) -> Result<Vec<Vec2>, usize> {
    const ATTEMPTS_PER_GRAIN: usize = 10_000;
    let span = max - min - Vec2::repeat(2.0 * r);
    if span.x < 0.0 || span.y < 0.0 {
        return Err(0);
    }
    let mut sites: Vec<Vec2> = Vec::with_capacity(count);
    for _ in 0..count {
        let placed = (0..ATTEMPTS_PER_GRAIN).find_map(|_| {
            let p =
                min + Vec2::repeat(r) + Vec2::new(rng.uniform() * span.x, rng.uniform() * span.y);
            sites
                .iter()
                .all(|q| (p - q).norm_squared() >= 4.0 * r * r)
                .then_some(p)
        });
        match placed {
            Some(p) => sites.push(p),
            None => return Err(sites.len()),
        }
    }
    Ok(sites)
}
