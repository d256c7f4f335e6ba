-- door-clearance.luau: the `door_clearance` check of the Rust example plug-in, written as a
-- run-time plug-in's system. Objects standing in a door's clear way (the opening's width,
-- 0.9 m deep out from either face of its wall, from the floor to the door head) are warned
-- about; the warnings are recomputed only when something moved.

local CLEAR_DEPTH = 0.9
local OVERLAP = 1e-4

local function clear_way(door)
	local d = door.b - door.a
	local width = vector.magnitude(d)
	if width == 0 then
		return nil
	end
	local along = d / width
	return {
		name = door.name,
		centre = (door.a + door.b) * 0.5,
		along = along,
		across = vector.create(-along.y, along.x, 0),
		half_width = width * 0.5,
		half_depth = door.thickness * 0.5 + CLEAR_DEPTH,
		floor = door.floor,
		head = door.head,
	}
end

-- Whether bounds reach into the clear way by more than touching: the separating-axis test of
-- the bounds' box against the way's box in plan, and between the floor and the head.
local function holds(way, bounds): boolean
	if bounds.min.z >= way.head - OVERLAP or bounds.max.z <= way.floor + OVERLAP then
		return false
	end
	local centre = vector.create((bounds.min.x + bounds.max.x) * 0.5, (bounds.min.y + bounds.max.y) * 0.5, 0)
	local half = vector.create((bounds.max.x - bounds.min.x) * 0.5, (bounds.max.y - bounds.min.y) * 0.5, 0)
	local offset = centre - vector.create(way.centre.x, way.centre.y, 0)
	for _, axis in { vector.create(1, 0, 0), vector.create(0, 1, 0), way.along, way.across } do
		local box_reach = half.x * math.abs(axis.x) + half.y * math.abs(axis.y)
		local way_reach = way.half_width * math.abs(vector.dot(way.along, axis))
			+ way.half_depth * math.abs(vector.dot(way.across, axis))
		if math.abs(vector.dot(offset, axis)) >= box_reach + way_reach - OVERLAP then
			return false
		end
	end
	return true
end

local function finite(v: vector): boolean
	return v.x == v.x and v.y == v.y and v.z == v.z
		and math.abs(v.x) ~= math.huge and math.abs(v.y) ~= math.huge and math.abs(v.z) ~= math.huge
end

walkedit.system("door_clearance_luau", {
	after = "sync_spatial",
	reads = { "objects", "structure" },
	writes = { "warnings" },
}, function(world)
	if not world:changed() then
		return
	end
	local ways = {}
	for _, door in world:doors() do
		local way = clear_way(door)
		if way then
			table.insert(ways, way)
		end
	end
	local found = {}
	for _, object in world:objects() do
		local b = object.bounds
		if object.stowed or not finite(b.min) or not finite(b.max) then
			continue
		end
		for _, way in ways do
			if holds(way, b) then
				table.insert(found, { object = object.name, message = "stands in the clear way of door " .. way.name })
			end
		end
	end
	world:set_warnings(found)
end)
