// Small text helpers shared by the file readers.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "common/diagnostics.hpp"

namespace maxq {

// Lines of `text` split at "\n", "\r\n" or a lone "\r" (old Mac files); an empty text gives no
// lines, a last line without a line end is kept.
std::vector<std::string> splitLines(const std::string& text);
// The same with the limits of docs/limits.md: a line longer than `maxLineLength` is reported
// ("file:LINE: error: line is N characters long; the limit is M") and kept as an empty line (so
// the line numbers stay right and nothing of it is echoed); at most `maxLines` lines are split,
// the next one is reported and the rest ignored. Returns false when anything was reported.
bool splitLinesChecked(const std::string& text, const std::string& fileName, std::size_t maxLines,
                       std::size_t maxLineLength, Diagnostics& diag,
                       std::vector<std::string>& lines);
// Fields of `text` split at `separator`, each trimmed of blanks, tabs and '\r'; "a, ,b" gives
// {"a", "", "b"} and "" gives {""}.
std::vector<std::string> splitTrimmed(const std::string& text, char separator);
// Trimmed, every run of blanks and tabs inside replaced by one space: "  Nominal   Thrust " ->
// "Nominal Thrust".
std::string collapseBlanks(const std::string& s);
// The words of a value list, separated by blanks, tabs and commas (empty words dropped):
// "1, 2  3" -> {"1", "2", "3"}.
std::vector<std::string> splitValues(const std::string& text);

// `s` in single quotes for a message: at most `maxChars` bytes of it (then "..." and the length),
// control characters and bytes that are not UTF-8 written as \xNN, so a message never carries a
// whole hostile line or raw binary.
std::string quoteForMessage(std::string_view s, std::size_t maxChars = 60);
// A name (system title, signal, matrix, dataset) quoted for a message: quoteForMessage with room
// for a long title (200 bytes).
std::string quotedName(std::string_view name);
// "'a', 'b', 'c'": each name quotedName(), at most `maxShown` of them, then ", ... (N more)".
std::string quotedList(const std::vector<std::string>& names, std::size_t maxShown = 12);
// The names a file or system offers, for a "not found" message: "it has: 'a', 'b'" or
// "it has none".
std::string namesOnOffer(const std::vector<std::string>& names, std::size_t maxShown = 12);

// "1 output", "3 outputs", "0 states": the count and the noun, with an "s" unless the count is 1
// (`plural` when the noun does not take an "s").
std::string countOf(long long n, std::string_view noun, std::string_view plural = {});

// UTF-8 policy (docs/limits.md): input files are UTF-8 or ASCII; a UTF-8 byte order mark is
// accepted and removed; UTF-16 (byte order mark FF FE / FE FF, or NUL bytes) is rejected.
bool isValidUtf8(std::string_view s);
// Invalid UTF-8 sequences replaced by U+FFFD, so the result is valid UTF-8 (for JSON output).
std::string toValidUtf8(std::string_view s);
// Removes every leading UTF-8 byte order mark, then rejects UTF-16 and NUL bytes with an error at
// `fileName` (line of the first NUL). Returns false when it reported an error.
bool normalizeTextEncoding(std::string& text, const std::string& fileName, Diagnostics& diag);

// Reads a text input file with the policy of docs/limits.md: regular files only (no folder,
// FIFO or device such as /dev/zero, which are never opened), at most limits::kMaxFileBytes,
// then normalizeTextEncoding. Errors are reported at `namedAt` when known (the line of the
// dataset that names the file, the message then names the file) and else at the file.
// `what` names the file in messages ("input table", "systems file", ...).
bool readTextFile(const std::string& path, std::string& text, Diagnostics& diag,
                  const SourceLocation& namedAt = {}, const std::string& what = "file");

// The one set of small text helpers (ASCII case rules; blanks are std::isspace).
std::string trimCopy(const std::string& s);  // leading and trailing blanks removed
std::string upperCopy(const std::string& s);
std::string lowerCopy(const std::string& s);
bool equalsIgnoreCase(const std::string& a, const std::string& b);
bool startsWithIgnoreCase(const std::string& text, const std::string& prefix);
bool endsWithIgnoreCase(const std::string& text, const std::string& suffix);

}  // namespace maxq
