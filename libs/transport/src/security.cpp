#include "security.hpp"

#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <vector>

namespace dtrrt::transport::detail {
namespace {

namespace fs = std::filesystem;

template <class T, auto Free>
struct Deleter {
  void operator()(T* p) const { Free(p); }
};
using Bio = std::unique_ptr<BIO, Deleter<BIO, BIO_free_all>>;
using Cert = std::unique_ptr<X509, Deleter<X509, X509_free>>;
using Key = std::unique_ptr<EVP_PKEY, Deleter<EVP_PKEY, EVP_PKEY_free>>;
using Store = std::unique_ptr<X509_STORE, Deleter<X509_STORE, X509_STORE_free>>;
using StoreCtx = std::unique_ptr<X509_STORE_CTX, Deleter<X509_STORE_CTX, X509_STORE_CTX_free>>;
using Pkcs7 = std::unique_ptr<PKCS7, Deleter<PKCS7, PKCS7_free>>;

const char* const kHint = " (scripts/make_pki.sh makes a directory with every file; see SECURITY.md)";

// The first OpenSSL error queued by this thread (the root cause), and the queue cleared.
std::string sslError() {
  const unsigned long e = ERR_get_error();
  char buf[256] = "no detail from OpenSSL";
  if (e != 0) ERR_error_string_n(e, buf, sizeof buf);
  ERR_clear_error();
  return buf;
}

Expected<Bio> openFile(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) return Error{path + " does not exist" + kHint};
  if (!fs::is_regular_file(path, ec)) return Error{path + " is not a regular file"};
  // fopen first: its errno says "Permission denied", where OpenSSL only says "system lib".
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) return Error{path + ": " + std::strerror(errno)};
  std::fclose(f);
  Bio bio(BIO_new_file(path.c_str(), "rb"));
  if (!bio) return Error{path + ": cannot be read (" + sslError() + ")"};
  return bio;
}

Expected<Cert> readCertificate(const std::string& path) {
  auto bio = openFile(path);
  if (!bio) return Error{bio.error()};
  Cert cert(PEM_read_bio_X509(bio.value().get(), nullptr, nullptr, nullptr));
  if (!cert) return Error{path + " is not a PEM certificate (" + sslError() + ")"};
  return cert;
}

Expected<Key> readKey(const std::string& path) {
  auto bio = openFile(path);
  if (!bio) return Error{bio.error()};
  // An empty password callback: a key with a passphrase fails here, with its reason, rather than prompting.
  auto noPassword = [](char*, int, int, void*) { return 0; };
  Key key(PEM_read_bio_PrivateKey(bio.value().get(), nullptr, noPassword, nullptr));
  if (!key) return Error{path + " is not an unencrypted PEM private key (" + sslError() + ")"};
  return key;
}

Expected<Store> storeOf(const std::string& caPath) {
  auto ca = readCertificate(caPath);
  if (!ca) return Error{ca.error()};
  Store store(X509_STORE_new());
  if (!store || X509_STORE_add_cert(store.get(), ca.value().get()) != 1) {
    return Error{caPath + ": cannot be used as a CA (" + sslError() + ")"};
  }
  return store;
}

// Verifies a clear-signed S/MIME document against the CA and returns its text.
Expected<std::string> readSignedDocument(const std::string& path, X509_STORE* store,
                                         const std::string& caPath) {
  auto bio = openFile(path);
  if (!bio) return Error{bio.error()};
  BIO* content = nullptr;
  Pkcs7 p7(SMIME_read_PKCS7(bio.value().get(), &content));
  Bio contentOwner(content);
  if (!p7) return Error{path + " is not an S/MIME signed document (" + sslError() + ")"};
  Bio out(BIO_new(BIO_s_mem()));
  if (PKCS7_verify(p7.get(), nullptr, store, content, out.get(), PKCS7_TEXT) != 1) {
    return Error{path + " is not signed by " + caPath + " (" + sslError() + ")"};
  }
  char* data = nullptr;
  const long n = BIO_get_mem_data(out.get(), &data);
  return std::string(data, static_cast<std::size_t>(std::max(0L, n)));
}

std::string subjectOf(X509* cert) {
  Bio out(BIO_new(BIO_s_mem()));
  X509_NAME_print_ex(out.get(), X509_get_subject_name(cert), 0, XN_FLAG_RFC2253);
  char* data = nullptr;
  const long n = BIO_get_mem_data(out.get(), &data);
  return std::string(data, static_cast<std::size_t>(std::max(0L, n)));
}

std::string trim(std::string s) {
  auto blank = [](unsigned char c) { return std::isspace(c) != 0; };
  s.erase(s.begin(), std::find_if_not(s.begin(), s.end(), blank));
  s.erase(std::find_if_not(s.rbegin(), s.rend(), blank).base(), s.end());
  return s;
}

// A distinguished name as its sorted "TYPE=value" parts, from RFC 2253 ("CN=a,O=b") or OpenSSL's one-line
// form ("/O=b/CN=a"): Cyclone compares the parts as a set. Escaped separators are not handled; such a name
// is refused here, with the names shown, rather than accepted wrongly.
std::vector<std::string> nameParts(const std::string& name) {
  std::vector<std::string> parts;
  const std::string t = trim(name);
  const char sep = !t.empty() && t.front() == '/' ? '/' : ',';
  std::size_t start = t.empty() || t.front() != '/' ? 0 : 1;
  while (start <= t.size()) {
    const std::size_t end = std::min(t.find(sep, start), t.size());
    std::string part = trim(t.substr(start, end - start));
    const auto eq = part.find('=');
    if (eq != std::string::npos) {
      std::string type = trim(part.substr(0, eq));
      std::transform(type.begin(), type.end(), type.begin(), [](unsigned char c) { return std::toupper(c); });
      parts.push_back(type + "=" + trim(part.substr(eq + 1)));
    }
    start = end + 1;
  }
  std::sort(parts.begin(), parts.end());
  return parts;
}

// Whether some <subject_name> of the permissions document names the certificate's subject.
bool hasGrantFor(const std::string& document, const std::string& subject) {
  const std::string open = "<subject_name>", close = "</subject_name>";
  const auto wanted = nameParts(subject);
  for (std::size_t at = document.find(open); at != std::string::npos; at = document.find(open, at + 1)) {
    const std::size_t from = at + open.size();
    const std::size_t to = document.find(close, from);
    if (to == std::string::npos) break;
    if (nameParts(document.substr(from, to - from)) == wanted) return true;
  }
  return false;
}

Expected<void> checkIdentity(const SecurityFiles& f, X509_STORE* identityStore) {
  auto cert = readCertificate(f.certificate);
  if (!cert) return Error{cert.error()};
  StoreCtx ctx(X509_STORE_CTX_new());
  if (!ctx || X509_STORE_CTX_init(ctx.get(), identityStore, cert.value().get(), nullptr) != 1) {
    return Error{f.certificate + ": cannot be verified (" + sslError() + ")"};
  }
  if (X509_verify_cert(ctx.get()) != 1) {
    return Error{f.certificate + " is not a valid certificate of " + f.identity_ca + " (" +
                 X509_verify_cert_error_string(X509_STORE_CTX_get_error(ctx.get())) + ")"};
  }
  auto key = readKey(f.private_key);
  if (!key) return Error{key.error()};
  if (X509_check_private_key(cert.value().get(), key.value().get()) != 1) {
    ERR_clear_error();
    return Error{f.private_key + " is not the private key of " + f.certificate};
  }
  return success();
}

}  // namespace

Expected<void> checkSecurityFiles(const TransportOptions& o) {
  std::error_code ec;
  if (!fs::is_directory(o.secure_dir, ec)) {
    return Error{"--secure: '" + o.secure_dir + "' is not a directory" + kHint};
  }
  const std::string id = securityIdentity(o);
  if (id.empty() || id.find('/') != std::string::npos || id.front() == '.') {
    return Error{"--secure-identity: '" + id + "' is not a file name in " + o.secure_dir};
  }
  const SecurityFiles f = securityFiles(o);
  auto identityStore = storeOf(f.identity_ca);
  if (!identityStore) return Error{"--secure: " + identityStore.error()};
  if (auto s = checkIdentity(f, identityStore.value().get()); !s) {
    return Error{"--secure: identity '" + id + "': " + s.error()};
  }
  auto permissionsStore = storeOf(f.permissions_ca);
  if (!permissionsStore) return Error{"--secure: " + permissionsStore.error()};
  auto governance = readSignedDocument(f.governance, permissionsStore.value().get(), f.permissions_ca);
  if (!governance) return Error{"--secure: " + governance.error()};
  auto permissions = readSignedDocument(f.permissions, permissionsStore.value().get(), f.permissions_ca);
  if (!permissions) return Error{"--secure: " + permissions.error()};
  auto cert = readCertificate(f.certificate);
  if (!cert) return Error{"--secure: " + cert.error()};
  const std::string subject = subjectOf(cert.value().get());
  if (!hasGrantFor(permissions.value(), subject)) {
    return Error{"--secure: " + f.permissions + " has no grant for '" + subject + "', the subject of " +
                 f.certificate};
  }
  return success();
}

}  // namespace dtrrt::transport::detail
