// The message of the rfm::Error a call throws, for tests that check what a
// user is told.
#pragma once

#include <functional>
#include <string>

namespace rfm::test {

/// The what() of the rfm::Error `f` throws; "(no rfm::Error thrown)" when it
/// returns normally (any other exception propagates).
std::string message_of(const std::function<void()>& f);

}  // namespace rfm::test
