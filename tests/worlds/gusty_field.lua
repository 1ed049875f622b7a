-- gusty_field.lua — A wall in an open field and strong gusts (the generator's windy class
-- at its roughest): a UAV that hovers must be held at its point, not left where the last
-- gust pushed it. The start faces the wall 3 m away (the failsafe-hover tests fly 3 s,
-- 3 m towards it, then hover 1.2 m before its face).
return {
  name = "gusty field",
  sun = false,
  ground = { z = 0 },
  bounds = { min = { -30, -30, -1 }, max = { 30, 30, 10 } },
  walls = {
    { center = { 0, 4.35, 1.5 }, size = { 8, 0.3, 3 }, yaw = math.pi },
  },
  start = { position = { 0, 0, 1.5 }, yaw = math.pi / 2 },
  wind = { mean = { 0.2, 0.3 }, gust_sigma = 0.8, correlation_time = 3.0 },
}
