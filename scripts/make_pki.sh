#!/usr/bin/env bash
# Makes a test PKI for DDS Security (SECURITY.md): an identity CA, a permissions CA, one certificate and key per
# node and test identity, and the governance and permissions documents signed with the permissions CA
# (S/MIME, clear-signed, as the DDS Security spec and both vendors' builtin plugins read them).
#
#   scripts/make_pki.sh [--days N] [--if-missing] DIR
#
# DIR then holds what every node's --secure DIR reads (libs/transport/README.md, "Security"):
#   identity_ca.pem  permissions_ca.pem  governance.p7s  permissions.p7s  <identity>.pem  <identity>.key
# with the identities planner controller sim_node mapping localization mission bridge (the nodes' participant names) and
# the test identities tester and tester2 (may publish anything) and rogue (may read, may publish only
# */rogue_*).
# Also, for the tests only:
#   test-outsider/  a complete PKI of its own that the node set does not trust (identity "outsider")
#   test-forged/    rogue's real certificate with a permissions document granting it everything, signed by a
#                   permissions CA of its own (a stolen key, no permissions-CA key)
#   test-lax/       rogue's real certificate and permissions with a governance that turns access control off,
#                   signed by the real permissions CA: it stands for a rogue whose DDS skips its local checks
#   private/        the two CA keys; src/ the unsigned XML documents
# The PKI is a build or test artifact: never commit it, and keep real CA keys off the robot.
# --if-missing does nothing when DIR already holds a PKI with every node's identity (for a node set's one-shot
# step).
set -euo pipefail

days=3650
if_missing=false
dir=""
while (($#)); do
  case "$1" in
    --days) days="$2"; shift 2 ;;
    --if-missing) if_missing=true; shift ;;
    -h|--help) awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "$0"; exit 0 ;;
    -*) echo "make_pki.sh: unknown option $1" >&2; exit 2 ;;
    *) dir="$1"; shift ;;
  esac
done
if [[ -z "$dir" ]]; then
  echo "usage: make_pki.sh [--days N] [--if-missing] DIR" >&2
  exit 2
fi
command -v openssl >/dev/null || { echo "make_pki.sh: openssl not found (apt-get install openssl)" >&2; exit 2; }
nodes=(planner controller sim_node mapping localization mission bridge)
tests=(tester tester2 rogue)
# A PKI of an older node set (without a node added since) is made again.
complete() {
  [[ -s "$dir/permissions.p7s" && -s "$dir/governance.p7s" ]] || return 1
  for n in "${nodes[@]}"; do [[ -s "$dir/$n.pem" ]] || return 1; done
}
if $if_missing && complete; then
  echo "PKI already in $dir"
  exit 0
fi

mkdir -p "$dir"/{private,src,test-outsider,test-forged,test-lax}
dir="$(cd "$dir" && pwd)"
chmod 700 "$dir/private"
cnf="$dir/src/openssl.cnf"
cat >"$cnf" <<'EOF'
[ req ]
distinguished_name = dn
prompt = no
[ dn ]
CN = unused
[ v3_ca ]
basicConstraints = critical, CA:TRUE
keyUsage = critical, keyCertSign, cRLSign, digitalSignature
subjectKeyIdentifier = hash
[ v3_leaf ]
basicConstraints = critical, CA:FALSE
keyUsage = critical, digitalSignature, keyAgreement
subjectKeyIdentifier = hash
authorityKeyIdentifier = keyid
EOF

# EC P-256 keys with ECDSA-SHA256 signatures: the one certificate algorithm both Fast DDS 2.9.1 and Cyclone DDS
# 0.10.2 accept besides RSASSA-PSS, and fast to make. A subject of only CN= keeps the grants' subject_name
# unambiguous: Fast DDS 2.9 compares names attribute by attribute in order, Cyclone as a set.
newkey() { openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:P-256 -out "$1" 2>/dev/null; chmod 600 "$1"; }

# ca KEY PEM CN
ca() {
  newkey "$1"
  openssl req -x509 -new -key "$1" -subj "/CN=$3" -days "$days" -sha256 -config "$cnf" -extensions v3_ca \
    -out "$2"
}

# leaf CA_PEM CA_KEY NAME OUT_DIR
leaf() {
  newkey "$4/$3.key"
  openssl req -new -key "$4/$3.key" -subj "/CN=$3" -config "$cnf" -out "$dir/src/$3.csr"
  openssl x509 -req -in "$dir/src/$3.csr" -CA "$1" -CAkey "$2" -set_serial "0x$(openssl rand -hex 8)" \
    -days "$days" -sha256 -extfile "$cnf" -extensions v3_leaf -out "$4/$3.pem" 2>/dev/null
}

# sign CA_PEM CA_KEY IN OUT: clear-signed S/MIME with a text/plain part, what the plugins verify and parse.
sign() { openssl smime -sign -text -in "$3" -signer "$1" -inkey "$2" -out "$4"; }

# Domains 0..230 in both documents: Cyclone DDS 0.10.2 refuses a document naming a domain id above 230 (its
# parser's limit), although both vendors' ports allow 232.
# governance OUT ACCESS_CONTROL(true|false)
governance() {
  cat >"$1" <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains><id_range><min>0</min><max>230</max></id_range></domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>SIGN</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>$2</enable_read_access_control>
          <enable_write_access_control>$2</enable_write_access_control>
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
EOF
}

# What each identity may publish (topic expressions; '*' also matches '/', so "*/odom" is rt/odom and
# rt/NS/odom). Everyone may subscribe to everything: reading moves no robot, and a node that reads a new
# topic must not fail to start. Writing is what moves the robot, so each node writes only its own topics,
# plus its own <name>_* topics (statuses added later keep working).
publishes() {
  case "$1" in
    planner) echo "*/trajectory */plan */planner_*" ;;
    controller) echo "*/cmd_vel */controller_*" ;;
    sim_node) echo "*/odom */ground_truth */scan */tf */tf_static */sim_* */fleet/bodies" ;;
    mapping) echo "*/map */map_updates */mapping_*" ;;
    localization) echo "*/pose */tf */localization_*" ;;
    mission) echo "*/goal_pose */mission_*" ;;
    bridge) echo "*/goal_pose */bridge_*" ;;
    tester|tester2|outsider) echo "*" ;;
    rogue) echo "*/rogue_*" ;;
    *) echo "make_pki.sh: no permissions for $1" >&2; exit 1 ;;
  esac
}

# grant NAME [PUBLISH...]: one <grant> for CN=NAME.
grant() {
  local name="$1"
  shift
  # Every node lists itself in the ROS 2 graph (ros_discovery_info: names, not commands).
  local topics="<topic>ros_discovery_info</topic>"
  for t in "$@"; do topics+="<topic>$t</topic>"; done
  cat <<EOF
    <grant name="$name">
      <subject_name>CN=$name</subject_name>
      <validity><not_before>$not_before</not_before><not_after>$not_after</not_after></validity>
      <allow_rule>
        <domains><id_range><min>0</min><max>230</max></id_range></domains>
        <publish><topics>$topics</topics></publish>
        <subscribe><topics><topic>*</topic></topics></subscribe>
      </allow_rule>
      <default>DENY</default>
    </grant>
EOF
}

# permissions OUT "NAME PUBLISH..." ...
permissions() {
  local out="$1"
  shift
  {
    echo '<?xml version="1.0" encoding="UTF-8"?>'
    echo '<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"'
    echo '     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">'
    echo '  <permissions>'
    local parts
    for g in "$@"; do
      read -r -a parts <<<"$g"  # split on blanks without globbing the '*' of the topics
      grant "${parts[@]}"
    done
    echo '  </permissions>'
    echo '</dds>'
  } >"$out"
}

# A day of slack before now: clocks of the nodes that disagree a little must not refuse a fresh document.
not_before="$(date -u -d '-1 day' +%Y-%m-%dT%H:%M:%S)"
not_after="$(date -u -d "+$days days" +%Y-%m-%dT%H:%M:%S)"

# The node set's PKI.
ca "$dir/private/identity_ca.key" "$dir/identity_ca.pem" "dtrrt identity CA"
ca "$dir/private/permissions_ca.key" "$dir/permissions_ca.pem" "dtrrt permissions CA"
grants=()
for n in "${nodes[@]}" "${tests[@]}"; do
  leaf "$dir/identity_ca.pem" "$dir/private/identity_ca.key" "$n" "$dir"
  grants+=("$n $(publishes "$n")")
done
governance "$dir/src/governance.xml" true
permissions "$dir/src/permissions.xml" "${grants[@]}"
sign "$dir/permissions_ca.pem" "$dir/private/permissions_ca.key" "$dir/src/governance.xml" "$dir/governance.p7s"
sign "$dir/permissions_ca.pem" "$dir/private/permissions_ca.key" "$dir/src/permissions.xml" "$dir/permissions.p7s"

# test-outsider: a PKI of its own, complete and valid, that the node set does not trust.
o="$dir/test-outsider"
ca "$dir/private/outsider_identity_ca.key" "$o/identity_ca.pem" "outsider identity CA"
ca "$dir/private/outsider_permissions_ca.key" "$o/permissions_ca.pem" "outsider permissions CA"
leaf "$o/identity_ca.pem" "$dir/private/outsider_identity_ca.key" outsider "$o"
permissions "$dir/src/outsider_permissions.xml" "outsider *"
sign "$o/permissions_ca.pem" "$dir/private/outsider_permissions_ca.key" "$dir/src/governance.xml" "$o/governance.p7s"
sign "$o/permissions_ca.pem" "$dir/private/outsider_permissions_ca.key" "$dir/src/outsider_permissions.xml" \
  "$o/permissions.p7s"

# test-forged: rogue's genuine identity, permissions it wrote for itself and signed with a CA of its own.
f="$dir/test-forged"
cp "$dir/identity_ca.pem" "$dir/rogue.pem" "$dir/rogue.key" "$f/"
cp "$o/permissions_ca.pem" "$f/permissions_ca.pem"
permissions "$dir/src/forged_permissions.xml" "rogue *"
sign "$f/permissions_ca.pem" "$dir/private/outsider_permissions_ca.key" "$dir/src/governance.xml" "$f/governance.p7s"
sign "$f/permissions_ca.pem" "$dir/private/outsider_permissions_ca.key" "$dir/src/forged_permissions.xml" \
  "$f/permissions.p7s"

# test-lax: rogue's genuine identity and permissions; a governance without access control, so that its own
# participant lets it write anything and only the other side's checks stand in its way.
l="$dir/test-lax"
cp "$dir/identity_ca.pem" "$dir/permissions_ca.pem" "$dir/permissions.p7s" "$dir/rogue.pem" "$dir/rogue.key" "$l/"
governance "$dir/src/lax_governance.xml" false
sign "$dir/permissions_ca.pem" "$dir/private/permissions_ca.key" "$dir/src/lax_governance.xml" "$l/governance.p7s"

rm -f "$dir"/src/*.csr "$dir"/*.srl
echo "PKI in $dir: identities ${nodes[*]} ${tests[*]}; test-outsider, test-forged, test-lax for the tests"
