walkedit.relocation("flat", function(pointer, adp, probe, scratch)
    local d = pointer.ray_direction
    if d.z == 0 then return end
    local t = (adp.initial_point.z - pointer.ray_origin.z) / d.z
    adp:translate(pointer.ray_origin + d * t - adp.point)
    scratch.n = (scratch.n or 0) + 1
    local q = walkedit.axis_angle(vector.create(0, 0, 1), math.rad(15)) * walkedit.identity()
    adp:rotate_about(adp.point, vector.create(0, 0, 1), q:yaw())
end)
walkedit.system("mover", { before = "sync_spatial", reads = { "objects", "structure" }, writes = { "placements", "warnings" } }, function(world)
    for _, o in world:objects() do
        if o.name == "t" then world:place(o.name, o.position + vector.create(0.01, 0, 0)) end
    end
    world:set_warnings({ { object = "a", message = tostring(#world:doors()) } })
end)
