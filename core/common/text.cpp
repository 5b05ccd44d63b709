#include "common/text.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>

#include "common/limits.hpp"

namespace maxq {

std::vector<std::string> splitLines(const std::string& text) {
  std::vector<std::string> lines;
  Diagnostics none;
  splitLinesChecked(text, {}, static_cast<std::size_t>(-1), static_cast<std::size_t>(-1), none,
                    lines);
  return lines;
}

bool splitLinesChecked(const std::string& text, const std::string& fileName, std::size_t maxLines,
                       std::size_t maxLineLength, Diagnostics& diag,
                       std::vector<std::string>& lines) {
  lines.clear();
  bool ok = true;
  const char* p = text.data();
  const char* const end = p + text.size();
  while (p < end) {
    const char* e = p;
    while (e < end && *e != '\n' && *e != '\r') ++e;
    const std::size_t lineNo = lines.size() + 1;
    if (lineNo > maxLines) {
      diag.error({fileName, static_cast<int>(lineNo)},
                 "the file has more than " + std::to_string(maxLines) + " lines; the limit is " +
                     std::to_string(maxLines) +
                     " lines (docs/limits.md); the rest of the file is ignored");
      return false;
    }
    const std::size_t len = static_cast<std::size_t>(e - p);
    if (len > maxLineLength) {
      diag.error({fileName, static_cast<int>(lineNo)},
                 "line is " + std::to_string(len) + " characters long; the limit is " +
                     std::to_string(maxLineLength) + " characters per line (docs/limits.md)");
      lines.emplace_back();
      ok = false;
    } else {
      lines.emplace_back(p, len);
    }
    if (e < end) {
      if (*e == '\r') {
        ++e;
        if (e < end && *e == '\n') ++e;  // "\r\n"
      } else {
        ++e;  // "\n"
      }
    }
    p = e;
  }
  return ok;
}

namespace {
std::string trimmed(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return {};
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

// Length of the valid UTF-8 sequence at s[i], or 0 when it is not valid.
std::size_t utf8Length(std::string_view s, std::size_t i) {
  const auto u = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned char c = u(i);
  if (c < 0x80) return 1;
  std::size_t n = 0;
  unsigned int cp = 0;
  if (c >= 0xC2 && c <= 0xDF) {
    n = 2;
    cp = c & 0x1F;
  } else if (c >= 0xE0 && c <= 0xEF) {
    n = 3;
    cp = c & 0x0F;
  } else if (c >= 0xF0 && c <= 0xF4) {
    n = 4;
    cp = c & 0x07;
  } else
    return 0;
  if (i + n > s.size()) return 0;
  for (std::size_t k = 1; k < n; ++k) {
    if ((u(i + k) & 0xC0) != 0x80) return 0;
    cp = (cp << 6) | (u(i + k) & 0x3F);
  }
  if ((n == 3 && cp < 0x800) || (n == 4 && (cp < 0x10000 || cp > 0x10FFFF)) ||
      (cp >= 0xD800 && cp <= 0xDFFF))
    return 0;
  return n;
}
}  // namespace

std::string collapseBlanks(const std::string& s) {
  std::string out;
  bool blank = false;
  for (char c : trimCopy(s)) {
    if (c == ' ' || c == '\t') {
      blank = true;
    } else {
      if (blank && !out.empty()) out += ' ';
      blank = false;
      out += c;
    }
  }
  return out;
}

std::vector<std::string> splitValues(const std::string& text) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : text) {
    if (c == ' ' || c == '\t' || c == ',') {
      if (!cur.empty()) out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) out.push_back(cur);
  return out;
}

std::vector<std::string> splitTrimmed(const std::string& text, char separator) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : text) {
    if (c == separator) {
      out.push_back(trimmed(cur));
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(trimmed(cur));
  return out;
}

std::string quoteForMessage(std::string_view s, std::size_t maxChars) {
  std::string out = "'";
  std::size_t i = 0;
  while (i < s.size() && i < maxChars) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    const std::size_t n = utf8Length(s, i);
    if (n == 1 && c >= 0x20 && c != 0x7F) {
      out += static_cast<char>(c);
      ++i;
    } else if (n > 1) {
      out.append(s.substr(i, n));
      i += n;
    } else {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02X", c);
      out += buf;
      ++i;
    }
  }
  if (i < s.size())
    out += "...' (" + std::to_string(s.size()) + " characters)";
  else
    out += "'";
  return out;
}

bool isValidUtf8(std::string_view s) {
  for (std::size_t i = 0; i < s.size();) {
    const std::size_t n = utf8Length(s, i);
    if (n == 0) return false;
    i += n;
  }
  return true;
}

std::string toValidUtf8(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (std::size_t i = 0; i < s.size();) {
    const std::size_t n = utf8Length(s, i);
    if (n == 0) {
      out += "\xEF\xBF\xBD";  // U+FFFD REPLACEMENT CHARACTER
      ++i;
    } else {
      out.append(s.substr(i, n));
      i += n;
    }
  }
  return out;
}

bool normalizeTextEncoding(std::string& text, const std::string& fileName, Diagnostics& diag) {
  // Every leading BOM (a file saved twice with one, found by fuzz_inp): a BOM left in the text
  // would be the start of the first line, and a rewrite of the file would then lose it.
  std::size_t bom = 0;
  while (text.compare(bom, 3, "\xEF\xBB\xBF") == 0) bom += 3;
  text.erase(0, bom);
  // The UTF-16 marks are looked for after the UTF-8 ones (fuzz_inp, CI of 2026-12-24: a UTF-8 BOM
  // then FF FE was read as text whose rewrite, without the BOM, was then refused as UTF-16).
  // Normalizing is thereby idempotent: its output starts with neither mark.
  if (text.size() >= 2 &&
      ((text[0] == '\xFF' && text[1] == '\xFE') || (text[0] == '\xFE' && text[1] == '\xFF'))) {
    diag.error({fileName, 1},
               std::string("the file is UTF-16 text (") + (text[0] == '\xFF' ? "little" : "big") +
                   " endian byte order mark); MaxQ reads UTF-8 or ASCII text: save it as UTF-8");
    return false;
  }
  const std::size_t nul = text.find('\0');
  if (nul != std::string::npos) {
    int line = 1;
    for (std::size_t k = 0; k < nul; ++k)
      if (text[k] == '\n') ++line;
    diag.error({fileName, line},
               "the file contains a NUL byte: it is UTF-16 or binary data, not text; MaxQ reads "
               "UTF-8 or ASCII text");
    return false;
  }
  return true;
}

bool readTextFile(const std::string& path, std::string& text, Diagnostics& diag,
                  const SourceLocation& namedAt, const std::string& what) {
  text.clear();
  // "cannot open the input file for reading" (no such file) / "...: it is a folder, not a file".
  auto fail = [&](const std::string& why) {
    if (namedAt.known())
      diag.error(namedAt, "cannot open the " + what + " " + quoteForMessage(path, 200) +
                              " for reading: " + (why.empty() ? std::string("no such file") : why));
    else
      diag.error({path, 0}, "cannot open the " + what + " for reading" +
                                (why.empty() ? std::string() : ": " + why));
    return false;
  };
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0)
    return fail(errno == ENOENT ? std::string() : std::string(std::strerror(errno)));
  if (S_ISDIR(st.st_mode)) return fail("it is a folder, not a file");
  if (S_ISFIFO(st.st_mode)) return fail("it is a FIFO (named pipe), not a regular file");
  if (S_ISCHR(st.st_mode) || S_ISBLK(st.st_mode)) return fail("it is a device, not a regular file");
  if (!S_ISREG(st.st_mode)) return fail("it is not a regular file");
  if (static_cast<std::uintmax_t>(st.st_size) > limits::kMaxFileBytes)
    return fail("it has " + std::to_string(st.st_size) + " bytes; the limit is " +
                std::to_string(limits::kMaxFileBytes) + " bytes (1 GiB, docs/limits.md)");
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return fail(std::strerror(errno));
  struct stat fst {};
  if (::fstat(fd, &fst) != 0 || !S_ISREG(fst.st_mode)) {
    ::close(fd);
    return fail("it is not a regular file");
  }
  text.resize(static_cast<std::size_t>(fst.st_size));
  std::size_t got = 0;
  char buf[65536];
  while (true) {
    const ssize_t n = got < text.size() ? ::read(fd, text.data() + got, text.size() - got)
                                        : ::read(fd, buf, sizeof buf);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      ::close(fd);
      text.clear();
      return fail(std::strerror(err));
    }
    if (n == 0) break;
    if (got >= text.size()) text.append(buf, static_cast<std::size_t>(n));  // the file grew
    got += static_cast<std::size_t>(n);
    if (got > limits::kMaxFileBytes) {
      ::close(fd);
      text.clear();
      return fail("it has more than " + std::to_string(limits::kMaxFileBytes) +
                  " bytes; the limit is " + std::to_string(limits::kMaxFileBytes) +
                  " bytes (1 GiB, docs/limits.md)");
    }
  }
  ::close(fd);
  text.resize(got);
  return normalizeTextEncoding(text, path, diag);
}

std::string trimCopy(const std::string& s) {
  size_t b = 0, e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
  return s.substr(b, e - b);
}

std::string upperCopy(const std::string& s) {
  std::string out = s;
  for (auto& c : out) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return out;
}

bool equalsIgnoreCase(const std::string& a, const std::string& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(a[i])) !=
        std::tolower(static_cast<unsigned char>(b[i])))
      return false;
  return true;
}

std::string lowerCopy(const std::string& s) {
  std::string out = s;
  for (auto& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

bool endsWithIgnoreCase(const std::string& text, const std::string& suffix) {
  return text.size() >= suffix.size() &&
         equalsIgnoreCase(text.substr(text.size() - suffix.size()), suffix);
}

bool startsWithIgnoreCase(const std::string& text, const std::string& prefix) {
  return text.size() >= prefix.size() && equalsIgnoreCase(text.substr(0, prefix.size()), prefix);
}

std::string quotedName(std::string_view name) { return quoteForMessage(name, 200); }

std::string quotedList(const std::vector<std::string>& names, std::size_t maxShown) {
  std::string out;
  for (std::size_t k = 0; k < names.size() && k < maxShown; ++k)
    out += (k ? ", " : "") + quotedName(names[k]);
  if (names.size() > maxShown)
    out += ", ... (" + std::to_string(names.size() - maxShown) + " more)";
  return out;
}

std::string namesOnOffer(const std::vector<std::string>& names, std::size_t maxShown) {
  return names.empty() ? "it has none" : "it has: " + quotedList(names, maxShown);
}

std::string countOf(long long n, std::string_view noun, std::string_view plural) {
  std::string out = std::to_string(n) + " ";
  if (n == 1)
    out += noun;
  else if (!plural.empty())
    out += plural;
  else
    out += std::string(noun) + "s";
  return out;
}

}  // namespace maxq
