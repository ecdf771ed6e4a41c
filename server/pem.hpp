// PEM files checked with OpenSSL before gRPC sees them, so that each problem is reported with the file's name.
#pragma once

#include <optional>
#include <string>

namespace quadify::server {

// The file's contents; nullopt and `error` ("--tls-cert server.pem: cannot read: No such file…") when unreadable.
std::optional<std::string> read_pem_file(const std::string& flag, const std::string& path, std::string& error);

// True when `pem` holds at least one certificate and nothing malformed; else `error` names flag and path.
bool check_certificates(const std::string& pem, const std::string& flag, const std::string& path, std::string& error);

// True when `key_pem` is a private key and it belongs to the first certificate of `cert_pem`.
bool check_key_pair(const std::string& cert_pem, const std::string& cert_path, const std::string& key_pem,
                    const std::string& key_path, std::string& error);

}  // namespace quadify::server
