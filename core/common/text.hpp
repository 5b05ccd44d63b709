// Small text helpers shared by the file readers.
#pragma once

#include <string>
#include <vector>

namespace maxq {

// Lines of `text` split at '\n', with a trailing '\r' removed from each ("\r\n" files); a last
// line without '\n' is kept, an empty text gives no lines.
std::vector<std::string> splitLines(const std::string& text);
// Fields of `text` split at `separator`, each trimmed of blanks, tabs and '\r'; "a, ,b" gives
// {"a", "", "b"} and "" gives {""}.
std::vector<std::string> splitTrimmed(const std::string& text, char separator);

}  // namespace maxq
