#include "common/option_check.hpp"

#include <cctype>

namespace maxq {

std::string withoutTypePrefix(const std::string& message) {
  // "<Type>.<field> = ..." -> "<field> = ...": a leading identifier followed by '.'.
  size_t i = 0;
  while (i < message.size() &&
         (std::isalnum(static_cast<unsigned char>(message[i])) || message[i] == '_'))
    ++i;
  if (i == 0 || i >= message.size() || message[i] != '.') return message;
  return message.substr(i + 1);
}

}  // namespace maxq
