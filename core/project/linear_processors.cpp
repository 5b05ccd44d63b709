#include "project/linear_processors.hpp"

#include <algorithm>
#include <cctype>
#include <map>
#include <optional>
#include <regex>
#include <sstream>

#include "linear/interconnect.hpp"
#include "linear/transfer_function.hpp"

namespace maxq {

namespace {

constexpr auto kIcase = std::regex::ECMAScript | std::regex::icase;

std::string q(const std::string& s) { return "'" + s + "'"; }

std::string plural(long n, const char* word) {
  return std::to_string(n) + " " + word + (n == 1 ? "" : "s");
}

void report(Diagnostics& diag, const MaxqError& e, const SourceLocation& fallback) {
  Diagnostic d = e.toDiagnostic();
  if (!d.where.known()) d.where = fallback;
  diag.add(std::move(d));
}

// The last step of both dataset builders: stop if the lines already reported errors, else build
// the interconnection, reporting a build error at the title line.
bool buildReported(const Interconnection& ic, const Dataset& ds, Diagnostics& diag, int errorsBefore,
                   StateSpace& out) {
  if (diag.errorCount() > errorsBefore) return false;
  try {
    out = ic.build(ds.title, &diag, ds.titleWhere);
  } catch (const MaxqError& e) {
    report(diag, e, ds.titleWhere);
    return false;
  }
  return diag.errorCount() == errorsBefore;
}

// "Input 1 Name : Theta Error (rad)" / "Output 2 Name : ..." definitions, numbered 1..N in order.
struct SignalDefs {
  std::vector<Signal> inputs, outputs;
  std::vector<SourceLocation> inputAt, outputAt;
};

// Returns true when the line is a definition (handled, possibly with an error).
bool parseDefinition(const InpLine& line, DatasetReader& rd, SignalDefs& defs) {
  static const std::regex re(R"(^\s*(input|output)\s+(\d+)\s+name\s*$)", kIcase);
  std::smatch m;
  if (!line.hasColon || !std::regex_match(line.label, m, re)) return false;
  const bool input = equalsIgnoreCase(m[1].str(), "input");
  auto& list = input ? defs.inputs : defs.outputs;
  auto& at = input ? defs.inputAt : defs.outputAt;
  const long k = std::stol(m[2].str());
  const char* kind = input ? "Input" : "Output";
  if (k != static_cast<long>(list.size()) + 1) {
    std::ostringstream os;
    os << kind << " " << k << " defined out of order: expected " << kind << " " << list.size() + 1
       << " next (definitions are numbered 1, 2, 3, ... in order)";
    rd.diagnostics().error(rd.at(line), os.str());
    return true;
  }
  std::string text;
  if (!rd.text(line, text, std::string(input ? "the input" : "the output") + " name and unit")) {
    text = std::string(input ? "u" : "y") + std::to_string(k);
  }
  list.push_back(parseSignalText(text));
  at.push_back(rd.at(line));
  return true;
}

// Splits "<endpoints>, Gain" off a connection label; false (and an error) without ", Gain".
bool splitGainLabel(const InpLine& line, DatasetReader& rd, std::string& body) {
  static const std::regex re(R"(^(.*\S)\s*,\s*gain\s*$)", kIcase);
  std::smatch m;
  if (!line.hasColon || !std::regex_match(line.label, m, re)) {
    rd.diagnostics().error(rd.at(line), "connection " + q(trimCopy(line.text)) +
                                            " must end with ', Gain : <value>'");
    return false;
  }
  body = m[1].str();
  return true;
}

bool splitArrow(const std::string& body, std::string& from, std::string& to) {
  const size_t a = body.find("->");
  if (a == std::string::npos) return false;
  from = trimCopy(body.substr(0, a));
  to = trimCopy(body.substr(a + 2));
  return true;
}

std::string dataLineHint(bool tf) {
  return tf ? "expected 'TF k : name', 'Numerator : ...', 'Denominator : ...', a connection "
              "'Input i -> TF k, Gain : g', or 'Input i Name : name (unit)'"
            : "expected 'Subsystem <block> : <system title>', 'Matrix <block> : <matrix name>', a "
              "connection '<from> -> <to>, Gain : g', or 'Input i Name : name (unit)'";
}

// ---------------------------------------------------------------------------------------------
// SYSTEM OF TRANSFER FUNCTIONS

struct TfBlock {
  std::string name;
  TransferFunction tf;
  SourceLocation where;
  bool complete = false;
};

enum class TfEndKind { Input, Tf, Output };
struct TfEnd {
  TfEndKind kind;
  int index;          // 0-based
  std::string label;  // text in braces, "" when absent
};
struct TfLink {
  TfEnd from, to;
  double gain = 1.0;
  SourceLocation where;
};

std::optional<TfEnd> parseTfEnd(const std::string& text) {
  static const std::regex re(R"(^\s*(input|tf|output)\s+(\d+)\s*(\{([^}]*)\})?\s*$)", kIcase);
  std::smatch m;
  if (!std::regex_match(text, m, re)) return std::nullopt;
  TfEnd e;
  const std::string w = m[1].str();
  e.kind = equalsIgnoreCase(w, "input") ? TfEndKind::Input
           : equalsIgnoreCase(w, "tf")  ? TfEndKind::Tf
                                        : TfEndKind::Output;
  e.index = static_cast<int>(std::stol(m[2].str())) - 1;
  e.label = m[3].matched ? trimCopy(m[4].str()) : std::string();
  return e;
}

std::string tfEndText(const TfEnd& e) {
  const char* w = e.kind == TfEndKind::Input ? "Input" : e.kind == TfEndKind::Tf ? "TF" : "Output";
  return std::string(w) + " " + std::to_string(e.index + 1);
}

bool readPolynomial(DatasetReader& rd, const char* word, const TfBlock& b,
                    std::vector<double>& out) {
  const InpLine* l = rd.peek();
  const std::string what = std::string(word) + " coefficients of TF " + q(b.name) + ", highest power of s first";
  if (!l || !std::regex_search(l->label, std::regex(std::string("^\\s*") + word, kIcase))) {
    SourceLocation where = l ? rd.at(*l) : b.where;
    rd.diagnostics().error(where, std::string("expected '") + word + " : <" + what + ">' after the line of TF " +
                                      q(b.name) + (l ? ", found " + q(trimCopy(l->text)) : std::string(", found the end of the dataset")));
    return false;
  }
  rd.next(word);
  return rd.numbersAtLeast(*l, 1, out, what);
}

}  // namespace

Signal parseSignalText(const std::string& textIn) {
  const std::string text = trimCopy(textIn);
  if (!text.empty() && text.back() == ')') {
    int depth = 0;
    for (size_t i = text.size(); i-- > 0;) {
      if (text[i] == ')') ++depth;
      if (text[i] == '(' && --depth == 0) {
        const std::string name = trimCopy(text.substr(0, i));
        if (name.empty()) break;
        return {name, trimCopy(text.substr(i + 1, text.size() - i - 2))};
      }
    }
  }
  return {text, ""};
}

bool buildTransferFunctionSystem(const Dataset& ds, StateSpace& out, Diagnostics& diag) {
  const int errorsBefore = diag.errorCount();
  DatasetReader rd(ds, diag);
  std::vector<TfBlock> blocks;
  std::vector<TfLink> links;
  SignalDefs defs;

  // "Continuous" (the only supported kind) first.
  if (const InpLine* l = rd.peek(); l && !l->hasColon && l->label.find("->") == std::string::npos) {
    rd.next("Continuous");
    if (!equalsIgnoreCase(trimCopy(l->text), "Continuous")) {
      if (std::regex_search(l->text, std::regex("^\\s*discrete", kIcase)))
        diag.error(rd.at(*l), "discrete transfer-function systems are not supported: expected 'Continuous'");
      else
        diag.error(rd.at(*l), "expected 'Continuous' as the first line after the title, found " +
                                  q(trimCopy(l->text)));
    }
  } else {
    diag.error(l ? rd.at(*l) : ds.where, "expected 'Continuous' as the first line after the title" +
                                             (l ? ", found " + q(trimCopy(l->text)) : std::string()));
  }

  static const std::regex tfLine(R"(^\s*tf\s+(\d+)\s*$)", kIcase);
  while (!rd.atEnd()) {
    const InpLine& line = *rd.next("a line");
    std::smatch m;
    if (line.hasColon && std::regex_match(line.label, m, tfLine)) {
      TfBlock b;
      b.where = rd.at(line);
      const long k = std::stol(m[1].str());
      bool ok = true;
      if (k != static_cast<long>(blocks.size()) + 1) {
        diag.error(b.where, "TF " + std::to_string(k) + " defined out of order: expected TF " +
                                std::to_string(blocks.size() + 1) + " next (numbered 1, 2, 3, ... in order)");
        ok = false;
      }
      if (!rd.text(line, b.name, "the transfer function's name")) ok = false;
      if (ok && (b.name.find_first_of(". \t{}") != std::string::npos)) {
        diag.error(b.where, "TF name " + q(b.name) + " must be one word without '.', '{' or '}'");
        ok = false;
      }
      for (const auto& o : blocks)
        if (ok && o.name == b.name) {
          diag.error(b.where, "TF name " + q(b.name) + " is already used at line " + std::to_string(o.where.line));
          ok = false;
        }
      const bool n = readPolynomial(rd, "Numerator", b, b.tf.num);
      const bool d = n && readPolynomial(rd, "Denominator", b, b.tf.den);
      b.complete = ok && n && d;
      if (ok) blocks.push_back(std::move(b));
      continue;
    }
    if (parseDefinition(line, rd, defs)) continue;
    std::string from, to, body;
    if (line.label.find("->") != std::string::npos) {
      if (!splitGainLabel(line, rd, body)) continue;
      splitArrow(body, from, to);
      auto a = parseTfEnd(from), b = parseTfEnd(to);
      if (!a || a->kind == TfEndKind::Output) {
        diag.error(rd.at(line), "the source " + q(from) + " must be 'Input i' or 'TF k' (optionally followed by {label})");
        continue;
      }
      if (!b || b->kind == TfEndKind::Input) {
        diag.error(rd.at(line), "the destination " + q(to) + " must be 'TF k' or 'Output j' (optionally followed by {label})");
        continue;
      }
      std::vector<double> g;
      if (!rd.numbers(line, 1, g, "the gain")) continue;
      links.push_back({*a, *b, g[0], rd.at(line)});
      continue;
    }
    diag.error(rd.at(line), "unrecognised line " + q(trimCopy(line.text)) + ": " + dataLineHint(true));
  }

  // Realise the blocks and check the connection ends against the definitions.
  Interconnection ic;
  for (auto& b : blocks) {
    if (!b.complete) continue;
    try {
      ic.addBlock(realize(b.tf, b.name), b.name, b.where);
    } catch (const MaxqError& e) {
      report(diag, e, b.where);
      b.complete = false;
    }
  }
  if (defs.inputs.empty()) diag.error(ds.titleWhere, "transfer-function system " + q(ds.title) + " defines no inputs: add 'Input 1 Name : <name (unit)>'");
  if (defs.outputs.empty()) diag.error(ds.titleWhere, "transfer-function system " + q(ds.title) + " defines no outputs: add 'Output 1 Name : <name (unit)>'");
  for (const auto& s : defs.inputs) ic.addInput(s);
  for (const auto& s : defs.outputs) ic.addOutput(s);
  if (diag.errorCount() > errorsBefore) return false;

  auto checkEnd = [&](const TfEnd& e, const SourceLocation& where) {
    const int count = e.kind == TfEndKind::Input  ? static_cast<int>(defs.inputs.size())
                      : e.kind == TfEndKind::Tf   ? static_cast<int>(blocks.size())
                                                  : static_cast<int>(defs.outputs.size());
    const char* what = e.kind == TfEndKind::Input ? "input" : e.kind == TfEndKind::Tf ? "transfer function" : "output";
    if (e.index < 0 || e.index >= count) {
      diag.error(where, tfEndText(e) + " does not exist: the system has " + plural(count, what));
      return false;
    }
    if (e.kind == TfEndKind::Tf && !e.label.empty() && e.label != blocks[e.index].name) {
      diag.error(where, "TF " + std::to_string(e.index + 1) + " is " + q(blocks[e.index].name) +
                            ", not " + q(e.label));
      return false;
    }
    return true;
  };
  for (const auto& l : links) {
    if (!checkEnd(l.from, l.where) || !checkEnd(l.to, l.where)) continue;
    try {
      if (l.from.kind == TfEndKind::Input && l.to.kind == TfEndKind::Tf)
        ic.feedInput(l.from.index, l.to.index, 0, l.gain, l.where);
      else if (l.from.kind == TfEndKind::Input)
        ic.feedOutputFromInput(l.to.index, l.from.index, l.gain, l.where);
      else if (l.to.kind == TfEndKind::Tf)
        ic.connect(l.from.index, 0, l.to.index, 0, l.gain, l.where);
      else
        ic.feedOutput(l.to.index, l.from.index, 0, l.gain, l.where);
    } catch (const MaxqError& e) {
      report(diag, e, l.where);
    }
  }
  return buildReported(ic, ds, diag, errorsBefore, out);
}

bool processTransferFunctionsDataset(const Dataset& dataset, RunContext& ctx) {
  StateSpace sys;
  if (!buildTransferFunctionSystem(dataset, sys, *ctx.diag)) return false;
  ctx.logLine("Transfer Functions: " + dataset.title + " (" + plural(sys.nstates(), "state") + ", " +
              plural(sys.ninputs(), "input") + ", " + plural(sys.noutputs(), "output") + ")");
  return ctx.saveSystem(std::move(sys), dataset.titleWhere);
}

// ---------------------------------------------------------------------------------------------
// INTERCONNECTION OF SYSTEMS

namespace {

enum class EndKind { SystemInput, SystemOutput, Block };
struct End {
  EndKind kind = EndKind::Block;
  int block = -1;
  std::vector<int> index;  // 0-based
  std::string text;        // for messages
};

std::string listNames(const std::vector<std::string>& names) {
  if (names.empty()) return "it has none";
  std::string out = "it has: ";
  for (size_t k = 0; k < names.size() && k < 12; ++k) out += (k ? ", " : "") + q(names[k]);
  if (names.size() > 12) out += ", ... (" + std::to_string(names.size() - 12) + " more)";
  return out;
}

std::vector<int> span(int a, int b) {
  std::vector<int> v;
  for (int i = a; i <= b; ++i) v.push_back(i);
  return v;
}

// Parses one end of a connection; throws MaxqError at `where`.
End parseEnd(const std::string& textIn, bool source, const Interconnection& ic, int nin, int nout,
             const SourceLocation& where) {
  static const std::regex sys(R"(^\s*(input|output)\s+(\d+)(\s*-\s*(\d+))?\s*$)", kIcase);
  static const std::regex range(R"(^\s*(\d+)\s*-\s*(\d+)\s*$)");
  const std::string text = trimCopy(textIn);
  End e;
  e.text = text;
  std::smatch m;
  if (std::regex_match(text, m, sys)) {
    const bool input = equalsIgnoreCase(m[1].str(), "input");
    if (input != source)
      throw MaxqError(std::string("a system ") + (input ? "input" : "output") + " (" + q(text) +
                          ") cannot be the " + (source ? "source" : "destination") +
                          " of a connection", where);
    e.kind = input ? EndKind::SystemInput : EndKind::SystemOutput;
    const int a = std::stoi(m[2].str()), b = m[3].matched ? std::stoi(m[4].str()) : a;
    const int count = input ? nin : nout;
    if (b < a) throw MaxqError("empty range " + q(text) + ": the last index is smaller than the first", where);
    if (a < 1 || b > count)
      throw MaxqError(std::string(input ? "Input " : "Output ") + std::to_string(b > count ? b : a) +
                          " is not defined: the dataset defines " + plural(count, input ? "input" : "output") +
                          " (add '" + (input ? "Input " : "Output ") + std::to_string(count + 1) +
                          " Name : <name (unit)>')", where);
    e.index = span(a - 1, b - 1);
    return e;
  }
  const size_t dot = text.find('.');
  if (dot != std::string::npos) {
    const std::string blockName = trimCopy(text.substr(0, dot));
    const std::string rest = trimCopy(text.substr(dot + 1));
    const int b = ic.blockIndex(blockName);
    if (b >= 0) {
      const StateSpace& g = ic.block(b);
      const int count = source ? g.noutputs() : g.ninputs();
      const char* kind = source ? "output" : "input";
      e.block = b;
      if (rest == "*") {
        e.index = span(0, count - 1);
        return e;
      }
      if (std::regex_match(rest, m, range)) {
        const int a = std::stoi(m[1].str()), z = std::stoi(m[2].str());
        if (z < a) throw MaxqError("empty range " + q(text) + ": the last index is smaller than the first", where);
        if (a < 1 || z > count)
          throw MaxqError(q(blockName) + " " + kind + "s " + rest + " do not exist: " + q(blockName) +
                              " has " + plural(count, kind) + " (in " + q(text) + ")", where);
        e.index = span(a - 1, z - 1);
        return e;
      }
    }
  }
  // A single number: checked by the Interconnection call, whose message names both ends.
  if (dot != std::string::npos) {
    const int b = ic.blockIndex(trimCopy(text.substr(0, dot)));
    const std::string rest = trimCopy(text.substr(dot + 1));
    if (b >= 0 && !rest.empty() && std::all_of(rest.begin(), rest.end(), ::isdigit) && rest.size() < 9) {
      e.block = b;
      e.index = {std::stoi(rest) - 1};
      return e;
    }
  }
  const Interconnection::Port p = source ? ic.findOutput(text, where) : ic.findInput(text, where);
  e.block = p.block;
  e.index = {p.index};
  return e;
}

std::string endSizeText(const End& e, const Interconnection& ic) {
  std::ostringstream os;
  os << q(e.text) << " (" << plural(static_cast<long>(e.index.size()), "signal");
  if (e.kind == EndKind::Block) {
    const StateSpace& g = ic.block(e.block);
    os << " of " << q(ic.blockName(e.block)) << ", which has " << plural(g.ninputs(), "input")
       << " and " << plural(g.noutputs(), "output");
  }
  os << ")";
  return os.str();
}

void applyLink(Interconnection& ic, const End& from, const End& to, const Eigen::MatrixXd& M,
               const SourceLocation& where) {
  const bool fromInput = from.kind == EndKind::SystemInput, toOutput = to.kind == EndKind::SystemOutput;
  if (from.index.size() == 1 && to.index.size() == 1) {
    const double g = M(0, 0);
    if (!fromInput && !toOutput)
      ic.connect(from.block, from.index[0], to.block, to.index[0], g, where);
    else if (fromInput && !toOutput)
      ic.feedInput(from.index[0], to.block, to.index[0], g, where);
    else if (!fromInput)
      ic.feedOutput(to.index[0], from.block, from.index[0], g, where);
    else
      ic.feedOutputFromInput(to.index[0], from.index[0], g, where);
    return;
  }
  if (!fromInput && !toOutput) {
    ic.connectMatrix(from.block, from.index, to.block, to.index, M, where);
  } else if (fromInput && !toOutput) {
    ic.feedInputMatrix(from.index, to.block, to.index, M, where);
  } else if (!fromInput && toOutput) {
    ic.feedOutputMatrix(to.index, from.block, from.index, M, where);
  } else {
    for (size_t i = 0; i < to.index.size(); ++i)
      for (size_t j = 0; j < from.index.size(); ++j)
        if (M(static_cast<long>(i), static_cast<long>(j)) != 0.0)
          ic.feedOutputFromInput(to.index[i], from.index[j], M(static_cast<long>(i), static_cast<long>(j)), where);
  }
}

}  // namespace

bool buildInterconnectedSystem(const Dataset& ds, const QdrFile& qdr, StateSpace& out,
                               Diagnostics& diag) {
  const int errorsBefore = diag.errorCount();
  DatasetReader rd(ds, diag);
  Interconnection ic;
  SignalDefs defs;
  std::vector<const InpLine*> connections;
  static const std::regex blockLine(R"(^\s*(subsystem|matrix)\s+(\S+)\s*$)", kIcase);

  while (!rd.atEnd()) {
    const InpLine& line = *rd.next("a line");
    const SourceLocation at = rd.at(line);
    // Block lines split at the FIRST ':' so system titles may contain ':'.
    const size_t colon = line.text.find(':');
    std::smatch m;
    const std::string left = colon == std::string::npos ? std::string() : line.text.substr(0, colon);
    if (colon != std::string::npos && std::regex_match(left, m, blockLine)) {
      const bool isMatrix = equalsIgnoreCase(m[1].str(), "matrix");
      const std::string name = m[2].str();
      const std::string ref = trimCopy(line.text.substr(colon + 1));
      if (ref.empty()) {
        diag.error(at, std::string("expected the ") + (isMatrix ? "matrix name" : "system title") +
                           " after ':' for block " + q(name));
        continue;
      }
      StateSpace sys;
      if (isMatrix) {
        const NamedMatrix* mat = qdr.findMatrix(ref);
        if (!mat) {
          diag.error(at, "matrix " + q(ref) + " (block " + q(name) + ") is not in the systems file; " +
                             listNames(qdr.matrixNames()));
          continue;
        }
        sys = staticGain(mat->value, mat->name);
        for (size_t k = 0; k < mat->colNames.size() && k < sys.inputs.size(); ++k) sys.inputs[k].name = mat->colNames[k];
        for (size_t k = 0; k < mat->rowNames.size() && k < sys.outputs.size(); ++k) sys.outputs[k].name = mat->rowNames[k];
      } else {
        const StateSpace* s = qdr.findSystem(ref);
        if (!s) {
          diag.error(at, "system " + q(ref) + " (block " + q(name) + ") is not in the systems file; " +
                             listNames(qdr.systemTitles()));
          continue;
        }
        sys = *s;
      }
      try {
        ic.addBlock(std::move(sys), name, at);
      } catch (const MaxqError& e) {
        report(diag, e, at);
      }
      continue;
    }
    if (parseDefinition(line, rd, defs)) continue;
    if (line.label.find("->") != std::string::npos) {
      connections.push_back(&line);
      continue;
    }
    diag.error(at, "unrecognised line " + q(trimCopy(line.text)) + ": " + dataLineHint(false));
  }
  if (ic.numBlocks() == 0 && diag.errorCount() == errorsBefore)
    diag.error(ds.titleWhere, "interconnection " + q(ds.title) + " has no blocks: add 'Subsystem <block> : <system title>'");
  if (defs.inputs.empty()) diag.error(ds.titleWhere, "interconnection " + q(ds.title) + " defines no inputs: add 'Input 1 Name : <name (unit)>'");
  if (defs.outputs.empty()) diag.error(ds.titleWhere, "interconnection " + q(ds.title) + " defines no outputs: add 'Output 1 Name : <name (unit)>'");
  for (const auto& s : defs.inputs) ic.addInput(s);
  for (const auto& s : defs.outputs) ic.addOutput(s);

  static const std::regex via(R"(^(.*\S)\s+via\s+(\S.*)$)", kIcase);
  for (const InpLine* lp : connections) {
    const InpLine& line = *lp;
    const SourceLocation at = rd.at(line);
    std::string body, from, to;
    if (!splitGainLabel(line, rd, body)) continue;
    splitArrow(body, from, to);
    std::string matrixName;
    std::smatch m;
    if (std::regex_match(to, m, via)) {
      to = trimCopy(m[1].str());
      matrixName = trimCopy(m[2].str());
    }
    std::vector<double> g;
    if (!rd.numbers(line, 1, g, "the gain")) continue;
    try {
      const End a = parseEnd(from, true, ic, ic.numInputs(), ic.numOutputs(), at);
      const End b = parseEnd(to, false, ic, ic.numInputs(), ic.numOutputs(), at);
      Eigen::MatrixXd M;
      if (!matrixName.empty()) {
        const NamedMatrix* mat = qdr.findMatrix(matrixName);
        if (!mat) {
          diag.error(at, "matrix " + q(matrixName) + " is not in the systems file; " + listNames(qdr.matrixNames()));
          continue;
        }
        if (mat->value.rows() != static_cast<long>(b.index.size()) ||
            mat->value.cols() != static_cast<long>(a.index.size())) {
          std::ostringstream os;
          os << "matrix " << q(matrixName) << " is " << mat->value.rows() << "x" << mat->value.cols()
             << " but the link goes from " << endSizeText(a, ic) << " to " << endSizeText(b, ic)
             << " (it needs " << b.index.size() << "x" << a.index.size() << ")";
          diag.error(at, os.str());
          continue;
        }
        M = g[0] * mat->value;
      } else {
        if (a.index.size() != b.index.size()) {
          diag.error(at, "the ends have different sizes: " + endSizeText(a, ic) + " -> " +
                             endSizeText(b, ic) + "; link them one to one with equal ranges or " +
                             "through a matrix ('... via <matrix>, Gain : 1')");
          continue;
        }
        M = g[0] * Eigen::MatrixXd::Identity(static_cast<long>(a.index.size()), static_cast<long>(a.index.size()));
      }
      applyLink(ic, a, b, M, at);
    } catch (const MaxqError& e) {
      report(diag, e, at);
    }
  }
  return buildReported(ic, ds, diag, errorsBefore, out);
}

bool processInterconnectionDataset(const Dataset& dataset, RunContext& ctx) {
  StateSpace sys;
  if (!buildInterconnectedSystem(dataset, *ctx.qdr, sys, *ctx.diag)) return false;
  ctx.logLine("System Connection: " + dataset.title + " (" + plural(sys.nstates(), "state") + ", " +
              plural(sys.ninputs(), "input") + ", " + plural(sys.noutputs(), "output") + ")");
  return ctx.saveSystem(std::move(sys), dataset.titleWhere);
}

}  // namespace maxq
