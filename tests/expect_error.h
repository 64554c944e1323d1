// Shared test check: a call throws lyapkit::Error whose one-line message names the input.
#pragma once

#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "lib/error.h"

namespace lyapkit::test {

inline void expect_error(const std::function<void()>& f, const std::string& fragment) {
  try {
    f();
    ADD_FAILURE() << "no Error; wanted one containing: " << fragment;
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
  }
}

}  // namespace lyapkit::test
