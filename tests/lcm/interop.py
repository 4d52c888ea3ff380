"""C++ <-> Python LCM interop check, driven by interop_test.cpp.

usage: interop.py CPP_PLAN_FILE PY_TASK_FILE
Decodes the plan_t the C++ side encoded, checks its fields, then encodes a task_t for C++ to read.
Exits non-zero with a message on any mismatch.
"""
import sys

import lcm  # noqa: F401  (PyPI lcm: the client library the project's Python tools use)
import pushgrasp


def main(plan_path, task_path):
    with open(plan_path, "rb") as f:
        plan = pushgrasp.plan_t.decode(f.read())
    checks = [
        (plan.request_id, 123456789012),
        (plan.status, pushgrasp.plan_t.SOLVED),
        (plan.num_actions, 2),
        (plan.actions[1].part, 13),
        (plan.actions[1].expected.ori, 60),
        (round(plan.actions[0].gripper_position[2], 6), 0.015),
        (plan.num_nodes, 3),
        (plan.tree[2].parent, 1),
        (list(plan.path_nodes), [0, 1, 2]),
        (plan.reason, "r\u00e9sum\u00e9"),
    ]
    for got, want in checks:
        if got != want:
            sys.exit(f"python decoded {got!r}, C++ encoded {want!r}")

    task = pushgrasp.task_t()
    task.utime = 1700000000000000
    task.task_id = 77
    task.seed = 2**40 + 3
    task.object.name = "SSL example"
    task.object.class_name = "SSL"
    task.object.dims = [0.03, 0.03, 0.10]
    task.object.mass = 0.1
    task.object.friction = 0.4
    task.start.x, task.start.y, task.start.ori = 0.20, 0.10, 38
    task.goal.x, task.goal.y, task.goal.ori = 0.10, 0.20, 60
    task.mode = "push"
    task.rule = "paper"
    task.replanning = True
    task.engine = "bullet"
    with open(task_path, "wb") as f:
        f.write(task.encode())
    print("python: ok")


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
