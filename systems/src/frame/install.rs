//! [`install_plugin`]: a plug-in's resources into the world and its systems into the frame
//! schedule, each checked first (the rules are in the module docs of [`crate::plugin`]).

use std::any::TypeId;

use walkedit_ecs::access::short_name;
use walkedit_ecs::{Declaration, Schedule, ScheduleError, System, World};
use walkedit_engine::database::WorldDb;
use walkedit_engine::visibility::Visibility;

use crate::plugin::{PluginError, PluginSystems, Point};

use super::edit_log::EditLog;
use super::links::DroppedLinks;
use super::placement_epoch::PlacementEpoch;
use super::stowed::Stowed;
use crate::components::{
    Body, CachedLinks, CellSpan, ClassRef, DoorLeaf, Joint, ObjectIndex, OpeningOrigin, Part,
    Parts, PieceIndex, PlanIndex, SpatialSlot, Statement, Structure, Transform, WorldBounds,
};

/// The resources a plug-in system may read but never write, with their short names: where
/// objects are and what they rest on, which change only through the core systems.
#[must_use]
pub fn reserved_resources() -> [(TypeId, &'static str); 6] {
    [
        (TypeId::of::<WorldDb>(), "WorldDb"),
        (TypeId::of::<Visibility>(), "Visibility"),
        (TypeId::of::<DroppedLinks>(), "DroppedLinks"),
        (TypeId::of::<EditLog>(), "EditLog"),
        (TypeId::of::<PlacementEpoch>(), "PlacementEpoch"),
        (
            TypeId::of::<super::structure_tools::DrawnStatements>(),
            "DrawnStatements",
        ),
    ]
}

/// The components a plug-in system may read but never write, with their short names: an
/// object's placement and presence, which change only through the placement queue and the log,
/// and what ties its entity to the indexes and the scene files (its row, spatial entry,
/// statement, class and body, and for a part what it hangs on and its joint), and what ties a
/// wall's or opening's entity to the plan (structure editing's alone).
#[must_use]
pub fn reserved_components() -> [(TypeId, &'static str); 18] {
    [
        (TypeId::of::<CachedLinks>(), "CachedLinks"),
        (TypeId::of::<ObjectIndex>(), "ObjectIndex"),
        (TypeId::of::<SpatialSlot>(), "SpatialSlot"),
        (TypeId::of::<Statement>(), "Statement"),
        (TypeId::of::<ClassRef>(), "ClassRef"),
        (TypeId::of::<Body>(), "Body"),
        (TypeId::of::<Transform>(), "Transform"),
        (TypeId::of::<WorldBounds>(), "WorldBounds"),
        (TypeId::of::<CellSpan>(), "CellSpan"),
        (TypeId::of::<Stowed>(), "Stowed"),
        (TypeId::of::<Part>(), "Part"),
        (TypeId::of::<Joint>(), "Joint"),
        (TypeId::of::<Parts>(), "Parts"),
        (TypeId::of::<DoorLeaf>(), "DoorLeaf"),
        (TypeId::of::<Structure>(), "Structure"),
        (TypeId::of::<PlanIndex>(), "PlanIndex"),
        (TypeId::of::<PieceIndex>(), "PieceIndex"),
        (TypeId::of::<OpeningOrigin>(), "OpeningOrigin"),
    ]
}

/// Inserts the plug-in's resources into `world`, then checks each of its systems and inserts
/// it at its point of `schedule`; stops at the first problem.
pub fn install_plugin(
    schedule: &mut Schedule,
    world: &mut World,
    systems: PluginSystems,
) -> Result<(), PluginError> {
    let (plugin, systems, resources) = systems.into_parts();
    for insert in resources {
        insert(world).map_err(|resource| PluginError::ResourceTaken { plugin, resource })?;
    }
    for (point, system) in systems {
        check_access(plugin, &system, world)?;
        let name = system.name();
        let inserted = match point {
            Point::After(anchor) => schedule.insert_after(anchor, system),
            Point::Before(anchor) => schedule.insert_before(anchor, system),
        };
        inserted.map_err(|e| match e {
            ScheduleError::DuplicateSystem(_) => PluginError::DuplicateSystem {
                plugin,
                system: name,
            },
            ScheduleError::UnknownSystem { known, .. } => PluginError::UnknownPoint {
                plugin,
                system: name,
                point,
                known,
            },
        })?;
    }
    Ok(())
}

/// Refuses a write of a [`reserved_resources`] resource or a [`reserved_components`]
/// component, and a resource the world does not hold.
fn check_access(plugin: &'static str, system: &System, world: &World) -> Result<(), PluginError> {
    let resources = reserved_resources();
    let components = reserved_components();
    let writes = |declared: &[Declaration], reserved: &[(TypeId, &'static str)]| {
        declared
            .iter()
            .filter(|d| d.write)
            .find_map(|d| reserved.iter().find(|(id, _)| *id == d.type_id))
            .map(|(_, name)| PluginError::ReservedResource {
                plugin,
                system: system.name(),
                resource: (*name).to_owned(),
            })
    };
    let declared: Vec<Declaration> = system.access().resources().collect();
    let own: Vec<Declaration> = system.access().components().collect();
    if let Some(e) = writes(&declared, &resources).or_else(|| writes(&own, &components)) {
        return Err(e);
    }
    for declared in declared {
        if !world.contains_resource_id(declared.type_id) {
            return Err(PluginError::MissingResource {
                plugin,
                system: system.name(),
                resource: short_name(declared.name),
            });
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::frame::frame_schedule;

    #[derive(Default)]
    struct Count(u32);

    fn count(world: &mut World) {
        world.resource_mut::<Count>().0 += 1;
    }

    fn names(schedule: &Schedule) -> Vec<&'static str> {
        schedule.systems().map(System::name).collect()
    }

    fn counting(plugin: &'static str, point: Point) -> PluginSystems {
        let mut systems = PluginSystems::new(plugin);
        systems.insert_resource(Count::default()).add(
            point,
            System::new("count", count).writes_resource::<Count>(),
        );
        systems
    }

    #[test]
    fn a_system_goes_in_at_its_point_marked_with_its_plugin() {
        let mut schedule = frame_schedule();
        let mut world = World::new();
        install_plugin(
            &mut schedule,
            &mut world,
            counting("counter", Point::after("associate")),
        )
        .unwrap();
        let order = names(&schedule);
        let at = order.iter().position(|n| *n == "count").unwrap();
        assert_eq!(order[at - 1], "associate");
        let system = schedule.systems().nth(at).unwrap();
        assert_eq!(system.origin(), Some("counter"));
        assert!(world.contains_resource::<Count>());
        assert!(schedule.to_string().contains(" counter "));
    }

    #[test]
    fn before_puts_it_ahead_of_its_anchor() {
        let mut schedule = frame_schedule();
        let mut world = World::new();
        install_plugin(
            &mut schedule,
            &mut world,
            counting("counter", Point::before("render")),
        )
        .unwrap();
        let order = names(&schedule);
        assert_eq!(order[order.len() - 2..], ["count", "render"]);
    }

    #[test]
    fn problems_are_errors_naming_plugin_system_and_cause() {
        let mut world = World::new();
        let e = install_plugin(
            &mut frame_schedule(),
            &mut world,
            counting("p", Point::after("nowhere")),
        )
        .unwrap_err();
        assert!(matches!(e, PluginError::UnknownPoint { .. }), "{e}");
        let text = e.to_string();
        assert!(
            text.starts_with(
                "plug-in `p`: system `count`: unknown insertion point after(\"nowhere\")"
            ) && text.contains("input, camera"),
            "{text}"
        );

        let mut systems = PluginSystems::new("p");
        systems.after("input", System::new("associate", count));
        let e = install_plugin(&mut frame_schedule(), &mut World::new(), systems).unwrap_err();
        assert_eq!(
            e,
            PluginError::DuplicateSystem {
                plugin: "p",
                system: "associate"
            }
        );

        let mut systems = PluginSystems::new("p");
        systems.after(
            "associate",
            System::new("mover", count).writes_resource::<WorldDb>(),
        );
        let e = install_plugin(&mut frame_schedule(), &mut World::new(), systems).unwrap_err();
        assert!(
            e.to_string()
                .starts_with("plug-in `p`: system `mover`: writes `WorldDb`"),
            "{e}"
        );

        let mut systems = PluginSystems::new("p");
        systems.after(
            "associate",
            System::new("reader", count).reads_resource::<Count>(),
        );
        let e = install_plugin(&mut frame_schedule(), &mut World::new(), systems).unwrap_err();
        assert_eq!(
            e,
            PluginError::MissingResource {
                plugin: "p",
                system: "reader",
                resource: "Count".into()
            }
        );

        let mut world = World::new();
        world.insert_resource(Count(3));
        let e = install_plugin(
            &mut frame_schedule(),
            &mut world,
            counting("p", Point::after("associate")),
        )
        .unwrap_err();
        assert_eq!(
            e.to_string(),
            "plug-in `p`: inserts resource `Count`, which the world already holds"
        );
        assert_eq!(world.resource::<Count>().0, 3, "the world's own is kept");
    }

    #[test]
    fn a_second_plugin_may_anchor_on_the_first_ones_system() {
        let mut schedule = frame_schedule();
        let mut world = World::new();
        install_plugin(
            &mut schedule,
            &mut world,
            counting("first", Point::after("group")),
        )
        .unwrap();
        let mut second = PluginSystems::new("second");
        second.after(
            "count",
            System::new("then", count).writes_resource::<Count>(),
        );
        install_plugin(&mut schedule, &mut world, second).unwrap();
        let order = names(&schedule);
        let at = order.iter().position(|n| *n == "then").unwrap();
        assert_eq!(order[at - 2..=at], ["group", "count", "then"]);
    }
}
