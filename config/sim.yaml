# pushgrasp-sim and the in-process arm world (libs/physics arm_world.hpp, issue 13): the robot
# of robot.yaml as an articulated body in Bullet or ODE (--engine), the table of table.yaml, the object of
# objects.yaml. Every key is optional (the defaults are the values below). SI units unless a key
# says _deg. The engine's timestep, gravity, margin and solver default to learner.yaml's
# `engines` (the world the models are learned in) and can be overridden under `engine`.
sim:
  engine:                        # the arm world's own step (without this section: learner.yaml's)
    timestep_s: 0.00333333333333333  # 1/300 s: 3 steps per ARM_STATE (100 Hz), 10 per camera frame (30 Hz); 0.6 x
                                 # learner.yaml's steps for the same simulated time (pushgrasp-sim bench: hold
                                 # 26x -> 49x with the end stops); the tracking, push and grasp tests hold with the
                                 # frames' 0.1 kg below (4 ms also held them but gives no 100 Hz; at 5 ms an arm push
                                 # moved the box 6.4 mm off the point pusher's, the test allows 4 mm)
    bullet_solver_iterations: 30 # learner.yaml's: 15 let a grasped box turn 0.28 rad in the pads (test)
    bullet_free_solver_iterations: 10  # steps in which no arm link or pad has a contact point and the
                                 # object is at rest (rest_* below): the joint motors' rows, warm-started
                                 # from the step before (pushgrasp-sim bench hold 48x -> 70x; the iCub
                                 # tracking test's mean tool error 0.25 mm -> 0.17 mm; 5 gave 0.32 mm)
  ode:                           # the ODE arm world (--engine ode: bodies joined by hinges and sliders, dWorldStep);
                                 # the keys of learner.yaml's engines.ode, the same values and reasons:
    erp: 0.2                     # fraction of contact and joint error fixed per step
    cfm: 1.0e-5                  # nearly rigid contacts, joints and end stops (1e-6 let the LCP meet singular
                                 # redundant contacts in the learning scene)
    surface_layer_m: 0.0002      # allowed overlap: resting contacts stay in touch instead of chattering
    max_correcting_vel_m_s: 0.1  # overlaps are removed without kicking the object
    max_contacts: 4              # per geom pair: a face on a face (the box on the table, a pad on the box) needs 4
    stop_fudge_factor: 0.1       # not a learner.yaml key (the learning scene has no joints): ODE solves a joint's stop
                                 # and motor in one row, and a joint past its stop driven back gets the motor's whole
                                 # force limit (URDF effort) outside the solve for one step, times this. ODE's default 1
                                 # spun an iCub shoulder joint to 19 rad/s at the end of a carry that ended on its limit
                                 # and threw the grasped box off the table; 0.3: 5.5 rad/s, 0.1 and 0.03: 3.4 rad/s
                                 # (the 3 rad/s drive limit), the task reached; 0: 4.4 rad/s. With 0.1 the exec bench's
                                 # random tasks in ODE reach 82 % (64 % with 1), 4 of 50 off the table (11 with 1)
  state_rate_hz: 100             # ARM_STATE / GRIPPER_STATE per second of simulated time
  arm_friction: 0.5              # arm link - object Coulomb coefficient (multiplied by the object's, both engines)
  table_friction: 1.0            # 1: the object's objects.yaml coefficient rules object-table friction
  rest_linear_m_s: 0.002         # the object is at rest below 2 mm/s ...
  rest_angular_rad_s: 0.05       # ... and 0.05 rad/s (learner.yaml's settle thresholds)
  settle_limit_s: 5.0            # idle at most 5 s after the arm and gripper stopped even if the object still
                                 # moves (pressed against the hand): --rate max stops its clock there, as the
                                 # in-process world does, so both give the same run

  drive:                         # position-controlled joints (Bullet btMultiBodyJointMotor, ODE's joint motors)
    kp: 0.3                      # 30 % of the position error corrected per step (time constant ~10 ms at 1/300 s steps)
    kd: 1.0                      # the commanded velocity is fed forward in full
    max_speed_rad_s: 3.0         # velocity limit: min(URDF, this); the iCub's URDF says 100 rad/s, its motors ~3
    effort_scale: 1.0            # torque limit: URDF effort x this (iCub wrist 0.65 N m, shoulder 84 N m)
    min_link_mass_kg: 0.1        # URDF links without mass (frames: iCub torso_1, torso_2, r_wrist_1) get 0.1 kg ...
    min_link_inertia: 1.0e-3     # ... and 1e-3 kg m^2 (Featherstone needs positive masses; with 10 g and 1e-6 at
                                 # 4 ms steps the iCub tracked up to 6.4 mm off, the tracking test allows 5 mm)
    start_tolerance_rad: 0.05    # a waypoint at time 0 must be this close to the measured posture
    goal_tolerance_rad: 0.01     # done: every joint this close to the last waypoint ...
    settle_timeout_s: 0.5        # ... or this long after the last waypoint's time
    max_points: 10000            # longer trajectories are refused
    max_duration_s: 600

  gripper:                       # two pads on the tool frame G (thumb fixed, finger on a prismatic drive along X_G)
    max_width_m: 0.10            # learner.yaml's max_opening_m
    min_width_m: 0.0
    pad_thickness_m: 0.01        # along X_G (the closing axis)
    pad_length_m: 0.02           # along Y_G (the tip is -Y_G)
    pad_depth_m: 0.015           # along Z_G
    pad_offset_y_m: 0.01         # pad centres at y_G = +1 cm: the pads end flush with the tool origin's
                                 # plane, so a push is made there and not by pads sticking out
                                 # ahead of it; a grasp that wants the part between the pads' centres
                                 # places G 1 cm further along the tip
    pad_mass_kg: 0.02
    pad_friction: 0.8            # learner.yaml's pad_friction (rubber-like)
    max_force_n: 4.0             # learner.yaml's close_force_n: the default grip force
    speed_m_s: 0.1
    width_tolerance_m: 0.001     # OPEN / WIDTH done within 1 mm
    hold_speed_m_s: 0.002        # CLOSE done once the pads move slower than 2 mm/s ...
    hold_s: 0.05                 # ... for 50 ms (they hold the object, or met)
    pads_replace_fingers: true   # the pads are the hand's fingers: the hand's capsules at the pads' level
                                 # (|z_G| <= pad_depth_m / 2: robot.yaml's finger capsules, past the palm) are
                                 # not built, so the object fits between the pads; pushes are made with the
                                 # pads closed, their faces at y_G = 0 centred on the tool origin (the push
                                 # point of the maps)

  camera:                        # OBJECT_STATE, as a camera reports the object
    rate_hz: 30
    noise_position_m: 0.002      # executor.yaml's sensing noise
    noise_yaw_deg: 2
