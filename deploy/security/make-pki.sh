#!/usr/bin/env bash
# DDS Security material for an orcamesh deployment: a project CA, and for every participant
# an identity (key + certificate signed by the CA) and signed permissions; one signed
# governance document. Fast DDS's built-in plugins read them (PKI-DH, Access-Permissions,
# AES-GCM-GMAC); see deploy/security/README.md for the rules and the layout.
#
#   deploy/security/make-pki.sh DIR [--drones drone1,drone2,...] [--days N] [--group GID]
#       [--protection encrypt|sign] [--identity NAME --publish T1,T2 --subscribe T3 [--expired]]...
#
# DIR/ca/{key.pem,cert.pem}                 the CA (identities and permissions)
# DIR/governance.xml, DIR/governance.p7s    domain rules (the .p7s is what DDS reads)
# DIR/identities/NAME/{key.pem,cert.pem,permissions.xml,permissions.p7s}
#
# NAME is "<namespace>.<participant>", the participant's name with '.' for '/': the services
# of drone1 are drone1.detector, drone1.estimator, drone1.avoidance; its pilot drone1.pilot;
# the world's processes world.sim, world.groundtruth_logger, world.monitor, world.liveview, and the benches'
# observer world.latency_bench (no discovery server:
# Fast DDS 2.9 cannot reach a secured one, so secure deployments use peers discovery).
# --drones makes all of these (default drone1,drone2); --identity adds one more with exactly
# the topics given (fnmatch patterns of DDS topic names, e.g. rt/drone1/cmd_velocity), for
# tools and tests; --expired gives that identity a certificate that expired in 2021.
#
# Re-running is safe: the CA and every existing key and certificate are kept (a certificate
# expiring within 30 days is renewed with its key); permissions and governance are written and
# signed again, so a new drone list takes effect. Private keys are mode 0600 in a 0700 DIR;
# they never belong in the repository (keep DIR outside it).
#
# --group GID: for containers, whose services run as the image's user orcamesh (uid and gid
# 10001, not the user running this script): what the services read (the CA certificate, the
# governance, every identity's key, certificate and permissions) becomes readable by group GID
# (files 0640, folders 0750, owner unchanged); the CA's key stays 0600, readable by its owner
# only, so no container can sign anything. Give it on every run (a run without it takes the
# group's access away again).
set -euo pipefail

usage() { sed -n '2,31p' "$0" | sed 's/^# \{0,1\}//'; exit 2; }
[ $# -ge 1 ] || usage
case "$1" in -h|--help) usage ;; esac
dir=$1; shift
drones=drone1,drone2
days=365
protection=encrypt
group=""
declare -a extra_names=() extra_pub=() extra_sub=() extra_expired=()
while [ $# -gt 0 ]; do
  case "$1" in
    --drones) drones=${2:?--drones needs a list}; shift 2 ;;
    --days) days=${2:?--days needs a number}; shift 2 ;;
    --protection) protection=${2:?--protection needs encrypt or sign}; shift 2 ;;
    --group) group=${2:?--group needs a numeric group id}; shift 2 ;;
    --identity) extra_names+=("${2:?--identity needs a name}"); extra_pub+=(""); extra_sub+=(""); extra_expired+=(0); shift 2 ;;
    --publish|--subscribe|--expired)
      [ ${#extra_names[@]} -gt 0 ] || { echo "make-pki.sh: $1 must follow --identity NAME" >&2; exit 2; }
      last=$((${#extra_names[@]} - 1))
      case "$1" in
        --publish) extra_pub[$last]=${2?--publish needs a list}; shift 2 ;;
        --subscribe) extra_sub[$last]=${2?--subscribe needs a list}; shift 2 ;;
        --expired) extra_expired[$last]=1; shift ;;
      esac ;;
    -h|--help) usage ;;
    *) echo "make-pki.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
[[ "$protection" =~ ^(encrypt|sign)$ ]] || { echo "make-pki.sh: --protection must be encrypt or sign, got '$protection'" >&2; exit 2; }
[[ -z "$group" || "$group" =~ ^[0-9]+$ ]] || { echo "make-pki.sh: --group must be a numeric group id, got '$group'" >&2; exit 2; }
[[ "$days" =~ ^[1-9][0-9]*$ ]] || { echo "make-pki.sh: --days must be a positive integer, got '$days'" >&2; exit 2; }
name_re='^[a-z][a-z0-9_]*\.[a-z0-9_]+$'
topic_re='^[][A-Za-z0-9_/*?.-]+$'
IFS=, read -r -a drone_list <<<"$drones"
for d in "${drone_list[@]}"; do
  [[ "$d" =~ ^[a-z][a-z0-9_]*$ && "$d" != world ]] || { echo "make-pki.sh: bad drone name '$d' ([a-z][a-z0-9_]*, not 'world')" >&2; exit 2; }
done
for n in "${extra_names[@]}"; do
  [[ "$n" =~ $name_re ]] || { echo "make-pki.sh: bad identity name '$n' (<namespace>.<participant>)" >&2; exit 2; }
done
command -v openssl >/dev/null || { echo "make-pki.sh: openssl is missing (apt-get install openssl)" >&2; exit 1; }

# Secured domains 0..230: Fast DDS takes 0..232, but Cyclone DDS 0.10 (a ROS 2 user's
# rmw_cyclonedds_cpp; tests/ros2) refuses to parse a governance or permissions document whose
# domain range ends above 230 ("Can not parse governance file", code 137).
max_secure_domain=230

umask 077
mkdir -p "$dir/ca" "$dir/identities"
chmod 700 "$dir"
dir=$(cd "$dir" && pwd)
ca=$dir/ca
org=orcamesh

# --- the CA (kept when it exists) -------------------------------------------------------------
if [ ! -s "$ca/key.pem" ] || [ ! -s "$ca/cert.pem" ]; then
  openssl ecparam -name prime256v1 -genkey -noout -out "$ca/key.pem" 2>/dev/null
  openssl req -x509 -new -sha256 -key "$ca/key.pem" -days 3650 -subj "/O=$org/CN=orcamesh CA" \
    -addext "basicConstraints=critical,CA:TRUE" -addext "keyUsage=critical,keyCertSign,cRLSign,digitalSignature" \
    -out "$ca/cert.pem"
  echo "make-pki.sh: new CA $ca/cert.pem"
fi
# `openssl ca` keeps its serial numbers and database here.
[ -f "$ca/index.txt" ] || : >"$ca/index.txt"
[ -f "$ca/serial" ] || openssl rand -hex 16 >"$ca/serial"
cat >"$ca/openssl.cnf" <<EOF
[ ca ]
default_ca = orcamesh_ca
[ orcamesh_ca ]
dir = $ca
database = \$dir/index.txt
serial = \$dir/serial
new_certs_dir = \$dir/issued
certificate = \$dir/cert.pem
private_key = \$dir/key.pem
default_md = sha256
policy = any_policy
unique_subject = no
copy_extensions = none
[ any_policy ]
organizationName = supplied
commonName = supplied
[ leaf ]
basicConstraints = critical,CA:FALSE
keyUsage = critical,digitalSignature,keyAgreement
EOF
mkdir -p "$ca/issued"

# --- topics ------------------------------------------------------------------------------------
# Each list is comma-separated DDS topic names (fnmatch patterns). mesh/stats is every
# process's own report; pilots, the logger and the monitor write nothing but what is listed.
declare -A pub sub
for d in "${drone_list[@]}"; do
  pub[$d.detector]="rt/$d/detections,rt/$d/mesh/stats"
  # camera/image is camera 0 of the drone's rig (the forward camera); camera/<name>/image each
  # further rig camera (world/rig.hpp).
  sub[$d.detector]="rt/$d/camera/image,rt/$d/camera/camera_info,rt/$d/camera/*/image,rt/$d/camera/*/camera_info"
  pub[$d.estimator]="rt/$d/relative_states,rt/$d/mesh/stats"
  sub[$d.estimator]="rt/$d/detections,rt/$d/odometry,rt/$d/cmd_velocity,rt/$d/camera/camera_info"
  pub[$d.avoidance]="rt/$d/cmd_velocity,rt/$d/avoidance/status,rt/$d/mesh/stats"
  sub[$d.avoidance]="rt/$d/relative_states,rt/$d/odometry,rt/$d/preferred_velocity"
  pub[$d.pilot]="rt/$d/preferred_velocity"
  sub[$d.pilot]="rt/world/mocap"
  pub[world.sim]+="rt/$d/camera/image,rt/$d/camera/camera_info,rt/$d/camera/*/image,rt/$d/camera/*/camera_info,"
  pub[world.sim]+="rt/$d/odometry,"
  sub[world.sim]+="rt/$d/cmd_velocity,rt/$d/preferred_velocity,"
done
pub[world.sim]+="rt/world/mocap,rt/world/mesh/stats"
sub[world.sim]=${sub[world.sim]%,}
pub[world.groundtruth_logger]=""
sub[world.groundtruth_logger]="rt/*"
pub[world.monitor]=""
sub[world.monitor]="rt/*"
# The benches' observer (tests/pipeline/control_path_latency): reads, writes nothing.
pub[world.latency_bench]=""
sub[world.latency_bench]="rt/*"
# The browser's live view (services/liveview): reads, writes nothing.
pub[world.liveview]=""
sub[world.liveview]="rt/*"
# Every participant is a ROS 2 node (common/mesh ros_graph.hpp): it writes its own entry of the
# ROS 2 graph, ros_discovery_info (rmw_dds_common's topic, no rt/ prefix), which names the node
# and its endpoints; that is all the logger and the monitor write. An --identity gets exactly
# the topics it names (add ros_discovery_info there to put it in the graph).
for name in "${!pub[@]}"; do pub[$name]="${pub[$name]:+${pub[$name]},}ros_discovery_info"; done
declare -A expired
for i in "${!extra_names[@]}"; do
  pub[${extra_names[$i]}]=${extra_pub[$i]}
  sub[${extra_names[$i]}]=${extra_sub[$i]}
  expired[${extra_names[$i]}]=${extra_expired[$i]}
done

topics_xml() {  # comma list -> <topic> lines
  local list=$1 t
  IFS=, read -r -a items <<<"$list"
  for t in "${items[@]}"; do
    [ -n "$t" ] || continue
    [[ "$t" =~ $topic_re ]] || { echo "make-pki.sh: bad topic pattern '$t'" >&2; exit 2; }
    printf '            <topic>%s</topic>\n' "$t"
  done
}

sign() {  # file.xml -> file.p7s (S/MIME, signed by the CA, as Fast DDS reads it)
  openssl smime -sign -text -in "$1" -out "${1%.xml}.p7s" -signer "$ca/cert.pem" -inkey "$ca/key.pem"
}

# --- governance ----------------------------------------------------------------------------------
# Discovery and liveliness are encrypted; every rt/ topic has read and write access control.
# Data protection per topic class (deploy/security/README.md):
#   commands and estimates (cmd_velocity, preferred_velocity, relative_states, detections):
#     payload encrypted and submessage signed (AES-GCM + GMAC): confidential and unforgeable;
#   sensors, truth and reports (camera/image, camera_info, odometry, mocap, status, stats):
#     submessage signed (GMAC) only: unforgeable, not confidential (the image is 230 KB at
#     30 Hz per drone; encrypting it buys nothing the camera does not already show).
#   --protection sign: the commands and estimates are signed only, like the rest.
rule() {  # expression metadata data
  cat <<EOF
        <topic_rule>
          <topic_expression>$1</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>$2</metadata_protection_kind>
          <data_protection_kind>$3</data_protection_kind>
        </topic_rule>
EOF
}
{
  cat <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<!-- Written by deploy/security/make-pki.sh; signed into governance.p7s. -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains>
        <id_range><min>0</min><max>$max_secure_domain</max></id_range>
      </domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>NONE</rtps_protection_kind>
      <topic_access_rules>
EOF
  control_data=ENCRYPT
  [ "$protection" = sign ] && control_data=NONE  # --protection sign: every topic signed, none encrypted
  for t in cmd_velocity preferred_velocity relative_states detections; do rule "rt/*/$t" SIGN "$control_data"; done
  rule "ros_discovery_info" SIGN NONE  # the ROS 2 graph: signed (no forged node names), not secret
  rule "rt/*" SIGN NONE
  rule "*" SIGN NONE
  cat <<EOF
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
EOF
} >"$dir/governance.xml"
sign "$dir/governance.xml"

# --- identities ----------------------------------------------------------------------------------
now_s=$(date -u +%s)
names=$(printf '%s\n' "${!pub[@]}" | sort)
for name in $names; do
  id=$dir/identities/$name
  mkdir -p "$id"
  [ -s "$id/key.pem" ] || openssl ecparam -name prime256v1 -genkey -noout -out "$id/key.pem" 2>/dev/null
  want_expired=${expired[$name]:-0}
  renew=1
  if [ -s "$id/cert.pem" ]; then
    if [ "$want_expired" = 1 ]; then
      openssl x509 -in "$id/cert.pem" -noout -checkend 0 >/dev/null 2>&1 || renew=0
    elif openssl x509 -in "$id/cert.pem" -noout -checkend $((30 * 86400)) >/dev/null 2>&1 &&
         openssl verify -CAfile "$ca/cert.pem" "$id/cert.pem" >/dev/null 2>&1; then
      renew=0
    fi
  fi
  if [ "$renew" = 1 ]; then
    openssl req -new -sha256 -key "$id/key.pem" -subj "/O=$org/CN=$name" -out "$id/req.pem"
    if [ "$want_expired" = 1 ]; then dates=(-startdate 20200101000000Z -enddate 20210101000000Z); else dates=(-days "$days"); fi
    openssl ca -batch -notext -config "$ca/openssl.cnf" -extensions leaf "${dates[@]}" -in "$id/req.pem" \
      -out "$id/cert.pem" 2>/dev/null
    rm -f "$id/req.pem"
  fi
  not_before=$(date -u -d "@$((now_s - 86400))" +%Y-%m-%dT%H:%M:%S)
  not_after=$(date -u -d "@$((now_s + days * 86400))" +%Y-%m-%dT%H:%M:%S)
  {
    cat <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<!-- Written by deploy/security/make-pki.sh; signed into permissions.p7s. -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="$name">
      <subject_name>CN=$name,O=$org</subject_name>
      <validity>
        <not_before>$not_before</not_before>
        <not_after>$not_after</not_after>
      </validity>
EOF
    # Every identity may join the domains (join access control); topics only as listed.
    if true; then
      echo "      <allow_rule>"
      echo "        <domains><id_range><min>0</min><max>$max_secure_domain</max></id_range></domains>"
      if [ -n "${pub[$name]}" ]; then
        echo "        <publish>"; echo "          <topics>"; topics_xml "${pub[$name]}"; echo "          </topics>"; echo "        </publish>"
      fi
      if [ -n "${sub[$name]}" ]; then
        echo "        <subscribe>"; echo "          <topics>"; topics_xml "${sub[$name]}"; echo "          </topics>"; echo "        </subscribe>"
      fi
      echo "      </allow_rule>"
    fi
    cat <<EOF
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
EOF
  } >"$id/permissions.xml"
  sign "$id/permissions.xml"
done
chmod -R go-rwx "$dir"
if [ -n "$group" ]; then  # what the services read, for the containers' group; never the CA key
  chgrp "$group" "$dir" "$ca" "$ca/cert.pem" "$dir"/governance.* "$dir/identities"
  chmod 750 "$dir" "$ca" "$dir/identities"
  chmod 640 "$ca/cert.pem" "$dir"/governance.*
  for id in "$dir"/identities/*/; do
    chgrp -R "$group" "$id"
    chmod 750 "$id"
    chmod 640 "$id"/*
  done
  echo "make-pki.sh: readable by group $group except the CA key ($ca/key.pem, owner only)"
fi
echo "make-pki.sh: $(echo "$names" | wc -l) identities in $dir/identities (CA $ca/cert.pem)"
