#!/usr/bin/env bash
# Every test of the project: pytest on the ROS-free Python modules, the C++ gtests, the rostests.
# Results (JUnit XML) go to build/test_results/; the summary line is "N passed, N failed".
# Exit status: non-zero when any test failed, any runner failed, or zero tests ran.
set -o pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
# shellcheck disable=SC1091
source "$root/scripts/ros_env.sh" || exit 1
res="$root/build/test_results"
rm -rf "$res"; mkdir -p "$res"
status=0
cd "$root"

echo "== pytest (test/python) =="
python3 -m pytest test/python -q --junitxml="$res/pytest.xml" -o junit_suite_name=pytest
rc=$?
if [ $rc -eq 5 ]; then echo "!! pytest collected no tests"; status=1
elif [ $rc -ne 0 ]; then status=1; fi

echo "== pytest (test/integration: multi-master relay) =="
python3 -m pytest test/integration -q --junitxml="$res/pytest_integration.xml" -o junit_suite_name=integration
rc=$?
if [ $rc -eq 5 ]; then echo "!! integration pytest collected no tests"; status=1
elif [ $rc -ne 0 ]; then status=1; fi

echo "== gtest =="
gtests=$(find "$root/build/ws/devel/lib/wall_building" -maxdepth 1 -type f -name 'test_*' -perm -u+x 2>/dev/null | sort)
if [ -z "$gtests" ]; then echo "(no gtest executables yet)"; fi
for g in $gtests; do
  n=$(basename "$g")
  "$g" --gtest_output="xml:$res/gtest_$n.xml" > "$res/gtest_$n.log" 2>&1 || { status=1; tail -n 30 "$res/gtest_$n.log"; }
  tail -n 1 "$res/gtest_$n.log"
done

echo "== rostest (test/rostest, 2 at a time) =="
tests=$(ls test/rostest/*.test 2>/dev/null | sort)
if [ -z "$tests" ]; then echo "(no rostests)"; fi
if [ -n "$tests" ]; then
  printf '%s\n' $tests | xargs -P 2 -I{} bash -c '
    t="{}"; n=$(basename "$t" .test)
    if rostest --results-base-dir="'"$res"'/rostest" --results-filename="rostest_$n.xml" wall_building "$n.test" > "'"$res"'/rostest_$n.log" 2>&1; then
      echo "rostest $n: ok"
    else
      echo "rostest $n: FAILED (log: build/test_results/rostest_$n.log)"; tail -n 40 "'"$res"'/rostest_$n.log"; exit 1
    fi' || status=1
fi

echo "== summary =="
python3 "$root/scripts/test_summary.py" "$res" || status=1
exit $status
