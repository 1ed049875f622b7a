-- bad_key.lua — A manifest with a misspelt key: uavm campaign refuses it, naming the path.
return {
  missions = {"../../missions/enter_explore_exit.lua"},
  worlds = {{class = "simple", seed = {1, 2}}},
}
