walkedit.association("bad", function(adp, probe, scratch)
    local hits = probe:containing(adp.point)
    local c = probe:cell_at(adp.point)
    if c then local names = probe:in_cell(c) end
    if probe:visible(adp.point) then return { 999999 } end
    return "nope"
end)
