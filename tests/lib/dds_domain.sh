# Sourced by the DDS shell tests: take a fixed DDS domain of the test's own range.
#
#   dds_domain_take FIRST LAST    sets $domain to the first domain of FIRST..LAST whose lock
#                                 (/tmp/orcamesh-dds-domain-D.lock, flock) is free, and holds
#                                 that lock until the test's shell exits; fails the test when
#                                 every one is held.
# A fixed domain keeps every run reproducible; a concurrent run of the same test (another build
# dir, another user) takes the next free one instead of talking to it. The lock is opened
# read-only, so another user's lock file works too. Called again, it takes one more domain (the
# earlier ones stay held). Who uses which domains on loopback (ctest -j2 runs tests side by side;
# a test that finds a stranger in its domain fails, e.g. an --expect-alone client):
#   20..59    the services' gtest DDS tests (test_peer::DomainLock, held the same way)
#   60..99    shell tests of fixed ranges: sim 60-69, pilot 70-79, pki_group 80-89, side camera 90-99
#   100..179  the mesh library's own gtests (held: testing::DomainLock)
#   180..214  every other loopback shell test (held: the flights, the services' DDS tests, monitor)
#   215..229  the ROS 2 clients' tests (cyclone_pki 215-219, ros2_client 220-229)
# The multihost tests use 10..209 by pid inside network namespaces of their own: loopback
# participants cannot discover them (their shared-memory segments are the host's, but only
# discovered peers use them), and they run one at a time (RUN_SERIAL).
dds_domain_take() {
  local first=$1 last=$2 d lock
  domain=""
  for d in $(seq "$first" "$last"); do
    lock="/tmp/orcamesh-dds-domain-$d.lock"
    [[ -e $lock ]] || { : >"$lock"; chmod a+r "$lock"; } 2>/dev/null || true
    { exec {dds_domain_fd}<"$lock"; } 2>/dev/null || continue
    if flock -n "$dds_domain_fd"; then domain=$d; break; fi
    exec {dds_domain_fd}<&-
  done
  [[ -n $domain ]] || { echo "FAIL no free DDS domain in $first..$last (locks in /tmp/orcamesh-dds-domain-*.lock)"; exit 1; }
  echo "DDS domain $domain"
}
