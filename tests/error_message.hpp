// What the tests ask of vismo's errors: the message of what a call throws,
// and that it names what the user must look at.
#pragma once

#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "vismo/error.hpp"

namespace vismo_test {

/// The message of the E that `call` throws, or "" when it throws nothing
/// (another exception propagates, failing the test).
template <class E = vismo::Error>
std::string message_of(const std::function<void()>& call) {
  try {
    call();
  } catch (const E& e) {
    return e.what();
  }
  return "";
}

/// `call` throws a vismo::Error whose message contains `what`.
inline void expect_error_naming(const std::function<void()>& call, const std::string& what) {
  const std::string message = message_of(call);
  if (message.empty())
    ADD_FAILURE() << "no vismo::Error; expected one naming '" << what << "'";
  else
    EXPECT_NE(message.find(what), std::string::npos) << "does not name '" << what << "': " << message;
}

}  // namespace vismo_test
