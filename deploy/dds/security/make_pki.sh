#!/usr/bin/env bash
# DDS Security for one run: a CA, an identity per process and the signed documents the Fast DDS
# built-in plugins need (PKI-DH authentication, Access-Permissions, AES-GCM-GMAC encryption).
#
#   deploy/dds/security/make_pki.sh OUT_DIR SCENARIO.yaml     (or: OUT_DIR world R0 R1 ...)
#
# Writes OUT_DIR/ca.pem, governance.p7s and, for the world and every robot N:
# N.cert.pem, N.key.pem (mode 600), N.permissions.p7s. Give the same OUT_DIR to every process
# (`--security OUT_DIR`; copy it to every host). The CA key (ca.key) signs the documents and
# can be deleted afterwards. On one host also give `--profile deploy/dds/security/secure_local.xml`:
# with the built-in transports Fast DDS 2.9.1 stalls about one secure launch in twelve (see there).
# What the documents say:
#   - only participants with a certificate of this CA join (unauthenticated ones are refused);
#   - every mitl topic is access controlled and its data encrypted;
#   - the world may write mitl/obs/* and mitl/control and read mitl/dec/* and mitl/status/*;
#     robot N may write only mitl/dec/N and mitl/status/N, and read only mitl/obs/N and
#     mitl/control (the relay pattern of docs/design.md §3a, enforced by the middleware).
set -euo pipefail
[[ $# -ge 2 ]] || { echo "usage: $0 OUT_DIR SCENARIO.yaml | OUT_DIR world R0 R1 ..." >&2; exit 2; }
out="$1"; shift
command -v openssl >/dev/null || { echo "make_pki: openssl not installed (apt-get install openssl)" >&2; exit 2; }
names=()
if [[ $# -eq 1 && -f "$1" ]]; then
  # The robots of a scenario: the keys under "robots:" (two-space indent), as mitl reads them.
  mapfile -t robots < <(awk '/^robots:/ {in_r=1; next} /^[^ #]/ {in_r=0} in_r && /^  [A-Za-z0-9_]+:/ {sub(":.*", "", $1); print $1}' "$1")
  [[ ${#robots[@]} -gt 0 ]] || { echo "make_pki: $1: no robots found" >&2; exit 2; }
  names=(world "${robots[@]}")
else
  names=("$@")
fi
for n in "${names[@]}"; do
  [[ "$n" =~ ^[A-Za-z0-9_]+$ ]] || { echo "make_pki: '$n' is not a plain name" >&2; exit 2; }
done
mkdir -p "$out"
cd "$out"
umask 077
subject() { echo "CN=$1,O=mitl,C=SE"; }  # RFC 2253 order, CN first (shared/notes/dds.md)
openssl ecparam -name prime256v1 -genkey -noout -out ca.key 2>/dev/null
openssl req -new -x509 -key ca.key -out ca.pem -days 3650 -subj "/C=SE/O=mitl/CN=mitl run CA" 2>/dev/null
now=$(date -u +%Y-%m-%dT%H:%M:%S)
later=$(date -u -d '+10 years' +%Y-%m-%dT%H:%M:%S)

# Domains 0..230, not 0..232: Cyclone DDS 0.10 refuses a governance or permissions document with a
# larger domain id ("Can not parse governance file"), so secure runs use domains up to 230.
cat > governance.xml <<GOV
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
      <rtps_protection_kind>NONE</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>false</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
GOV
openssl smime -sign -in governance.xml -text -out governance.p7s -signer ca.pem -inkey ca.key

topics() { for t in "$@"; do echo "            <topic>$t</topic>"; done; }
for n in "${names[@]}"; do
  openssl ecparam -name prime256v1 -genkey -noout -out "$n.key.pem" 2>/dev/null
  openssl req -new -key "$n.key.pem" -out "$n.csr" -subj "/C=SE/O=mitl/CN=$n" 2>/dev/null
  openssl x509 -req -in "$n.csr" -CA ca.pem -CAkey ca.key -CAcreateserial -out "$n.cert.pem" -days 3650 2>/dev/null
  rm -f "$n.csr"
  if [[ "$n" == world ]]; then
    pub=('mitl/obs/*' mitl/control); sub=('mitl/dec/*' 'mitl/status/*')
  else
    pub=("mitl/dec/$n" "mitl/status/$n"); sub=("mitl/obs/$n" mitl/control)
  fi
  cat > "$n.permissions.xml" <<PERM
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="$n">
      <subject_name>$(subject "$n")</subject_name>
      <validity><not_before>$now</not_before><not_after>$later</not_after></validity>
      <allow_rule>
        <domains><id_range><min>0</min><max>230</max></id_range></domains>
        <publish>
          <topics>
$(topics "${pub[@]}")
          </topics>
        </publish>
        <subscribe>
          <topics>
$(topics "${sub[@]}")
          </topics>
        </subscribe>
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
PERM
  openssl smime -sign -in "$n.permissions.xml" -text -out "$n.permissions.p7s" -signer ca.pem -inkey ca.key
done
chmod 644 ca.pem governance.p7s ./*.cert.pem ./*.permissions.p7s ./*.xml
echo "make_pki: $out: CA, governance and identities for ${names[*]}"
