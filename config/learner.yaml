# pushgrasp-learn: simulated push and grasp trials (paper sections III-A2, III-A3, V-A).
# Read by libs/physics (physics::loadLearnerConfig). SI units unless a key says otherwise.
learner:
  engine: bullet                 # default --engine (bullet | ode)

  engines:
    timestep_s: 0.002            # fixed step, both engines: 0.2 mm of pusher travel per step at
                                 # 0.1 m/s, 0.02 rad per step for a box toppling at 10 rad/s
    gravity_m_s2: 9.81
    table_half_extent_m: 0.25    # the table is a 50 x 50 cm box: the 3x3 grid (9 x 9 cm) fits well
    table_thickness_m: 0.03
    bullet:
      margin_m: 0.0005           # 0.5 mm; Bullet's default 4 cm is bigger than the objects
      solver_iterations: 30      # sequential impulse: enough for a box resting on 4 contacts
      erp: 0.2
      split_impulse: true        # penetration recovery that adds no momentum (no creeping)
    ode:
      erp: 0.2                   # fraction of contact error fixed per step
      cfm: 1.0e-5                # nearly rigid (1e-6 let the LCP meet singular redundant contacts)
      surface_layer_m: 0.0002    # allowed overlap: resting contacts stay in touch
      max_correcting_vel_m_s: 0.1  # overlaps are removed without kicking the object
      max_contacts: 4            # per geom pair: a face on a face needs 4; more are redundant rows

  push:
    trials_per_part: 40          # L_P per (canonical orientation, part): 56 rows -> 2240 for SSL
    speed_m_s: 0.1               # slow, quasi-static pushing (3 cm in 0.3 s)
    offset_max_m: 0.005          # contact point = part centre + uniform offset in the facet plane
    tilt_cone_deg: 15            # push direction = -normal tilted uniformly within this cone
    pusher_radius_m: 0.005       # paper: a 0.5 cm sphere ...
    pusher_mass_ratio: 10        # ... 10 times heavier than the object
    pusher_friction: 0.3         # pusher-object Coulomb coefficient
    contact_gap_m: 0.001         # the pusher starts 1 mm off the facet
    settle_max_s: 1.0            # after the push, simulate until at rest or this long
    settle_linear_m_s: 0.002     # at rest: |v| < 2 mm/s ...
    settle_angular_rad_s: 0.05   # ... and |w| < 0.05 rad/s ...
    settle_steps: 10             # ... for 10 consecutive steps (20 ms)
    lean_tolerance_deg: 20       # final pose further from every face-down pose: unsettled, not counted

  grasp:
    trials_per_roll: 10          # L_G per (canonical orientation, part, roll)
    offset_max_m: 0.003          # thumb at part centre + uniform offset (sensing / arm error)
    close_force_n: 4.0           # grip force limit
    lift_height_m: 0.03          # lift 3 cm ...
    lift_speed_m_s: 0.1
    hold_s: 0.3                  # ... and hold 0.3 s
    close_s: 0.15                # time to close the fingers
    tolerance_deg: 15            # success: the object turned less than this ...
    lifted_fraction: 0.7         # ... and rose at least 70 % of the lift
    max_opening_m: 0.10          # wider objects cannot be taken
    pad_thickness_m: 0.01
    thumb_pad_m: 0.015           # thumb pad 1.5 x 1.5 cm
    finger_pad_length_m: 0.02    # opposing finger pad 2 cm along the tip direction ...
    finger_pad_width_m: 0.01     # ... 1 cm across: the gripper roll changes where it presses
    finger_tip_offset_m: 0.01    # the finger presses 1 cm further along the tip than the thumb
    pad_mass_kg: 0.2
    pad_friction: 0.8            # rubber-like pads
    stiffness_n_m: 3000          # pad position servo on the non-closing axes
    damping_n_s_m: 40
    table_clearance_m: 0.001     # pads that would start closer to the table: grasp infeasible

  prior:
    push_alpha: 0.01             # Dirichlet alpha per outcome (648 per row): 6.5 pseudo-trials per row
    grasp_a: 1                   # Beta(1, 1): uniform prior on grasp success
    grasp_b: 1

  # learning from experience (pushgrasp-learn serve / experience, pushgrasp-exec bench-learning):
  # an executed outcome is added to its row as this many trials. The simulated rows hold
  # trials_per_part = 40 push trials and trials_per_roll = 10 grasp trials, each from the box
  # exactly at its orientation's yaw, so most simulated push rows hold one outcome; executed
  # pushes start anywhere in the 30 deg yaw bin and spread over 3-4 outcomes.
  # Chosen by measurement (README, "Learning from experience, measured": the Bullet prior in ODE,
  # 200 tasks, seeds 1 and 2, the distance to the world's model learned with the executor's
  # pushes): weight 10 reaches 94 % / 96 % of the last 50 tasks (control 70 % / 76 %) and cuts
  # the distance by 72 % / 65 %; weight 1 moves a row by a fortieth a push (88 %, -42 %); 5 gives
  # 96 % / 94 % and -63 %; 20 and 30 no more than 10 (90 %, -71 % / -72 %).
  experience:
    push_weight: 10              # one executed outcome counts as ten simulated trials;
    grasp_weight: 10             # pushgrasp-exec bench-learning --push-weight W --grasp-weight W
                                 # measures another value against the control
