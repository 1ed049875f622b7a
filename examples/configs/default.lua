-- uavm engine configuration: every engine parameter (uavm sim/run/replay/repl --config FILE).
-- Keys, units and ranges: docs/configuration.md, docs/parameters.md. Keys left out keep
-- their defaults; an unknown key or a value out of range is an error.
---@type uavm.EngineConfig
return {
  mode = "lidar+apriori",  -- realsense+lidar | realsense+lidar+apriori | lidar+apriori
  -- A-priori windows {width [m], height [m], altitude [m] of the centre} (a-priori modes;
  -- a world file's apriori_windows when this is empty).
  apriori = {},
  pipeline = {
    lidar = {  -- LidarDetectorParams
      d_thr_sef = 0.3,  -- [m] (0, 5] Range jump between neighbouring beams that separates segments. (Alg. 1, eq. 3.3–3.4)
      sub_beam_edges = true,  -- Move a jump edge along its wall half a beam towards the gap, the expected position of the true edge.
      d_thr_iepf = 0.1,  -- [m] (0, 2] Distance from the chord that splits a segment and makes a corner. (Alg. 2)
      d_thr_iepf_per_m = 0.01,  -- [m/m] [0, 1] The split threshold is max(`d_thr_iepf`, this × the range). (Alg. 2)
      h_tol = 0.5,  -- [m] (0, 10] Altitude tolerance for a window to be in the scan plane. (eq. 3.5, 3.12)
      alpha = 0.5,  -- [0, 10] Weight of the distance-to-centre term against the distance-to-corner term. (eq. 3.6)
      d_cor_max = 0.6,  -- [m] (0, 10] Largest distance between an estimate's corner and the edge linked to it. (eq. 3.7)
      w_w_min = 0.6,  -- [m] (0, 20] Narrowest plausible window of a linked pair. (eq. 3.9)
      w_w_max = 5,  -- [m] (0, 50] Widest plausible window of a linked pair. (eq. 3.9)
      f_max = 0.2,  -- [0, 1] Largest fraction of beams between the edges that do not go beyond the window. (eq. 3.11)
      d_beyond_outside = 0.2,  -- [m] [0, 10] A beam counts as through the window when it reaches this far behind the window line. (SPACE_IS_EMPTY)
      d_empty = 1,  -- [m] [0, 20] Free space required behind a window seen from inside. (eq. 3.14)
      max_reveal_depth = 0.6,  -- [m] [0, 10] Returns less than this behind the window line, at a jamb (within `reveal_tolerance` plus the edge's beam spacing along the line), are the jamb's reveal and left out of the fraction. (SPACE_IS_EMPTY)
      reveal_tolerance = 0.05,  -- [m] [0, 1] How far from a jamb along the window line (plus the edge's beam spacing on its wall), and in front of the line, a return still counts as the reveal. (SPACE_IS_EMPTY)
      black_range = 10,  -- [m] (0, 100] From inside, a pair whose far edge is farther than this, with fewer than `f_min_finite` of its beams returning, is not reported. (Alg. 4)
      l_min = 8,  -- [beams] [1, 1000] One edge must end a wall segment at least this long (in measurements, as in the thesis). (Alg. 4 line 5)
      l_min_length = 0.25,  -- [m] [0, 100] ... or a wall segment at least this long in metres (and of at least 3 beams). (Alg. 4 line 5)
      w_tol = 0.25,  -- [m] [0, 5] Tolerance between the edge distance and an a-priori width. (eq. 3.13)
      fov_min = 0.05235987755982988,  -- [rad] = 3° [0, π] The window must subtend at least this angle. (eq. 3.15)
      f_min_finite = 0.3,  -- [0, 1] Least fraction of returns between the edges in a scan of the outdoor (stability) mode. (Alg. 4 line 10)
      d_duplicate = 0.3,  -- [m] [0, 10] Standalone pairs whose centres are closer than this describe one window; the best-scored pair is kept.
      alignment_weight = 0.5,  -- [m] [0, 100] Score of a standalone pair = width error + this × sine of the angle between the pair's line and the walls its edges end.
      max_misalignment = 0.5235987755982988,  -- [rad] = 30° [0, π/2] Standalone pairs whose line turns more than this from the wall either edge ends are not a window in that wall.
      max_jamb_offset = 0.3,  -- [m] [0, 10] Standalone pairs whose edges both end walls running along the pair, the far edge this far off the better placed wall (plus its direction's uncertainty over the pair's width), are not a window in one wall.
      perpendicular_jambs = true,  -- From inside, a jump edge ending a wall at right angles to the pair, the wall in front of the window line, is aligned too.
      max_edge_spacing = 0.2,  -- [m] (0, 10] Standalone pairs with an edge whose beams fall further apart than this on its wall are not reported.
      d_verified = 0.5,  -- [m] [0, 10] A dark gap whose centre is this close to one verified open (at the same altitude) is a window.
      sun_openings = true,  -- Outside, in a scan of the indoor (sensitivity) mode, look for openings in the facade lines the outdoor mode saw: a run of returns from behind the line between beams without return.
      sun_d_through = 0.6,  -- [m] [0, 20] A return this far behind the facade line (perpendicular) comes from the room.
      sun_d_front = 0.3,  -- [m] [0, 10] A return this far in front of the facade line is something before the wall: the opening's extent is not known there.
      sun_min_silent = 3,  -- [beams] [1, 1000] The run of returns must be bounded on each side by this many beams without return (the sunlit wall); fewer within it are dropped beams.
      sun_min_wall = 0.25,  -- [m] [0, 100] ... spanning at least this along the facade line; shorter stretches without return are dropouts.
      sun_f_through = 0.5,  -- [0, 1] Least fraction of the run's returns that come from the room (the others: its reveals).
      sun_reach = 6,  -- [m] [0, 100] An opening may lie this far along a facade line beyond the wall the outdoor mode saw.
      sun_corner_margin = 1,  -- [m] [0, 100] ... but not past a corner: another facade line (turned more than `max_misalignment`) crossing the line within this of both lines' seen extents.
      sun_max_incidence = 1.2217304763960306,  -- [rad] = 70° [0, π/2] Beams meeting the facade line at a larger incidence are not used.
      sun_min_distance = 0.5,  -- [m] [0, 100] The UAV must be at least this far in front of a facade line to use it.
      sun_min_blind_beams = 10,  -- [beams] [1, 100000] The scan must be blind to the facade line: at least this many of its beams meeting the line where the outdoor mode saw the wall return nothing ...
      sun_max_face_fraction = 0.25,  -- [0, 1] ... and at most this fraction of those without return or returning from the wall's face return from the face.
      sun_blind_range = 20,  -- [m] (0, 100] Beams meeting the facade line farther than this are not counted for `sun_min_blind_beams`.
      sun_blind_incidence = 1.3962634015954636,  -- [rad] = 80° [0, π/2] ... nor those meeting it at a larger incidence.
      sun_face_tolerance = 0.01,  -- [m/m] [0, 10] A return within this × (1 m + its range to the line) of the facade line is from the wall's face.
      min_length = 1,  -- [m] [0, 100] A wall segment of the outdoor mode's scans outside this long is a facade line.
      min_beams = 8,  -- [beams] [2, 100000] ... and has at least this many returns.
      memory_scans = 130,  -- [scans] [1, 100000] A facade line not seen again for this many scans of the outdoor mode outside is forgotten (the indoor mode's scans do not count: nothing refreshes the lines while it looks).
      merge_angle = 0.05,  -- [rad] = 2.865° [0, π/2] Wall segments this parallel to a facade line ...
      merge_offset = 0.15,  -- [m] [0, 10] ... with both ends this close to the line are that wall (the line is extended over both).
      merge_dz = 0.3,  -- [m] [0, 10] ... when seen from altitudes this close.
      max_lines = 32,  -- [1, 1024] Facade lines remembered (fixed storage; the oldest makes room).
      confirm_travel = 1,  -- [m] [0, 100] A line is a facade's only once seen from UAV positions this far apart along it or in distance from it.
      max_gap = 0.5,  -- [m] (0, 100] A wall's returns are no farther apart than this; a segment is cut into walls there.
      ground_margin = 0.15,  -- [m/m] [0, 10] Returns within this fraction of the range where the scan plane, tilted by roll and pitch, meets the ground (at the UAV's altitude) are not a wall's.
      max_rms = 0.02,  -- [m] (0, 10] A wall's returns lie this close to their fitted line (RMS).
      through_beams = 3,  -- [beams] [1, 10000] A facade line does not run on past the place where this many beams of one outdoor scan return from `through_depth` behind its extension ...
      through_depth = 0.6,  -- [m] [0, 100] ... this far behind it, perpendicular ...
      reach = 6,  -- [m] [0, 100] ... within this past an end of the wall seen.
      open_width = 3,  -- [m] (0, 100] A stretch of a line's seen extent this wide that one outdoor scan saw through (consecutive beams all returning from `through_depth` behind it) is no wall: no window is put there.
      max_beams = 16384,  -- [beams] [16, 1048576] A scan with more beams is a corrupt message and is refused.
    },
    depth = {  -- DepthDetectorParams
      working_width = 160,  -- [px] [8, 4096] Images are block-downsampled by `width / working_width`.
      min_depth = 0.105,  -- [m] [0, 100] Nearest valid reading; nearer ones are "no data".
      max_depth = 10,  -- [m] (0, 100] Farthest valid reading; farther ones are "no data".
      continuity_abs = 0.15,  -- [m] [0, 5] Neighbouring pixels closer than `continuity_abs + continuity_rel·depth` belong to one surface.
      continuity_rel = 0.04,  -- [0, 1] The relative part of the continuity threshold.
      min_surface_pixels = 40,  -- [px] [1, 1000000] Surfaces smaller than this cannot frame a window.
      coplanar_tol = 0.1,  -- [m] [0, 5] Planar surface pieces whose planes agree within this (and 0.1 rad) are one wall.
      min_hole_pixels = 12,  -- [px] [1, 1000000] Smallest enclosed region examined (working resolution).
      frame_ring = 2,  -- [px] [1, 100] Width of the band of wall around a hole fitted by the wall plane.
      max_plane_rms = 0.04,  -- [m] (0, 5] The frame must be planar to `max_plane_rms + max_plane_rms_quadratic·z²` RMS at depth z (after one outlier rejection).
      max_plane_rms_quadratic = 0.003,  -- [1/m] [0, 1] The quadratic part of the planarity threshold.
      behind_margin = 0.25,  -- [m] [0, 10] Hole pixels must lie at least this far behind the wall plane (no data counts as behind).
      min_behind_fraction = 0.85,  -- [0, 1] Fraction of hole pixels that must be behind.
      min_fill = 0.8,  -- [0, 1] Fraction of the rectangle fitted in the wall plane that the hole must cover.
      min_size = 0.3,  -- [m] [0, 20] Smallest seen width and height.
      max_invalid_edges = 2,  -- [0, 4] Largest number of the four edges that may be cut by the image border.
      apriori_sizes = {},  -- [m] (0, 50] Optional a-priori (width, height) filter: detections must fit one of them; empty = none. (thesis 3.1)
      apriori_tol = 0.3,  -- [m] [0, 10] Tolerance of the a-priori size filter.
      max_detections = 16,  -- [1, 1024] Detections per frame.
    },
    estimator = {  -- WindowEstimatorParams
      rate_hz = 20,  -- [Hz] [1, 1000] How often the estimator steps; `q` and the step counts are per step.
      q = {1e-05, 1e-05, 1e-05, 1e-05, 1e-05, 1e-05},  -- [m², rad²] (0, 100] Process noise per step of [cx, cy, cz, φ, w, h] (m², rad² for φ). (eq. 3.27)
      r_depth = {0.05, 0.05, 0.05, 0.05, 0.05, 0.05},  -- [m², rad²] (0, 100] Measurement noise of depth detections of [cx, cy, cz, φ, w, h] (m², rad² for φ). (eq. 3.35)
      r_lidar = {0.0025, 0.0025, 0.0025, 0.0025},  -- [m², rad²] (0, 100] Measurement noise of LiDAR detections of [cx, cy, φ, w] (m², rad² for φ). (eq. 3.42)
      lidar_quantisation = true,  -- Add each LiDAR detection's edge quantisation variance to `r_lidar`.
      p0 = {1, 1, 1, 1, 1, 1},  -- [m², rad²] (0, 1000000] Initial covariance of [cx, cy, cz, φ, w, h] (m², rad² for φ).
      w_min = 0.5,  -- [m] [0, 20] Narrowest plausible depth detection, when both vertical edges are seen. (eq. 3.28)
      w_max = 5,  -- [m] (0, 50] Widest plausible depth detection. (eq. 3.28)
      h_min = 0.3,  -- [m] [0, 20] Lowest plausible depth detection, when both horizontal edges are seen. (eq. 3.29)
      h_max = 5,  -- [m] (0, 50] Highest plausible depth detection. (eq. 3.29)
      v_max = 0.3,  -- [0, 1] Largest `|v_z|` of a detection's unit normal. (eq. 3.30)
      d_depth_thr = 1,  -- [m] (0, 20] A depth detection is linked to the estimate whose centre is nearer than this (3D). (3.3.2)
      d_lidar_thr = 0.8,  -- [m] (0, 20] A LiDAR detection is linked by 2D centre distance below this (a-priori modes). (3.3.2)
      z_lidar_thr = 1,  -- [m] (0, 20] … and by an altitude difference between estimate and detection below this. (3.3.2)
      apriori_size_tol = 0.3,  -- [m] [0, 10] A partial depth detection matches an a-priori window when its seen sizes fit within this.
      apriori_altitude_tol = 0.5,  -- [m] [0, 10] … and its seen edges lie at the a-priori window's edges within this.
      k_safe = 20,  -- [steps] [1, 100000] After this many filter steps an estimate is judged: safe or discarded. (3.3.2)
      sigma2_max_safe = 0.005,  -- [m²] (0, 100] Largest var(cx), var(cy) to be marked safe. (3.3.2)
      n_lost_max = 200,  -- [steps] [1, 1000000] Discard an estimate after this many steps without a detection. (3.3.2)
      sigma2_max_best = 0.002,  -- [m²] (0, 100] Largest var(cx), var(cy) for the best estimate. (3.3.2)
      n_min = 10,  -- [0, 100000] Detections an estimate needs to be the best. (3.3.2)
      min_safe_width = 1.3,  -- [m] [0, 50] Narrower estimates are never marked safe, nor chosen as the best.
      min_safe_height = 0.75,  -- [m] [0, 50] Lower estimates are never marked safe, nor chosen as the best.
      apriori_width_tol = 0.1,  -- [m] [0, 5] An estimate from LiDAR pairs may be each a-priori window whose width is within this, plus twice the filtered width's standard deviation, of its filtered width (and whose opening one of its scan planes crossed).
      narrowed_margin = 0.1,  -- [m] [0, 5] A safe estimate that narrows more than this below `min_safe_width` or `min_safe_height` is no longer safe (kept, and safe again once passable).
      probe_altitude_tol = 0.2,  -- [m] [0, 5] Three pairs whose tilted scan plane lay, at the window, further than this outside an a-priori window's opening rule that window out of an estimate's candidates.
      min_lidar_detections = 5,  -- [1, 100000] In realsense+lidar, LiDAR detections (Alg. 3) an estimate needs by `k_safe` to be marked safe. (3.3.2)
      max_estimates = 32,  -- [1, 1024] Live estimates; further ones are refused and counted.
      max_queued = 64,  -- [1, 4096] Detections of each kind queued between steps; more are dropped and counted.
    },
    dark_gaps = {  -- DarkGapParams
      max_age_scans = 40,  -- [scans] [1, 10000] A dark gap waits this long for a look in the sensitivity mode.
      d_same = 0.5,  -- [m] [0, 10] Dark gaps with closer centres (at one altitude) are one gap.
      plane_tol = 0.3,  -- [m] [0, 10] Only a scan within this of the plane the gap was seen in looks at it.
      edge_margin = 0.15,  -- [m] [0, 5] Beams this close to an edge are not counted.
      d_behind = 1,  -- [m] [0, 20] A return this far behind the gap's line comes from the room.
      min_beams = 4,  -- [beams] [1, 1000] Fewer crossing beams give no verdict.
      min_open_fraction = 0.3,  -- [0, 1] Of the crossing beams, this many must return from behind.
      max_pending = 16,  -- [1, 1024] Dark gaps waiting for a look (fixed storage).
      max_verified = 16,  -- [1, 1024] Gaps verified open that are remembered (fixed storage).
      d_at_line = 0.5,  -- [m] [0, 5] A return this close to an opening's line (either side) is a surface in the opening.
      min_closed_fraction = 0.8,  -- [0, 1] Of the beams crossing an opening, this many must return at its line to close it.
      closed_plane_margin = 0.3,  -- [m] [0, 5] A return at an opening's line counts as a surface only where the tilted scan plane crosses it this far from the sill and the lintel (the tilt taken either way).
      max_closed = 16,  -- [1, 1024] Openings found closed that are remembered (fixed storage; the oldest goes first).
    },
    altitude = {  -- AltitudeFilterParams
      k_edge = 5,  -- [samples] [1, 101] Edge median filter window. (eq. 4.29)
      delta_edge = 0.25,  -- [m] (0, 10] A reading further than this from the edge median is an edge. (eq. 4.29)
      delta_step = 0.1,  -- [m] (0, 10] A change from the previous reading larger than this is an edge too, whatever the edge median says. (Alg. 5 line 2 (ours))
      k_stable = 15,  -- [samples] [1, 101] Stable median filter window. (eq. 4.29)
      delta_stable = 0.04,  -- [m] (0, 10] Readings this close to the stable median are stable. (eq. 4.29)
      d_off_max = 0.15,  -- [m] (0, 10] Disagreement between the stable and edge offsets that re-anchors the offset. (Alg. 5 line 6)
      k_upper = 7,  -- [samples] [1, 101] Upper rangefinder median window.
      delta_upper = 0.08,  -- [m] (0, 10] Upper readings this close to their median are stable.
      room_height = 0,  -- [m] [0, 100] Expected floor-to-ceiling height; when > 0 the outside→inside switch also needs `lower + upper ≈ room_height`.
      room_height_tol = 0.4,  -- [m] [0, 10] … within this.
      range_min = 0.05,  -- [m] [0, 100] Shortest valid rangefinder reading; others are no reading.
      range_max = 40,  -- [m] (0, 1000] Longest valid rangefinder reading; others are no reading.
      max_tilt = 0.6,  -- [rad] = 34.38° (0, π/2] Readings at larger roll or pitch are not used.
      exit_offset_decay = 0.002,  -- [m/reading] [0, 1] After flying out, the offset carried over from inside goes back to zero this fast while the lower readings are stable; an edge (an obstacle below) ends it. 0 keeps the offset. (4.3.3, 5.3)
    },
    opening = {  -- OpeningCheckParams
      min_width = 1.2,  -- [m] [0, 50] Free parts of an opening narrower than this are not reported as windows.
      depth_front = 0.3,  -- [m] [0, 10] Returns between the jambs up to this far in front of the window line block the opening.
      depth_behind = 1,  -- [m] [0, 20] … and up to this far behind it.
      black_margin = 0.5,  -- [m] [0, 10] A beam without a return that meets the window line farther than `black_range` minus this is no look at empty space to a scan that sees black only to `black_range`; each part of an opening needs `f_min_finite` of its beams seen open.
      threshold_zone = 1,  -- [m] [0, 10] Outside, a scan taken this close to a window's line (a detection's, or an estimate's between its edges) is taken in that window's threshold: its detections of that window do not count as seen from outside, what it sees off that window's line is dropped, and a pair there only corrects an estimate of its width (within twice `w_tol`) — it starts none.
    },
  },
  bumper = {  -- BumperParams
    enabled = true,  -- Cut trajectories short before LiDAR returns (uavm sim --no-bumper turns it off).
    radius = 0.6,  -- [m] [0, 10] From the UAV's centre to a return.
    vertical_band = 0.5,  -- [m] [0, 100] Only points within this of the scan's height are checked.
    scans_kept = 3,  -- [scans] [1, 100] The returns of this many latest scans are checked.
    max_age_scans = 40,  -- [scans] [1, 10000] A scan's returns are checked until this many scans (of either LiDAR mode) came after it.
  },
  limits = {  -- CommandLimits
    v_max = 2,  -- [m/s] (0, 50] Largest speed between consecutive points of a trajectory, and from the UAV to the first.
    max_first_jump = 1,  -- [m] (0, 100] Largest distance of a trajectory's first point from the UAV.
    fence_min = {-10000, -10000, -10000},  -- [m] Geofence: every point must be at or above these {x, y, z}.
    fence_max = {10000, 10000, 10000},  -- [m] Geofence: every point must be at or below these {x, y, z}.
    dt_min = 0.01,  -- [s] [0.001, 10] Smallest sampling step of a trajectory: a smaller dt is refused (the tracker divides by it).
    dt_max = 10,  -- [s] [0.001, 60] Largest sampling step of a trajectory.
    ground_clearance = 0.2,  -- [m] [0, 10] Every point at least this far above the ground the altitude filter and the lower rangefinder know.
    ceiling_clearance = 0.2,  -- [m] [0, 10] Inside, every point at least this far below the ceiling the upper rangefinder sees.
  },
  wall_follow = {  -- WallFollowParams
    counter_clockwise = true,  -- Counter-clockwise keeps the wall on the UAV's right; clockwise on its left. (5.2)
    d_des = 1.5,  -- [m] (0, 20] Desired wall distance. (4.2)
    phi_des = 1.5707963267948966,  -- [rad] = 90° [-π, π] Yaw relative to the motion. (4.2)
    d_off = 0.5,  -- [m] [0, 20] Oncoming-wall offset. (eq. 4.28)
    v_des = 0.5,  -- [m/s] (0, 20] Following speed. (5.2)
    dt = 0.2,  -- [s] [0.01, 10] Trajectory sampling.
    alpha_1_back = 0.3490658503988659,  -- [rad] = 20° [0, π] The P1 sector starts this far behind the wall-side perpendicular … (Fig. 4.2a)
    alpha_1 = 1.9198621771937625,  -- [rad] = 110° (0, 2π] … and spans this far towards the motion. (Fig. 4.2a)
    alpha_off = 0.17453292519943295,  -- [rad] = 10° [0, π] Offset of the P2 sector from P1. (eq. 4.21)
    alpha_2 = 1.0471975511965976,  -- [rad] = 60° (0, 2π] Size of the P2 sector. (eq. 4.22)
    alpha_2_max = 2.6179938779914944,  -- [rad] = 150° (0, 2π] The P2 search goes on up to this far when nothing nearer than `d_p2_max` is in the first `alpha_2`.
    d_p2_max = 6,  -- [m] (0, 100] P2 is the first return nearer than this; farther returns are holes (windows, doors), stepped over.
    lookahead = 1,  -- [m] (0, 20] Length of the wall vector. (eq. 4.25)
    w_seg = 1,  -- [m] (0, 20] Half-length of the wall segment inspected ahead. (eq. 4.27)
    beta_default = 0.5235987755982988,  -- [rad] = 30° [0, π] The angle without a previous `d_min`. (eq. 4.27)
    goal_jump_max = 1,  -- [m] [0, 100] Wall approach hysteresis: a new goal farther than this from the last …
    goal_yaw_jump_max = 0.7853981633974483,  -- [rad] = 45° [0, π] … or turned more than this is ignored …
    goal_hold_max = 25,  -- [updates] [0, 100000] … but only this many times in a row (then the wall really changed).
    reach_distance = 0.25,  -- [m] (0, 20] Wall approach done within this (2D) …
    reach_yaw = 0.17453292519943295,  -- [rad] = 10° (0, π] … and this yaw error.
    done_radius = 1,  -- [m] (0, 100] Wall following is done back within this of the start after a full turn. (4.2.2)
    round_tolerance = 0.7853981633974483,  -- [rad] = 45° [0, π] The full turn of the round-completion check may fall short of 2π by this much. (4.2.2)
    round_corners = false,  -- Where the wall ends (no P2 beyond P1: an outer corner, a pillar), round P1 at `d_des` (eq. 4.24–4.26 with the tangent of the circle round P1) instead of stopping. (ours)
  },
  runner = {  -- InputCheckParams
    stale_odometry_s = 0.2,  -- [s] (0, 60] Odometry older than this (or no input at all for this long): failsafe hover, the mission is not asked.
    silent_sensor_s = 1,  -- [s] (0, 600] A LiDAR or depth stream silent this long while others talk: a warning and a counted fault.
  },
}
