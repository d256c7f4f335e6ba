//! The editor's app core: the ECS world running the frame schedule of `walkedit-systems`
//! (DESIGN §3, [`walkedit_systems::frame`]), driven by a window or by a recorded session
//! through the same [`App::step`] — one code path, fixed 1/64 s frames ([`FRAME_SECONDS`]).
//! The systems and their resources live in `walkedit-systems` and are re-exported here; this
//! module assembles the world, adds the bundled plug-ins and redoes edit scripts.
//!
//! # Design
//! [`App`] owns a [`World`] whose entities are the objects, structure pieces, openings,
//! elevator cars and the avatar ([`spawn_entities`]) and whose resources are the rest of the
//! editor state: the [`WorldDb`] (what the objects share: classes, structure, cells and the
//! spatial index; every placement reaches the entities and the indexes through the
//! [`PendingPlacements`] queue), the [`Visibility`] index, the
//! [`Avatar`] and [`Viewport`], the frame's [`InputFrame`], the [`Selection`], the [`Hover`],
//! the [`ViewOptions`] and [`Settings`], the [`VisibleSet`] with its [`VisibilityStats`], the
//! [`FramePacket`], and the editing state: the operation log ([`EditLog`], thesis §3.3), where
//! each object is ([`Stowed`]: placed, stowed or gone — objects are despawned only when the
//! session ends, so their rows stay stable), the [`Knapsack`] (thesis
//! §3.4) and the seeded generator of copy names ([`CopyNames`]). A step sends the frame's
//! [`Event`]s into the world and runs the schedule ([`frame_schedule`]): `input` folds the
//! events into the [`InputFrame`], `camera` walks or flies the avatar (no walking through
//! walls), `avatar_gravity` keeps the walking eye over the floors and moves the elevator cars
//! ([`Gravity`], [`Elevators`], thesis §4.1), `pick` keeps the hover and the selection as thesis §2.3.1 describes and applies the
//! view commands, `drag` and `knapsack` edit (every edit a chunk of the log; `knapsack` also
//! undoes and redoes), `visibility` finds the visible set, and `render` fills the packet that
//! [`App::frame_input`] lends to the renderer.
//! Every system is a plain `fn(&mut World)` declaring its access; the table prints with
//! `{}` on the schedule.
//!
//! Determinism: nothing reads a clock or a hash-map order; [`App::state_hash`] digests the
//! avatar, what persists of the input (pointer, buttons and modifiers held), the selection,
//! the hover, the options and every object's name, class and placement, the same on every run
//! for the same events.

mod plugins;
mod scripting;

use walkedit_ecs::{Schedule, StateHasher, World};
use walkedit_engine::database::{Instance, Loaded, WorldDb};
use walkedit_engine::view::{Camera, FrameInput};
use walkedit_engine::visibility::{Visibility, VisibilityStats, VisibleSet};
use walkedit_systems::association::{ClassBehaviors, Plugin, Registry, RegistryError};
use walkedit_systems::components::CachedLinks;
use walkedit_systems::objects::{instance_record, Objects};
use walkedit_systems::plugin::PluginSystems;

pub use plugins::{plugin_files, plugins_in, user_plugin_dir, LoadedPlugin, Reload, ScriptPlugins};
pub use scripting::{redo_script, script_from, script_of};
pub use walkedit_systems::frame::*;

use crate::input::{CameraPose, Event};

/// The editor: its world, its schedule and the frame count.
pub struct App {
    world: World,
    schedule: Schedule,
    frame: u64,
}

/// Builds an [`App`]: the database, the view, and the procedures plug-ins add.
pub struct AppBuilder {
    db: Loaded,
    viewport: (u32, u32),
    camera: CameraPose,
    registry: Registry,
    plugin_systems: Vec<PluginSystems>,
    origins: plugins::Origins,
    scripts: ScriptPlugins,
}

impl AppBuilder {
    /// Registers a plug-in's procedures and collects its systems (installed, and checked, by
    /// [`AppBuilder::build`]).
    pub fn plugin(self, plugin: &dyn Plugin) -> Result<Self, RegistryError> {
        let origin = plugins::rust_origin(plugin);
        self.add_plugin(plugin, &origin)
    }

    /// [`Self::plugin`], noting its procedures as registered by `origin`.
    fn add_plugin(mut self, plugin: &dyn Plugin, origin: &str) -> Result<Self, RegistryError> {
        self.registry.add_plugin(plugin)?;
        self.origins.note(&self.registry, origin);
        let mut systems = PluginSystems::new(plugin.name());
        plugin.systems(&mut systems);
        self.plugin_systems.push(systems);
        Ok(self)
    }

    /// Registers the plug-ins that ship with the program (the example `offset-from-wall`
    /// association, `plugins/offset-from-wall`): what `walkedit` and `walkedit replay` run.
    #[must_use]
    pub fn bundled_plugins(self) -> Self {
        self.plugin(&walkedit_plugin_offset_from_wall::OffsetFromWallPlugin)
            .expect("the bundled plug-ins' names differ from the built-ins'")
    }

    /// The database the app will run on.
    #[must_use]
    pub fn db(&self) -> &Loaded {
        &self.db
    }

    /// The registry so far (the built-ins and the plug-ins added).
    #[must_use]
    pub fn registry(&self) -> &Registry {
        &self.registry
    }

    /// The app; a `behave` line naming an unregistered procedure is an error naming its file,
    /// line and column, and a plug-in system that cannot go in (unknown insertion point, name
    /// taken, a reserved or missing resource, [`install_plugin`]) one naming the plug-in, the
    /// system and the problem.
    pub fn build(self) -> Result<App, String> {
        let behaviors = ClassBehaviors::from_db(&self.db, &self.registry)?;
        let mut app = App::assemble(
            self.db,
            self.viewport,
            self.camera,
            self.registry,
            behaviors,
        );
        app.world.insert_resource(self.scripts);
        for systems in self.plugin_systems {
            install_plugin(&mut app.schedule, &mut app.world, systems)
                .map_err(|e| e.to_string())?;
        }
        Ok(app)
    }
}

impl App {
    /// A builder for the editor on `db`, drawing `viewport` (width, height) pixels, the avatar
    /// at `camera`, with the built-in procedures.
    #[must_use]
    pub fn builder(db: Loaded, viewport: (u32, u32), camera: CameraPose) -> AppBuilder {
        let registry = Registry::with_builtins();
        let mut origins = plugins::Origins::default();
        origins.note(&registry, "the built-in procedures");
        AppBuilder {
            db,
            viewport,
            camera,
            registry,
            plugin_systems: Vec::new(),
            origins,
            scripts: ScriptPlugins::default(),
        }
    }

    /// The editor on `db` with the built-in procedures. A `behave` line naming an unknown
    /// procedure gets the default behaviour; use [`App::builder`] to have it refused instead.
    #[must_use]
    pub fn new(db: Loaded, viewport: (u32, u32), camera: CameraPose) -> Self {
        let registry = Registry::with_builtins();
        let behaviors = ClassBehaviors::from_db(&db, &registry)
            .unwrap_or_else(|_| ClassBehaviors(vec![Default::default(); db.classes.len()]));
        Self::assemble(db, viewport, camera, registry, behaviors)
    }

    fn assemble(
        db: Loaded,
        viewport: (u32, u32),
        camera: CameraPose,
        registry: Registry,
        behaviors: ClassBehaviors,
    ) -> Self {
        let mut world = World::new();
        let viewport = Viewport::new(viewport.0, viewport.1);
        let avatar = Avatar::new(camera);
        world.insert_resource(DroppedLinks::default());
        world.insert_resource(CopyNames::for_scene(
            db.instances.iter().map(|i| i.name.as_str()),
        ));
        world.insert_resource(Knapsack::default());
        world.insert_resource(Visibility::new(&db, &db.instances));
        world.insert_resource(Elevators::for_db(&db));
        world.insert_resource(Gravity::default());
        let Loaded { db, instances } = db;
        world.insert_resource(db);
        world.insert_resource(registry);
        world.insert_resource(behaviors);
        world.insert_resource(Drag::default());
        world.insert_resource(PendingPlacements::default());
        world.insert_resource(LoadedClasses::default());
        world.insert_resource(GroupJob::default());
        world.insert_resource(Joiners::default());
        world.insert_resource(EditLog::default());
        world.insert_resource(Notice::default());
        world.insert_resource(PlacementEpoch::default());
        world.insert_resource(Warnings::default());
        world.insert_resource(ScriptPlugins::default());
        world.insert_resource(viewport);
        world.insert_resource(avatar);
        world.insert_resource(InputFrame::default());
        world.insert_resource(Selection::default());
        world.insert_resource(MarkedSelection::default());
        world.insert_resource(StructureEdit::default());
        world.insert_resource(DrawnStatements::default());
        world.insert_resource(Hover::default());
        world.insert_resource(ViewOptions::default());
        world.insert_resource(Settings::default());
        world.insert_resource(VisibleSet::new());
        world.insert_resource(VisibilityStats::default());
        world.insert_resource(FramePacket::new(avatar.camera(), viewport));
        spawn_entities(&mut world, instances);
        world.add_event::<Event>();
        world.hash_resource::<Avatar>();
        world.hash_resource::<Gravity>();
        world.hash_resource::<Elevators>();
        world.hash_resource::<InputFrame>();
        world.hash_resource::<Selection>();
        world.hash_resource::<Hover>();
        world.hash_resource::<ViewOptions>();
        world.hash_resource::<Settings>();
        world.hash_component::<CachedLinks>();
        world.hash_resource::<Drag>();
        world.hash_resource::<GroupJob>();
        world.hash_resource::<EditLog>();
        world.hash_component::<Stowed>();
        world.hash_resource::<Knapsack>();
        world.hash_resource::<CopyNames>();
        world.hash_resource::<Notice>();
        world.hash_resource::<PendingPlacements>();
        world.hash_resource::<ObjectEntities>();
        world.hash_resource::<StructureEdit>();
        world.hash_resource::<DrawnStatements>();
        Self {
            world,
            schedule: frame_schedule(),
            frame: 0,
        }
    }

    /// Runs one frame of [`FRAME_SECONDS`] with `events`.
    pub fn step(&mut self, events: &[Event]) {
        for event in events {
            self.world.send_event(event.clone());
        }
        self.schedule.run(&mut self.world);
        self.frame += 1;
    }

    /// The last frame's packet as the renderer takes it (before the first frame: the whole
    /// world, frustum culled, nothing selected).
    #[must_use]
    pub fn frame_input(&self) -> FrameInput<'_> {
        self.packet().frame_input()
    }

    /// The last frame's packet.
    #[must_use]
    pub fn packet(&self) -> &FramePacket {
        self.world.resource::<FramePacket>()
    }

    /// A digest of everything observable: the avatar, the pointer, buttons and modifiers
    /// held, the selection, the hover, the options and every object's name, class and
    /// placement. The same events give the same hashes.
    #[must_use]
    pub fn state_hash(&self) -> u64 {
        let mut hasher = StateHasher::default();
        hasher.add(&self.world.state_hash());
        let objects = self.objects();
        hasher.add(&objects.len());
        for object in objects.iter() {
            hasher.add(objects.name(object));
            hasher.add(&objects.class_index(object));
            hasher.add(&objects.placement(object).map(|p| p.to_cols_array()));
        }
        hasher.finish()
    }

    /// The number of frames run.
    #[must_use]
    pub fn frame_number(&self) -> u64 {
        self.frame
    }

    /// The schedule of a frame (prints as a table).
    #[must_use]
    pub fn schedule(&self) -> &Schedule {
        &self.schedule
    }

    /// The world.
    #[must_use]
    pub fn world(&self) -> &World {
        &self.world
    }

    /// The world, mutably (for tests and the later systems' setup).
    pub fn world_mut(&mut self) -> &mut World {
        &mut self.world
    }

    /// The world database.
    #[must_use]
    pub fn db(&self) -> &WorldDb {
        self.world.resource::<WorldDb>()
    }

    /// The objects, read from their entities.
    #[must_use]
    pub fn objects(&self) -> Objects<'_> {
        Objects::of_world(&self.world)
    }

    /// The object at `row` as an engine instance record (a snapshot; none for a vacant row).
    #[must_use]
    pub fn object_record(&self, row: usize) -> Option<Instance> {
        instance_record(&self.world, row)
    }

    /// The row of the object called `name`.
    #[must_use]
    pub fn object_row(&self, name: &str) -> Option<usize> {
        let objects = self.objects();
        objects.row(objects.named(name)?)
    }

    /// The avatar's pose.
    #[must_use]
    pub fn pose(&self) -> CameraPose {
        self.world.resource::<Avatar>().pose
    }

    /// The avatar's camera.
    #[must_use]
    pub fn camera(&self) -> Camera {
        self.world.resource::<Avatar>().camera()
    }

    /// The viewport.
    #[must_use]
    pub fn viewport(&self) -> Viewport {
        *self.world.resource::<Viewport>()
    }

    /// Sets the viewport (a resized window); zero sizes become 1.
    pub fn set_viewport(&mut self, width: u32, height: u32) {
        self.world.insert_resource(Viewport::new(width, height));
    }

    /// The selection.
    #[must_use]
    pub fn selection(&self) -> &Selection {
        self.world.resource::<Selection>()
    }

    /// The row of the object under the pointer.
    #[must_use]
    pub fn hover(&self) -> Option<usize> {
        self.objects().row(self.world.resource::<Hover>().0?)
    }

    /// The rows of the selected objects, in the order they were clicked.
    #[must_use]
    pub fn selected_rows(&self) -> Vec<usize> {
        let objects = self.objects();
        let selection = self.selection();
        selection
            .objects
            .iter()
            .filter_map(|&o| objects.row(o))
            .collect()
    }

    /// The row of the focal object.
    #[must_use]
    pub fn focal_row(&self) -> Option<usize> {
        self.objects().row(self.selection().focal?)
    }

    /// The view options.
    #[must_use]
    pub fn options(&self) -> &ViewOptions {
        self.world.resource::<ViewOptions>()
    }

    /// The option settings.
    #[must_use]
    pub fn settings(&self) -> &Settings {
        self.world.resource::<Settings>()
    }

    /// Every object's links: a view of the association cache.
    #[must_use]
    pub fn links(&self) -> LinkCache<'_> {
        LinkCache::new(&self.world)
    }

    /// Every object's behaviour.
    #[must_use]
    pub fn behaviors(&self) -> ObjectBehaviors<'_> {
        ObjectBehaviors::of_world(&self.world)
    }

    /// The run-time plug-ins loaded, with their records of errors.
    #[must_use]
    pub fn script_plugins(&self) -> &ScriptPlugins {
        self.world.resource::<ScriptPlugins>()
    }

    /// The procedures registered.
    #[must_use]
    pub fn registry(&self) -> &Registry {
        self.world.resource::<Registry>()
    }

    /// The manipulation state.
    #[must_use]
    pub fn drag(&self) -> &Drag {
        self.world.resource::<Drag>()
    }

    /// Ends the editing session: the undo log and the knapsack are emptied and every object
    /// still deleted or in the knapsack is despawned ([`end_session`]); returns those objects.
    pub fn end_session(&mut self) -> Vec<usize> {
        end_session(&mut self.world)
    }

    /// The operation log.
    #[must_use]
    pub fn edit_log(&self) -> &EditLog {
        self.world.resource::<EditLog>()
    }

    /// Where every object is: placed, stowed or gone (an undone copy).
    #[must_use]
    pub fn stowed(&self) -> Presences<'_> {
        Presences::of_world(&self.world)
    }

    /// The knapsack.
    #[must_use]
    pub fn knapsack(&self) -> &Knapsack {
        self.world.resource::<Knapsack>()
    }

    /// What the checks (plug-ins' systems) found wrong, sorted by object.
    #[must_use]
    pub fn warnings(&self) -> &Warnings {
        self.world.resource::<Warnings>()
    }

    /// What the last gesture could not do, if anything.
    #[must_use]
    pub fn notice(&self) -> Option<&str> {
        self.world.resource::<Notice>().0.as_deref()
    }

    /// The classes loaded at run time with their declarations (for writeback).
    #[must_use]
    pub fn loaded_classes(&self) -> &LoadedClasses {
        self.world.resource::<LoadedClasses>()
    }

    /// The operation log as an edit script (`file.write_script`).
    #[must_use]
    pub fn script(&self) -> crate::script::Script {
        script_of(&self.world, self.edit_log())
    }

    /// Redoes an edit script read from `file` onto the world (`file.load_script`): refused
    /// whole, with the line of the first problem, if an operation names an object that is not
    /// there; otherwise one log chunk per gesture. Returns the chunks redone.
    pub fn redo_script(
        &mut self,
        text: &str,
        file: &str,
    ) -> Result<usize, crate::session::SessionError> {
        let (script, lines) = crate::script::Script::parse_with_lines(text, file)?;
        redo_script(&mut self.world, &script, &lines, file)
    }

    /// This frame's input.
    #[must_use]
    pub fn input(&self) -> &InputFrame {
        self.world.resource::<InputFrame>()
    }
}
