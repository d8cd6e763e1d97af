// SPDX-License-Identifier: MIT
#pragma once
// Always-on invariant checks for bugs (never for user errors: those are Result<T>/Error).
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>

namespace seed::detail {
template <typename A, typename B>
[[noreturn]] void checkFailed(const char* file, int line, const char* expr, const A& a, const B& b) {
  std::ostringstream os;
  os << a << " vs " << b;
  std::fprintf(stderr, "%s:%d: SEED_CHECK(%s) failed: %s\n", file, line, expr, os.str().c_str());
  std::abort();
}
[[noreturn]] inline void checkFailed(const char* file, int line, const char* expr) {
  std::fprintf(stderr, "%s:%d: SEED_CHECK(%s) failed\n", file, line, expr);
  std::abort();
}
}  // namespace seed::detail

#define SEED_CHECK(cond)                                                 \
  do {                                                                   \
    if (!(cond)) ::seed::detail::checkFailed(__FILE__, __LINE__, #cond); \
  } while (0)
#define SEED_CHECK_OP(a, op, b)                                                                                  \
  do {                                                                                                           \
    const auto& seedA_ = (a);                                                                                    \
    const auto& seedB_ = (b);                                                                                    \
    if (!(seedA_ op seedB_)) ::seed::detail::checkFailed(__FILE__, __LINE__, #a " " #op " " #b, seedA_, seedB_); \
  } while (0)
#define SEED_CHECK_EQ(a, b) SEED_CHECK_OP(a, ==, b)
#define SEED_CHECK_LT(a, b) SEED_CHECK_OP(a, <, b)
#define SEED_CHECK_LE(a, b) SEED_CHECK_OP(a, <=, b)
#define SEED_CHECK_GE(a, b) SEED_CHECK_OP(a, >=, b)
