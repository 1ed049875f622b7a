-- missing_world.lua — A run that cannot fly (its world file is not there): recorded with
-- its error, uavm campaign exits 1, and the next run of the campaign tries it again.
return {
  missions = {"../../missions/enter_explore_exit.lua"},
  worlds = {"no_such_world.lua"},
}
