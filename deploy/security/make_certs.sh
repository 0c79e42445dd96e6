#!/usr/bin/env bash
# DDS-Security for navint: a certificate authority, one identity per service, and the governance and
# permissions documents signed by that CA (Fast DDS's builtin PKI-DH authentication,
# Access-Permissions access control and AES-GCM-GMAC encryption; the OMG DDS-Security 1.1 formats).
#
# usage: deploy/security/make_certs.sh OUT_DIR [--ca-name NAME]
#
# OUT_DIR gets ca.pem (the identity and permissions CA; ca.key stays beside it — keep it off the
# service hosts), governance.p7s, and per role ROLE/cert.pem, ROLE/key.pem, ROLE/permissions.p7s.
# Point a service at it with NAVINT_SECURITY_DIR=OUT_DIR (or `navint run --secure OUT_DIR`); a
# service's role is its program's name without "navint-" (simulator, controller, visibility,
# recognizer, planner); the DDS tools (spy, record, view) use "viewer", navint run and replay "run".
#
# Governance: no unauthenticated participant joins; discovery, liveliness, metadata and data
# encrypted; read and write access controlled on every topic. Permissions: every role may read
# navint's topics; each writes only its own (the topic patterns start with "*" so a topic prefix,
# as the tests use, still matches). Requires the openssl command.
set -euo pipefail
[ $# -ge 1 ] || { sed -n '5,6p' "$0" | sed 's/^# \{0,1\}//' >&2; exit 2; }
out=$1; shift
ca_name="navint CA"
while [ $# -gt 0 ]; do
  case "$1" in
    --ca-name) ca_name=$2; shift 2 ;;
    *) echo "make_certs.sh: unknown option '$1'" >&2; exit 2 ;;
  esac
done
command -v openssl >/dev/null || { echo "make_certs.sh: needs the openssl command (Debian: openssl)" >&2; exit 1; }
mkdir -p "$out"
cd "$out"

# What each role publishes (subscribe: every navint topic).
declare -A publishes=(
  [simulator]="navint/world/map navint/world/agents navint/world/state navint/alerts"
  [controller]="navint/control/commands navint/control/acks navint/truth/labels"
  [visibility]="navint/visibility/views navint/control/acks"
  [recognizer]="navint/intent/low navint/control/acks"
  [planner]="navint/intent/high navint/alerts navint/control/acks"
  [viewer]=""
  [run]="navint/*"
)

openssl ecparam -name prime256v1 -genkey -noout -out ca.key 2>/dev/null
openssl req -x509 -new -key ca.key -sha256 -days 3650 -subj "/CN=$ca_name" -out ca.pem
sign() { openssl smime -sign -in "$1" -text -out "$2" -signer ca.pem -inkey ca.key; }

cat > governance.xml <<'XML'
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains><id_range><min>0</min><max>232</max></id_range></domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>ENCRYPT</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
XML
sign governance.xml governance.p7s

for role in "${!publishes[@]}"; do
  mkdir -p "$role"
  openssl ecparam -name prime256v1 -genkey -noout -out "$role/key.pem" 2>/dev/null
  openssl req -new -key "$role/key.pem" -subj "/CN=navint-$role" -out "$role/cert.csr"
  openssl x509 -req -in "$role/cert.csr" -CA ca.pem -CAkey ca.key -CAcreateserial -days 3650 -sha256 \
    -out "$role/cert.pem" 2>/dev/null
  rm "$role/cert.csr"
  publish=""
  for t in ${publishes[$role]}; do publish+="<topic>*$t</topic>"; done
  [ -n "$publish" ] && publish="<publish><topics>$publish</topics></publish>"
  cat > "$role/permissions.xml" <<XML
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="navint-$role">
      <subject_name>CN=navint-$role</subject_name>
      <validity><not_before>2020-01-01T00:00:00</not_before><not_after>2045-01-01T00:00:00</not_after></validity>
      <allow_rule>
        <domains><id_range><min>0</min><max>232</max></id_range></domains>
        $publish
        <subscribe><topics><topic>*navint/*</topic></topics></subscribe>
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
XML
  sign "$role/permissions.xml" "$role/permissions.p7s"
done
echo "make_certs.sh: CA '$ca_name' and identities for ${!publishes[*]} in $PWD"
