# The robot of the reach maps (paper section II-C, III-A1, V-B): iCub (icub-models, robot
# iCubLisboa01), chain root_link -> r_hand_dh_frame (3 torso + 7 right-arm joints), read by
# libs/kinematics (kinematics::loadRobot). SI units unless a key says _deg.
#
# Frames (X_AB = pose of B in A): W the table frame (a table corner, x/y along the edges, z up,
# table top z = 0), B = root_link (iCub: x points backward, y to the robot's right, z up),
# T = r_hand_dh_frame, G = the paper's gripper frame G1 (table III: thumb +X, arm continuation +Y,
# tip -Y).
robot:
  name: iCubLisboa01
  # "icub-models:<robot>": share/iCub/robots/<robot>/model.urdf of the PyPI package icub-models,
  # found under $PUSHGRASP_VENV, $VIRTUAL_ENV, the checkout's .venv (../.venv from this folder),
  # ~/.local, /usr/local or /usr. A plain path works too (relative to this file).
  urdf: icub-models:iCubLisboa01
  base_link: root_link
  tip_link: r_hand_dh_frame
  # true: fold the torso joints below at locked_deg and solve with the 7 arm joints only
  lock_torso: false
  torso:
    - {joint: torso_pitch, locked_deg: 0}
    - {joint: torso_roll, locked_deg: 0}
    - {joint: torso_yaw, locked_deg: 0}

  # X_WB: root_link in the table frame. Rz(180 deg): the robot faces W +x (its x points to W -x)
  # and its right (+y) is W -y. root_link sits 0.10 m behind the near table edge x = 0, 7 cm above
  # the table top, its centre at W y = 0.27: the right shoulder (0.11 m to the right of the
  # centre) is over y = 0.16, so the 30 x 30 cm table lies in front-right of the robot (section
  # V-B). Height: the elbow of the hanging arm (r_elbow_1, 0.023 m above root_link by FK) is 9.3 cm
  # above the table top, so the paper's 18 cm high workspace is centred on the elbow, where the
  # forearm works level (at 4 cm the workspace sat mostly above the elbow: 13 % fewer push entries
  # over all levels, 355 instead of 415 at the lowest level; at 10 cm the elbow would be 12 cm
  # above a table, higher than iCub demo tables).
  base_in_table: {xyz: [-0.10, 0.27, 0.07], rpy_deg: [0, 0, 180]}

  # X_TG: the gripper frame G1 on r_hand_dh_frame T. In T (checked with the URDF's hand collision
  # mesh and FK of the hanging arm): x_T runs along the fingers, z_T is the palm normal pointing
  # out of the palm, -y_T points to the thumb side. The paper pushes along the palm normal (fig. 7),
  # so the tip direction -Y_G = +z_T, the thumb +X_G = -y_T, and Z_G = X_G x Y_G = +x_T (the
  # fingers). R_TG = [x_G y_G z_G] = [-y_T, -z_T, x_T] = Rz(-90) Ry(0) Rx(-90).
  # Origin (the paper's "gripper point chosen to execute the push"): the palmar pads of the distal
  # phalanges, mid-width of the four fingers: x_T = 0.050 (the fingertips end at x_T = 0.064),
  # y_T = 0.0205 (the hand spans y_T -0.012 .. 0.053), z_T = -0.004 (the palmar surface). T itself
  # is not a usable push point at table height: it is the knuckle edge of the palm, 1.2 cm from the
  # thumb-side edge and 4 cm from the little-finger edge, so at the lowest level (z = 1.5 cm) the
  # fingers or the palm would have to go through the table in every posture but thumb-down, and
  # there the wrist and forearm lie on the table. With the fingertip pads, the lowest level is
  # pushed as a person pushes a flat object: fingers pointing down, tips 1.4 cm below the contact
  # (just above the table), wrist and forearm above.
  tool: {xyz: [0.050, 0.0205, -0.004], rpy_deg: [-90, 0, -90]}

  # Only name, urdf, base_link, tip_link, base_in_table and tool are required. The ik, path, reach
  # and collision settings below are the defaults (libs/kinematics, kinematics::makeRobot): a new
  # robot can leave them out. package_paths: folders holding packages for package:// URIs (like
  # ROS_PACKAGE_PATH, also read); srdf: an SRDF whose disable_collisions pairs are honoured.
  ik:
    position_tolerance_m: 1.0e-5
    orientation_tolerance_rad: 1.0e-5
    orientation_weight_m: 0.2      # objective weight of orientation error (m per rad)
    max_iterations: 60             # per attempt of the damped least squares iteration
    restarts: 20                   # random restarts (fk/ik commands; the builder uses reach.restarts)
    nlopt_max_evaluations: 150     # NLopt LD_SLSQP fallback per attempt
    method: dls+nlopt              # dls | nlopt | dls+nlopt

  path:
    step_m: 0.005                  # waypoints every 5 mm along the 3 cm push / lift
    max_joint_step_deg: 10         # smooth: no joint moves more than this between waypoints
    max_iterations: 30             # IK iterations per waypoint (seeded by the previous one)
    nlopt_max_evaluations: 40      # NLopt SLSQP finish of a waypoint whose DLS stalls at a joint limit (0: off)

  reach:
    free_angle_deg: 30             # rotation tolerance about the push axis (section V-B)
    free_axis: [0, -1, 0]          # in G: the tip direction
    first_seeds: 2                 # neighbour seeds (nearest probe cells, previous orientation) per entry
    restarts: 1                    # random IK restarts per (cell, orientation) after those seeds
    path_retries: 12               # other IK solutions (next seeds, then random) when a path fails
    repair_rounds: 6               # a solution whose arm touches the table is repaired in the null space
                                   # of the tool pose (kinematics::repairCollision) before a retry (0: off)
    center_rounds: 3               # a solution whose path fails is moved off its joint limits in that null
                                   # space and tried again (kinematics::centerPosture; 0: off)
    reverse_paths: true            # a failed path is also searched from its far end back to the start
    orientation_pass: true         # per cell, a backward pass re-solves an entry lacking a bit its yaw
                                   # neighbours (+-30 deg) have, from their postures
    pass_restarts: 2               # random restarts of that pass when the entry's IK failed
    probe_restarts: 20             # restarts at the 9 probe cells that provide the neighbour seeds
    lift_height_m: 0.03            # grasp check: lift 3 cm straight up (W z)
    seed: 1                        # base of the per-cell random streams (same seed -> same map; 0 to 2^64 - 1, as --seed)

  # Collision geometry (libs/kinematics/README.md, "Collision"): every <collision> element of the
  # chain's links and of the links fixed below them is read from the URDF (the iCub's simple
  # collision meshes share/iCub/meshes/upmc/collision/icub_simple_collision_*.dae, package://iCub/
  # found above the URDF); each shape is enclosed by fit_pieces capsules (the broad phase) and
  # tested exactly (its convex hull) when they touch. Gripper links (default: the links after the
  # last moving joint, r_hand and r_hand_dh_frame) may press into the table top by
  # contact_tolerance_m, the compliance of the fingertip skin pads (a few mm); the others must keep
  # clearance_m. Non-adjacent links must not touch each other (self_collision; the pairs touching
  # in some but not all of self_samples random postures are checked, as MoveIt's setup assistant
  # chooses them; `pushgrasp-reach robot` lists them).
  collision:
    contact_tolerance_m: 0.003
    clearance_m: 0.0
    # extra capsules for what the URDF lacks: the iCub's r_hand mesh is the palm only (x_T
    # -0.0625 .. 0.0065, y_T -0.012 .. 0.053, z_T -0.028 .. -0.004); the extended fingers, 5.75 cm
    # past the knuckles (tips at x_T = 0.064), 2 cm thick, over the palm's width: two r 1.0 cm
    # capsules (gripper, as their link).
    extra:
      - {link: r_hand_dh_frame, radius_m: 0.010, from: [0.0065, 0.0, -0.014], to: [0.054, 0.0, -0.014]}
      - {link: r_hand_dh_frame, radius_m: 0.010, from: [0.0065, 0.041, -0.014], to: [0.054, 0.041, -0.014]}
