#!/usr/bin/env bash
# The ROS 2 bag of a flight of deploy/run-mesh.sh (the ground-truth logger's, beside its database
# in RUN/db/): rosbag2's sqlite3 format (check_rosbag2.py: tables and columns, metadata.yaml's
# keys, one message definition per topic type with its RIHS01 hash, each compiled by Cyclone
# DDS's idlc from the bag's text alone), every message decoded back and
# encoded again to the same bytes (orcamesh_bag_to_log), and the flight scored from the bag
# equal to the flight scored from the logger's own database (orcamesh_score_log on both; the
# logger's drop table is not in a bag and is left out). Also, since the flight ran secured: no
# participant was left out of the ROS 2 graph (its ros_discovery_info writer refused).
#
#   flight_bag_check.sh RUN_DIR BUILD_DIR DRONE...
# Prints what it checked; exit 0 when all holds, else 1 with a FAIL line per problem.
set -uo pipefail
here=$(cd "$(dirname "$0")" && pwd)
run=${1:?usage: flight_bag_check.sh RUN_DIR BUILD_DIR DRONE...}
build=${2:?usage: flight_bag_check.sh RUN_DIR BUILD_DIR DRONE...}
shift 2
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
need() { [ -x "$1" ] || { echo "FAIL: $1 was not built (this build tree has no such program)"; exit 1; }; }

db=$(ls "$run"/db/*.db 2>/dev/null | head -1)
bag=${db%.db}_bag
[ -n "$db" ] && [ -d "$bag" ] || { echo "FAIL: no logger database with its bag (<db>_bag) in $run/db"; exit 1; }
echo "bag: $bag"

expect=(--expect-topic /world/mocap=orcamesh_msgs/msg/MocapFrame)
for d in "$@"; do
  expect+=(--expect-topic "/$d/cmd_velocity=geometry_msgs/msg/TwistStamped"
           --expect-topic "/$d/preferred_velocity=geometry_msgs/msg/TwistStamped"
           --expect-topic "/$d/relative_states=orcamesh_msgs/msg/RelativeStates"
           --expect-topic "/$d/detections=orcamesh_msgs/msg/Detections"
           --expect-topic "/$d/avoidance/status=orcamesh_msgs/msg/AvoidanceStatus"
           --expect-topic "/$d/odometry=nav_msgs/msg/Odometry"
           --expect-topic "/$d/camera/camera_info=sensor_msgs/msg/CameraInfo")
done
idlc=$(command -v idlc) || { echo "FAIL: no idlc (cyclonedds-tools) to compile the bag's message definitions"; exit 1; }
/usr/bin/python3 "$here/check_rosbag2.py" "$bag" "${expect[@]}" --min-messages 5 --idlc "$idlc" >"$run/bag_format.out" 2>&1 ||
  fail "the bag is not in rosbag2's format: $(grep FAIL "$run/bag_format.out" | head -5 | tr '\n' ' ')"
grep "^bag .*message definitions" "$run/bag_format.out"
tail -1 "$run/bag_format.out" | sed 's/^/bag format: /'

replayed=$run/from_bag.db
bag_to_log=$build/services/groundtruth_logger/orcamesh_bag_to_log
need "$bag_to_log"
"$bag_to_log" "$bag" --db "$replayed" >"$run/bag_to_log.out" 2>&1 ||
  fail "orcamesh_bag_to_log: $(tail -1 "$run/bag_to_log.out")"
line=$(grep "^bag_to_log: .* messages=" "$run/bag_to_log.out")
echo "$line"
field() { sed -n "s/.* $1=\([0-9]*\).*/\1/p" <<<"$line"; }
[ -n "$(field messages)" ] && [ "$(field messages)" = "$(field decoded)" ] ||
  fail "not every message of the bag decoded: $line"
for k in undecodable unknown_topic reencoded_differently refused; do
  [ "$(field "$k")" = 0 ] || fail "$k=$(field "$k") (expected 0)"
done

score=$build/common/scoring/orcamesh_score_log
need "$score"
# The scoring's report without its first line (the file's name) and the logger's drop table.
scored() { "$score" "$1" | sed -n '2,/^| table | accepted/p' | grep -v '^| table | accepted'; }
scored "$db" >"$run/score_db.out" 2>&1 || fail "orcamesh_score_log $db"
scored "$replayed" >"$run/score_bag.out" 2>&1 || fail "orcamesh_score_log $replayed"
if ! grep -q "^| drone" "$run/score_db.out" 2>/dev/null && ! grep -q "^| .*-.* |" "$run/score_db.out"; then
  fail "the logger's database scored no pair: $(head -3 "$run/score_db.out" | tr '\n' ' ')"
fi
if diff "$run/score_db.out" "$run/score_bag.out" >"$run/score.diff"; then
  echo "scoring: from the bag as from the logger's database ($(grep -c '^| ' "$run/score_db.out") report lines)"
else
  fail "scoring from the bag differs from the logger's database: $(head -6 "$run/score.diff" | tr '\n' ' ')"
fi

if grep -l "not in the ROS 2 graph" "$run"/*/*.log 2>/dev/null; then
  fail "participants left out of the ROS 2 graph (above)"
else
  echo "ros2 graph: every participant of the secured flight publishes ros_discovery_info"
fi
exit $((fails > 0))
