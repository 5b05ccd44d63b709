#include "project/linear_processors.hpp"

#include <algorithm>
#include <cctype>
#include <map>
#include <optional>
#include <sstream>

#include "common/limits.hpp"
#include "common/parse_number.hpp"
#include "common/scanner.hpp"
#include "common/text.hpp"

#include "linear/interconnect.hpp"
#include "linear/transfer_function.hpp"

namespace maxq {

namespace {

// Connection and definition lines are parsed by hand (common/scanner.hpp), not with std::regex,
// whose recursive matcher overflows the stack on lines of some 40,000 characters.

// A signal or block index as written ("Input 3", "TF 2", "Plant.1-4"): 0 .. limits::kMaxSignals,
// so no index can overflow an int; an index beyond the defined ones is reported by the caller.
bool parseIndex(std::string_view digits, long& out, std::string* why) {
  long long v = 0;
  if (!parseInteger(digits, 0LL, static_cast<long long>(limits::kMaxSignals), v, why)) return false;
  out = static_cast<long>(v);
  return true;
}

std::string trimRight(std::string_view s) {
  size_t e = s.size();
  while (e > 0 && (s[e - 1] == ' ' || s[e - 1] == '\t' || s[e - 1] == '\r')) --e;
  return std::string(s.substr(0, e));
}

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
bool buildReported(const Interconnection& ic, const Dataset& ds, Diagnostics& diag,
                   int errorsBefore, StateSpace& out) {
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
  // "(input|output) <digits> name", case-insensitive.
  if (!line.hasColon) return false;
  Scanner sc(line.label);
  std::string_view digits;
  const bool input = sc.word("input");
  if (!input && !sc.word("output")) return false;
  if (!(sc.blanks() && sc.digits(digits) && sc.blanks() && sc.word("name") && sc.end()))
    return false;
  auto& list = input ? defs.inputs : defs.outputs;
  auto& at = input ? defs.inputAt : defs.outputAt;
  const char* kind = input ? "Input" : "Output";
  long k = 0;
  std::string why;
  if (!parseIndex(digits, k, &why)) {
    rd.diagnostics().error(rd.at(line), std::string(kind) + " number: " + why);
    return true;
  }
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
  // "<body>, gain" (case-insensitive): the body is what precedes the last ','.
  const size_t comma = line.hasColon ? line.label.rfind(',') : std::string::npos;
  if (comma == std::string::npos ||
      !equalsIgnoreCase(trimCopy(line.label.substr(comma + 1)), "gain") ||
      trimCopy(line.label.substr(0, comma)).empty()) {
    rd.diagnostics().error(rd.at(line), "connection " + quoteForMessage(trimCopy(line.text), 120) +
                                            " must end with ', Gain : <value>'");
    return false;
  }
  body = trimRight(std::string_view(line.label).substr(0, comma));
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

bool readPolynomial(DatasetReader& rd, const char* word, const TfSystemBlock& b,
                    std::vector<double>& out, int& lineOut) {
  const InpLine* l = rd.peek();
  const std::string what = std::string(word) + " coefficients of TF " + quotedName(b.name) +
                           ", highest power of s first";
  if (!l || !startsWithWordIgnoreCase(l->label, word)) {
    SourceLocation where = l ? rd.at(*l) : b.where;
    rd.diagnostics().error(where, std::string("expected '") + word + " : <" + what +
                                      ">' after the line of TF " + quotedName(b.name) +
                                      (l ? ", found " + quotedName(trimCopy(l->text))
                                         : std::string(", found the end of the dataset")));
    return false;
  }
  rd.next(word);
  lineOut = l->line;
  if (!rd.numbersAtLeast(*l, 1, out, what)) return false;
  if (static_cast<long>(out.size()) > limits::kMaxTransferFunctionOrder + 1) {
    rd.diagnostics().error(
        rd.at(*l), std::string(word) + " of TF " + quotedName(b.name) + " has " +
                       std::to_string(out.size()) + " coefficients (order " +
                       std::to_string(out.size() - 1) + "); the limit is order " +
                       std::to_string(limits::kMaxTransferFunctionOrder) + " (docs/limits.md)");
    return false;
  }
  return true;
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

std::optional<TfEndpoint> parseTfEndpoint(const std::string& text, std::string* why) {
  std::string whyLocal;
  std::string& w = why ? *why : whyLocal;
  w.clear();
  Scanner sc(text);
  TfEndpoint e;
  if (sc.word("input"))
    e.kind = TfEndKind::Input;
  else if (sc.word("tf"))
    e.kind = TfEndKind::Tf;
  else if (sc.word("output"))
    e.kind = TfEndKind::Output;
  else
    return std::nullopt;
  std::string_view digits, label;
  if (!(sc.blanks() && sc.digits(digits))) return std::nullopt;
  sc.skipBlanks();
  if (sc.literal('{')) {
    if (!sc.until('}', label)) return std::nullopt;
    sc.literal('}');
    e.label = trimCopy(std::string(label));
  }
  if (!sc.end()) return std::nullopt;
  long k = 0;
  if (!parseIndex(digits, k, &w)) return std::nullopt;
  e.index = static_cast<int>(k) - 1;
  return e;
}

std::string tfEndpointText(const TfEndpoint& e) {
  const char* w = e.kind == TfEndKind::Input ? "Input" : e.kind == TfEndKind::Tf ? "TF" : "Output";
  return std::string(w) + " " + std::to_string(e.index + 1);
}

bool parseTransferFunctionSystem(const Dataset& ds, TfSystemSpec& spec, Diagnostics& diag) {
  const int errorsBefore = diag.errorCount();
  spec = {};
  DatasetReader rd(ds, diag);
  std::vector<TfSystemBlock>& blocks = spec.blocks;
  std::vector<TfSystemLink>& links = spec.links;
  SignalDefs defs;

  // "Continuous" (the only supported kind) first.
  if (const InpLine* l = rd.peek(); l && !l->hasColon && l->label.find("->") == std::string::npos) {
    rd.next("Continuous");
    if (!equalsIgnoreCase(trimCopy(l->text), "Continuous")) {
      if (startsWithWordIgnoreCase(l->text, "discrete"))
        diag.error(rd.at(*l),
                   "discrete transfer-function systems are not supported: expected 'Continuous'");
      else
        diag.error(rd.at(*l), "expected 'Continuous' as the first line after the title, found " +
                                  quotedName(trimCopy(l->text)));
    }
  } else {
    diag.error(l ? rd.at(*l) : ds.where,
               "expected 'Continuous' as the first line after the title" +
                   (l ? ", found " + quotedName(trimCopy(l->text)) : std::string()));
  }

  long totalOrder = 0;  // states of the realised blocks so far
  while (!rd.atEnd()) {
    const InpLine& line = *rd.next("a line");
    Scanner tfScan(line.label);
    std::string_view tfDigits;
    if (line.hasColon && tfScan.word("tf") && tfScan.blanks() && tfScan.digits(tfDigits) &&
        tfScan.end()) {
      TfSystemBlock b;
      b.where = rd.at(line);
      long k = 0;
      std::string why;
      bool ok = true;
      if (!parseIndex(tfDigits, k, &why)) {
        diag.error(b.where, "TF number: " + why);
        continue;
      }
      if (k != static_cast<long>(blocks.size()) + 1) {
        diag.error(b.where, "TF " + std::to_string(k) + " defined out of order: expected TF " +
                                std::to_string(blocks.size() + 1) +
                                " next (numbered 1, 2, 3, ... in order)");
        ok = false;
      }
      if (!rd.text(line, b.name, "the transfer function's name")) ok = false;
      if (ok && (b.name.find_first_of(". \t{}") != std::string::npos)) {
        diag.error(b.where,
                   "TF name " + quotedName(b.name) + " must be one word without '.', '{' or '}'");
        ok = false;
      }
      for (const auto& o : blocks)
        if (ok && o.name == b.name) {
          diag.error(b.where, "TF name " + quotedName(b.name) + " is already used at line " +
                                  std::to_string(o.where.line));
          ok = false;
        }
      const bool n = readPolynomial(rd, "Numerator", b, b.tf.num, b.numeratorLine);
      const bool d = n && readPolynomial(rd, "Denominator", b, b.tf.den, b.denominatorLine);
      b.complete = ok && n && d;
      if (d) totalOrder += static_cast<long>(b.tf.den.size()) - 1;
      if (ok && d && totalOrder > limits::kMaxStates) {
        diag.error(b.where, "TF " + std::to_string(k) + " brings the system to " +
                                std::to_string(totalOrder) + " states; the limit is " +
                                std::to_string(limits::kMaxStates) + " states (docs/limits.md)");
        ok = false;
      }
      if (ok && static_cast<int>(blocks.size()) >= limits::kMaxBlocks) {
        diag.error(b.where,
                   "TF " + std::to_string(k) + ": a transfer-function system has at most " +
                       std::to_string(limits::kMaxBlocks) + " transfer functions (docs/limits.md)");
        ok = false;
      }
      if (ok) blocks.push_back(std::move(b));
      continue;
    }
    if (parseDefinition(line, rd, defs)) continue;
    std::string from, to, body;
    if (line.label.find("->") != std::string::npos) {
      if (!splitGainLabel(line, rd, body)) continue;
      splitArrow(body, from, to);
      std::string whyA, whyB;
      auto a = parseTfEndpoint(from, &whyA), b = parseTfEndpoint(to, &whyB);
      if (!whyA.empty() || !whyB.empty()) {
        diag.error(rd.at(line), "index in " + quoteForMessage(!whyA.empty() ? from : to, 120) +
                                    ": " + (!whyA.empty() ? whyA : whyB));
        continue;
      }
      if (!a || a->kind == TfEndKind::Output) {
        diag.error(rd.at(line),
                   "the source " + quotedName(from) +
                       " must be 'Input i' or 'TF k' (optionally followed by {label})");
        continue;
      }
      if (!b || b->kind == TfEndKind::Input) {
        diag.error(rd.at(line),
                   "the destination " + quotedName(to) +
                       " must be 'TF k' or 'Output j' (optionally followed by {label})");
        continue;
      }
      std::vector<double> g;
      if (!rd.numbers(line, 1, g, "the gain")) continue;
      links.push_back({*a, *b, g[0], rd.at(line)});
      continue;
    }
    diag.error(rd.at(line), "unrecognised line " + quoteForMessage(trimCopy(line.text), 120) +
                                ": " + dataLineHint(true));
  }
  spec.inputs = std::move(defs.inputs);
  spec.outputs = std::move(defs.outputs);
  spec.inputAt = std::move(defs.inputAt);
  spec.outputAt = std::move(defs.outputAt);
  return diag.errorCount() == errorsBefore;
}

bool buildTransferFunctionSystem(const Dataset& ds, StateSpace& out, Diagnostics& diag) {
  const int errorsBefore = diag.errorCount();
  TfSystemSpec spec;
  parseTransferFunctionSystem(ds, spec, diag);
  std::vector<TfSystemBlock>& blocks = spec.blocks;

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
  if (spec.inputs.empty())
    diag.error(ds.titleWhere, "transfer-function system " + quotedName(ds.title) +
                                  " defines no inputs: add 'Input 1 Name : <name (unit)>'");
  if (spec.outputs.empty())
    diag.error(ds.titleWhere, "transfer-function system " + quotedName(ds.title) +
                                  " defines no outputs: add 'Output 1 Name : <name (unit)>'");
  for (const auto& s : spec.inputs) ic.addInput(s);
  for (const auto& s : spec.outputs) ic.addOutput(s);
  if (diag.errorCount() > errorsBefore) return false;

  auto checkEnd = [&](const TfEndpoint& e, const SourceLocation& where) {
    const int count = e.kind == TfEndKind::Input ? static_cast<int>(spec.inputs.size())
                      : e.kind == TfEndKind::Tf  ? static_cast<int>(blocks.size())
                                                 : static_cast<int>(spec.outputs.size());
    const char* what = e.kind == TfEndKind::Input ? "input"
                       : e.kind == TfEndKind::Tf  ? "transfer function"
                                                  : "output";
    if (e.index < 0 || e.index >= count) {
      diag.error(where,
                 tfEndpointText(e) + " does not exist: the system has " + plural(count, what));
      return false;
    }
    if (e.kind == TfEndKind::Tf && !e.label.empty() && e.label != blocks[e.index].name) {
      diag.error(where, "TF " + std::to_string(e.index + 1) + " is " +
                            quotedName(blocks[e.index].name) + ", not " + quotedName(e.label));
      return false;
    }
    return true;
  };
  for (const auto& l : spec.links) {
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
  ctx.logLine("Transfer Functions: " + dataset.title + " (" + plural(sys.nstates(), "state") +
              ", " + plural(sys.ninputs(), "input") + ", " + plural(sys.noutputs(), "output") +
              ")");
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

std::vector<int> span(int a, int b) {
  std::vector<int> v;
  for (int i = a; i <= b; ++i) v.push_back(i);
  return v;
}

// Parses one end of a connection; throws MaxqError at `where`.
End parseEnd(const std::string& textIn, bool source, const Interconnection& ic, int nin, int nout,
             const SourceLocation& where) {
  const std::string text = trimCopy(textIn);
  End e;
  e.text = text;
  // "(input|output) <a>[ - <b>]" and "<a> - <b>", case-insensitive.
  auto index = [&](std::string_view digits) {
    long v = 0;
    std::string why;
    if (!parseIndex(digits, v, &why))
      throw MaxqError("index in " + quoteForMessage(text, 120) + ": " + why, where);
    return static_cast<int>(v);
  };
  Scanner sc(text);
  std::string_view d1, d2;
  const bool input = sc.word("input");
  const bool output = !input && sc.word("output");
  bool hasRange = false, sysMatch = false;
  if ((input || output) && sc.blanks() && sc.digits(d1)) {
    sc.skipBlanks();
    if (sc.literal('-')) {
      sc.skipBlanks();
      hasRange = sc.digits(d2);
      sysMatch = hasRange && sc.end();
    } else {
      sysMatch = sc.end();
    }
  }
  if (sysMatch) {
    if (input != source)
      throw MaxqError(std::string("a system ") + (input ? "input" : "output") + " (" +
                          quotedName(text) + ") cannot be the " +
                          (source ? "source" : "destination") + " of a connection",
                      where);
    e.kind = input ? EndKind::SystemInput : EndKind::SystemOutput;
    const int a = index(d1), b = hasRange ? index(d2) : a;
    const int count = input ? nin : nout;
    if (b < a)
      throw MaxqError(
          "empty range " + quotedName(text) + ": the last index is smaller than the first", where);
    if (a < 1 || b > count)
      throw MaxqError(
          std::string(input ? "Input " : "Output ") + std::to_string(b > count ? b : a) +
              " is not defined: the dataset defines " + plural(count, input ? "input" : "output") +
              " (add '" + (input ? "Input " : "Output ") + std::to_string(count + 1) +
              " Name : <name (unit)>')",
          where);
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
      Scanner rs(rest);
      std::string_view r1, r2;
      if (rs.digits(r1) && (rs.skipBlanks(), rs.literal('-')) && (rs.skipBlanks(), rs.digits(r2)) &&
          rs.end()) {
        const int a = index(r1), z = index(r2);
        if (z < a)
          throw MaxqError(
              "empty range " + quotedName(text) + ": the last index is smaller than the first",
              where);
        if (a < 1 || z > count)
          throw MaxqError(quotedName(blockName) + " " + kind + "s " + rest +
                              " do not exist: " + quotedName(blockName) + " has " +
                              plural(count, kind) + " (in " + quotedName(text) + ")",
                          where);
        e.index = span(a - 1, z - 1);
        return e;
      }
    }
  }
  // A single number: checked by the Interconnection call, whose message names both ends.
  if (dot != std::string::npos) {
    const int b = ic.blockIndex(trimCopy(text.substr(0, dot)));
    const std::string rest = trimCopy(text.substr(dot + 1));
    if (b >= 0 && !rest.empty() && std::all_of(rest.begin(), rest.end(), ::isdigit) &&
        rest.size() < 9) {
      e.block = b;
      e.index = {index(rest) - 1};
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
  os << quotedName(e.text) << " (" << plural(static_cast<long>(e.index.size()), "signal");
  if (e.kind == EndKind::Block) {
    const StateSpace& g = ic.block(e.block);
    os << " of " << quotedName(ic.blockName(e.block)) << ", which has "
       << plural(g.ninputs(), "input") << " and " << plural(g.noutputs(), "output");
  }
  os << ")";
  return os.str();
}

void applyLink(Interconnection& ic, const End& from, const End& to, const Eigen::MatrixXd& M,
               const SourceLocation& where) {
  const bool fromInput = from.kind == EndKind::SystemInput,
             toOutput = to.kind == EndKind::SystemOutput;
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
          ic.feedOutputFromInput(to.index[i], from.index[j],
                                 M(static_cast<long>(i), static_cast<long>(j)), where);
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
  long totalStates = 0, totalInputs = 0, totalOutputs = 0;

  while (!rd.atEnd()) {
    const InpLine& line = *rd.next("a line");
    const SourceLocation at = rd.at(line);
    // Block lines split at the FIRST ':' so system titles may contain ':'.
    const size_t colon = line.text.find(':');
    const std::string left =
        colon == std::string::npos ? std::string() : line.text.substr(0, colon);
    // "(subsystem|matrix) <name>", case-insensitive.
    Scanner bs(left);
    std::string_view blockName;
    bool isMatrix = false;
    bool isBlock = false;
    if (colon != std::string::npos) {
      const bool isSubsystem = bs.word("subsystem");
      isMatrix = !isSubsystem && bs.word("matrix");
      isBlock = (isSubsystem || isMatrix) && bs.blanks() && bs.nonBlank(blockName) && bs.end();
    }
    if (isBlock) {
      const std::string name(blockName);
      const std::string ref = trimCopy(line.text.substr(colon + 1));
      if (ref.empty()) {
        diag.error(at, std::string("expected the ") + (isMatrix ? "matrix name" : "system title") +
                           " after ':' for block " + quotedName(name));
        continue;
      }
      StateSpace sys;
      if (isMatrix) {
        const NamedMatrix* mat = qdr.findMatrix(ref);
        if (!mat) {
          diag.error(at, "matrix " + quotedName(ref) + " (block " + quotedName(name) +
                             ") is not in the systems file; " + namesOnOffer(qdr.matrixNames()));
          continue;
        }
        sys = staticGain(mat->value, mat->name);
        for (size_t k = 0; k < mat->colNames.size() && k < sys.inputs.size(); ++k)
          sys.inputs[k].name = mat->colNames[k];
        for (size_t k = 0; k < mat->rowNames.size() && k < sys.outputs.size(); ++k)
          sys.outputs[k].name = mat->rowNames[k];
      } else {
        const StateSpace* s = qdr.findSystem(ref);
        if (!s) {
          diag.error(at, "system " + quotedName(ref) + " (block " + quotedName(name) +
                             ") is not in the systems file; " + namesOnOffer(qdr.systemTitles()));
          continue;
        }
        sys = *s;
      }
      // The limits of docs/limits.md, checked before anything of the block is built.
      if (ic.numBlocks() >= limits::kMaxBlocks) {
        diag.error(at, "block " + quotedName(name) + ": an interconnection has at most " +
                           std::to_string(limits::kMaxBlocks) + " blocks (docs/limits.md)");
        continue;
      }
      if (totalStates + sys.nstates() > limits::kMaxStates ||
          totalInputs + sys.ninputs() > limits::kMaxBlockSignals ||
          totalOutputs + sys.noutputs() > limits::kMaxBlockSignals) {
        diag.error(at, "block " + quotedName(name) + " brings the interconnection to " +
                           std::to_string(totalStates + sys.nstates()) + " states, " +
                           std::to_string(totalInputs + sys.ninputs()) + " block inputs and " +
                           std::to_string(totalOutputs + sys.noutputs()) +
                           " block outputs; the limits are " + std::to_string(limits::kMaxStates) +
                           " states and " + std::to_string(limits::kMaxBlockSignals) +
                           " block inputs and outputs (docs/limits.md)");
        continue;
      }
      totalStates += sys.nstates();
      totalInputs += sys.ninputs();
      totalOutputs += sys.noutputs();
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
    diag.error(at, "unrecognised line " + quoteForMessage(trimCopy(line.text), 120) + ": " +
                       dataLineHint(false));
  }
  if (ic.numBlocks() == 0 && diag.errorCount() == errorsBefore)
    diag.error(ds.titleWhere, "interconnection " + quotedName(ds.title) +
                                  " has no blocks: add 'Subsystem <block> : <system title>'");
  if (defs.inputs.empty())
    diag.error(ds.titleWhere, "interconnection " + quotedName(ds.title) +
                                  " defines no inputs: add 'Input 1 Name : <name (unit)>'");
  if (defs.outputs.empty())
    diag.error(ds.titleWhere, "interconnection " + quotedName(ds.title) +
                                  " defines no outputs: add 'Output 1 Name : <name (unit)>'");
  for (const auto& s : defs.inputs) ic.addInput(s);
  for (const auto& s : defs.outputs) ic.addOutput(s);

  // "<to> via <matrix>" (case-insensitive; the last " via " with text on both sides).
  auto splitVia = [](const std::string& text, std::string& to, std::string& matrix) {
    auto blank = [](char c) { return c == ' ' || c == '\t'; };
    for (size_t k = text.size() >= 3 ? text.size() - 3 : 0; k-- > 1;) {
      if (!blank(text[k - 1]) || k + 3 >= text.size() || !blank(text[k + 3])) continue;
      if (!equalsIgnoreCase(text.substr(k, 3), "via")) continue;
      const std::string left = trimCopy(text.substr(0, k)), right = trimCopy(text.substr(k + 3));
      if (left.empty() || right.empty()) continue;
      to = left;
      matrix = right;
      return true;
    }
    return false;
  };
  for (const InpLine* lp : connections) {
    const InpLine& line = *lp;
    const SourceLocation at = rd.at(line);
    std::string body, from, to;
    if (!splitGainLabel(line, rd, body)) continue;
    splitArrow(body, from, to);
    std::string matrixName, viaTo;
    if (splitVia(to, viaTo, matrixName)) to = viaTo;
    std::vector<double> g;
    if (!rd.numbers(line, 1, g, "the gain")) continue;
    try {
      const End a = parseEnd(from, true, ic, ic.numInputs(), ic.numOutputs(), at);
      const End b = parseEnd(to, false, ic, ic.numInputs(), ic.numOutputs(), at);
      Eigen::MatrixXd M;
      if (!matrixName.empty()) {
        const NamedMatrix* mat = qdr.findMatrix(matrixName);
        if (!mat) {
          diag.error(at, "matrix " + quotedName(matrixName) + " is not in the systems file; " +
                             namesOnOffer(qdr.matrixNames()));
          continue;
        }
        if (mat->value.rows() != static_cast<long>(b.index.size()) ||
            mat->value.cols() != static_cast<long>(a.index.size())) {
          std::ostringstream os;
          os << "matrix " << quotedName(matrixName) << " is " << mat->value.rows() << "x"
             << mat->value.cols() << " but the link goes from " << endSizeText(a, ic) << " to "
             << endSizeText(b, ic) << " (it needs " << b.index.size() << "x" << a.index.size()
             << ")";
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
        M = g[0] * Eigen::MatrixXd::Identity(static_cast<long>(a.index.size()),
                                             static_cast<long>(a.index.size()));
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
