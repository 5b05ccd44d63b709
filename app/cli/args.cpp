#include "commands.hpp"

namespace maxq::cli {

ArgParser::ArgParser(const Args& args) : m_args(args), m_used(args.size(), false) {}

bool ArgParser::flag(const std::string& name) {
  bool found = false;
  for (size_t i = 0; i < m_args.size(); ++i)
    if (m_args[i] == "--" + name) {
      m_used[i] = true;
      found = true;
    }
  return found;
}

std::string ArgParser::value(const std::string& name, const std::string& fallback) {
  std::string v = fallback;
  for (size_t i = 0; i + 1 < m_args.size(); ++i)
    if (m_args[i] == "--" + name) {
      m_used[i] = m_used[i + 1] = true;
      v = m_args[i + 1];
    }
  return v;
}

std::vector<std::string> ArgParser::values(const std::string& name) {
  std::vector<std::string> out;
  for (size_t i = 0; i + 1 < m_args.size(); ++i)
    if (m_args[i] == "--" + name) {
      m_used[i] = m_used[i + 1] = true;
      out.push_back(m_args[i + 1]);
      ++i;
    }
  return out;
}

bool ArgParser::has(const std::string& name) const {
  for (const auto& a : m_args)
    if (a == "--" + name) return true;
  return false;
}

std::vector<std::string> ArgParser::positional() const {
  std::vector<std::string> out;
  for (size_t i = 0; i < m_args.size(); ++i)
    if (!m_used[i] && !(m_args[i].size() > 2 && m_args[i].rfind("--", 0) == 0))
      out.push_back(m_args[i]);
  return out;
}

std::vector<std::string> ArgParser::unused() const {
  std::vector<std::string> out;
  for (size_t i = 0; i < m_args.size(); ++i)
    if (!m_used[i] && m_args[i].size() > 2 && m_args[i].rfind("--", 0) == 0)
      out.push_back(m_args[i]);
  return out;
}

}  // namespace maxq::cli
