#pragma once
// ${name} substitution in node-set strings: "$${" stands for a literal "${".
#include <map>
#include <string>

#include "dtrrt/expected.hpp"

namespace dtrrt::launch {

using Variables = std::map<std::string, std::string>;

// Replaces every ${name} with its value; an unknown name or an unclosed "${" is an error naming it.
Expected<std::string> substitute(const std::string& text, const Variables& vars);

}  // namespace dtrrt::launch
