// DDS Security files of a participant (--secure DIR): where they are, and whether they hold what the
// vendors' builtin plugins need. Both vendors only log a line and fail (or worse, start and never match)
// when a file is wrong, so the files are checked here first, each error naming the file.
#pragma once

#include <filesystem>
#include <string>

#include "dtrrt/expected.hpp"
#include "dtrrt/transport/options.hpp"

namespace dtrrt::transport::detail {

struct SecurityFiles {
  std::string identity_ca;  // absolute paths
  std::string permissions_ca;
  std::string governance;
  std::string permissions;
  std::string certificate;
  std::string private_key;
};

// The identity whose certificate the participant presents: secure_identity, else the participant's name.
inline std::string securityIdentity(const TransportOptions& o) {
  return o.secure_identity.empty() ? o.participant_name : o.secure_identity;
}

// The files of DIR's fixed layout (nothing is opened). Inline: the backends, static libraries linked after
// this one, use it too.
inline SecurityFiles securityFiles(const TransportOptions& o) {
  std::error_code ec;
  std::filesystem::path dir = std::filesystem::absolute(o.secure_dir, ec);
  if (ec) dir = o.secure_dir;
  dir = dir.lexically_normal();
  auto in = [&](const std::string& name) { return (dir / name).string(); };
  const std::string id = securityIdentity(o);
  return {in("identity_ca.pem"), in("permissions_ca.pem"), in("governance.p7s"),
          in("permissions.p7s"), in(id + ".pem"),          in(id + ".key")};
}

// Every file is there and readable; the certificates and the key parse; the node's certificate is signed by
// the identity CA, valid now, and its key is the certificate's; both documents are signed by the
// permissions CA; the permissions hold a grant for the certificate's subject.
Expected<void> checkSecurityFiles(const TransportOptions& options);

}  // namespace dtrrt::transport::detail
