# The README's "Your own robot" guide: the UR5 of the PyPI package example-robot-data (install it
# with tools/get-ur5) at the paper's table, with the project's planner, learner, table and objects.
# Use it with --config config/robots/ur5/pushgrasp.yaml (or PUSHGRASP_CONFIG); its map is
# <data_dir>/ur5.pgmap, beside the iCub's.
robot: robot.yaml
planner: ../../planner.yaml
learner: ../../learner.yaml
table: ../../table.yaml
objects: ../../objects.yaml
data_dir: ../../../build/data
model_dir: models
