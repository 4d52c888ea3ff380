#!/usr/bin/env bash
# cmake --install into a fresh prefix, then a project outside the tree finds it with
# find_package(pushgrasp), builds against the pushgrasp:: targets, plans case 1 and writes a plan
# that the installed pushgrasp-report reads; the installed apps find the installed config.
#   install_test.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1 src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
prefix=$work/prefix
cmake --install "$build" --prefix "$prefix" >/dev/null
for f in bin/pushgrasp-plan bin/pushgrasp-reach lib/cmake/pushgrasp/pushgraspConfig.cmake \
         include/pushgrasp/planning/planner.hpp include/pushgrasp/plan_t.hpp \
         share/pushgrasp/config/pushgrasp.yaml share/pushgrasp/python/pushgrasp/__init__.py; do
  [ -e "$prefix/$f" ] || { echo "missing in the prefix: $f" >&2; exit 1; }
done
# nothing installed may point back into the build or source tree
if grep -rIl -e "$build" -e "$src/" "$prefix/lib/cmake" "$prefix/share/pushgrasp/config" 2>/dev/null; then
  echo "installed files name the build or source tree" >&2; exit 1
fi
# (in the code and data: a build with debug info, such as --sanitize's, names its folders there)
mkdir "$work/nodebug"
for a in "$prefix"/lib/libpushgrasp_*.a; do objcopy --strip-debug "$a" "$work/nodebug/$(basename "$a")"; done
if strings "$work"/nodebug/*.a | grep -F -e "$src" | grep -v '\.cpp$\|\.hpp$' | head -3 | grep -q .; then
  echo "a library has a path of the checkout compiled in:" >&2
  strings "$work"/nodebug/*.a | grep -F -e "$src" | grep -v '\.cpp$\|\.hpp$' | head -3 >&2
  exit 1
fi
cmake -S "$src/tests/install/consumer" -B "$work/consumer" -G Ninja -DCMAKE_PREFIX_PATH="$prefix" \
      -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$work/consumer" >/dev/null
"$work/consumer/case1" "$work/case1.pgplan"
# the installed apps: the default config is the installed one (no --config, no environment)
help=$(env -u PUSHGRASP_CONFIG "$prefix/bin/pushgrasp-plan" solve --help)
grep -qF "$prefix/share/pushgrasp/config/pushgrasp.yaml" <<<"$help" \
  || { echo "installed pushgrasp-plan does not default to the installed config" >&2; exit 1; }
"$prefix/bin/pushgrasp-report" plan "$work/case1.pgplan" --out "$work/report" >/dev/null
ls "$work/report"/*.png >/dev/null
echo "install: ok (prefix $prefix)"
