# The iCub of config/robot.yaml with the hand-measured capsules of the first version instead of
# the URDF's collision meshes, kept as the reference of `pushgrasp-reach bench-build --reference`
# (sizes from the bounding boxes of share/iCub/meshes/upmc/collision/icub_simple_collision_
# {chest,r_arm,r_forearm,r_hand}.dae placed by the URDF's collision origins; the forearm as two
# capsules, r 3.3 cm near the elbow and r 2.4 cm at the wrist; the palm as two r 1.2 cm capsules
# along its edges; the fingers, not in the meshes, as two r 1.0 cm capsules). No self-collision.
robot:
  name: iCubLisboa01
  urdf: icub-models:iCubLisboa01
  base_link: root_link
  tip_link: r_hand_dh_frame
  base_in_table: {xyz: [-0.10, 0.27, 0.07], rpy_deg: [0, 0, 180]}
  tool: {xyz: [0.050, 0.0205, -0.004], rpy_deg: [-90, 0, -90]}
  collision:
    urdf: false
    self_collision: false
    contact_tolerance_m: 0.003
    extra:
      - {link: chest, radius_m: 0.085, from: [-0.02, 0.06, 0], to: [-0.02, 0.15, 0]}
      - {link: r_upper_arm, radius_m: 0.035, from: [-0.02, 0, -0.05], to: [-0.02, 0, 0.075]}
      - {link: r_forearm, radius_m: 0.033, from: [0, -0.01, -0.025], to: [0, -0.085, -0.025]}
      - {link: r_forearm, radius_m: 0.024, from: [0, -0.095, -0.02], to: [0, -0.118, -0.02]}
      - {link: r_hand_dh_frame, radius_m: 0.012, from: [-0.0505, 0.0, -0.016], to: [-0.0055, 0.0, -0.016]}
      - {link: r_hand_dh_frame, radius_m: 0.012, from: [-0.0505, 0.041, -0.016], to: [-0.0055, 0.041, -0.016]}
      - {link: r_hand_dh_frame, radius_m: 0.010, from: [0.0065, 0.0, -0.014], to: [0.054, 0.0, -0.014]}
      - {link: r_hand_dh_frame, radius_m: 0.010, from: [0.0065, 0.041, -0.014], to: [0.054, 0.041, -0.014]}
