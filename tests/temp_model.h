// A model file (SPEC §8) written for a test from its text, removed at scope exit.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace lyapkit::test {

class TempModel {
 public:
  explicit TempModel(const std::string& text) {
    static int counter = 0;
    path_ =
        std::filesystem::temp_directory_path() /
        ("lyapkit_model_" + std::to_string(::getpid()) + "_" + std::to_string(counter++) + ".toml");
    std::ofstream(path_) << text;
  }
  ~TempModel() { std::filesystem::remove(path_); }
  TempModel(const TempModel&) = delete;
  TempModel& operator=(const TempModel&) = delete;
  std::string path() const { return path_.string(); }

 private:
  std::filesystem::path path_;
};

}  // namespace lyapkit::test
