#include "lib/private_folder.h"

#include <fmt/format.h>
#include <stdlib.h>

#include <cerrno>
#include <cstring>
#include <system_error>

#include "lib/error.h"

namespace lyapkit {

namespace fs = std::filesystem;

PrivateFolder::PrivateFolder(const std::string& prefix, const std::string& purpose) {
  std::error_code ec;
  const fs::path temp = fs::temp_directory_path(ec);
  if (ec)
    throw Error(fmt::format("{}: no temp folder for a private folder: {}", purpose, ec.message()));
  std::string name = (temp / (prefix + "-XXXXXX")).string();
  if (::mkdtemp(name.data()) == nullptr)
    throw Error(fmt::format("{}: cannot create a private folder {}: {}", purpose, name,
                            std::strerror(errno)));
  path_ = name;
}

PrivateFolder::~PrivateFolder() {
  std::error_code ec;
  fs::remove_all(path_, ec);
}

}  // namespace lyapkit
