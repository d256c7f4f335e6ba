--!strict
-- offset-from-wall.luau: the Rust example plug-in `offset-from-wall` (plugins/offset-from-wall)
-- written as a run-time plug-in. It keeps an object 0.5 m out from the nearest wall:
--
-- 1. from the selection point, cast a horizontal ray at most 3 m long along each of the
--    object's four local horizontal axes (flattened) and along the four world axes;
-- 2. of the faces hit, keep the walls (normal within 30 degrees of horizontal); the nearest
--    wall is the one whose plane lies closest to the selection point (the first on a tie);
-- 3. move the object along that wall's normal until the nearest point of its bounds is the
--    distance out from the wall's plane, and rest on the wall.
--
-- The name differs from the Rust one's so both can be loaded side by side.

local DISTANCE = 0.5
local REACH = 3.0
-- sin(30 degrees), rounded to single precision as the Rust version computes it.
local MAX_TILT = vector.create(math.sin(math.rad(30)), 0, 0).x

-- A vector flattened onto the horizontal and made unit length, or the zero vector.
local function flat(v: vector): vector
	if v.x == 0 and v.y == 0 then
		return vector.zero
	end
	return vector.normalize(vector.create(v.x, v.y, 0))
end

local function directions(adp)
	return {
		flat(adp:axis(vector.create(1, 0, 0))),
		flat(adp:axis(vector.create(-1, 0, 0))),
		flat(adp:axis(vector.create(0, 1, 0))),
		flat(adp:axis(vector.create(0, -1, 0))),
		vector.create(1, 0, 0),
		vector.create(-1, 0, 0),
		vector.create(0, 1, 0),
		vector.create(0, -1, 0),
	}
end

local function nearest_wall(adp, probe)
	local s = adp.point
	local nearest = nil
	for _, direction in directions(adp) do
		if direction == vector.zero then
			continue
		end
		local hit = probe:first_hit(s, direction, REACH)
		if hit == nil or math.abs(hit.normal.z) > MAX_TILT then
			continue
		end
		local n = hit.normal
		if n.x == 0 and n.y == 0 then
			continue
		end
		local normal = vector.normalize(vector.create(n.x, n.y, 0))
		local gap = vector.dot(s - hit.point, normal)
		if nearest == nil or gap < nearest.gap then
			nearest = { hit = hit, normal = normal, gap = gap }
		end
	end
	return nearest
end

-- How far the nearest corner of the object's bounds lies out from the wall's plane.
local function clearance(adp, wall): number
	local b = adp.bounds
	local least = math.huge
	for _, x in { b.min.x, b.max.x } do
		for _, y in { b.min.y, b.max.y } do
			for _, z in { b.min.z, b.max.z } do
				local d = vector.dot(vector.create(x, y, z) - wall.hit.point, wall.normal)
				least = math.min(least, d)
			end
		end
	end
	return least
end

walkedit.association("offset-from-wall-luau", function(adp, probe, scratch)
	local wall = nearest_wall(adp, probe)
	if wall == nil then
		return nil
	end
	local step = DISTANCE - clearance(adp, wall)
	if step == step and math.abs(step) ~= math.huge then
		adp:translate(wall.normal * step)
	end
	return { wall.hit }
end)
