#!/usr/bin/env bash
# Run every test of the workspace and end with one plain "N passed, N failed"
# line over all of them: gtest, rostest and pytest through `catkin_make run_tests`
# (dhrta/cmake/pytest.cmake), then the install-space test, which runs `make install`
# on the finished build tree (so it is not one of catkin's).
set -uo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
build_dir=${BUILD_DIR:-$root/build}
results="$build_dir/test_results"
rm -rf "$results"
mkdir -p "$results"

# Loopback only: rostest starts its own master on a free port.
export ROS_IP=127.0.0.1 ROS_HOSTNAME=localhost
export ROS_MASTER_URI=http://localhost:11311
# ROS setup scripts use unset variables: source them without -u.
set +u
source "${DEVEL_DIR:-$root/devel}/setup.bash"
set -u
export PATH="$root/.venv/bin:$PATH"

status=0
echo "== gtest + rostest + pytest (catkin run_tests)"
catkin_make --source "$root" --build "$build_dir" run_tests -j2 >"$build_dir/run_tests.log" 2>&1 || status=1
grep -E '^\[( +OK|  FAILED|  PASSED) |^\[ROSTEST\]|FAILURE|^SUMMARY|Ran [0-9]+ test|^[0-9]+ (passed|failed)|^(FAILED|ERROR) ' \
  "$build_dir/run_tests.log" | tail -n 200

echo "== pytest: the install space"
"$root/.venv/bin/python" -m pytest -q -p no:cacheprovider --junitxml="$results/pytest/install_space.xml" \
  "$root/tools/test/python/test_install_space.py" || status=1

echo "== summary"
python3 "$root/tools/test_summary.py" "$results" || status=1
exit $status
