// Helpers shared by the analysis verbs (freq, margins, sigma, plot); defined in cmd_freq.cpp.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "linear/state_space.hpp"

namespace maxq::cli::analysis_verbs {

// Loads `path` and finds `title`; prints diagnostics to err and returns false on failure.
bool loadSystem(const std::string& verb, const std::string& path, const std::string& title,
                StateSpace& sys, std::ostream& err);
// --input / --output as 1-based indices (0-based in `index`); returns 0 ok, 1 out of range, 2 not a number.
int parseIndex(ArgParser& ap, const std::string& verb, const std::string& name, int count,
               int fallback, const std::string& title, int& index, std::ostream& err);
// --wmin --wmax --points (default logspace(-4, 2.5, 25000); --points at most 1e7, as the
// dataset's Frequency Range); returns 0 ok, 2 usage error.
int parseGrid(ArgParser& ap, const std::string& verb, std::vector<double>& w, std::ostream& err,
              bool* given = nullptr);
// common/parse_number.hpp: the value and the range in *why on failure.
bool parseInt(const std::string& s, int& v, std::string* why = nullptr);
bool parseDouble(const std::string& s, double& v, std::string* why = nullptr);
std::string g17(double v);

}  // namespace maxq::cli::analysis_verbs
