#include "pem.hpp"

#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/x509.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <memory>
#include <sstream>

namespace quadify::server {
namespace {

struct BioFree {
  void operator()(BIO* bio) const { BIO_free(bio); }
};
struct X509Free {
  void operator()(X509* x) const { X509_free(x); }
};
struct KeyFree {
  void operator()(EVP_PKEY* key) const { EVP_PKEY_free(key); }
};
using Bio = std::unique_ptr<BIO, BioFree>;
using Certificate = std::unique_ptr<X509, X509Free>;
using PrivateKey = std::unique_ptr<EVP_PKEY, KeyFree>;

Bio memory_bio(const std::string& pem) { return Bio(BIO_new_mem_buf(pem.data(), static_cast<int>(pem.size()))); }

// OpenSSL's reason for the last failure, and the error queue cleared.
std::string openssl_reason() {
  const unsigned long code = ERR_peek_last_error();
  ERR_clear_error();
  if (code == 0) return "no PEM data found";
  const char* reason = ERR_reason_error_string(code);
  return reason != nullptr ? reason : "unknown OpenSSL error";
}

std::string named(const std::string& flag, const std::string& path) { return flag + " " + path; }

}  // namespace

std::optional<std::string> read_pem_file(const std::string& flag, const std::string& path, std::string& error) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    error = named(flag, path) + ": cannot read: " + std::strerror(errno);
    return std::nullopt;
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) {
    error = named(flag, path) + ": cannot read: " + std::strerror(errno);
    return std::nullopt;
  }
  return text.str();
}

bool check_certificates(const std::string& pem, const std::string& flag, const std::string& path, std::string& error) {
  ERR_clear_error();
  Bio bio = memory_bio(pem);
  int count = 0;
  while (Certificate cert{PEM_read_bio_X509(bio.get(), nullptr, nullptr, nullptr)}) ++count;
  const unsigned long last = ERR_peek_last_error();
  // Reading stops with "no start line" at the end of the data; anything else is a malformed certificate.
  const bool clean_end = last == 0 || ERR_GET_REASON(last) == PEM_R_NO_START_LINE;
  if (count == 0 || !clean_end) {
    error = named(flag, path) + ": not a PEM certificate file (" +
            (count == 0 && clean_end ? std::string("no certificate in it") : openssl_reason()) + ")";
    ERR_clear_error();
    return false;
  }
  ERR_clear_error();
  return true;
}

bool check_key_pair(const std::string& cert_pem, const std::string& cert_path, const std::string& key_pem,
                    const std::string& key_path, std::string& error) {
  ERR_clear_error();
  Bio key_bio = memory_bio(key_pem);
  PrivateKey key(PEM_read_bio_PrivateKey(key_bio.get(), nullptr, nullptr, nullptr));
  if (!key) {
    error = named("--tls-key", key_path) + ": not a PEM private key (" + openssl_reason() + ")";
    return false;
  }
  Bio cert_bio = memory_bio(cert_pem);
  Certificate cert(PEM_read_bio_X509(cert_bio.get(), nullptr, nullptr, nullptr));
  if (!cert || X509_check_private_key(cert.get(), key.get()) != 1) {
    ERR_clear_error();
    error = named("--tls-key", key_path) + ": this key does not belong to the certificate in " +
            named("--tls-cert", cert_path);
    return false;
  }
  return true;
}

}  // namespace quadify::server
