// SPDX-License-Identifier: MIT
#pragma once
// Expected failures (bad files, bad session fields, budgets) travel as values, not exceptions.
#include <string>
#include <utility>
#include <variant>

#include "engine/base/check.h"

namespace seed {

// A user-facing error: which file, which field (JSON pointer, header field, flag), and why.
struct Error {
  std::string file;
  std::string field;
  std::string reason;
  bool operator==(const Error&) const = default;
  // "file: field: reason", omitting empty parts.
  std::string message() const;
};

// Holds a T or an Error. Accessing the wrong alternative is a bug (SEED_CHECK).
template <typename T>
class [[nodiscard]] Result {
 public:
  Result(T value) : v_(std::move(value)) {}
  Result(Error error) : v_(std::move(error)) {}
  bool ok() const { return v_.index() == 0; }
  explicit operator bool() const { return ok(); }
  T& value() & {
    SEED_CHECK(ok());
    return std::get<0>(v_);
  }
  const T& value() const& {
    SEED_CHECK(ok());
    return std::get<0>(v_);
  }
  T&& value() && {
    SEED_CHECK(ok());
    return std::get<0>(std::move(v_));
  }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }
  const Error& error() const {
    SEED_CHECK(!ok());
    return std::get<1>(v_);
  }

 private:
  std::variant<T, Error> v_;
};

struct Ok {};  // the value of a Result that carries no data
using Status = Result<Ok>;
inline Status okStatus() { return Ok{}; }

inline std::string Error::message() const {
  std::string m;
  for (const std::string* part : {&file, &field, &reason}) {
    if (part->empty()) continue;
    if (!m.empty()) m += ": ";
    m += *part;
  }
  return m;
}

}  // namespace seed
