# iaco3d planner node parameters: the library's defaults, generated from the Options
# tables (do not edit; regenerate with
#   rosrun iaco3d iaco3d_defaults_yaml > config/iaco3d.yaml
# the test iaco3d_defaults_yaml_test fails when this file and the tables differ).
# map_file is not here: give it to planner.launch (map_file:=...) or as _map_file:=...
# currents_file (a CF NetCDF current field) is not here either: as map_file, or at run
# time through ~load_currents.

# --- node
frame_id: map                # output frame (REP 105 map): local, its origin map_origin in grid_frame
grid_frame: auto             # the map's own coordinates (the planner runs in them); auto = utm for a grid, octomap for a tree; tf: grid_frame -> frame_id
map_origin: []               # frame_id's origin [x, y, z] in grid_frame [m]; [] = the map's lower-left corner, z 0
robot_frame: base_link       # the vehicle's frame: the start from tf
spacing: []                  # lattice spacing [dx, dy, dz] [m]; [] = the map's cells and `levels`
preset: default              # planner options to start from; the planner parameters set override it (paper, default)
levels: 11                   # depth levels of the default lattice (unused when spacing is set) [levels] (2 .. 100000)
cloud_clearance: 0           # margin around each ~cloud_in point, added to half the lattice spacing [m] (0 .. 1000000)
start_source: auto           # start of a ~goal's plan: auto = ~start, else ~odom, else tf (auto, topic, odom, tf)
start_from_odom: false       # same as start_source odom (kept for old configurations) (true/false)
transform_timeout: 0.1       # how long to wait for a tf2 transform into grid_frame [s] (0 .. 10)
publish_raw_path: false      # publish the raw lattice path instead of the refined one (refine.hpp) (true/false)
marker_exaggeration: 1       # vertical exaggeration of the RViz markers (z times it; ~plan stays true) (0.01 .. 1000)
replan_period_s: 0           # replan the current goal from the current start this often (0: never) [s] (0 .. 86400)
replan_on_every_cloud: false # replan on every ~cloud_in, not only when it blocks the rest of the path (true/false)

# --- map (bathymetry feasibility)
clearance: 0                 # minimum height above the seabed [m] (0 .. 100000)
min_depth: 0                 # minimum depth below the sea surface [m] (0 .. 100000)
max_depth_m: 0               # rated depth: never deeper (0: none) [m] (0 .. 100000)
max_altitude_m: 0            # never higher above the seabed than this (0: none) [m] (0 .. 100000)

# --- map (OctoMap trees .bt/.ot; clearance above applies to them too)
unknown: occupied            # unknown space inside the bounds is (occupied, free)

# --- planner (search graph, colony, IACO-only, ACO-only)
algorithm: iaco              # planner (iaco, aco, optimal)
time_limit: .inf             # wall-clock budget of the whole request (inf: none) [s] (0 .. .inf)
window_lateral: 2            # lateral half-width of the move window (L_y,max/2) [nodes] (0 .. 7)
window_vertical: 2           # vertical half-height of the move window (L_z,max/2) [nodes] (0 .. 7)
edge_check: true             # check segments between consecutive nodes against the map (true/false)
safety_lookahead: 1          # planes ahead in the visual domain of S (L_x,max) [planes] (1 .. 64)
safety_lateral: 2            # lateral half-width of the visual domain of S [nodes] (0 .. 64)
safety_vertical: 2           # vertical half-height of the visual domain of S [nodes] (0 .. 64)
w_distance: 1                # weight of D (step length), H ~ D^-w (0 .. 100)
w_safety: 1                  # weight of S (safety grade), H ~ S^w (0 .. 100)
w_goal: 10                   # weight of Q (distance to goal), H ~ Q^-w (0 .. 1000)
threads: 0                   # threads of every parallel stage (0: all cores); results do not depend on it (0 .. 1024)
max_edge_checks: 500000000   # most segment checks of one graph build (feasible nodes x moves), refused before any work (1000 .. 4294967295)
ants: 10                     # number of ants (1 .. 100000)
iterations: 100              # iteration cap (1 .. 100000000)
alpha: 5                     # pheromone exponent alpha (0 .. 100)
rho: 0.5                     # evaporation / global-update rate rho, 0 < rho < 1 (1.0e-09 .. 0.999999999)
tau0: 1                      # initial pheromone tau0 (1.0e-100 .. 1.0e+100)
q0: 0.7                      # probability of taking the best candidate (ACS rule) (0 .. 1)
cost_unit_m: 1000            # length unit of the fitness in K/length and Q/f [m] (1.0e-06 .. 1000000000000)
best_path: iteration_best    # path reinforced by the global update (iteration_best, global_best)
seed: 1                      # random seed (0 .. 18446744073709551615)
local_search: 1              # corridor half-width of the local search on each iteration's best path (0: off, the paper) [nodes] (0 .. 7)
local_search_rounds: 10      # passes of the local search, each around the last one's result, while it shortens (1 .. 100000)
fitness: lattice             # what an ant path's fitness measures: its lattice length (the paper) or the length of its refined path (lattice, refined)
fitness_ants: 3              # fitness refined: the iteration's shortest distinct ant paths refined and compared (1 .. 100000)
stop_at_optimum: true        # stop a colony once its best equals the request's exact optimum (fitness lattice; off: every iteration runs, the paper) (true/false)
deposit: 100                 # Q^k, pheromone deposit of eq. 11 and 15 (0 .. 1.0e+100)
local_factor: 0              # scale of the local update eq. 11 (1: the paper) (0 .. 1000000)
global_deposit: best_ant     # whose field gets the global deposit (best_ant, all_ants)
zeta: 0.2                    # local decay zeta, 0 <= zeta < 1 (0 .. 0.999999999)
k: 100                       # K of eq. 14 (0 .. 1.0e+100)

# --- path refinement and vehicle limits (the refined path is published on ~plan)
shortcut: true               # pull the refined path taut (visibility shortcuts) (true/false)
refine_rounds: 4             # re-anchoring rounds (subdivide + shortcut) (0 .. 100)
refine_subdivisions: 6       # points per segment in a re-anchoring round (2 .. 64)
lift_levels: 10              # vertical alternatives per path point, each way (0 .. 1000)
lift_step_m: 0               # spacing of the vertical alternatives (0: auto) [m] (0 .. 1000000)
relax_sweeps: 4              # corner-sliding sweeps after re-anchoring (0 .. 1000)
refine_tolerance_m: 0.01     # stop re-anchoring when a round gains less [m] (0 .. 1000000000)
smoothing: true              # round horizontal corners with min_turn_radius_m arcs (true/false)
max_pitch_deg: 90            # maximum climb/dive angle (90: none) [deg] (0.1 .. 90)
min_turn_radius_m: 0         # minimum horizontal turning radius (0: none) [m] (0 .. 10000000)
window_from_pitch: true      # derive window_vertical from max_pitch_deg when it is < 90 (true/false)
densify_spacing_m: 0         # longest segment of the refined path (0: corners only) [m] (0 .. 1000000000)
arc_step_deg: 5              # heading change between arc points [deg] (0.1 .. 45)

# --- vehicle and objective (used with an ocean current field: ~currents_file)
speed_mps: 1.5               # speed through the water [m/s] (0.001 .. 100)
speed_min_mps: 0.5           # slowest water speed the energy objective may choose (<= speed_mps) [m/s] (0.001 .. 100)
objective: auto              # what the path minimises (auto: length without currents, time with) (auto, length, time, energy)
hotel_power_w: 20            # hotel power (sensors, computers) [W] (0 .. 10000000)
drag_coefficient: 10         # k of the propulsion power k v^3 [W s^3/m^3] (0 .. 1000000000)
depart_s: 0                  # departure, seconds after the current field's time origin [s] (-1000000000000 .. 1000000000000)
unknown_current: infeasible  # segments meeting a fill value (no information): infeasible, or still water (infeasible, zero)
time_tolerance: 1.0e-07      # relative error allowed in a segment's travel time (1.0e-12 .. 0.01)
max_wait_s: 0                # time-varying currents: longest wait at a node for a segment that cannot be held yet (0: never wait) [s] (0 .. 10000000)
wait_step_s: 60              # step of the wait search (refined by bisection) [s] (0.001 .. 1000000)
energy_labels: 16            # energy objective, time-varying currents: (arrival time, energy) labels kept per lattice node (1 .. 1024)
depart_window_s: 0           # time-varying currents: departure sweep over depart_s .. depart_s + this, planned at the best (0: no sweep) [s] (0 .. 1000000000)
depart_count: 25             # departures the sweep tries, evenly over its window (2 .. 10000)

# --- currents file reading (~currents_file, ~load_currents)
currents_outside: error      # a lattice or time beyond the current field: refused, or still water (error, zero)
currents_target_epsg: 0      # EPSG code of the metric CRS a lon/lat currents file is put into (0: the UTM zone of its centre) (0 .. 999999)
