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
#   - the world may write mitl/obs/*, mitl/control and mitl/task_reply and read mitl/dec/*,
#     mitl/status/* and mitl/task; robot N may write only mitl/dec/N and mitl/status/N, and
#     read only mitl/obs/N and mitl/control (the relay pattern of docs/design.md §3a, enforced
#     by the middleware); the operator (`mitl task --security OUT_DIR`, an identity made for
#     every scenario) may write only mitl/task and read only mitl/task_reply.
set -euo pipefail
[[ $# -ge 2 ]] || { echo "usage: $0 OUT_DIR SCENARIO.yaml | OUT_DIR world R0 R1 ..." >&2; exit 2; }
out="$1"; shift
command -v openssl >/dev/null || { echo "make_pki: openssl not installed (apt-get install openssl)" >&2; exit 2; }
names=()
if [[ $# -eq 1 && -f "$1" ]]; then
  # The robots of a scenario: the keys under "robots:" (two-space indent), as mitl reads them.
  mapfile -t robots < <(awk '/^robots:/ {in_r=1; next} /^[^ #]/ {in_r=0} in_r && /^  [A-Za-z0-9_]+:/ {sub(":.*", "", $1); print $1}' "$1")
  [[ ${#robots[@]} -gt 0 ]] || { echo "make_pki: $1: no robots found" >&2; exit 2; }
  names=(world "${robots[@]}" operator)
else
  names=("$@")
fi
for n in "${names[@]}"; do
  [[ "$n" =~ ^[A-Za-z0-9_]+$ ]] || { echo "make_pki: '$n' is not a plain name" >&2; exit 2; }
done
mkdir -p "$out"
cd "$out"
umask 077
# RFC 2253 order, CN first (shared/notes/dds.md); the world's subject also carries an OU (below).
subject() { if [[ "$1" == world ]]; then echo "CN=world,OU=$world_ou,O=mitl,C=SE"; else echo "CN=$1,O=mitl,C=SE"; fi; }

# The first 47 bits of a participant's GUID prefix under DDS Security are those of SHA-256 over
# its certificate's subject (DER), and of two participants the one with the lower prefix starts
# the authentication handshake. Fast DDS 2.9.1 then offers DH key agreement in an encoding
# Cyclone 0.10 refuses (Fast-DDS#3802); Cyclone's own handshake request (ECDH) works both ways.
# So the world gets the highest prefix of the run: every agent starts its handshake with the
# world, and a Fast DDS world accepts Cyclone agents (mitl launch --transport mixed --security).
# Prints the 12 hex digits that order the prefix of certificate $1.
subject_hash() {
  python3 - "$1" <<'PY'
import hashlib, subprocess, sys
der = subprocess.check_output(["openssl", "x509", "-in", sys.argv[1], "-outform", "DER"])
def items(off, end):
    out = []
    while off < end:
        n, hl = der[off + 1], 2
        if n & 0x80:
            k = n & 0x7F
            n, hl = int.from_bytes(der[off + 2:off + 2 + k], "big"), 2 + k
        out.append((der[off], off, off + hl, off + hl + n))
        off += hl + n
    return out
cert = items(0, len(der))[0]
tbs = items(cert[2], cert[3])[0]
fields = items(tbs[2], tbs[3])
first = 1 if fields[0][0] == 0xA0 else 0  # [0] version
subject = fields[first + 4]  # serial, signature, issuer, validity, subject
print(hashlib.sha256(der[subject[1]:subject[3]]).hexdigest()[:12])
PY
}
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
certify() {  # certify NAME SUBJECT: key and certificate of one identity
  [[ -f "$1.key.pem" ]] || openssl ecparam -name prime256v1 -genkey -noout -out "$1.key.pem" 2>/dev/null
  openssl req -new -key "$1.key.pem" -out "$1.csr" -subj "$2" 2>/dev/null
  openssl x509 -req -in "$1.csr" -CA ca.pem -CAkey ca.key -CAcreateserial -out "$1.cert.pem" -days 3650 2>/dev/null
  rm -f "$1.csr"
}
highest=000000000000
for n in "${names[@]}"; do
  [[ "$n" == world ]] && continue
  certify "$n" "/C=SE/O=mitl/CN=$n"
  if command -v python3 >/dev/null; then
    h=$(subject_hash "$n.cert.pem")
    [[ "$h" > "$highest" ]] && highest=$h
  fi
done
world_ou=run
if [[ " ${names[*]} " == *" world "* ]]; then
  if command -v python3 >/dev/null; then
    for ((k = 0; ; ++k)); do
      world_ou="w$k"
      certify world "/C=SE/O=mitl/OU=$world_ou/CN=world"
      [[ "$(subject_hash world.cert.pem)" > "$highest" ]] && break
    done
  else
    echo "make_pki: python3 not found: the world's GUID prefix is not ordered last, so secure runs mixing Fast DDS and Cyclone may not come up" >&2
    certify world "/C=SE/O=mitl/OU=$world_ou/CN=world"
  fi
fi
for n in "${names[@]}"; do
  if [[ "$n" == world ]]; then
    pub=('mitl/obs/*' mitl/control mitl/task_reply); sub=('mitl/dec/*' 'mitl/status/*' mitl/task)
  elif [[ "$n" == operator ]]; then
    pub=(mitl/task); sub=(mitl/task_reply)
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
