//! walkedit-ecs: the entity-component-system under WalkEdit.
