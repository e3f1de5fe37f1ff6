// error.h -- the one exception type for bad input and usage (exit status 2).
#pragma once

#include <stdexcept>
#include <string>

namespace lakecast {

/// Bad input or usage: a file, variable or option that is not what was expected.
/// The message names the file/variable/option, what was expected and what was found.
/// main() prints "lakecast: error: <what>" and exits with status 2. Any other
/// std::exception reaching main() is an internal failure (status 1).
class Error : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

}  // namespace lakecast
