"""The Python client applies the project's one LCM URL rule: every case of tests/data/lcm_urls.txt
(the C++ rule passes the same cases in messaging_test)."""
import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "tools", "python"))
import pushgrasp_client  # noqa: E402


def cases():
    with open(os.path.join(ROOT, "tests", "data", "lcm_urls.txt")) as f:
        for line in f:
            line = line.rstrip("\n")
            if line.startswith("#") or not line.strip():
                continue
            if line.endswith(" refused"):
                yield line[: -len(" refused")], None
            else:
                url, out = line.split(" -> ")
                yield url, out


failed = 0
n = 0
for url, want in cases():
    n += 1
    try:
        got = pushgrasp_client.check_lcm_url(url)
    except ValueError:
        got = None
    if got != want:
        failed += 1
        print(f"FAIL {url!r}: expected {want!r}, got {got!r}")
print(f"{n - failed}/{n} URL cases agree with the rule")
sys.exit(1 if failed or n < 20 else 0)
