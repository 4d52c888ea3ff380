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
  # found under $PUSHGRASP_VENV, the build's .venv, or by asking its Python. A plain path works
  # too (relative to this file).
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
  # and its right (+y) is W -y. root_link sits 0.10 m behind the near table edge x = 0, 4 cm above
  # the table top, its centre at W y = 0.27: the right shoulder (0.11 m to the right of the
  # centre) is over y = 0.16, so the 30 x 30 cm table lies in front-right of the robot (section
  # V-B) and its top is slightly below the elbow (elbow of the hanging arm: 0.063 m above it).
  base_in_table: {xyz: [-0.10, 0.27, 0.04], rpy_deg: [0, 0, 180]}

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

  reach:
    free_angle_deg: 30             # rotation tolerance about the push axis (section V-B)
    free_axis: [0, -1, 0]          # in G: the tip direction
    first_seeds: 2                 # neighbour seeds (nearest probe cells, previous orientation) per entry
    restarts: 1                    # random IK restarts per (cell, orientation) after those seeds
    path_retries: 8                # other IK solutions (next seeds, then random) when a path fails
    probe_restarts: 20             # restarts at the 9 probe cells that provide the neighbour seeds
    lift_height_m: 0.03            # grasp check: lift 3 cm straight up (W z)
    seed: 1                        # base of the per-cell random streams (same seed -> same map)

  # Arm-vs-table collision: capsules in their link frames (the URDF has meshes only). Sizes from
  # the bounding boxes of the iCub's simple collision meshes (share/iCub/meshes/upmc/collision/
  # icub_simple_collision_{chest,r_arm,r_forearm,r_hand}.dae placed by the URDF's collision origins):
  #  - r_forearm: y 0 .. -0.14, a 6.6 x 8 cm section near the elbow tapering to 3.8 x 4.5 cm at
  #    the wrist (z -0.043 .. 0.002): two capsules, r 3.3 cm proximal and r 2.4 cm distal.
  #  - the palm (r_hand mesh, in T): x -0.0625 .. 0.0065, y -0.012 .. 0.053, z -0.028 .. -0.004:
  #    two r 1.2 cm capsules along its thumb-side and little-finger-side edges.
  #  - the fingers are not in the iCub meshes: extended fingers, 5.75 cm past the knuckles
  #    (tips at x_T = 0.064), 2 cm thick, over the palm's width: two r 1.0 cm capsules.
  # gripper: true capsules (palm, fingers) may press into the table top by contact_tolerance_m,
  # the compliance of the fingertip skin pads (a few mm; not a capsule radius: a tolerance as
  # large as the radius would let the finger's axis reach the table top); the others must keep
  # clearance_m.
  collision:
    contact_tolerance_m: 0.003
    clearance_m: 0.0
    extra:
      - {link: chest, radius_m: 0.085, from: [-0.02, 0.06, 0], to: [-0.02, 0.15, 0]}
      - {link: r_upper_arm, radius_m: 0.035, from: [-0.02, 0, -0.05], to: [-0.02, 0, 0.075]}
      - {link: r_forearm, radius_m: 0.033, from: [0, -0.01, -0.025], to: [0, -0.085, -0.025]}
      - {link: r_forearm, radius_m: 0.024, from: [0, -0.095, -0.02], to: [0, -0.118, -0.02]}
      - {link: r_hand_dh_frame, radius_m: 0.012, from: [-0.0505, 0.0, -0.016], to: [-0.0055, 0.0, -0.016], gripper: true}
      - {link: r_hand_dh_frame, radius_m: 0.012, from: [-0.0505, 0.041, -0.016], to: [-0.0055, 0.041, -0.016], gripper: true}
      - {link: r_hand_dh_frame, radius_m: 0.010, from: [0.0065, 0.0, -0.014], to: [0.054, 0.0, -0.014], gripper: true}
      - {link: r_hand_dh_frame, radius_m: 0.010, from: [0.0065, 0.041, -0.014], to: [0.054, 0.041, -0.014], gripper: true}
