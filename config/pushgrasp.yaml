# pushgrasp top-level configuration (loaded by core::loadConfig; every app takes --config FILE,
# default core::defaultConfigPath(): $PUSHGRASP_CONFIG, else <source>/config/pushgrasp.yaml).
#
# Relative paths are relative to the folder of this file, except map_file and model_dir, which
# are relative to data_dir. Every key but map_file is required; a wrong type, a missing key or a file that
# does not exist is an `error:` naming this file, the key and the value.

# the files of the other sections (each read by the library that owns it)
robot: robot.yaml        # robot URDF, base pose X_WG0, tool frame, IK (libs/kinematics)
planner: planner.yaml    # RRT / local push planner / grasp planner parameters (libs/planning)
learner: learner.yaml    # push and grasp trials, priors (libs/physics, apps/learn)

# core's own sections, kept as separate files (a top-level `table:` key and `objects:` list)
table: table.yaml        # table top and its grid (section V-B)
objects: objects.yaml    # one example object per class of table I

# generated data: reach maps, models, logs, reports (git-ignored; created on first write)
data_dir: ../build/data
# map_file: the default pushability/graspability map, relative to data_dir; when absent (as here)
# <data_dir>/<robot.name of robot.yaml>.pgmap (iCubLisboa01.pgmap), so each robot has its own
model_dir: models        # = <data_dir>/models, push/grasp models as <class>.pgmodel
