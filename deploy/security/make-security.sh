#!/usr/bin/env bash
# Makes the DDS Security material of a Flydar deployment (deploy/dds/secure.xml uses it):
# an openssl CA, one certificate and key per identity of grants.txt, the governance document and
# one permissions document per identity, each signed by the CA with `openssl smime -sign`.
#
#   deploy/security/make-security.sh OUTDIR [--grants FILE] [--ca-name NAME] [--days N]
#
#   OUTDIR/ca/ca.key                      CA private key (keep it off the vehicle; mode 600)
#   OUTDIR/ca/identity_ca.pem             CA certificate (trust anchor for identities)
#   OUTDIR/ca/permissions_ca.pem          the same CA (signer of governance and permissions)
#   OUTDIR/governance.xml, governance.p7s
#   OUTDIR/identities/NAME/cert.pem, key.pem, permissions.xml, permissions.p7s
#
# Copy ca/*_ca.pem, governance.p7s and identities/NAME/ of the services a host runs to that host.
# --ca-name makes a distinct CA (tests use it for "a certificate from another CA"). Elliptic-curve
# keys (prime256v1) and SHA-256, as PKI-DH requires. Nothing here is ever committed: the material
# is generated where it is used (tests generate theirs at test time). Reruns reuse an existing CA.
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
grants="$here/grants.txt"
ca_name="Flydar CA"
days=3650
outdir=""
usage() { sed -n '2,18p' "$0" | sed 's/^# \{0,1\}//'; }
while [ $# -gt 0 ]; do
  case "$1" in
    --grants) grants=$2; shift 2 ;;
    --ca-name) ca_name=$2; shift 2 ;;
    --days) days=$2; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    -*) echo "make-security.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
    *) if [ -n "$outdir" ]; then echo "make-security.sh: one OUTDIR only" >&2; exit 2; fi; outdir=$1; shift ;;
  esac
done
if [ -z "$outdir" ]; then echo "make-security.sh: OUTDIR is required (see --help)" >&2; exit 2; fi
if [ ! -r "$grants" ]; then echo "make-security.sh: cannot read grants file '$grants'" >&2; exit 2; fi
command -v openssl >/dev/null || { echo "make-security.sh: openssl not found (apt-get install openssl)" >&2; exit 1; }

umask 077
mkdir -p "$outdir/ca" "$outdir/identities"
ca_key="$outdir/ca/ca.key"
ca_cert="$outdir/ca/identity_ca.pem"
org="Flydar"

# ---- CA ----
if [ ! -s "$ca_key" ] || [ ! -s "$ca_cert" ]; then
  openssl ecparam -name prime256v1 -genkey -noout -out "$ca_key" 2>/dev/null
  openssl req -x509 -new -key "$ca_key" -sha256 -days "$days" -subj "/O=$org/CN=$ca_name" \
    -addext "basicConstraints=critical,CA:TRUE" -addext "keyUsage=critical,digitalSignature,keyCertSign,cRLSign" \
    -out "$ca_cert"
fi
cp "$ca_cert" "$outdir/ca/permissions_ca.pem"
chmod 644 "$outdir/ca/identity_ca.pem" "$outdir/ca/permissions_ca.pem"

sign() {  # sign IN OUT: S/MIME (text/plain, clear-signed) by the CA
  openssl smime -sign -text -in "$1" -out "$2" -signer "$ca_cert" -inkey "$ca_key"
}

# Topic list ("imu,health", "*", "-") -> <topic> elements
topics_xml() {
  local list=$1 indent=$2 t
  [ "$list" = "-" ] && return 0
  IFS=',' read -r -a items <<<"$list"
  for t in "${items[@]}"; do
    printf '%s<topic>flydar/%s</topic>\n' "$indent" "$t"
  done
}

not_before=$(date -u -d '-1 day' +%Y-%m-%dT%H:%M:%S)
not_after=$(date -u -d "+$days days" +%Y-%m-%dT%H:%M:%S)

# ---- governance: every topic of every domain authenticated, access-controlled and encrypted ----
cat >"$outdir/governance.xml" <<GOV
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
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
GOV
sign "$outdir/governance.xml" "$outdir/governance.p7s"
chmod 644 "$outdir/governance.xml" "$outdir/governance.p7s"

# ---- one identity per line of the grants table ----
count=0
while read -r name host pubs subs extra; do
  case "$name" in ''|'#'*) continue ;; esac
  if [ -z "$subs" ] || [ -n "$extra" ]; then
    echo "make-security.sh: $grants: line for '$name' needs exactly NAME HOST PUBLISHES SUBSCRIBES" >&2; exit 2
  fi
  dir="$outdir/identities/$name"
  mkdir -p "$dir"
  openssl ecparam -name prime256v1 -genkey -noout -out "$dir/key.pem" 2>/dev/null
  openssl req -new -key "$dir/key.pem" -sha256 -subj "/O=$org/OU=$host/CN=$name" -out "$dir/cert.csr"
  openssl x509 -req -in "$dir/cert.csr" -CA "$ca_cert" -CAkey "$ca_key" -CAcreateserial \
    -CAserial "$outdir/ca/ca.srl" -sha256 -days "$days" -out "$dir/cert.pem" 2>/dev/null
  rm -f "$dir/cert.csr"
  subject=$(openssl x509 -in "$dir/cert.pem" -noout -subject -nameopt RFC2253 | sed 's/^subject=//')
  {
    cat <<PERM_HEAD
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="$name">
      <subject_name>$subject</subject_name>
      <validity>
        <not_before>$not_before</not_before>
        <not_after>$not_after</not_after>
      </validity>
      <allow_rule>
        <domains><id_range><min>0</min><max>232</max></id_range></domains>
PERM_HEAD
    if [ "$pubs" != "-" ]; then
      printf '        <publish>\n          <topics>\n'
      topics_xml "$pubs" '            '
      printf '          </topics>\n        </publish>\n'
    fi
    if [ "$subs" != "-" ]; then
      printf '        <subscribe>\n          <topics>\n'
      topics_xml "$subs" '            '
      printf '          </topics>\n        </subscribe>\n'
    fi
    cat <<PERM_TAIL
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
PERM_TAIL
  } >"$dir/permissions.xml"
  sign "$dir/permissions.xml" "$dir/permissions.p7s"
  chmod 644 "$dir/cert.pem" "$dir/permissions.xml" "$dir/permissions.p7s"
  chmod 600 "$dir/key.pem"
  count=$((count + 1))
done <"$grants"

echo "make-security.sh: CA '$ca_name' and $count identities in $outdir"
