# pushgrasp-exec: the physics-simulated robot (apps/exec). Every key is optional.
executor:
  drift_tolerance_m: 0.03   # replan when the observed pose is farther than this from the plan's
                            # expected state (pose distance, ARCHITECTURE.md: 3 cm or 30 deg)
  max_replans: 30           # then the task fails
  plan_max_targets: 0       # the RRT's target budget asked of the planner (0: its own max_targets)
  search_retries: 10        # a search that found nothing is tried again with new seeds, this
                            # many times in a row (each counts as a replan)
  max_actions: 80           # a task never takes more actions than this
  max_refusals: 10          # actions refused in a row from one observation (the arm's motions
                            # for every roll infeasible; each named to the planner, which leaves
                            # it out of the next plan) before the task fails; not replans
  plan_timeout_s: 5         # wait this long for each plan request (UDP can drop) ...
  plan_retries: 3           # ... sending it this many times in all
  goal_threshold_m: 0.03    # reached: pose distance to the goal at most this (paper V-C)
  noise_position_m: 0.002   # sensing noise of the observed object centre (std. dev., x and y)
  noise_yaw_deg: 2          # sensing noise of the observed yaw (std. dev.)
