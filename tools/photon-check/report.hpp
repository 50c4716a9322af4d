#pragma once
/// \file
/// photon-check's reports, each written from a `check_result` and nothing else: the readable text
/// (ending in PASS or FAIL, with the reasons and the likely causes) and JSON for graders who
/// script it (one object; its fields are listed in docs/conformance.md).
#include "check.hpp"

#include <string>

namespace photon::check {

/// The readable report; `quiet`: only the verdict and its reasons.
[[nodiscard]] std::string text_report(const check_result& r, bool quiet = false);

/// The result as one JSON object (UTF-8, numbers as JSON numbers, non-finite ones as null).
[[nodiscard]] std::string json_report(const check_result& r);

} // namespace photon::check
