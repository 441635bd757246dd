#pragma once
// ${name} substitution in node-set strings: "$${" stands for a literal "${".
#include <map>
#include <string>
#include <vector>

#include "dtrrt/expected.hpp"

namespace dtrrt::launch {

using Variables = std::map<std::string, std::string>;

// Why a name is not defined where it was used, e.g. "only per_robot nodes have it"; replaces the usual
// advice.
using UnknownHints = std::map<std::string, std::string>;

// Replaces every ${name} with its value; an unknown name or an unclosed "${" is an error naming it.
Expected<std::string> substitute(const std::string& text, const Variables& vars,
                                 const UnknownHints& hints = {});

// The names of the ${name} references in text, in order ("$${" and an unclosed "${" are not references).
std::vector<std::string> referencedNames(const std::string& text);

}  // namespace dtrrt::launch
