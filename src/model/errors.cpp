#include "loopdyn/model/errors.hpp"

#include <fmt/format.h>

namespace loopdyn {

std::string located_message(const std::string& file, SourceLoc loc, const std::string& message) {
  const std::string name = file.size() > kMaxPathChars ? excerpt(file) : file;
  if (loc.line > 0) return fmt::format("{}:{}:{}: error: {}", name, loc.line, loc.col, message);
  return fmt::format("{}: error: {}", name, message);
}

std::string excerpt(std::string_view text, std::size_t max_chars) {
  const auto starts_char = [](char c) { return (static_cast<unsigned char>(c) & 0xC0) != 0x80; };
  std::size_t chars = 0, cut = text.size();
  for (std::size_t i = 0; i < text.size(); ++i)
    if (starts_char(text[i]) && chars++ == max_chars) cut = i;
  if (chars <= max_chars) return std::string(text);
  return fmt::format("{}... ({} characters)", text.substr(0, cut), chars);
}

void check_size(const char* function, const char* argument, size_t size, size_t expected, const char* what,
                bool may_be_empty) {
  if (size == expected || (may_be_empty && size == 0)) return;
  throw std::invalid_argument(fmt::format("{}: {} has {} entr{}, the model has {} {}{}", function, argument, size,
                                          size == 1 ? "y" : "ies", expected, what,
                                          may_be_empty ? " (or give none)" : ""));
}

std::string counted(long long n, const std::string& one, const std::string& many) {
  if (n == 1 || n == -1) return fmt::format("{} {}", n, one);
  if (many.empty()) return fmt::format("{} {}s", n, one);
  return fmt::format("{} {}", n, many);
}

void assertion_failed(const char* file, int line, const char* condition, const std::string& message) {
  std::string where = file;  // from the source tree's src/ or include/ on
  for (const char* top : {"/src/", "/include/", "/tools/"})
    if (const auto at = where.rfind(top); at != std::string::npos) {
      where = where.substr(at + 1);
      break;
    }
  throw std::logic_error(fmt::format("internal error: {}:{}: {} ({})", where, line, message, condition));
}

}  // namespace loopdyn
