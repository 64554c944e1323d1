// A fresh private folder for the files one computation writes (codegen's header): made by
// mkdtemp (mode 0700, a name no one can guess or plant beforehand) in the system temp folder,
// and removed with everything in it when the handle goes, whatever the computation's end.
#pragma once

#include <filesystem>

namespace lyapkit::explorer {

class PrivateDir {
 public:
  // Throws ApiError 500 naming the temp folder when mkdtemp fails.
  PrivateDir();
  ~PrivateDir();
  PrivateDir(const PrivateDir&) = delete;
  PrivateDir& operator=(const PrivateDir&) = delete;

  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace lyapkit::explorer
