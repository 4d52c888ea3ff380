# Planner parameters (libs/planning, apps/plan). Defaults of the paper's section V-C.
# Distances in metres; the pose distance is sqrt(|dp|^2 + (w * theta)^2), w given per 30 deg.
# Each key is also a --set name (nested keys dotted: --set mixed.samples=24); `pushgrasp-plan solve
# --help` lists every parameter with its range. A value out of range is refused here and in --set.
planner:
  goal_bias: 0.1                        # p of algorithm 2 (ChooseTarget)
  max_targets: 1000                     # a run fails after this many targets (section V-C)
  goal_threshold_m: 0.03                # Threshold of algorithm 1
  orientation_weight_m_per_30deg: 0.03  # w: 3 cm per 30 deg of geodesic angle
  time_limit_s: 1.0                     # wall-clock budget of a whole planning call, every stage (0 < t <= 60)
  goal_once: false                      # beyond the paper: extend a node towards the goal once
  eps_m: 0.001                          # eps of algorithm 4: the paper's 0.1 read in cm (its distances
                                        # are in cm, threshold = 3 cm); 0.1 m would stop every
                                        # extension towards a target closer than 10 cm
  pushes_per_step: 300                  # N of algorithm 4 (random pushes per step)
  max_iter: 3                           # MaxIter of algorithm 4
  max_fail: 3                           # MaxFail of algorithm 4
  rule: paper                           # selectAction: paper | progress | probability
  unobserved_after: 60                  # progress/probability: after this many targets without
                                        # getting closer to the goal, extensions towards the goal
                                        # may use never-observed outcomes (prior mass) where no
                                        # observed one gets closer (sparse models, iCub map)
  max_edge_risk: 0.05                   # progress/probability: a push whose observed outcomes put more
                                        # than this probability mass off the table top is not taken
  edge_fall_risk: false                 # progress/probability: true: max_edge_risk counts the share of an
                                        # outcome's cell beyond the table's edges (where the box falls),
                                        # false: an outcome whose footprint reaches over an edge
  rescue_max_edge_risk: 1.0             # progress/probability: a dead-end start's rescue never takes a
                                        # push whose edge risk is above this (1: any)
  approach_m: 0.03                      # pusher path checked from this far before the part
  gripper:                              # grippability (algorithm 6)
    finger_length_m: 0.06               # palm to finger tips: how deep a part may lie
    opening_m: 0.07                     # widest thumb-to-finger gap: object thickness limit
  mixed:                                # mixed planner (section IV-A3)
    samples: 12                         # random poses around the start / the goal
    radius_m: 0.06                      # neighbourhood radius
    targets: 300                        # target budget of each neighbourhood RRT
    place_step_m: 0.01                  # grid step of the place search (grasp mode)
  # Obstacles standing on the table (boxes), also taken from a plan request:
  # obstacles:
  #   - {center_m: [0.15, 0.15], half_size_m: [0.02, 0.05], yaw_deg: 0, height_m: 0.1}
  obstacles: []

# The optimal policy (pushgrasp-plan policy; libs/planning policy.hpp): the table as a Markov
# decision process, solved by value iteration, as the planners' yardstick.
policy:
  cell_m: 0.01                          # lattice step of x and y (points at i * cell_m)
  tolerance: 1.0e-7                     # stop when a sweep changes no value by more than this
  max_iterations: 20000                 # ... or after this many sweeps (then not converged)
  unobserved: renormalise               # renormalise: observed outcomes with their observed
                                        # frequencies (the RRT's rules 'ours' score only those);
                                        # loss: posterior means, unobserved prior mass lost
  threads: 0                            # 0: every core (the result does not depend on it)
