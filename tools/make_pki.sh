#!/usr/bin/env bash
# A development PKI for DDS Security (docs/dds.md, "Who may command it"):
#   tools/make_pki.sh OUT [--protection encrypt|sign|none] [--participants "server operator viewer"]
# OUT/ca/ holds the identity CA and the permissions CA (keys included: keep
# them out of a deployment). OUT/<name>/ holds one participant's set, what
# `--secure OUT/<name>` takes: identity_ca.pem, permissions_ca.pem,
# governance.p7s, permissions.p7s, cert.pem, key.pem.
# Roles: server publishes the state and the replies and reads the requests;
# operator orders and commands and reads everything; viewer reads the state
# and the replies and may not write anything. Any other name is a viewer.
# --protection: what governance asks of the data and its metadata on every
# topic: encrypt (default), sign, or none (authentication and access control only).
set -euo pipefail
out=${1:?usage: make_pki.sh OUT [--protection encrypt|sign|none] [--participants "server operator viewer"]}
shift
protection=ENCRYPT
participants="server operator viewer"
while (($#)); do
  case "$1" in
    --protection) protection=$(echo "${2:?}" | tr a-z A-Z); shift 2 ;;
    --participants) participants=${2:?}; shift 2 ;;
    *) echo "make_pki.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
case "$protection" in ENCRYPT | SIGN | NONE) ;; *) echo "make_pki.sh: --protection must be encrypt, sign or none" >&2; exit 2 ;; esac
command -v openssl >/dev/null || { echo "make_pki.sh: openssl not found (apt-get install openssl)" >&2; exit 2; }
mkdir -p "$out/ca"
cd "$out"
q() { openssl "$@" 2>/dev/null; }
# Two CAs, as the DDS Security specification has them: one for identities, one for permissions.
for ca in identity permissions; do
  q req -x509 -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes -days 3650 -sha256 \
    -subj "/C=NL/O=AutoDrone/CN=AutoDrone $ca CA" -keyout "ca/${ca}_ca_key.pem" -out "ca/${ca}_ca.pem"
done
sign() { q smime -sign -in "$1" -text -out "$2" -signer ca/permissions_ca.pem -inkey ca/permissions_ca_key.pem; }

# Governance: every topic of every domain (0..230, the most DDS Security allows), read and write access controlled,
# no unauthenticated participant.
cat >ca/governance.xml <<XML
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains><id_range><min>0</min><max>230</max></id_range></domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>$protection</discovery_protection_kind>
      <liveliness_protection_kind>$protection</liveliness_protection_kind>
      <rtps_protection_kind>NONE</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>$protection</metadata_protection_kind>
          <data_protection_kind>$protection</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
XML
sign ca/governance.xml ca/governance.p7s

state_topics="autodrone/world autodrone/drone_state autodrone/obstacle_state autodrone/plan autodrone/event autodrone/status autodrone/reply rt/map rt/drones/poses rt/clock"
request_topics="autodrone/order_request autodrone/command_request"
topics() { local t; for t in "$@"; do printf '<topic>%s</topic>' "$t"; done; }
for name in $participants; do
  mkdir -p "$name"
  q req -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes -sha256 -subj "/C=NL/O=AutoDrone/CN=$name" -keyout "$name/key.pem" -out "$name/req.csr"
  q x509 -req -in "$name/req.csr" -CA ca/identity_ca.pem -CAkey ca/identity_ca_key.pem -CAcreateserial -days 3650 -sha256 -out "$name/cert.pem"
  rm "$name/req.csr"
  case "$name" in
    server) publish=$(topics $state_topics) subscribe=$(topics $request_topics) ;;
    operator) publish=$(topics $request_topics) subscribe=$(topics $state_topics $request_topics) ;;
    *) publish="" subscribe=$(topics $state_topics) ;;
  esac
  {
    echo '<?xml version="1.0" encoding="UTF-8"?>'
    echo '<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">'
    echo "  <permissions><grant name=\"$name\">"
    echo "    <subject_name>C=NL,O=AutoDrone,CN=$name</subject_name>"
    echo '    <validity><not_before>2020-01-01T00:00:00</not_before><not_after>2099-01-01T00:00:00</not_after></validity>'
    echo '    <allow_rule><domains><id_range><min>0</min><max>230</max></id_range></domains>'
    [ -n "$publish" ] && echo "      <publish><topics>$publish</topics></publish>"
    echo "      <subscribe><topics>$subscribe</topics></subscribe>"
    echo '    </allow_rule>'
    echo '    <default>DENY</default>'
    echo '  </grant></permissions>'
    echo '</dds>'
  } >"$name/permissions.xml"
  sign "$name/permissions.xml" "$name/permissions.p7s"
  cp ca/identity_ca.pem ca/permissions_ca.pem ca/governance.p7s "$name/"
done
echo "make_pki.sh: $out/{$(echo $participants | tr ' ' ,)} ($protection), CAs in $out/ca"
