#include "apps/explorer/private_dir.h"

#include <fmt/format.h>
#include <stdlib.h>

#include <cerrno>
#include <cstring>
#include <string>
#include <system_error>

#include "apps/explorer/api.h"

namespace lyapkit::explorer {

namespace fs = std::filesystem;

PrivateDir::PrivateDir() {
  std::error_code ec;
  const fs::path temp = fs::temp_directory_path(ec);
  if (ec)
    throw ApiError{500,
                   fmt::format("serve: no temp folder for a private folder: {}", ec.message())};
  std::string name = (temp / "lyapkit-serve-XXXXXX").string();
  if (::mkdtemp(name.data()) == nullptr)
    throw ApiError{500, fmt::format("serve: cannot create a private folder {}: {}", name,
                                    std::strerror(errno))};
  path_ = name;
}

PrivateDir::~PrivateDir() {
  std::error_code ec;
  fs::remove_all(path_, ec);  // never follows a link inside it: removes the link
}

}  // namespace lyapkit::explorer
