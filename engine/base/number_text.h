// SPDX-License-Identifier: MIT
#pragma once
// Numbers as users read them: the shortest decimal that reads back to the same value, so a
// float 38.1 prints as "38.1", never "38.100002" (%g of the widened double) or "38.0999985".
#include <string>

namespace seed {

// Shortest round-trip text (std::to_chars): 0.04f -> "0.04", 1e-7 -> "1e-07", 3.0 -> "3".
// Non-finite values print as "inf", "-inf", "nan". Thread-safe, no locale.
std::string numberText(double value);
std::string numberText(float value);

// The double that the float's shortest text denotes (0.04f -> 0.04, not 0.03999999910593033),
// for JSON writers, which print doubles shortest; float(tidyFloat(f)) == f always.
double tidyFloat(float value);

// `value` rounded to `decimals` places after the point, trailing zeros (and a bare point)
// dropped: (12.50, 2) -> "12.5", (3.0, 1) -> "3". For timings and ratios in text reports.
std::string fixedText(double value, int decimals);

// `value` to `digits` significant digits, shortest form (%g): (50.00000000000001, 6) -> "50",
// (0.19999999999999998, 6) -> "0.2". For labels of computed values (plot ticks).
std::string significantText(double value, int digits);

}  // namespace seed
