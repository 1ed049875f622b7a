// parameters.cc — The descriptions: key, unit, range, equation, doc and reason of every
// engine parameter (the defaults are the structs' own initialisers).
//
// Ranges say what the code can work with and what is physically sensible for a
// multirotor with a planar LiDAR and a depth camera, wide enough for other buildings and
// sensors; they are not tuned to any world. Texts are the tables of docs/parameters.md.
#include "engine/parameters.h"

#include "engine/common/angles.h"

namespace uavm {

template <>
const ParamStruct<LidarDetectorParams>& Description<LidarDetectorParams>() {
  using P = LidarDetectorParams;
  static const ParamStruct<P> d{
      "LidarDetectorParams",
      {
          Real("d_thr_sef", &P::d_thr_sef, "m", OpenClosed(0, 5),
               {"Alg. 1, eq. 3.3–3.4", "Range jump between neighbouring beams that separates segments.",
                "Above range noise (~1–2 cm) and above the beam-to-beam step on a wall seen at 70° incidence from "
                "10 m with 0.54° beams (0.26 m); below any window's depth step (wall to room ≥ 2 m)."}),
          Boolean("sub_beam_edges", &P::sub_beam_edges,
                  {"", "Move a jump edge along its wall half a beam towards the gap, the expected position of the true edge.",
                   "Halves the quantisation error (3 cm → 1.5 cm at 5 m, 0.3375°). Not in the thesis."}),
          Real("d_thr_iepf", &P::d_thr_iepf, "m", OpenClosed(0, 2),
               {"Alg. 2", "Distance from the chord that splits a segment and makes a corner.", ""}),
          Real("d_thr_iepf_per_m", &P::d_thr_iepf_per_m, "m/m", Closed(0, 1),
               {"Alg. 2", "The split threshold is max(`d_thr_iepf`, this × the range).",
                "Range noise grows with the range (5 mm + 0.3 % in our labelled scans: 3 σ is 0.1 m at 10 m); at "
                "10–15 m a fixed 0.1 m split walls at noise into short segments whose direction was noise. Below "
                "10 m the thesis' threshold. Ours: see [algorithms](algorithms.md#measured-on-labelled-scans)."}),
          Real("h_tol", &P::h_tol, "m", OpenClosed(0, 10),
               {"eq. 3.5, 3.12", "Altitude tolerance for a window to be in the scan plane.",
                "Altitude error plus the scan plane's rise at 10 m for a 2° tilt (0.35 m)."}),
          Real("alpha", &P::alpha, "", Closed(0, 10),
               {"eq. 3.6", "Weight of the distance-to-centre term against the distance-to-corner term.", ""}),
          Real("d_cor_max", &P::d_cor_max, "m", OpenClosed(0, 10),
               {"eq. 3.7", "Largest distance between an estimate's corner and the edge linked to it.",
                "Twice the 0.3 m error of a depth-initialised estimate."}),
          Real("w_w_min", &P::w_w_min, "m", OpenClosed(0, 20),
               {"eq. 3.9", "Narrowest plausible window of a linked pair.", ""}),
          Real("w_w_max", &P::w_w_max, "m", OpenClosed(0, 50),
               {"eq. 3.9", "Widest plausible window of a linked pair.", ""}),
          Real("f_max", &P::f_max, "", Closed(0, 1),
               {"eq. 3.11", "Largest fraction of beams between the edges that do not go beyond the window.", ""}),
          Real("d_beyond_outside", &P::d_beyond_outside, "m", Closed(0, 10),
               {"SPACE_IS_EMPTY", "A beam counts as through the window when it reaches this far behind the window line.",
                "Above range noise, below a window reveal's depth of view. See [algorithms](algorithms.md#space_is_empty)."}),
          Real("d_empty", &P::d_empty, "m", Closed(0, 20),
               {"eq. 3.14", "Free space required behind a window seen from inside.", ""}),
          Real("max_reveal_depth", &P::max_reveal_depth, "m", Closed(0, 10),
               {"SPACE_IS_EMPTY", "Returns less than this behind the window line, at a jamb (within `reveal_tolerance` plus "
                                  "the edge's beam spacing along the line), are the jamb's reveal and left out of the "
                                  "fraction.",
                "Walls are 0.1–0.5 m thick. Seen obliquely the far reveal fills part of the view through the opening "
                "(from inside at 60–70°, a third of it). Ours: see [algorithms](algorithms.md#measured-on-labelled-scans)."}),
          Real("reveal_tolerance", &P::reveal_tolerance, "m", Closed(0, 1),
               {"SPACE_IS_EMPTY", "How far from a jamb along the window line (plus the edge's beam spacing on its wall), and "
                                  "in front of the line, a return still counts as the reveal.",
                "Range noise and the edge's quantisation."}),
          Real("black_range", &P::black_range, "m", OpenClosed(0, 100),
               {"Alg. 4", "From inside, a pair whose far edge is farther than this, with fewer than `f_min_finite` of its "
                          "beams returning, is not reported.",
                "The RPLIDAR's indoor-mode range on dark and black surfaces (thesis 2.1): a black cover there returns "
                "nothing either, so from inside it looked like an open window (the MBZIRC mission kept \"safe\" estimates "
                "of two covered south windows seen from 10.2 m across the room). Ours."}),
          Integer("l_min", &P::l_min, "beams", Closed(1, 1000),
                  {"Alg. 4 line 5", "One edge must end a wall segment at least this long (in measurements, as in the thesis).",
                   "Removes pairs made of noise."}),
          Real("l_min_length", &P::l_min_length, "m", Closed(0, 100),
               {"Alg. 4 line 5", "... or a wall segment at least this long in metres (and of at least 3 beams).",
                "Ours: in beams the least pier grows with the range (a 0.25 m pier is 7 beams at 6 m, 3 at 15 m), so "
                "far views and the desert hut's 0.25 m piers from 6 m were lost. See "
                "[algorithms](algorithms.md#measured-on-labelled-scans)."}),
          Real("w_tol", &P::w_tol, "m", Closed(0, 5),
               {"eq. 3.13", "Tolerance between the edge distance and an a-priori width.",
                "Beam quantisation (≤ 8 cm at 7 m, 0.54°) plus a-priori uncertainty."}),
          Real("fov_min", &P::fov_min, "rad", Closed(0, kPi),
               {"eq. 3.15", "The window must subtend at least this angle.",
                "A 2 m window at 38 m. The thesis prints the inequality as `n < FOV_min/Δθ`, which contradicts "
                "\"minimal field of view\"; we require `(n+1)·Δθ ≥ FOV_min`."}),
          Real("f_min_finite", &P::f_min_finite, "", Closed(0, 1),
               {"Alg. 4 line 10", "Least fraction of returns between the edges in a scan of the outdoor (stability) mode.",
                "Black covers return nothing in it (thesis 6.6); an open window shows the room. Such gaps are \"dark "
                "gaps\" (see below). Also the share `black_range` asks for inside."}),
          Real("d_duplicate", &P::d_duplicate, "m", Closed(0, 10),
               {"", "Standalone pairs whose centres are closer than this describe one window; the best-scored pair is kept.",
                ""}),
          Real("alignment_weight", &P::alignment_weight, "m", Closed(0, 100),
               {"", "Score of a standalone pair = width error + this × sine of the angle between the pair's line and "
                    "the walls its edges end.",
                "Seen obliquely through a thick wall the far edge is also found at the inner end of the reveal; that "
                "pair may fit the width as well but cuts across the wall (9° off at 6 m for a 0.3 m wall)."}),
          Real("max_misalignment", &P::max_misalignment, "rad", Closed(0, kPi / 2),
               {"", "Standalone pairs whose line turns more than this from the wall either edge ends are not a window "
                    "in that wall.",
                "The reveal case above, when the proper pair is not available."}),
          Real("max_jamb_offset", &P::max_jamb_offset, "m", Closed(0, 10),
               {"", "Standalone pairs whose edges both end walls running along the pair, the far edge this far off the "
                    "better placed wall (plus its direction's uncertainty over the pair's width), are not a window "
                    "in one wall.",
                "A pillar's face 0.64 m before the facade: a pair from its corner to the jamb turned 19° from the "
                "facade, within `max_misalignment`, and fitted another a-priori width (generated annex 47). A "
                "window's jambs lie on one face."}),
          Boolean("perpendicular_jambs", &P::perpendicular_jambs,
                  {"", "From inside, a jump edge ending a wall at right angles to the pair, the wall in front of the window "
                       "line, is aligned too.",
                   "From inside a jamb is the end of its reveal, at a building's corner the end of the side wall: "
                   "`max_misalignment` refused every such pair. Ours: see "
                   "[algorithms](algorithms.md#measured-on-labelled-scans)."}),
          Real("max_edge_spacing", &P::max_edge_spacing, "m", OpenClosed(0, 10),
               {"", "Standalone pairs with an edge whose beams fall further apart than this on its wall are not reported.",
                "At 0.54°: 21 m face-on, or 9 m at 60° incidence. The edge is too coarse to place a window, and such "
                "views were the estimator's outliers."}),
          Real("d_verified", &P::d_verified, "m", Closed(0, 10),
               {"", "A dark gap whose centre is this close to one verified open (at the same altitude) is a window.",
                "The centres move with the edges' quantisation and the localisation's drift between scans. See [dark "
                "gaps](algorithms.md#dark-gaps-windows-onto-smoke)."}),
          Boolean("sun_openings", &P::sun_openings,
                  {"", "Outside, in a scan of the indoor (sensitivity) mode, look for openings in the facade lines the "
                       "outdoor mode saw: a run of returns from behind the line between beams without return.",
                   "In the sun the indoor mode is blind to the sunlit wall and the outdoor mode loses the wall in a "
                   "smoke plume: neither sees both jambs. See [smoke outside in the sun](algorithms.md#smoke-outside-in-the-sun). Ours."}),
          Real("sun_d_through", &P::sun_d_through, "m", Closed(0, 20),
               {"", "A return this far behind the facade line (perpendicular) comes from the room.",
                "Deeper than any reveal, shutter or cover in the wall (walls 0.1–0.5 m, a cover in the middle plane)."}),
          Real("sun_d_front", &P::sun_d_front, "m", Closed(0, 10),
               {"", "A return this far in front of the facade line is something before the wall: the opening's extent is "
                    "not known there.", "Range noise and the facade line's error, with margin."}),
          Integer("sun_min_silent", &P::sun_min_silent, "beams", Closed(1, 1000),
                  {"", "The run of returns must be bounded on each side by this many beams without return (the sunlit "
                       "wall); fewer within it are dropped beams.", "Beams drop out singly (1 %)."}),
          Real("sun_min_wall", &P::sun_min_wall, "m", Closed(0, 100),
               {"", "... spanning at least this along the facade line; shorter stretches without return are dropouts.",
                "The narrowest pier (0.25 m, the desert hut). In a smoke-filled room the indoor mode loses a third of its "
                "returns, a few in a row now and then: such a run end gave a wrong width that matched another a-priori "
                "window (an estimate 0.6 m off in altitude)."}),
          Real("sun_f_through", &P::sun_f_through, "", Closed(0, 1),
               {"", "Least fraction of the run's returns that come from the room (the others: its reveals).",
                "Seen obliquely the far reveal fills up to a third of the view through the opening."}),
          Real("sun_reach", &P::sun_reach, "m", Closed(0, 100),
               {"", "An opening may lie this far along a facade line beyond the wall the outdoor mode saw.",
                "A smoke plume 2–6 m wide before the facade hides that much of the wall, more in its shadow."}),
          Real("sun_corner_margin", &P::sun_corner_margin, "m", Closed(0, 100),
               {"", "... but not past a corner: another facade line (turned more than `max_misalignment`) crossing the "
                    "line within this of both lines' seen extents.",
                "Past a building's corner the line runs on behind the side wall, whose covered and closed windows "
                "(shaded, in their recesses) then looked like rooms 3–6 m from any window."}),
          Real("sun_max_incidence", &P::sun_max_incidence, "rad", Closed(0, kPi / 2),
               {"", "Beams meeting the facade line at a larger incidence are not used.",
                "The envelope of the detector (incidence ≤ 70°)."}),
          Real("sun_min_distance", &P::sun_min_distance, "m", Closed(0, 100),
               {"", "The UAV must be at least this far in front of a facade line to use it.", ""}),
          Integer("sun_min_blind_beams", &P::sun_min_blind_beams, "beams", Closed(1, 100000),
                  {"", "The scan must be blind to the facade line: at least this many of its beams meeting the line where "
                       "the outdoor mode saw the wall return nothing ...",
                   "A beam without return is a wall only where the mode is blinded by the sun: without sun (or in the "
                   "shade) it sees the facade, and silence past a building's corner is open space (estimates 4–7 m from "
                   "any window, sun off)."}),
          Real("sun_max_face_fraction", &P::sun_max_face_fraction, "", Closed(0, 1),
               {"", "... and at most this fraction of those without return or returning from the wall's face return "
                    "from the face.",
                "Shaded parts of a sunlit facade return; a facade in the shade returns nearly everywhere. Covers, "
                "shutters and rooms are behind the face and count neither way."}),
          Real("sun_blind_range", &P::sun_blind_range, "m", OpenClosed(0, 100),
               {"", "Beams meeting the facade line farther than this are not counted for `sun_min_blind_beams`.",
                "The indoor mode's range on white (25 m), with margin."}),
          Real("sun_blind_incidence", &P::sun_blind_incidence, "rad", Closed(0, kPi / 2),
               {"", "... nor those meeting it at a larger incidence.",
                "The wall beside a plume is often seen at a slant from in front of the window."}),
          Real("sun_face_tolerance", &P::sun_face_tolerance, "m/m", Closed(0, 10),
               {"", "A return within this × (1 m + its range to the line) of the facade line is from the wall's face.",
                "Range noise (1 cm, 0.3 %) and the line's error; a cover in the wall's middle plane is 5–25 cm behind."}),
          Nested("facade", &P::facade,
                 Real("min_length", &FacadeLinesSettings::min_length, "m", Closed(0, 100),
                      {"", "A wall segment of the outdoor mode's scans outside this long is a facade line.",
                       "A pier between two windows is shorter; the walls beside a plume are longer."})),
          Nested("facade", &P::facade,
                 Integer("min_beams", &FacadeLinesSettings::min_beams, "beams", Closed(2, 100000),
                         {"", "... and has at least this many returns.", "A line fitted to fewer is noise."})),
          Nested("facade", &P::facade,
                 Integer("memory_scans", &FacadeLinesSettings::memory_scans, "scans", Closed(1, 100000),
                         {"", "A facade line not seen again for this many scans of the outdoor mode outside is forgotten (the indoor "
                              "mode's scans do not count: nothing refreshes the lines while it looks).",
                          "10 s at 13 Hz: a look in the indoor mode lasts up to 4 s, and the UAV moves along the facade."})),
          Nested("facade", &P::facade,
                 Real("merge_angle", &FacadeLinesSettings::merge_angle, "rad", Closed(0, kPi / 2),
                      {"", "Wall segments this parallel to a facade line ...", "Range noise on a 1 m segment."})),
          Nested("facade", &P::facade,
                 Real("merge_offset", &FacadeLinesSettings::merge_offset, "m", Closed(0, 10),
                      {"", "... with both ends this close to the line are that wall (the line is extended over both).",
                       "The walls either side of a smoke plume are one line; a wall set back by a pier's depth is another."})),
          Nested("facade", &P::facade,
                 Real("merge_dz", &FacadeLinesSettings::merge_dz, "m", Closed(0, 10),
                      {"", "... when seen from altitudes this close.", ""})),
          Nested("facade", &P::facade,
                 Integer("max_lines", &FacadeLinesSettings::max_lines, "", Closed(1, 1024),
                         {"", "Facade lines remembered (fixed storage; the oldest makes room).", ""})),
          Nested("facade", &P::facade,
                 Real("confirm_travel", &FacadeLinesSettings::confirm_travel, "m", Closed(0, 100),
                      {"", "A line is a facade's only once seen from UAV positions this far apart along it or in distance from it.",
                       "A tilted scan plane meets the ground in a straight line too (a 27 m \"wall\" 6 m from the UAV, "
                       "`--class smoke --seed 26`), which moves with the UAV; a wall does not."})),
          Nested("facade", &P::facade,
                 Real("max_gap", &FacadeLinesSettings::max_gap, "m", OpenClosed(0, 100),
                      {"", "A wall's returns are no farther apart than this; a segment is cut into walls there.",
                       "A segment may span beams without return, its returns then on several walls (a 28 m \"wall\" of "
                       "21 returns in 426 beams). 0.27 m is the beam spacing at 10 m and 70° incidence."})),
          Nested("facade", &P::facade,
                 Real("ground_margin", &FacadeLinesSettings::ground_margin, "m/m", Closed(0, 10),
                      {"", "Returns within this fraction of the range where the scan plane, tilted by roll and pitch, "
                           "meets the ground (at the UAV's altitude) are not a wall's.",
                       "The ground is a straight line in a tilted scan."})),
          Nested("facade", &P::facade,
                 Real("max_rms", &FacadeLinesSettings::max_rms, "m", OpenClosed(0, 10),
                      {"", "A wall's returns lie this close to their fitted line (RMS).",
                       "Twice the range noise (1 cm): pieces bent at a recess or a corner (RMS 3-5 cm, turned 9° "
                       "from the facade) are no line to extend metres beyond them."})),
          Nested("facade", &P::facade,
                 Integer("through_beams", &FacadeLinesSettings::through_beams, "beams", Closed(1, 10000),
                         {"", "A facade line does not run on past the place where this many beams of one outdoor scan "
                              "return from `through_depth` behind its extension ...",
                          "Past a building's corner the outdoor mode sees the side wall behind the line's extension; "
                          "behind a smoke plume it sees nothing (a few returns through thin smoke: more than one)."})),
          Nested("facade", &P::facade,
                 Real("through_depth", &FacadeLinesSettings::through_depth, "m", Closed(0, 100),
                      {"", "... this far behind it, perpendicular ...", "Deeper than a recess (as `sun_d_through`)."})),
          Nested("facade", &P::facade,
                 Real("reach", &FacadeLinesSettings::reach, "m", Closed(0, 100),
                      {"", "... within this past an end of the wall seen.", "`sun_reach`."})),
          Nested("facade", &P::facade,
                 Real("open_width", &FacadeLinesSettings::open_width, "m", OpenClosed(0, 100),
                      {"", "A stretch of a line's seen extent this wide that one outdoor scan saw through (consecutive "
                           "beams all returning from `through_depth` behind it) is no wall: no window is put there.",
                       "Collinear walls merged into one line span the mouth of a U-shaped building, or run past a "
                       "corner to a wall further on; wider than any window (2.6 m), whose room is seen between "
                       "its jambs."})),
          Nested("limits", &P::limits,
                 Integer("max_beams", &ScanLimits::max_beams, "beams", Closed(16, 1 << 20),
                         {"", "A scan with more beams is a corrupt message and is refused.",
                          "A 360° scan at 0.025° is 14400 beams."})),
      },
      {{"w_w_min <= w_w_max", [](const P& p) { return p.w_w_min <= p.w_w_max; }}}};
  return d;
}

template <>
const ParamStruct<DarkGapParams>& Description<DarkGapParams>() {
  using P = DarkGapParams;
  static const ParamStruct<P> d{
      "DarkGapParams",
      {
          Integer("max_age_scans", &P::max_age_scans, "scans", Closed(1, 10000),
                  {"", "A dark gap waits this long for a look in the sensitivity mode.",
                   "3 s at 13 Hz; the mission looks every 2 s."}),
          Real("d_same", &P::d_same, "m", Closed(0, 10),
               {"", "Dark gaps with closer centres (at one altitude) are one gap.", ""}),
          Real("plane_tol", &P::plane_tol, "m", Closed(0, 10),
               {"", "Only a scan within this of the plane the gap was seen in looks at it.",
                "The same opening, not the wall above or another floor's window at the same x, y."}),
          Real("edge_margin", &P::edge_margin, "m", Closed(0, 5),
               {"", "Beams this close to an edge are not counted.", "They may graze the jambs."}),
          Real("d_behind", &P::d_behind, "m", Closed(0, 20),
               {"", "A return this far behind the gap's line comes from the room.",
                "A cover in the wall's middle plane is up to ~0.25 m behind the face; the margin covers the localisation's drift between the scan that found the gap and the look (1 m: the opening check's depth_behind)."}),
          Integer("min_beams", &P::min_beams, "beams", Closed(1, 1000),
                  {"", "Fewer crossing beams give no verdict.", ""}),
          Real("min_open_fraction", &P::min_open_fraction, "", Closed(0, 1),
               {"", "Of the crossing beams, this many must return from behind.",
                "Smoke thins the sensitivity mode's returns too (~2 in 3 over 10 m of density 0.8/m), a cover lets none "
                "through."}),
          Integer("max_pending", &P::max_pending, "", Closed(1, 1024),
                  {"", "Dark gaps waiting for a look (fixed storage).", ""}),
          Integer("max_verified", &P::max_verified, "", Closed(1, 1024),
                  {"", "Gaps verified open that are remembered (fixed storage).", ""}),
          Real("d_at_line", &P::d_at_line, "m", Closed(0, 5),
               {"", "A return this close to an opening's line (either side) is a surface in the opening.",
                "A cover sits in the wall's middle plane, up to ~0.25 m behind the face; the rest is the "
                "localisation's drift between the estimate and the look. A room returns metres behind the line."}),
          Real("min_closed_fraction", &P::min_closed_fraction, "", Closed(0, 1),
               {"", "Of the beams crossing an opening, this many must return at its line to close it.",
                "Positive evidence only: a beam without return (a sunlit room, beyond reach) never closes an opening; "
                "the returns must also spread over half its width (not a jamb or a frame). A closed opening is one the "
                "command check refuses lines through."}),
          Real("closed_plane_margin", &P::closed_plane_margin, "m", Closed(0, 5),
               {"", "A return at an opening's line counts as a surface only where the tilted scan plane crosses it this far "
                    "from the sill and the lintel (the tilt taken either way).",
                "A tilted UAV's scan through an open window grazes the sill or the lintel inside the wall's thickness, "
                "at the line, across the whole width (7° of roll made the window flown in by look closed from 6 m)."}),
          Integer("max_closed", &P::max_closed, "", Closed(1, 1024),
                  {"", "Openings found closed that are remembered (fixed storage; the oldest goes first).", ""}),
      },
      {}};
  return d;
}

template <>
const ParamStruct<DepthDetectorParams>& Description<DepthDetectorParams>() {
  using P = DepthDetectorParams;
  static const ParamStruct<P> d{
      "DepthDetectorParams",
      {
          Integer("working_width", &P::working_width, "px", Closed(8, 4096),
                  {"", "Images are block-downsampled by `width / working_width`.",
                   "1280 → ×8, as in the thesis. Each block keeps its nearest valid return, so a hole can shrink but "
                   "never grow."}),
          Real("min_depth", &P::min_depth, "m", Closed(0, 100),
               {"", "Nearest valid reading; nearer ones are \"no data\".", "RealSense D435 range."}),
          Real("max_depth", &P::max_depth, "m", OpenClosed(0, 100),
               {"", "Farthest valid reading; farther ones are \"no data\".", "RealSense D435 range."}),
          Real("continuity_abs", &P::continuity_abs, "m", Closed(0, 5),
               {"", "Neighbouring pixels closer than `continuity_abs + continuity_rel·depth` belong to one surface.", ""}),
          Real("continuity_rel", &P::continuity_rel, "", Closed(0, 1),
               {"", "The relative part of the continuity threshold.", "Follows the stereo error growth (~z²)."}),
          Integer("min_surface_pixels", &P::min_surface_pixels, "px", Closed(1, 1000000),
                  {"", "Surfaces smaller than this cannot frame a window.", ""}),
          Real("coplanar_tol", &P::coplanar_tol, "m", Closed(0, 5),
               {"", "Planar surface pieces whose planes agree within this (and 0.1 rad) are one wall.",
                "Close to a window the jambs may be the only wall in view."}),
          Integer("min_hole_pixels", &P::min_hole_pixels, "px", Closed(1, 1000000),
                  {"", "Smallest enclosed region examined (working resolution).", ""}),
          Integer("frame_ring", &P::frame_ring, "px", Closed(1, 100),
                  {"", "Width of the band of wall around a hole fitted by the wall plane.", ""}),
          Real("max_plane_rms", &P::max_plane_rms, "m", OpenClosed(0, 5),
               {"", "The frame must be planar to `max_plane_rms + max_plane_rms_quadratic·z²` RMS at depth z (after one "
                    "outlier rejection).",
                "Stereo noise grows as z² (D435: ≈ 7 cm at 6 m), so a fixed threshold refuses every window beyond ~5 m."}),
          Real("max_plane_rms_quadratic", &P::max_plane_rms_quadratic, "1/m", Closed(0, 1),
               {"", "The quadratic part of the planarity threshold.", ""}),
          Real("behind_margin", &P::behind_margin, "m", Closed(0, 10),
               {"", "Hole pixels must lie at least this far behind the wall plane (no data counts as behind).",
                "A hole, not a protrusion."}),
          Real("min_behind_fraction", &P::min_behind_fraction, "", Closed(0, 1),
               {"", "Fraction of hole pixels that must be behind.", ""}),
          Real("min_fill", &P::min_fill, "", Closed(0, 1),
               {"", "Fraction of the rectangle fitted in the wall plane that the hole must cover.", ""}),
          Real("min_size", &P::min_size, "m", Closed(0, 20), {"", "Smallest seen width and height.", ""}),
          Integer("max_invalid_edges", &P::max_invalid_edges, "", Closed(0, 4),
                  {"", "Largest number of the four edges that may be cut by the image border.",
                   "A region cut by three image borders is sky above a roof, not a window."}),
          Sizes("apriori_sizes", &P::apriori_sizes, "m", OpenClosed(0, 50),
                {"thesis 3.1", "Optional a-priori (width, height) filter: detections must fit one of them; empty = none.",
                 "A dimension whose edges are not both seen must only not exceed the a-priori size."}),
          Real("apriori_tol", &P::apriori_tol, "m", Closed(0, 10),
               {"", "Tolerance of the a-priori size filter.", ""}),
          Integer("max_detections", &P::max_detections, "", Closed(1, 1024), {"", "Detections per frame.", ""}),
      },
      {{"min_depth < max_depth", [](const P& p) { return p.min_depth < p.max_depth; }}}};
  return d;
}

template <>
const ParamStruct<WindowEstimatorParams>& Description<WindowEstimatorParams>() {
  using P = WindowEstimatorParams;
  static const ParamStruct<P> d{
      "WindowEstimatorParams",
      {
          Real("rate_hz", &P::rate_hz, "Hz", Closed(1, 1000),
               {"", "How often the estimator steps; `q` and the step counts are per step.",
                "Faster than both sensors (13 and 15 Hz), so a step rarely holds two scans."}),
          Reals("q", &P::q, "m², rad²", OpenClosed(0, 100),
                {"eq. 3.27", "Process noise per step of [cx, cy, cz, φ, w, h] (m², rad² for φ).",
                 "Windows are static; the noise allows for localisation drift (σ grows 1.4 cm/s at 20 Hz)."}),
          Reals("r_depth", &P::r_depth, "m², rad²", OpenClosed(0, 100),
                {"eq. 3.35", "Measurement noise of depth detections of [cx, cy, cz, φ, w, h] (m², rad² for φ).",
                 "σ ≈ 0.22 m / 13°: depth detections are noisy and biased by partial views (thesis 6.1.1)."}),
          Reals("r_lidar", &P::r_lidar, "m², rad²", OpenClosed(0, 100),
                {"eq. 3.42", "Measurement noise of LiDAR detections of [cx, cy, φ, w] (m², rad² for φ).",
                 "σ = 5 cm / 3°: LiDAR edges are precise but quantised by the beam spacing."}),
          Boolean("lidar_quantisation", &P::lidar_quantisation,
                  {"", "Add each LiDAR detection's edge quantisation variance to `r_lidar`.",
                   "The beam spacing on the wall, s²/12 per edge, propagated through eq. 3.37–3.40, so far and grazing "
                   "views count for less. The thesis uses a constant R."}),
          Reals("p0", &P::p0, "m², rad²", OpenClosed(0, 1e6),
                {"", "Initial covariance of [cx, cy, cz, φ, w, h] (m², rad² for φ).", "The thesis uses the identity."}),
          Real("w_min", &P::w_min, "m", Closed(0, 20), {"eq. 3.28", "Narrowest plausible depth detection, when both vertical edges are seen.", ""}),
          Real("w_max", &P::w_max, "m", OpenClosed(0, 50), {"eq. 3.28", "Widest plausible depth detection.", ""}),
          Real("h_min", &P::h_min, "m", Closed(0, 20), {"eq. 3.29", "Lowest plausible depth detection, when both horizontal edges are seen.", ""}),
          Real("h_max", &P::h_max, "m", OpenClosed(0, 50), {"eq. 3.29", "Highest plausible depth detection.", ""}),
          Real("v_max", &P::v_max, "", Closed(0, 1),
               {"eq. 3.30", "Largest `|v_z|` of a detection's unit normal.", "17° tilt."}),
          Real("d_depth_thr", &P::d_depth_thr, "m", OpenClosed(0, 20),
               {"3.3.2", "A depth detection is linked to the estimate whose centre is nearer than this (3D).",
                "Half the smallest window spacing we expect."}),
          Real("d_lidar_thr", &P::d_lidar_thr, "m", OpenClosed(0, 20),
               {"3.3.2", "A LiDAR detection is linked by 2D centre distance below this (a-priori modes).", ""}),
          Real("z_lidar_thr", &P::z_lidar_thr, "m", OpenClosed(0, 20),
               {"3.3.2", "… and by an altitude difference between estimate and detection below this.", ""}),
          Real("apriori_size_tol", &P::apriori_size_tol, "m", Closed(0, 10),
               {"", "A partial depth detection matches an a-priori window when its seen sizes fit within this.", ""}),
          Real("apriori_altitude_tol", &P::apriori_altitude_tol, "m", Closed(0, 10),
               {"", "… and its seen edges lie at the a-priori window's edges within this.", ""}),
          Integer("k_safe", &P::k_safe, "steps", Closed(1, 100000),
                  {"3.3.2", "After this many filter steps an estimate is judged: safe or discarded.", "1 s at 20 Hz."}),
          Real("sigma2_max_safe", &P::sigma2_max_safe, "m²", OpenClosed(0, 100),
               {"3.3.2", "Largest var(cx), var(cy) to be marked safe.", "≥ 3 LiDAR detections."}),
          Integer("n_lost_max", &P::n_lost_max, "steps", Closed(1, 1000000),
                  {"3.3.2", "Discard an estimate after this many steps without a detection.",
                   "10 s: long enough to turn round inside a room and still leave by the window."}),
          Real("sigma2_max_best", &P::sigma2_max_best, "m²", OpenClosed(0, 100),
               {"3.3.2", "Largest var(cx), var(cy) for the best estimate.", ""}),
          Integer("n_min", &P::n_min, "", Closed(0, 100000), {"3.3.2", "Detections an estimate needs to be the best.", ""}),
          Real("min_safe_width", &P::min_safe_width, "m", Closed(0, 50),
               {"", "Narrower estimates are never marked safe, nor chosen as the best.",
                "A SAFE window is one the UAV can fly through: twice `bumper.radius` (1.2 m: the 0.8 m body and "
                "its margin) and 0.05 m either side for tracking — in a 1.23 m window the bumper held the UAV in "
                "the opening until the budget (generated l_shape 67). The sashes of a divided window (1 m each) "
                "are not."}),
          Real("min_safe_height", &P::min_safe_height, "m", Closed(0, 50),
               {"", "Lower estimates are never marked safe, nor chosen as the best.",
                "A LiDAR pair knows no altitude: an estimate from pairs is each a-priori window of its filtered width "
                "(`apriori_width_tol`) whose opening one of its scan planes crossed; when several, it keeps the part "
                "of their openings common to all (a corner window's first pair, measured wide, matched a window "
                "0.65 m higher than the real one, and the UAV flew into the lintel). That part must pass the "
                "0.45 m body with 0.15 m above and below."}),
          Real("apriori_width_tol", &P::apriori_width_tol, "m", Closed(0, 5),
               {"", "An estimate from LiDAR pairs may be each a-priori window whose width is within this, plus twice "
                    "the filtered width's standard deviation, of its filtered width (and whose opening one of its scan "
                    "planes crossed).",
                "The filtered width is within a few centimetres of the truth (a corner's wide first pair included); "
                "windows whose widths differ by less cannot be told apart by the LiDAR. After a few pairs the width "
                "is known to +-0.07 m only: two pairs (2.16, 1.99 m) made a 2.16 m window the 2.01 m one, 0.76 m "
                "lower, and safe there (generated interior 8)."}),
          Real("narrowed_margin", &P::narrowed_margin, "m", Closed(0, 5),
               {"", "A safe estimate that narrows more than this below `min_safe_width` or `min_safe_height` is no "
                    "longer safe (kept, and safe again once passable).",
                "The depth camera, looking into a smoke-filled room, shrank the university's 1 m window to its top "
                "0.39 m; flown at that centre, the UAV hit the lintel. The margin is the edges' noise: a 1.31 m "
                "window measured 1.29 m in its opening."}),
          Real("probe_altitude_tol", &P::probe_altitude_tol, "m", Closed(0, 5),
               {"", "Three pairs whose tilted scan plane lay, at the window, further than this outside an a-priori "
                    "window's opening rule that window out of an estimate's candidates.",
                "The altitude's error (~0.1 m) and the plane's height at the window with a margin: a plane between "
                "one window's lintel and another's that still saw the opening tells them apart (the probe, "
                "`probe_lo`/`probe_hi` in ctx.windows)."}),
          Integer("min_lidar_detections", &P::min_lidar_detections, "", Closed(1, 100000),
                  {"3.3.2", "In realsense+lidar, LiDAR detections (Alg. 3) an estimate needs by `k_safe` to be marked safe.",
                   "The thesis asks for one; a stray pair linked once by Alg. 3 to an estimate the depth camera started "
                   "(inside the MBZIRC building, 1.1 m from a covered window) made it SAFE. A window in view gives ~13 "
                   "in the second of `k_safe`. The a-priori modes' pairs match a known width: one is enough there (the desert "
                   "hut's entrance is seen by Alg. 4 only from within ~3.3 m). In every mode one LiDAR detection must "
                   "come from outside: from inside an interior doorway looks like a window (kept, judged once seen "
                   "from outside)."}),
          Integer("max_estimates", &P::max_estimates, "", Closed(1, 1024),
                  {"", "Live estimates; further ones are refused and counted.", ""}),
          Integer("max_queued", &P::max_queued, "", Closed(1, 4096),
                  {"", "Detections of each kind queued between steps; more are dropped and counted.", ""}),
      },
      {{"w_min <= w_max", [](const P& p) { return p.w_min <= p.w_max; }},
       {"h_min <= h_max", [](const P& p) { return p.h_min <= p.h_max; }}}};
  return d;
}

template <>
const ParamStruct<AltitudeFilterParams>& Description<AltitudeFilterParams>() {
  using P = AltitudeFilterParams;
  static const ParamStruct<P> d{
      "AltitudeFilterParams",
      {
          Integer("k_edge", &P::k_edge, "samples", Closed(1, 101), {"eq. 4.29", "Edge median filter window.", "0.1 s."}),
          Real("delta_edge", &P::delta_edge, "m", OpenClosed(0, 10),
               {"eq. 4.29", "A reading further than this from the edge median is an edge.",
                "Climbing at 2 m/s moves 4 cm per tick, far below."}),
          Real("delta_step", &P::delta_step, "m", OpenClosed(0, 10),
               {"Alg. 5 line 2 (ours)",
                "A change from the previous reading larger than this is an edge too, whatever the edge median says.",
                "5 m/s at 50 Hz: no climb the tracker flies, far above the noise."}),
          Integer("k_stable", &P::k_stable, "samples", Closed(1, 101), {"eq. 4.29", "Stable median filter window.", "0.3 s."}),
          Real("delta_stable", &P::delta_stable, "m", OpenClosed(0, 10),
               {"eq. 4.29", "Readings this close to the stable median are stable.", "Garmin ±2.5 cm."}),
          Real("d_off_max", &P::d_off_max, "m", OpenClosed(0, 10),
               {"Alg. 5 line 6", "Disagreement between the stable and edge offsets that re-anchors the offset.", ""}),
          Integer("k_upper", &P::k_upper, "samples", Closed(1, 101), {"", "Upper rangefinder median window.", ""}),
          Real("delta_upper", &P::delta_upper, "m", OpenClosed(0, 10),
               {"", "Upper readings this close to their median are stable.", ""}),
          Real("room_height", &P::room_height, "m", Closed(0, 100),
               {"", "Expected floor-to-ceiling height; when > 0 the outside→inside switch also needs `lower + upper ≈ "
                    "room_height`.",
                "0 = unknown."}),
          Real("room_height_tol", &P::room_height_tol, "m", Closed(0, 10), {"", "… within this.", ""}),
          Real("range_min", &P::range_min, "m", Closed(0, 100),
               {"", "Shortest valid rangefinder reading; others are no reading.", "Garmin LIDAR-Lite v3."}),
          Real("range_max", &P::range_max, "m", OpenClosed(0, 1000),
               {"", "Longest valid rangefinder reading; others are no reading.", "Garmin LIDAR-Lite v3."}),
          Real("max_tilt", &P::max_tilt, "rad", OpenClosed(0, kPi / 2),
               {"", "Readings at larger roll or pitch are not used.", "Tilt compensation `r·cos φ·cos θ` degrades."}),
          Real("exit_offset_decay", &P::exit_offset_decay, "m/reading", Closed(0, 1),
               {"4.3.3, 5.3",
                "After flying out, the offset carried over from inside goes back to zero this fast while the lower "
                "readings are stable; an edge (an obstacle below) ends it. 0 keeps the offset.",
                "0.1 m/s at 50 Hz. Continuity at the passage (4.3.3), then the height above the ground outside, as "
                "in the thesis' flight (5.3): a building visit had left the height 0.27 m off, and a landing went into "
                "the ground."}),
      },
      {{"range_min < range_max", [](const P& p) { return p.range_min < p.range_max; }}}};
  return d;
}

template <>
const ParamStruct<LineTrajectoryParams>& Description<LineTrajectoryParams>() {
  using P = LineTrajectoryParams;
  static const ParamStruct<P> d{
      "LineTrajectoryParams",
      {
          Real("v_des", &P::v_des, "m/s", OpenClosed(0, 20), {"eq. 4.1", "Speed of a line trajectory.", ""}),
          Real("dt", &P::dt, "s", Closed(0.01, 10), {"2.2.1", "Sampling step of the MPC tracker.", ""}),
          Integer("max_points", &P::max_points, "", Closed(1, TrajectoryReference::kMaxPoints),
                  {"", "Longer lines are cut (they are replanned every tick).", ""}),
          OptionalReal("constant_altitude", &P::constant_altitude, "m", AnyFinite(),
                       {"eq. 4.16", "Hold this altitude at every point; none = interpolate to the goal's.", ""}),
      },
      {}};
  return d;
}

template <>
const ParamStruct<FlythroughParams>& Description<FlythroughParams>() {
  using P = FlythroughParams;
  static const ParamStruct<P> d{
      "FlythroughParams",
      {
          Real("d_front", &P::d_front, "m", OpenClosed(0, 50),
               {"eq. 4.9", "Approach / hover point in front of the window centre.",
                "The depth camera still sees a 2 × 2 m window whole (87° × 58° FOV)."}),
          Real("d_beh", &P::d_beh, "m", OpenClosed(0, 50),
               {"eq. 4.13", "Flythrough goal behind the window.", "The UAV body (0.8 m) is well clear of the wall."}),
          Real("v_appr", &P::v_appr, "m/s", OpenClosed(0, 20), {"", "Approach speed.", ""}),
          Real("v_hover", &P::v_hover, "m/s", OpenClosed(0, 20), {"", "Settling speed at the hover point.", ""}),
          Real("v_through", &P::v_through, "m/s", OpenClosed(0, 20),
               {"", "Speed through the window.", "Thesis flights: 0.5 m/s."}),
          Real("dt", &P::dt, "s", Closed(0.01, 10), {"", "Trajectory sampling.", ""}),
      },
      {}};
  return d;
}

template <>
const ParamStruct<WallFollowParams>& Description<WallFollowParams>() {
  using P = WallFollowParams;
  static const ParamStruct<P> d{
      "WallFollowParams",
      {
          Boolean("counter_clockwise", &P::counter_clockwise,
                  {"5.2", "Counter-clockwise keeps the wall on the UAV's right; clockwise on its left.", ""}),
          Real("d_des", &P::d_des, "m", OpenClosed(0, 20), {"4.2", "Desired wall distance.", "Thesis: 1.5–2 m."}),
          Real("phi_des", &P::phi_des, "rad", Closed(-kPi, kPi),
               {"4.2", "Yaw relative to the motion.", "90° faces the room (thesis 6.2)."}),
          Real("d_off", &P::d_off, "m", Closed(0, 20), {"eq. 4.28", "Oncoming-wall offset.", "Thesis: 0.5–1 m."}),
          Real("v_des", &P::v_des, "m/s", OpenClosed(0, 20), {"5.2", "Following speed.", ""}),
          Real("dt", &P::dt, "s", Closed(0.01, 10), {"", "Trajectory sampling.", ""}),
          Real("alpha_1_back", &P::alpha_1_back, "rad", Closed(0, kPi),
               {"Fig. 4.2a", "The P1 sector starts this far behind the wall-side perpendicular …", ""}),
          Real("alpha_1", &P::alpha_1, "rad", OpenClosed(0, 2 * kPi),
               {"Fig. 4.2a", "… and spans this far towards the motion.", ""}),
          Real("alpha_off", &P::alpha_off, "rad", Closed(0, kPi), {"eq. 4.21", "Offset of the P2 sector from P1.", ""}),
          Real("alpha_2", &P::alpha_2, "rad", OpenClosed(0, 2 * kPi), {"eq. 4.22", "Size of the P2 sector.", ""}),
          Real("alpha_2_max", &P::alpha_2_max, "rad", OpenClosed(0, 2 * kPi),
               {"", "The P2 search goes on up to this far when nothing nearer than `d_p2_max` is in the first `alpha_2`.",
                "An opening nearer than its own width (a 1.85 m window 1 m away) fills all of it."}),
          Real("d_p2_max", &P::d_p2_max, "m", OpenClosed(0, 100),
               {"", "P2 is the first return nearer than this; farther returns are holes (windows, doors), stepped over.", ""}),
          Real("lookahead", &P::lookahead, "m", OpenClosed(0, 20),
               {"eq. 4.25", "Length of the wall vector.",
                "The thesis uses `P2 − P1` as it is, whose length depends on the beams found. A fixed length makes the "
                "distance correction a proportional term with gain 1/lookahead."}),
          Real("w_seg", &P::w_seg, "m", OpenClosed(0, 20), {"eq. 4.27", "Half-length of the wall segment inspected ahead.", ""}),
          Real("beta_default", &P::beta_default, "rad", Closed(0, kPi), {"eq. 4.27", "The angle without a previous `d_min`.", ""}),
          Real("goal_jump_max", &P::goal_jump_max, "m", Closed(0, 100),
               {"", "Wall approach hysteresis: a new goal farther than this from the last …", ""}),
          Real("goal_yaw_jump_max", &P::goal_yaw_jump_max, "rad", Closed(0, kPi), {"", "… or turned more than this is ignored …", ""}),
          Integer("goal_hold_max", &P::goal_hold_max, "updates", Closed(0, 100000),
                  {"", "… but only this many times in a row (then the wall really changed).", ""}),
          Real("reach_distance", &P::reach_distance, "m", OpenClosed(0, 20), {"", "Wall approach done within this (2D) …", ""}),
          Real("reach_yaw", &P::reach_yaw, "rad", OpenClosed(0, kPi), {"", "… and this yaw error.", ""}),
          Real("done_radius", &P::done_radius, "m", OpenClosed(0, 100),
               {"4.2.2", "Wall following is done back within this of the start after a full turn.", ""}),
          Real("round_tolerance", &P::round_tolerance, "rad", Closed(0, kPi),
               {"4.2.2", "The full turn of the round-completion check may fall short of 2π by this much.",
                "A follow starts turned off the wall's steady heading (up to ~35° after the approach): a strict "
                "2π − 10° was met only a lap later (47 % of MBZIRC runs flew the room twice). Three walls of a room "
                "are 270°, far below."}),
          Boolean("round_corners", &P::round_corners,
                  {"ours", "Where the wall ends (no P2 beyond P1: an outer corner, a pillar), round P1 at `d_des` "
                           "(eq. 4.24–4.26 with the tangent of the circle round P1) instead of stopping.",
                   "For following a building from outside (the facade search); off inside, where a return without a "
                   "wall beyond it is as likely a doorway's edge."}),
      },
      {}};
  return d;
}

template <>
const ParamStruct<OpeningCheckParams>& Description<OpeningCheckParams>() {
  using P = OpeningCheckParams;
  static const ParamStruct<P> d{
      "OpeningCheckParams",
      {
          Real("min_width", &P::min_width, "m", Closed(0, 50),
               {"", "Free parts of an opening narrower than this are not reported as windows.",
                "The 0.8 m body and twice the bumper's 0.2 m margin: a divided window's 1 m sashes either side of a "
                "mullion are each too narrow."}),
          Real("depth_front", &P::depth_front, "m", Closed(0, 10),
               {"", "Returns between the jambs up to this far in front of the window line block the opening.",
                "Frames, sills, a mullion standing proud of the wall."}),
          Real("depth_behind", &P::depth_behind, "m", Closed(0, 20),
               {"", "… and up to this far behind it.",
                "The UAV's length into the room: bars, a mullion in the wall's middle, an obstacle close behind."}),
          Real("black_margin", &P::black_margin, "m", Closed(0, 10),
               {"", "A beam without a return that meets the window line farther than `black_range` minus this is no "
                    "look at empty space to a scan that sees black only to `black_range`; each part of an opening needs "
                    "`f_min_finite` of its beams seen open.",
                "A cover sits behind the window line (the wall's middle plane): from inside the MBZIRC rooms the far "
                "wall's inner face is 9.9 m away, its covers 10.05 m — just out of the sensitivity mode's reach."}),
          Real("threshold_zone", &P::threshold_zone, "m", Closed(0, 10),
               {"", "Outside, a scan taken this close to a window's line (a detection's, or an estimate's between its "
                    "edges) is taken in that window's threshold: its detections of that window do not count as seen "
                    "from outside, what it sees off that window's line is dropped, and a pair there only corrects an "
                    "estimate of its width (within twice `w_tol`) — it starts none.",
                "Flying through a window the mission's `inside` flips at its middle plane; from within the wall the "
                "scans see the room (an interior doorway 3 m in became a SAFE estimate \"seen from outside\"), and "
                "just out of it they see the room's furniture at the window's line. The UAV's length."}),
      },
      {}};
  return d;
}

template <>
const ParamStruct<BumperParams>& Description<BumperParams>() {
  using P = BumperParams;
  static const ParamStruct<P> d{
      "BumperParams",
      {
          Real("radius", &P::radius, "m", Closed(0, 10),
               {"", "From the UAV's centre to a return.",
                "The 0.8 m frame's half-diagonal (0.57 m — the UAV may be turned any way) plus a little tracking error. "
                "With 0.45 m (the half-width) a UAV turning while it flew at a wall came to 4 mm of it; with 0.6 m, "
                "0.14 m (`tests/missions/fly_into_wall.lua`). Windows must be wider than 1.2 m to be flown through with "
                "it on."}),
          Real("vertical_band", &P::vertical_band, "m", Closed(0, 100),
               {"", "Only points within this of the scan's height are checked.",
                "A planar scan says nothing about what is above or below it (a window above the wall it sees)."}),
          Integer("scans_kept", &P::scans_kept, "scans", Closed(1, 100),
                  {"", "The returns of this many latest scans are checked.",
                   "A thin obstacle (a mullion, one or two beams) is missed by some scans; a UAV stopped by one scan "
                   "must not fly on at the next that misses it. 3 scans: a quarter of a second at 13 Hz."}),
          Integer("max_age_scans", &P::max_age_scans, "scans", Closed(1, 10000),
                  {"", "A scan's returns are checked until this many scans (of either LiDAR mode) came after it.",
                   "The bumper keeps the latest `scans_kept` of each mode: the stability mode cannot see black covers, "
                   "the sensitivity mode outside is blinded by sunlit surfaces, so each mode's latest scans stand for "
                   "what the other cannot see after a switch. 40 scans: 3 s at 13 Hz; older, and the pose they were "
                   "put in the world with has drifted."}),
      },
      {}};
  return d;
}

template <>
const ParamStruct<OccupancyGridParams>& Description<OccupancyGridParams>() {
  using P = OccupancyGridParams;
  static const ParamStruct<P> d{
      "OccupancyGridParams",
      {
          Real("resolution", &P::resolution, "m", Closed(0.02, 1), {"ours", "Cell side of the exploration map.", ""}),
          Real("size", &P::size, "m", Closed(1, 200),
               {"ours", "Side of the square mapped, centred where the map is reset (the entry).",
                "Allocated once: (size / resolution)² cells. 60 m holds a 26 m building entered at one end."}),
          Real("l_occ", &P::l_occ, "", Closed(0, 10), {"ours", "Log-odds added to a beam's end cell (a return).", ""}),
          Real("l_free", &P::l_free, "", Closed(-10, 0), {"ours", "Log-odds added to each cell a beam crosses.", ""}),
          Real("l_min", &P::l_min, "", Closed(-50, 0), {"ours", "Lower clamp of a cell's log-odds …", ""}),
          Real("l_max", &P::l_max, "", Closed(0, 50),
               {"ours", "… and upper clamp.", "Clamped so that a cell seen wrongly a few times is re-learnt quickly."}),
          Real("occupied_above", &P::occupied_above, "", Closed(-50, 50), {"ours", "A cell is occupied above this log-odds …", ""}),
          Real("free_below", &P::free_below, "", Closed(-50, 50), {"ours", "… free below this, unknown between.", ""}),
          Real("max_range", &P::max_range, "m", OpenClosed(0, 100),
               {"ours", "Beams are traced this far at most; a farther return only clears this much.",
                "Far returns at grazing angles, or off the floor when the UAV tilts, are the least trustworthy."}),
          Real("bridge_angle", &P::bridge_angle, "rad", Closed(0, 3.2),
               {"ours", "A beam without return is traced up to the line joining the returns within this angle either side.",
                "No return is mostly an open window onto the outside: the room in front of it is free, the outside "
                "must not be mapped (the exploration would fly out)."}),
          Real("max_drop", &P::max_drop, "m", OpenClosed(0, 100),
               {"ours", "A beam of a tilted scan is trusted, as free only, until it is this far above or below the UAV.",
                "The scan plane tilts with the UAV: braking at 0.1 rad puts the floor 1.5 m below in a 15 m beam; "
                "before this, floor returns seen through the entry window mapped the outside free and the "
                "exploration flew back out."}),
      },
      {{"free_below <= occupied_above", [](const P& p) { return p.free_below <= p.occupied_above; }},
       {"l_min <= l_max", [](const P& p) { return p.l_min <= p.l_max; }}}};
  return d;
}

template <>
const ParamStruct<FrontierParams>& Description<FrontierParams>() {
  using P = FrontierParams;
  static const ParamStruct<P> d{
      "FrontierParams",
      {
          Real("clearance", &P::clearance, "m", Closed(0, 5),
               {"ours", "Least distance from an occupied cell to a planned path.",
                "The bumper's radius (0.6 m from the UAV's centre: its half-diagonal and tracking error) plus 0.15 m, "
                "so that the bumper never cuts a planned path. Doorways narrower than twice this (1.5 m) are not "
                "flown through."}),
          Real("preferred_clearance", &P::preferred_clearance, "m", Closed(0, 10),
               {"ours", "Paths nearer to a wall than this cost more …", "So paths keep to the middle of doorways."}),
          Real("clearance_cost", &P::clearance_cost, "", Closed(0, 100),
               {"ours", "… up to (1 + this) times their length at `clearance`.", ""}),
          Integer("min_cluster_cells", &P::min_cluster_cells, "cells", Closed(1, 100000),
                  {"ours", "Frontier clusters with fewer cells are noise (a beam slipping between two others).", ""}),
          Real("view_radius", &P::view_radius, "m", OpenClosed(0, 20),
               {"ours", "A frontier is visited from a traversable cell this near it.", ""}),
          Real("reach_radius", &P::reach_radius, "m", OpenClosed(0, 5), {"ours", "A goal is reached this near it.", ""}),
          Real("give_up_radius", &P::give_up_radius, "m", Closed(0, 20),
               {"ours", "Frontiers this near a goal reached are given up (at least `view_radius`: they were in view from it).",
                "Still a frontier once the UAV is there: it cannot be seen from the inside (an opening onto the "
                "outside, a gap under furniture); without this the exploration loops on it."}),
          Real("budget_m", &P::budget_m, "m", OpenClosed(0, 100000),
               {"ours", "Flight distance after which the exploration ends (“budget spent”, said so).", ""}),
          Real("waypoint_spacing", &P::waypoint_spacing, "m", OpenClosed(0, 100),
               {"ours", "Longest straight leg of a returned path.", ""}),
      },
      {{"clearance <= preferred_clearance", [](const P& p) { return p.clearance <= p.preferred_clearance; }},
       {"view_radius <= give_up_radius", [](const P& p) { return p.view_radius <= p.give_up_radius; }}}};
  return d;
}

template <>
const ParamStruct<CommandLimits>& Description<CommandLimits>() {
  using P = CommandLimits;
  static const ParamStruct<P> d{
      "CommandLimits",
      {
          Real("v_max", &P::v_max, "m/s", OpenClosed(0, 50),
               {"", "Largest speed between consecutive points of a trajectory, and from the UAV to the first.", ""}),
          Real("max_first_jump", &P::max_first_jump, "m", OpenClosed(0, 100),
               {"", "Largest distance of a trajectory's first point from the UAV.", ""}),
          Reals("fence_min", &P::fence_min, "m", AnyFinite(),
                {"", "Geofence: every point must be at or above these {x, y, z}.",
                 "The world's bounds in the simulator; on a real UAV, from the configuration."}),
          Reals("fence_max", &P::fence_max, "m", AnyFinite(), {"", "Geofence: every point must be at or below these {x, y, z}.", ""}),
          Real("dt_min", &P::dt_min, "s", Closed(0.001, 10),
               {"", "Smallest sampling step of a trajectory: a smaller dt is refused (the tracker divides by it).", ""}),
          Real("dt_max", &P::dt_max, "s", Closed(0.001, 60), {"", "Largest sampling step of a trajectory.", ""}),
          Real("ground_clearance", &P::ground_clearance, "m", Closed(0, 10),
               {"", "Every point at least this far above the ground the altitude filter and the lower rangefinder know.",
                "Refused below it; nothing is checked before the first rangefinder reading."}),
          Real("ceiling_clearance", &P::ceiling_clearance, "m", Closed(0, 10),
               {"", "Inside, every point at least this far below the ceiling the upper rangefinder sees.", ""}),
      },
      {{"fence_min <= fence_max", [](const P& p) { return (p.fence_min.array() <= p.fence_max.array()).all(); }},
       {"dt_min <= dt_max", [](const P& p) { return p.dt_min <= p.dt_max; }}}};
  return d;
}

template <>
const ParamStruct<AprioriWindow>& Description<AprioriWindow>() {
  using P = AprioriWindow;
  static const ParamStruct<P> d{
      "AprioriWindow",
      {
          Real("width", &P::width, "m", OpenClosed(0, 50), {"eq. 3.13", "Window width w_w.", ""}),
          Real("height", &P::height, "m", OpenClosed(0, 50), {"", "Window height w_h.", ""}),
          Real("altitude", &P::altitude, "m", Closed(-1000, 10000), {"eq. 3.12", "Altitude c_z of the window centre.", ""}),
      },
      {}};
  return d;
}

template <>
const ParamStruct<InputCheckParams>& Description<InputCheckParams>() {
  using P = InputCheckParams;
  static const ParamStruct<P> d{
      "InputCheckParams",
      {
          Real("stale_odometry_s", &P::stale_odometry_s, "s", OpenClosed(0, 60),
               {"", "Odometry older than this (or no input at all for this long): failsafe hover, the mission is not asked.",
                "Ten ticks: a pose that old is no longer where the UAV is."}),
          Real("silent_sensor_s", &P::silent_sensor_s, "s", OpenClosed(0, 600),
               {"", "A LiDAR or depth stream silent this long while others talk: a warning and a counted fault.",
                "Over ten scans missed at 13 Hz."}),
      },
      {}};
  return d;
}

namespace {
template <typename P>
DescribedStruct Collect() {
  P defaults{};
  DescribedStruct d;
  d.type_name = Description<P>().type_name;
  for (const ParamRef& r : Bind(Description<P>(), &defaults)) {
    d.fields.push_back(*r.spec);
    d.defaults.push_back(ParamValueLua(r));
  }
  return d;
}
}  // namespace

std::vector<DescribedStruct> AllDescriptions() {
  return {Collect<LidarDetectorParams>(), Collect<DarkGapParams>(),        Collect<OpeningCheckParams>(), Collect<DepthDetectorParams>(),
          Collect<WindowEstimatorParams>(), Collect<AltitudeFilterParams>(), Collect<LineTrajectoryParams>(),
          Collect<FlythroughParams>(),    Collect<WallFollowParams>(),     Collect<BumperParams>(),
          Collect<OccupancyGridParams>(), Collect<FrontierParams>(),
          Collect<CommandLimits>(),       Collect<AprioriWindow>(),        Collect<InputCheckParams>()};
}

}  // namespace uavm
