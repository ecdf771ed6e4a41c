#!/usr/bin/env bash
# Writes throwaway certificates for the TLS tests into DIR (made at test time, never checked in):
#   ca.pem ca.key            a CA
#   server.pem server.key    a server certificate from ca for 127.0.0.1, ::1 and localhost
#   client.pem client.key    a client certificate from ca (CN quadify-test-client)
#   other_ca.pem other_ca.key  a second CA, which signed nothing the server or client uses
#   other_client.pem other_client.key  a client certificate from other_ca
# usage: make_test_certs.sh DIR
set -euo pipefail
dir=$1
mkdir -p "$dir"
cd "$dir"
quiet() { "$@" 2>/dev/null; }

make_ca() {  # NAME
  quiet openssl req -x509 -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes -days 2 \
    -subj "/CN=quadify test $1" -keyout "$1.key" -out "$1.pem"
}
make_leaf() {  # NAME CA CN EXTENSIONS
  quiet openssl req -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes -subj "/CN=$3" \
    -keyout "$1.key" -out "$1.csr"
  printf '%s\n' "$4" >"$1.ext"
  quiet openssl x509 -req -in "$1.csr" -CA "$2.pem" -CAkey "$2.key" -CAcreateserial -days 2 \
    -extfile "$1.ext" -out "$1.pem"
  rm -f "$1.csr" "$1.ext"
}

make_ca ca
make_ca other_ca
make_leaf server ca localhost "subjectAltName=IP:127.0.0.1,IP:::1,DNS:localhost
extendedKeyUsage=serverAuth"
make_leaf client ca quadify-test-client "extendedKeyUsage=clientAuth"
make_leaf other_client other_ca quadify-other-client "extendedKeyUsage=clientAuth"
