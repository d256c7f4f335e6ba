-- grid-snap.luau: while an object is dragged, its position snaps to a 10 cm grid in plan and
-- its yaw (its turn about the vertical) to steps of 15 degrees.
--
-- Use it after the relocation and before gravity, so gravity still sets the height:
--     behave chair on-horizontal grid-snap pseudo-gravity

local GRID = 0.1
local YAW_STEP = math.rad(15)

local function snap(value: number, step: number): number
	return math.round(value / step) * step
end

walkedit.association("grid-snap", function(adp, probe, scratch)
	local placement = adp.placement
	local position = placement.position
	local yaw = placement.rotation:yaw()
	local turn = snap(yaw, YAW_STEP) - yaw
	if turn ~= 0 then
		adp:rotate_about(position, vector.create(0, 0, 1), turn)
	end
	local x, y = snap(position.x, GRID), snap(position.y, GRID)
	adp:translate(vector.create(x - position.x, y - position.y, 0))
	return nil
end)
