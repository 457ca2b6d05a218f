#pragma once
// JSON scalars for the reports every stage writes.
//
// json_number: `significant` digits (1..17; 17 round-trips a double), or
// null when the value is not finite (JSON has no inf or nan).
// json_string: the text quoted, with quotes, backslashes and control
// characters escaped, so that a name, a path or a message can never break
// the document. Bytes >= 0x80 pass through (UTF-8 stays UTF-8).

#include <string>

namespace pullbounds::io {

std::string json_number(double value, int significant = 17);
std::string json_string(const std::string& text);

}  // namespace pullbounds::io
