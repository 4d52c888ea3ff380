# The test arm standing beside a 9 x 9 cm table, reaching over it: the robot section the
# reachability unit tests and the pushgrasp-reach CLI tests share (tests/data/test_arm.urdf).
robot:
  name: test_arm
  urdf: test_arm.urdf
  base_link: base
  tip_link: tool
  lock_torso: false
  base_in_table: {xyz: [0.045, -0.25, -0.30], rpy_deg: [0, 0, 90]}
  tool: {xyz: [0, 0, 0], rpy_deg: [0, 0, 0]}
  ik: {position_tolerance_m: 1.0e-5, orientation_tolerance_rad: 1.0e-5, orientation_weight_m: 0.2,
       max_iterations: 60, restarts: 10, nlopt_max_evaluations: 100, method: dls+nlopt}
  path: {step_m: 0.005, max_joint_step_deg: 10, max_iterations: 30}
  reach: {free_angle_deg: 30, free_axis: [0, -1, 0], first_seeds: 2, restarts: 2, path_retries: 1,
          probe_restarts: 10, lift_height_m: 0.03, seed: 1}
  collision:
    contact_tolerance_m: 0.01
    clearance_m: 0.0
    extra:
      - {link: upper, radius_m: 0.01, from: [0, 0, 0], to: [0.25, 0, 0]}
      - {link: fore, radius_m: 0.01, from: [0, 0, 0], to: [0.2, 0, 0]}
      - {link: tool, radius_m: 0.01, from: [-0.05, 0, 0], to: [0, 0, 0], gripper: true}
