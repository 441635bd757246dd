#include "substitute.hpp"

namespace dtrrt::launch {

Expected<std::string> substitute(const std::string& text, const Variables& vars) {
  std::string out;
  std::size_t pos = 0;
  while (pos < text.size()) {
    const std::size_t dollar = text.find('$', pos);
    if (dollar == std::string::npos) {
      out.append(text, pos);
      break;
    }
    out.append(text, pos, dollar - pos);
    if (text.compare(dollar, 3, "$${") == 0) {
      out += "${";
      pos = dollar + 3;
      continue;
    }
    if (text.compare(dollar, 2, "${") != 0) {
      out += '$';
      pos = dollar + 1;
      continue;
    }
    const std::size_t close = text.find('}', dollar + 2);
    if (close == std::string::npos) {
      return Expected<std::string>::failure("unclosed '${' in '" + text + "'");
    }
    const std::string name = text.substr(dollar + 2, close - dollar - 2);
    const auto it = vars.find(name);
    if (it == vars.end()) {
      return Expected<std::string>::failure("unknown variable '${" + name + "}' in '" + text +
                                            "' (define it under 'vars:' or pass --set " + name + "=...)");
    }
    out += it->second;
    pos = close + 1;
  }
  return out;
}

}  // namespace dtrrt::launch
