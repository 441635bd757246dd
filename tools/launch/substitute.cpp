#include "substitute.hpp"

#include <functional>

namespace dtrrt::launch {
namespace {

// Walks text, handing literal pieces and ${name} references to the callbacks; false (with the error) on an
// unclosed "${" or when on_name says stop.
bool scan(const std::string& text, const std::function<void(std::string_view)>& on_literal,
          const std::function<bool(const std::string&)>& on_name, std::string& error) {
  std::size_t pos = 0;
  while (pos < text.size()) {
    const std::size_t dollar = text.find('$', pos);
    if (dollar == std::string::npos) {
      on_literal(std::string_view(text).substr(pos));
      break;
    }
    on_literal(std::string_view(text).substr(pos, dollar - pos));
    if (text.compare(dollar, 3, "$${") == 0) {
      on_literal("${");
      pos = dollar + 3;
      continue;
    }
    if (text.compare(dollar, 2, "${") != 0) {
      on_literal("$");
      pos = dollar + 1;
      continue;
    }
    const std::size_t close = text.find('}', dollar + 2);
    if (close == std::string::npos) {
      error = "unclosed '${' in '" + text + "'";
      return false;
    }
    if (!on_name(text.substr(dollar + 2, close - dollar - 2))) return false;
    pos = close + 1;
  }
  return true;
}

}  // namespace

Expected<std::string> substitute(const std::string& text, const Variables& vars, const UnknownHints& hints) {
  std::string out, error;
  const auto on_literal = [&](std::string_view piece) { out += piece; };
  const auto on_name = [&](const std::string& name) {
    if (const auto it = vars.find(name); it != vars.end()) {
      out += it->second;
      return true;
    }
    const auto hint = hints.find(name);
    error = "unknown variable '${" + name + "}' in '" + text + "' (" +
            (hint != hints.end() ? hint->second : "define it under 'vars:' or pass --set " + name + "=...") +
            ")";
    return false;
  };
  if (!scan(text, on_literal, on_name, error)) return Expected<std::string>::failure(error);
  return out;
}

std::vector<std::string> referencedNames(const std::string& text) {
  std::vector<std::string> names;
  std::string error;
  scan(
      text, [](std::string_view) {},
      [&](const std::string& name) {
        names.push_back(name);
        return true;
      },
      error);
  return names;
}

}  // namespace dtrrt::launch
