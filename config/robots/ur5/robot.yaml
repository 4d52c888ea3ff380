# A UR5 pushing on the paper's 30 x 30 cm table: the six keys a robot needs, and one extra shape.
# The URDF (example-robot-data's ur5_robot.urdf, installed by tools/get-ur5 into .venv) brings its
# own collision meshes (package://example-robot-data/... found above the URDF, as it lies in its
# package); everything else (ik, path, reach, collision) takes the documented defaults.
robot:
  name: ur5
  urdf: ../../../.venv/lib/python3.11/site-packages/cmeel.prefix/share/example-robot-data/robots/ur_description/urdf/ur5_robot.urdf
  base_link: base_link
  tip_link: tool0
  # the base on a stand level with the table top, 25 cm behind its near edge, facing W +x
  base_in_table: {xyz: [-0.25, 0.15, 0.0], rpy_deg: [0, 0, 0]}
  # G1 on tool0 (z out of the flange): the tip direction -Y_G along +z_T, so R_TG = Rx(-90 deg);
  # the push point 10 cm out, at the end of a pusher rod
  tool: {xyz: [0, 0, 0.10], rpy_deg: [-90, 0, 0]}
  collision:
    # the rod the URDF does not have: 1 cm radius from the flange to the push point
    extra:
      - {link: tool0, radius_m: 0.01, from: [0, 0, 0], to: [0, 0, 0.09], gripper: true}
