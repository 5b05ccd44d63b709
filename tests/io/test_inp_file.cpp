// The .Inp reader: datasets, titles, comments, "label : values", line numbers, diagnostics,
// verbatim rewrite, DatasetReader helpers and Fortran-style numbers.

#include "io/inp_file.hpp"
#include "test_support.hpp"

using namespace maxq;

namespace {

const char* kTwoDatasets =
    "Some text before the first dataset\n"                    // 1
    "FLIGHT VEHICLE INPUT DATA ......\n"                      // 2
    "Shuttle with RLB, Max-Q\n"                               // 3
    "! a comment\n"                                           // 4
    "Body Axes Output, Attitude=Euler Angles\n"               // 5
    "Vehicle Mass (slug), g (ft/sec^2) :  102567.  32.174\n"  // 6
    "\n"                                                      // 7
    "Time: t (sec) : 1.0d3, 2.5D-01\n"                        // 8
    "--------------------------------------\n"                // 9
    "between datasets\n"                                      // 10
    "MYSTERY DATASET ......\n"                                // 11
    "Kept as is\n"                                            // 12
    "  anything : 1 2 3\n"                                    // 13
    "------\n"                                                // 14
    "trailer line\n";                                         // 15

}  // namespace

class TestInpFile : public QObject {
  Q_OBJECT
 private slots:
  void inpHeaderRecognisesKeywordsAndRejectsDataLines();
  void inpNumbersFortranExponentsAndStrictness();
  void inpReaderSplitsDatasetsWithLineNumbers();
  void inpReaderRewriteIsVerbatimIncludingUnknownDatasets();
  void inpReaderCollectsAllStructuralErrors();
  void inpReaderMissingFileIsAnError();
  void datasetReaderTestHelpersReportWhatWasExpected();
};

void TestInpFile::inpHeaderRecognisesKeywordsAndRejectsDataLines() {
  MAXQ_VERIFY_EQ(headerKeyword("FLIGHT VEHICLE INPUT DATA ......"), "FLIGHT VEHICLE INPUT DATA");
  MAXQ_VERIFY_EQ(headerKeyword("BATCH MODE   INSTRUCTIONS ..."), "BATCH MODE INSTRUCTIONS");
  MAXQ_VERIFY_EQ(headerKeyword("STATE-SPACE SYSTEM ......"), "STATE-SPACE SYSTEM");
  MAXQ_VERIFY_EQ(headerKeyword("CONVERT TO MATLAB FORMAT ...."), "CONVERT TO MATLAB FORMAT");
  MAXQ_VERIFY_EQ(headerKeyword("Vehicle Mass ...... : 3"), "");
  MAXQ_VERIFY_EQ(headerKeyword("Lower case header ......"), "");
  MAXQ_VERIFY_EQ(headerKeyword("NO DOTS"), "");
  MAXQ_VERIFY_EQ(headerKeyword("TWO DOTS .."), "");
  MAXQ_VERIFY_EQ(headerKeyword("HEADER ... trailing text"), "");
  MAXQ_VERIFY_EQ(headerKeyword("   ......"), "");
}

void TestInpFile::inpNumbersFortranExponentsAndStrictness() {
  double v = 0;
  QVERIFY(parseNumber("102567.", v));
  MAXQ_VERIFY_EQ(v, 102567.0);
  QVERIFY(parseNumber("1.0d3", v));
  MAXQ_VERIFY_EQ(v, 1000.0);
  QVERIFY(parseNumber("1.0D+03", v));
  MAXQ_VERIFY_EQ(v, 1000.0);
  QVERIFY(parseNumber("-2.5E-01", v));
  MAXQ_VERIFY_EQ(v, -0.25);
  QVERIFY(parseNumber("+7", v));
  MAXQ_VERIFY_EQ(v, 7.0);
  QVERIFY(parseNumber(".5", v));
  MAXQ_VERIFY_EQ(v, 0.5);
  QVERIFY(parseNumber("  3  ", v));
  MAXQ_VERIFY_EQ(v, 3.0);
  for (const char* bad :
       {"", "abc", "1.2.3", "1e", "nan", "inf", "0x10", "1,5", "--1", "+-1", "12a", "1 2"})
    QVERIFY2(!parseNumber(bad, v), MAXQ_MSG(bad));
}

void TestInpFile::inpReaderSplitsDatasetsWithLineNumbers() {
  Diagnostics diag;
  InpFile f = parseInpText(kTwoDatasets, "x.Inp", diag);
  QVERIFY2(!diag.hasErrors(), MAXQ_MSG(diag.toString()));
  MAXQ_VERIFY_EQ(f.datasets.size(), 2u);
  const Dataset& d = f.datasets[0];
  MAXQ_VERIFY_EQ(d.keyword, "FLIGHT VEHICLE INPUT DATA");
  MAXQ_VERIFY_EQ(d.title, "Shuttle with RLB, Max-Q");
  MAXQ_VERIFY_EQ(d.where.line, 2);
  MAXQ_VERIFY_EQ(d.titleWhere.line, 3);
  QVERIFY(d.terminated);
  MAXQ_VERIFY_EQ(d.lines.size(), 5u);
  QVERIFY(d.lines[0].comment);
  MAXQ_VERIFY_EQ(d.lines[0].line, 4);
  QVERIFY(!(d.lines[1].hasColon));
  MAXQ_VERIFY_EQ(d.lines[1].label, "Body Axes Output, Attitude=Euler Angles");
  MAXQ_VERIFY_EQ(d.lines[2].label, "Vehicle Mass (slug), g (ft/sec^2)");
  MAXQ_VERIFY_EQ(d.lines[2].values, (std::vector<std::string>{"102567.", "32.174"}));
  QVERIFY(d.lines[3].blank);
  // Split at the LAST ':'.
  MAXQ_VERIFY_EQ(d.lines[4].label, "Time: t (sec)");
  MAXQ_VERIFY_EQ(d.lines[4].valueText, "1.0d3, 2.5D-01");
  MAXQ_VERIFY_EQ(d.lines[4].values, (std::vector<std::string>{"1.0d3", "2.5D-01"}));
  MAXQ_VERIFY_EQ(d.lines[4].line, 8);
  auto data = d.dataLines();
  MAXQ_VERIFY_EQ(data.size(), 3u);
  MAXQ_VERIFY_EQ(data[2]->line, 8);
  MAXQ_VERIFY_EQ(d.at(*data[2]).file, "x.Inp");

  MAXQ_VERIFY_EQ(f.datasets[1].keyword, "MYSTERY DATASET");
  MAXQ_VERIFY_EQ(f.datasets[1].preamble, (std::vector<std::string>{"between datasets"}));
  MAXQ_VERIFY_EQ(f.datasets[0].preamble,
                 (std::vector<std::string>{"Some text before the first dataset"}));
  MAXQ_VERIFY_EQ(f.trailer, (std::vector<std::string>{"trailer line"}));
  MAXQ_VERIFY_EQ(f.find("MYSTERY DATASET", "Kept as is"), &f.datasets[1]);
  MAXQ_VERIFY_EQ(f.findByTitle("Shuttle with RLB, Max-Q"), &f.datasets[0]);
  MAXQ_VERIFY_EQ(f.find("FLIGHT VEHICLE INPUT DATA", "Kept as is"), nullptr);
  MAXQ_VERIFY_EQ(f.ofKeyword("MYSTERY DATASET").size(), 1u);
}

void TestInpFile::inpReaderRewriteIsVerbatimIncludingUnknownDatasets() {
  Diagnostics diag;
  InpFile f = parseInpText(kTwoDatasets, "x.Inp", diag);
  MAXQ_VERIFY_EQ(inpText(f), kTwoDatasets);
  // CRLF input is read the same; rewriting normalises to LF.
  std::string crlf;
  for (char c : std::string(kTwoDatasets)) {
    if (c == '\n') crlf += '\r';
    crlf += c;
  }
  Diagnostics d2;
  InpFile g = parseInpText(crlf, "x.Inp", d2);
  QVERIFY(!d2.hasErrors());
  MAXQ_VERIFY_EQ(inpText(g), kTwoDatasets);
  MAXQ_VERIFY_EQ(g.datasets.size(), 2u);
  MAXQ_VERIFY_EQ(g.datasets[0].title, "Shuttle with RLB, Max-Q");

  // Saved to disk atomically and read back.
  std::string dir = maxq::test::freshTempDir("inp_rewrite");
  QVERIFY(saveInpFile(f, dir + "/a.Inp", diag));
  MAXQ_VERIFY_EQ(maxq::test::readFile(dir + "/a.Inp"), kTwoDatasets);
  Diagnostics d3;
  InpFile h = readInpFile(dir + "/a.Inp", d3);
  QVERIFY(!d3.hasErrors());
  MAXQ_VERIFY_EQ(h.datasets.size(), 2u);
}

void TestInpFile::inpReaderCollectsAllStructuralErrors() {
  const char* text =
      "MIXING LOGIC MATRIX ......\n"    // 1
      "\n"                              // 2: missing title
      "a : 1\n"                         // 3
      "----\n"                          // 4
      "MIXING LOGIC MATRIX ......\n"    // 5
      "K\n"                             // 6
      "----\n"                          // 7
      "MIXING LOGIC MATRIX ......\n"    // 8
      "K\n"                             // 9: duplicate
      "b : 2\n"                         // 10
      "CONVERT TO MATLAB FORMAT ...\n"  // 11: previous not terminated
      "C\n"                             // 12
      "x : y\n";                        // 13: unterminated at EOF
  Diagnostics diag;
  InpFile f = parseInpText(text, "m.Inp", diag);
  MAXQ_VERIFY_EQ(diag.errorCount(), 4, diag.toString());
  MAXQ_VERIFY_EQ(
      diag.all()[0].format(),
      "m.Inp:2: error: missing title: expected the title of the 'MIXING LOGIC MATRIX' dataset on the line "
      "after its header (found a blank line)");
  MAXQ_VERIFY_EQ(
      diag.all()[1].format(),
      "m.Inp:9: error: duplicate title 'K': a 'MIXING LOGIC MATRIX' dataset with this title is already "
      "defined at line 6");
  MAXQ_VERIFY_EQ(
      diag.all()[2].format(),
      "m.Inp:11: error: dataset 'K' (header at line 8) is not terminated: expected a line of dashes "
      "'-----' before the next header");
  MAXQ_VERIFY_EQ(
      diag.all()[3].format(),
      "m.Inp:11: error: dataset 'C' is not terminated: expected a line of dashes '-----' before the end of "
      "the file");
  MAXQ_VERIFY_EQ(f.datasets.size(), 4u);
}

void TestInpFile::inpReaderMissingFileIsAnError() {
  Diagnostics diag;
  readInpFile("/nonexistent/folder/x.Inp", diag);
  QVERIFY(diag.hasErrors());
  MAXQ_VERIFY_EQ(diag.all()[0].format(),
                 "/nonexistent/folder/x.Inp: error: cannot open the input file for reading");
}

void TestInpFile::datasetReaderTestHelpersReportWhatWasExpected() {
  const char* text =
      "TEST DATA ......\n"              // 1
      "T\n"                             // 2
      "Inertia Ixx Iyy Izz : 1 2 3\n"   // 3
      "Inertia Ixx Iyy Izz : 1 2\n"     // 4
      "Inertia Ixx Iyy Izz : 1 x 3\n"   // 5
      "Number of Engines : 9\n"         // 6
      "Number of Engines : 2.5\n"       // 7
      "Engine Type : SSME Gimbaling\n"  // 8
      "Engine Type : SSME Rocking\n"    // 9
      "no colon here\n"                 // 10
      "Name : \n"                       // 11
      "Coefficients : 1 2 3 4\n"        // 12
      "-----\n";
  Diagnostics diag;
  InpFile f = parseInpText(text, "t.Inp", diag);
  QVERIFY(!diag.hasErrors());
  DatasetReader rd(f.datasets[0], diag);
  std::vector<double> v;
  QVERIFY(rd.numbers(*rd.next("inertias"), 3, v, "Ixx Iyy Izz"));
  MAXQ_VERIFY_EQ(v, (std::vector<double>{1, 2, 3}));
  QVERIFY(!(rd.numbers(*rd.next("inertias"), 3, v, "Ixx Iyy Izz")));
  QVERIFY(!(rd.numbers(*rd.next("inertias"), 3, v, "Ixx Iyy Izz")));
  int n = 0;
  QVERIFY(rd.integer(*rd.next("engines"), n, "the number of engines", 0, 20));
  MAXQ_VERIFY_EQ(n, 9);
  QVERIFY(!(rd.integer(*rd.next("engines"), n, "the number of engines", 0, 20)));
  std::string w;
  QVERIFY(rd.word(*rd.next("type"), 1, {"Gimbaling", "Throttling"}, w, "the engine type"));
  MAXQ_VERIFY_EQ(w, "Gimbaling");
  QVERIFY(!(rd.word(*rd.next("type"), 1, {"Gimbaling", "Throttling"}, w, "the engine type")));
  QVERIFY(!(rd.numbers(*rd.next("x"), 1, v, "the mass")));
  QVERIFY(!(rd.text(*rd.next("name"), w, "the name")));
  QVERIFY(rd.numbersAtLeast(*rd.next("coefficients"), 2, v, "coefficients"));
  MAXQ_VERIFY_EQ(v.size(), 4u);
  QVERIFY(rd.atEnd());
  MAXQ_VERIFY_EQ(rd.next("the accelerometer location"), nullptr);
  const std::vector<std::string> expected = {
      "t.Inp:4: error: expected 3 values (Ixx Iyy Izz) after ':', found 2",
      "t.Inp:5: error: expected a number for value 2 of Ixx Iyy Izz, found 'x'",
      "t.Inp:7: error: expected an integer between 0 and 20 for the number of engines, found '2.5'",
      "t.Inp:9: error: expected the engine type (Gimbaling / Throttling), found 'Rocking'",
      "t.Inp:10: error: missing ':' in 'no colon here': expected 'the mass : value(s)'",
      "t.Inp:11: error: expected the name after ':', found nothing",
      "t.Inp:1: error: dataset 'T' ends early: expected the accelerometer location",
  };
  MAXQ_VERIFY_EQ(diag.all().size(), expected.size(), diag.toString());
  for (size_t k = 0; k < expected.size(); ++k) MAXQ_VERIFY_EQ(diag.all()[k].format(), expected[k]);
}

QTEST_GUILESS_MAIN(TestInpFile)
#include "test_inp_file.moc"
