//! The geometry and the parameters' checks; the stream itself is tested through the
//! framework (`tests/obstacle_channel.rs`).

use super::*;

fn params(text: &str) -> Result<ObstacleChannel, InputError> {
    let table: toml::Table = toml::from_str(text).unwrap();
    ObstacleChannel::new(plugin_params("scenario", &table)?)
}

/// MigFlow's zones at h = 1.4 m: held below −0.5, recycled below −0.55, reinjected in
/// [0.5, 0.65]; the buffer [0.4, 0.5).
#[test]
fn the_default_zones_are_migflows() {
    let z = params("").unwrap().zones;
    let expected = [-0.7, -0.55, -0.5, 0.4, 0.5, 0.65, 0.7];
    let got = [
        z.bottom,
        z.recycle_below,
        z.hold_below,
        z.buffer_min,
        z.inject_min,
        z.inject_max,
        z.top,
    ];
    for (a, b) in got.iter().zip(expected) {
        assert!((a - b).abs() < 1e-12, "{got:?}");
    }
}

/// The lattice: `count` sites, none overlapping another, the obstacle or a wall, none
/// straddling inject_min.
#[test]
fn the_initial_lattice_holds_count_grains_apart() {
    let c = params("").unwrap();
    let sites = initial_sites(&c.params, &c.zones).unwrap();
    assert_eq!(sites.len(), 9500);
    let r = c.params.grain_radius;
    for (i, a) in sites.iter().enumerate() {
        assert!(a.norm() >= c.params.obstacle_radius + r);
        assert!(a.x.abs() <= 0.5 * c.params.width - r);
        assert!((a.y - c.zones.inject_min).abs() >= r);
        for b in &sites[i + 1..] {
            assert!((a - b).norm() >= 2.0 * r, "{a} {b}");
        }
    }
}

#[test]
fn a_count_beyond_the_lattice_is_refused() {
    let mut c = params("count = 20000").unwrap();
    let mut scene = SceneBuilder::default();
    let error = c
        .build(Vec2::new(0.0, -9.81), &mut scene)
        .expect_err("refused");
    assert_eq!(error.key.as_deref(), Some("scenario.count"));
    assert!(error.message.contains("fit"), "{}", error.message);
}

#[test]
fn bad_keys_name_the_key() {
    for (text, key) in [
        ("speed = -1.0", "scenario.speed"),
        ("inject_speed = 0.01", "scenario.inject_speed"),
        ("mu_grain = -0.1", "scenario.mu_grain"),
        ("hold_below = 0.1", "scenario.hold_below"),
        ("buffer_min = 0.01", "scenario.buffer_min"),
        ("inject_max = 0.9", "scenario.inject_max"),
        ("width = 0.05", "scenario.width"),
        ("inject_attempts = 0", "scenario.inject_attempts"),
    ] {
        let error = params(text)
            .err()
            .unwrap_or_else(|| panic!("{text} accepted"));
        assert_eq!(error.key.as_deref(), Some(key), "{text}: {}", error.message);
    }
    let error = params("spead = 0.1").err().expect("unknown key refused");
    assert!(error.message.contains("spead"), "{}", error.message);
}

/// Parking slots are apart by more than 2 r and find their index again.
#[test]
fn parking_slots_are_apart_and_indexed() {
    let c = params("").unwrap();
    let p = c.parking;
    for k in [0, 1, p.rows - 1, p.rows, 3 * p.rows + 7] {
        assert_eq!(p.index_of(p.slot(k)), k);
        assert!(c.parked(p.slot(k)));
    }
    assert!((p.slot(0) - p.slot(1)).norm() > 2.0 * c.params.grain_radius);
    assert!((p.slot(0) - p.slot(p.rows)).norm() > 2.0 * c.params.grain_radius);
}
