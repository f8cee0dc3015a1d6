#pragma once
// `--secure DIR` for every program on the bus (server and clients): the
// participant's DDS Security set. Header-only, for programs that use CLI11.
#include "autodrone/dds/dds.hpp"

#include <CLI/CLI.hpp>

namespace autodrone::dds {

/// Adds `--secure DIR` to `app`; when given, every participant the program
/// creates authenticates with DIR's set (use_security), and a missing file is
/// a usage error naming it.
inline CLI::Option* add_secure_option(CLI::App& app) {
  return app.add_option_function<std::string>(
      "--secure",
      [](const std::string& dir) {
        try {
          use_security(dir);
        } catch (const Error& e) {
          throw CLI::ValidationError("--secure", e.what());
        }
      },
      "DDS Security: this participant's set (identity_ca.pem, permissions_ca.pem, governance.p7s, permissions.p7s, cert.pem, key.pem; "
      "bash tools/autodrone.sh pki OUT makes one)");
}

}  // namespace autodrone::dds
