# Sourced by the shell tests: a range assertion that reports and remembers a failure.
#
#   check NAME MIN MAX VALUE    prints "ok   NAME = VALUE in [MIN, MAX]", or "FAIL ..." and sets
#                               fail=1 when VALUE is empty, not a number or outside [MIN, MAX].
# The test ends with `exit $fail` (it sets fail=0 before its checks).
check() { # name min max value
  if [[ -n "$4" ]] && awk -v v="$4" -v lo="$2" -v hi="$3" 'BEGIN { exit !(v >= lo && v <= hi) }'; then
    echo "ok   $1 = $4 in [$2, $3]"
  else
    echo "FAIL $1 = '$4' not in [$2, $3]"; fail=1
  fi
}
