// maxq-cli modes FILE.Inp --dataset TITLE [--select TEXT] [--save] [--json]
//
// Flex Mode Selection: ranks the bending modes of a flexible vehicle dataset (or of the vehicle
// a FLEX MODE SELECTION dataset names) by their modal gain from the engines to the gyro and the
// accelerometer, and prints the ranking table (--json: JSON). --select overrides the dataset's
// selection ("Largest 6", "List 1 3 5-7", "Band 1 8 Hz", "All"); --save writes it into the
// vehicle's Mode Selection line (the input file is rewritten atomically). Exit 0 ok, 1 input
// errors, 2 usage errors.
#include "commands.hpp"
#include "io/inp_file.hpp"
#include "project/flex_selection.hpp"

namespace maxq::cli {

int cmdModes(const Args& args, std::ostream& out, std::ostream& err) {
  const char* usage =
      "usage: maxq-cli modes FILE.Inp --dataset TITLE [--select TEXT] [--save] [--json]\n";
  ArgParser ap(args);
  const std::string title = ap.value("dataset"), select = ap.value("select");
  const bool save = ap.flag("save"), json = ap.flag("json");
  const auto pos = ap.positional();
  if (!ap.unused().empty()) {
    err << "maxq-cli modes: unknown option '" << ap.unused()[0] << "'\n" << usage;
    return 2;
  }
  if (pos.size() != 1 || title.empty()) {
    err << "maxq-cli modes: need an input file and --dataset\n" << usage;
    return 2;
  }
  if (save && select.empty()) {
    err << "maxq-cli modes: --save needs --select TEXT (the selection to write)\n" << usage;
    return 2;
  }
  Diagnostics diag;
  InpFile inp = readInpFile(pos[0], diag);
  if (diag.hasErrors()) {
    diag.print(err);
    return 1;
  }
  FlexRanking r;
  if (!rankModes(inp, title, select, r, diag)) {
    diag.print(err);
    return 1;
  }
  out << (json ? modeRankingJson(r.vehicle, r.ranks) + "\n" : modeRankingTable(r.vehicle, r.ranks));
  if (save) {
    if (!saveModeSelection(inp, pos[0], r, select, diag)) {
      diag.print(err);
      return 1;
    }
    if (!json)
      out << "saved 'Mode Selection : " << selectionText(r.vehicle.flex.selection) << "' in "
          << pos[0] << "\n";
  }
  diag.print(err);
  return 0;
}

}  // namespace maxq::cli
