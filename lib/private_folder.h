// A fresh private folder for the files one computation writes (gnuplot's script and data, the
// server's generated header): made by mkdtemp in the system temp folder (mode 0700, a name no one
// can guess or plant beforehand), and removed with everything in it when the handle goes,
// whatever the computation's end. Removal never follows a link inside it: it removes the link.
#pragma once

#include <filesystem>
#include <string>

namespace lyapkit {

class PrivateFolder {
 public:
  // `prefix` begins the folder's name (e.g. "lyapkit-plot"); `purpose` names what it is for in
  // the Error thrown when there is no temp folder or mkdtemp fails.
  PrivateFolder(const std::string& prefix, const std::string& purpose);
  ~PrivateFolder();
  PrivateFolder(const PrivateFolder&) = delete;
  PrivateFolder& operator=(const PrivateFolder&) = delete;

  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace lyapkit
