"""The project's shell tools behave as their --help says: help text only, and lcm-spy without a
display refuses in one line with exit 2 and installs nothing (a PATH shim records any apt-get)."""
import os
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))


def run(args, env=None):
    return subprocess.run(args, cwd=ROOT, env=env, capture_output=True, text=True, timeout=60)


class HelpTest(unittest.TestCase):
    def test_help_is_the_comment_block_only(self):
        for tool in ("tools/demo", "tools/lcm-spy", "tools/test", "tools/bootstrap", "tools/fuzz", "tools/cluster/submit",
                     "tools/cluster/local-slurm", "tools/get-ur5"):
            with self.subTest(tool=tool):
                r = run([os.path.join(ROOT, tool), "--help"])
                self.assertEqual(r.returncode, 0, r.stderr)
                self.assertTrue(r.stdout.strip(), "empty help")
                for line in r.stdout.splitlines():
                    self.assertNotRegex(line, r"^(set -|root=|cd |for |if )", f"{tool} --help prints code")

    def test_unknown_option_is_refused(self):
        for tool in ("tools/demo", "tools/lcm-spy", "tools/get-ur5"):
            with self.subTest(tool=tool):
                r = run([os.path.join(ROOT, tool), "--frobnicate"])
                self.assertEqual(r.returncode, 2)
                self.assertTrue(r.stderr.startswith("error:"), r.stderr)


class LcmSpyHeadlessTest(unittest.TestCase):
    def test_no_display_refuses_and_installs_nothing(self):
        with tempfile.TemporaryDirectory() as shim:
            record = os.path.join(shim, "calls")
            for name in ("apt-get", "sudo", "java"):
                path = os.path.join(shim, name)
                with open(path, "w") as f:
                    f.write(f"#!/bin/sh\necho {name} \"$@\" >> {record}\nexit 0\n")
                os.chmod(path, 0o755)
            env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
            env["PATH"] = shim + os.pathsep + env.get("PATH", "")
            r = run([os.path.join(ROOT, "tools/lcm-spy")], env=env)
            self.assertEqual(r.returncode, 2)
            lines = r.stderr.strip().splitlines()
            self.assertEqual(len(lines), 1, r.stderr)
            self.assertTrue(lines[0].startswith("error:") and "display" in lines[0], lines[0])
            self.assertFalse(os.path.exists(record), "lcm-spy ran " + (open(record).read() if os.path.exists(record) else ""))


class FuzzArgumentsTest(unittest.TestCase):
    def test_bad_arguments_refused_before_installing_or_building(self):
        """0 s (libFuzzer would run forever) and an unknown target: one error line, exit 2, and
        neither apt-get nor cmake started (a PATH shim records them)."""
        with tempfile.TemporaryDirectory() as shim:
            record = os.path.join(shim, "calls")
            for name in ("apt-get", "sudo", "cmake", "dpkg-query"):
                path = os.path.join(shim, name)
                with open(path, "w") as f:
                    f.write(f"#!/bin/sh\necho {name} \"$@\" >> {record}\nexit 0\n")
                os.chmod(path, 0o755)
            env = dict(os.environ, PATH=shim + os.pathsep + os.environ.get("PATH", ""),
                       PUSHGRASP_FUZZ_DIR=os.path.join(shim, "tree"))
            for args, words in ((["0"], "at least 1"), (["5", "pgmap", "nosuch"], "no fuzz target 'nosuch'")):
                with self.subTest(args=args):
                    r = run([os.path.join(ROOT, "tools/fuzz")] + args, env=env)
                    self.assertEqual(r.returncode, 2, r.stdout + r.stderr)
                    lines = r.stderr.strip().splitlines()
                    self.assertEqual(len(lines), 1, r.stderr)
                    self.assertTrue(lines[0].startswith("error:") and words in lines[0], lines[0])
            self.assertFalse(os.path.exists(record), "tools/fuzz ran " + (open(record).read() if os.path.exists(record) else ""))


if __name__ == "__main__":
    unittest.main(verbosity=2)
