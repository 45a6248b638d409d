//! Built-in scenarios: the inclined plane, the rotating drum, a falling cloud, the
//! obstacle in a granular channel flow, and a plain scene.

pub mod channel;
pub mod cloud;
pub mod drum;
pub mod inclined_plane;
pub mod scene;

use sablier_framework::Registry;
use sablier_framework::registry::Factory;

pub fn register(registry: &mut Registry) {
    registry.add(
        "inclined-plane",
        "one grain on an inclined plane (seed Table 1)",
        Factory::Scenario(inclined_plane::build),
    );
    registry.add(
        "drum",
        "rotating drum: fill, polydisperse radii, Fr; regime observables",
        Factory::Scenario(drum::build),
    );
    registry.add(
        "cloud",
        "a cloud of grains released in a fluid (MigFlow's 2d_drop_mono); fall, width, tail",
        Factory::Scenario(cloud::build),
    );
    registry.add(
        "obstacle-channel",
        "a granular stream past a fixed disk, recycled (seed section 4, MigFlow's 2d_drag); drag",
        Factory::Scenario(channel::build),
    );
    registry.add(
        "scene",
        "walls and grains from the case file only",
        Factory::Scenario(scene::build),
    );
}
