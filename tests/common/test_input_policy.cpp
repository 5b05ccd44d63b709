// The shared input helpers of core/common: number parsing with ranges (parse_number.hpp), the
// UTF-8 policy, line splitting with limits, quoting for messages (text.hpp), the message cap
// (diagnostics.hpp) and the path policy (paths.hpp).
#include <QtTest/QtTest>

#include <climits>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "common/diagnostics.hpp"
#include "common/limits.hpp"
#include "common/parse_number.hpp"
#include "common/paths.hpp"
#include "common/scanner.hpp"
#include "common/text.hpp"
#include "test_support.hpp"

using namespace maxq;
namespace fs = std::filesystem;

class TestInputPolicy : public QObject {
  Q_OBJECT

 private slots:
  void integers_data() {
    QTest::addColumn<QString>("text");
    QTest::addColumn<bool>("ok");
    QTest::addColumn<qlonglong>("value");
    QTest::addColumn<QString>("why");
    QTest::newRow("plain") << "42" << true << 42LL << "";
    QTest::newRow("blanks and sign") << " +7 " << true << 7LL << "";
    QTest::newRow("2^32+1 does not wrap")
        << "4294967297" << false << 0LL
        << "'4294967297' is out of range: expected an integer from 1 to 1000";
    QTest::newRow("beyond long long")
        << "99999999999999999999" << false << 0LL
        << "'99999999999999999999' is out of range: expected an integer from 1 to 1000";
    QTest::newRow("1.9 is not 1") << "1.9" << false << 0LL
                                  << "'1.9' is not an integer: expected an integer from 1 to 1000";
    QTest::newRow("below") << "0" << false << 0LL
                           << "'0' is out of range: expected an integer from 1 to 1000";
    QTest::newRow("empty") << "" << false << 0LL
                           << "nothing is not an integer: expected an integer from 1 to 1000";
    QTest::newRow("hex") << "0x10" << false << 0LL
                         << "'0x10' is not an integer: expected an integer from 1 to 1000";
  }
  void integers() {
    QFETCH(QString, text);
    QFETCH(bool, ok);
    QFETCH(qlonglong, value);
    QFETCH(QString, why);
    long long v = 0;
    std::string w;
    QCOMPARE(parseInteger(text.toStdString(), 1LL, 1000LL, v, &w), ok);
    if (ok)
      QCOMPARE(static_cast<qlonglong>(v), value);
    else
      QCOMPARE(QString::fromStdString(w), why);
  }

  void reals_data() {
    QTest::addColumn<QString>("text");
    QTest::addColumn<bool>("ok");
    QTest::addColumn<double>("value");
    QTest::newRow("fortran exponent") << "1.5d3" << true << 1500.0;
    QTest::newRow("subnormal") << "4.9e-324" << true << 4.9406564584124654e-324;
    QTest::newRow("underflow to zero") << "1e-400" << true << 0.0;
    QTest::newRow("overflow") << "1e400" << false << 0.0;
    QTest::newRow("inf") << "inf" << false << 0.0;
    QTest::newRow("nan") << "nan" << false << 0.0;
    QTest::newRow("largest") << "1.7976931348623157e308" << true << 1.7976931348623157e308;
  }
  void reals() {
    QFETCH(QString, text);
    QFETCH(bool, ok);
    QFETCH(double, value);
    double v = -1;
    std::string why;
    QCOMPARE(parseReal(text.toStdString(), v, &why), ok);
    if (ok) QCOMPARE(v, value);
    if (text == "1e400")
      QCOMPARE(
          why,
          std::string(
              "'1e400' is out of range: numbers must be finite, at most 1.7976931348623157e+308 in magnitude"));
  }

  void wholeNumbers() {
    long long v = 0;
    QVERIFY(wholeNumberInRange(25000.0, 2, limits::kMaxFrequencyPoints, v));
    QCOMPARE(v, 25000LL);
    QVERIFY(!wholeNumberInRange(4294967298.0, 2, limits::kMaxFrequencyPoints, v));
    QVERIFY(!wholeNumberInRange(1e300, 0, LLONG_MAX, v));  // no undefined cast
    QVERIFY(!wholeNumberInRange(INFINITY, 0, LLONG_MAX, v));
    QVERIFY(!wholeNumberInRange(2.5, 0, 10, v));
    std::string why;
    QVERIFY(!parseWholeNumber("1e300", 1, 10, v, &why));
    QCOMPARE(why, std::string("'1e300' is out of range: expected an integer from 1 to 10"));
  }

  void linesAndLimits() {
    QCOMPARE(splitLines("a\r\nb\rc\n\nd"), (std::vector<std::string>{"a", "b", "c", "", "d"}));
    QCOMPARE(splitLines(""), std::vector<std::string>{});
    Diagnostics d;
    std::vector<std::string> lines;
    QVERIFY(
        !splitLinesChecked("ok\n" + std::string(50, 'x') + "\nok\n", "f.txt", 10, 20, d, lines));
    QCOMPARE(lines, (std::vector<std::string>{"ok", "", "ok"}));
    QCOMPARE(
        d.all().at(0).format(),
        std::string("f.txt:2: error: line is 50 characters long; the limit is 20 characters per "
                    "line (docs/limits.md)"));
    d.clear();
    QVERIFY(!splitLinesChecked(std::string(100, '\n'), "f.txt", 10, 20, d, lines));
    QCOMPARE(lines.size(), size_t(10));
    QCOMPARE(d.all().at(0).where.line, 11);
  }

  void encodings() {
    Diagnostics d;
    std::string t = "\xEF\xBB\xBFTITLE";
    QVERIFY(normalizeTextEncoding(t, "f", d));
    QCOMPARE(t, std::string("TITLE"));
    // Two BOMs (fuzz_inp's reproducer of 2026-12-22 was exactly these 6 bytes): both stripped.
    t = "\xEF\xBB\xBF\xEF\xBB\xBF";
    QVERIFY(normalizeTextEncoding(t, "f", d));
    QCOMPARE(t, std::string());
    t = "\xEF\xBB\xBF\xEF\xBB\xBFTITLE\n";
    QVERIFY(normalizeTextEncoding(t, "f", d));
    QCOMPARE(t, std::string("TITLE\n"));
    t = std::string("\xFE\xFF\0A", 4);
    QVERIFY(!normalizeTextEncoding(t, "f", d));
    QVERIFY(d.all().at(0).message.find("UTF-16 text (big endian") != std::string::npos);
    // A UTF-8 BOM before a UTF-16 one (fuzz_inp's reproducer of CI, 2026-12-24): refused as
    // UTF-16, as the same text without its UTF-8 BOM is, so a rewrite cannot change the verdict.
    d.clear();
    t = "\xEF\xBB\xBF\xFF\xFEhello\n";
    QVERIFY(!normalizeTextEncoding(t, "f", d));
    QVERIFY(d.all().at(0).message.find("UTF-16 text (little endian") != std::string::npos);
    QCOMPARE(d.all().at(0).format().substr(0, 11), std::string("f:1: error:"));
    QVERIFY(isValidUtf8("plain \xC3\xA9t\xC3\xA9"));
    QVERIFY(!isValidUtf8("bad \xFF"));
    QVERIFY(!isValidUtf8("\xED\xA0\x80"));  // a UTF-16 surrogate
    QVERIFY(!isValidUtf8("\xC0\xAF"));      // overlong
    QCOMPARE(toValidUtf8("a\xFF"
                         "b"),
             std::string("a\xEF\xBF\xBD"
                         "b"));
    QCOMPARE(quoteForMessage("ab\x01"), std::string("'ab\\x01'"));
    QCOMPARE(quoteForMessage(std::string(100, 'z'), 5), std::string("'zzzzz...' (100 characters)"));
  }

  // The file-size bound (limits::kMaxFileBytes, 1 GiB) is checked before reading: a sparse
  // file one byte over it is refused at once, naming the limit, and a 70 MB file (over the old
  // 64 MiB bound, under the 400-mode flexible vehicle's 82 MB systems file) is read.
  void fileSizeBound() {
    const std::string dir = maxq::test::freshTempDir("input_policy_size");
    const std::string over = dir + "/over.Qdr", big = dir + "/big.txt";
    { std::ofstream(over).put('x'); }
    fs::resize_file(over, limits::kMaxFileBytes + 1);  // sparse: no disk used
    std::string text;
    Diagnostics d;
    QVERIFY(!readTextFile(over, text, d, {}, "systems file"));
    MAXQ_VERIFY_NE(d.toString().find("the limit is 1073741824 bytes (1 GiB"), std::string::npos,
                   d.toString());
    QVERIFY(text.empty());
    {
      std::ofstream out(big);
      const std::string line(99, '1');
      for (int k = 0; k < 700000; ++k) out << line << '\n';
    }
    Diagnostics ok;
    QVERIFY2(readTextFile(big, text, ok, {}, "table"), ok.toString().c_str());
    MAXQ_VERIFY_EQ(text.size(), std::size_t(70000000));
  }

  void messageCap() {
    Diagnostics d;
    for (int k = 0; k < 500000; ++k) d.error({"f.Inp", k + 1}, "bad");
    QCOMPARE(d.errorCount(), 500000);
    QCOMPARE(static_cast<int>(d.all().size()), limits::kMaxErrorsShown);
    const std::string text = d.toString();
    QVERIFY(text.find("\nand 499900 more errors (only the first 100 are listed") !=
            std::string::npos);
    Diagnostics outer;
    outer.append(d);
    QCOMPARE(outer.errorCount(), 500000);
    QCOMPARE(outer.suppressedErrors(), 499900);
  }

  void scanner() {
    Scanner sc("  Input 12  Name ");
    std::string_view k;
    QVERIFY(sc.word("input") && sc.blanks() && sc.digits(k) && sc.blanks() && sc.word("NAME") &&
            sc.end());
    QCOMPARE(std::string(k), std::string("12"));
    Scanner no("Inputs 1");
    QVERIFY(!no.word("input"));
    // Linear in the length: a million blanks.
    const std::string line = "input" + std::string(1000000, ' ') + "3";
    Scanner big(line);
    QVERIFY(big.word("input") && big.blanks() && big.digits(k) && big.end());
  }

  void pathPolicy() {
    const std::string dir = maxq::test::freshTempDir("path_policy");
    fs::create_directories(dir + "/proj/sub");
    maxq::test::writeFile(dir + "/proj/in.txt", "1\n");
    PathPolicy p;
    p.projectDir = dir + "/proj";
    p.protectedFiles = {dir + "/proj/P.Inp", dir + "/proj/P.Qdr"};
    Diagnostics d;
    std::string out;
    QVERIFY(resolveProjectPath(p, "sub/x.m", PathUse::Output, {"P.Inp", 3}, d, out));
    QCOMPARE(out, dir + "/proj/sub/x.m");
    QVERIFY(resolveProjectPath(p, "in.txt", PathUse::Input, {"P.Inp", 3}, d, out));
    QVERIFY(!d.hasErrors());
    QVERIFY(!resolveProjectPath(p, "../x.m", PathUse::Output, {"P.Inp", 3}, d, out));
    QVERIFY(!resolveProjectPath(p, "sub/../../x.m", PathUse::Output, {"P.Inp", 4}, d, out));
    QVERIFY(!resolveProjectPath(p, "/etc/passwd", PathUse::Input, {"P.Inp", 5}, d, out));
    QVERIFY(!resolveProjectPath(p, "./P.Qdr", PathUse::Output, {"P.Inp", 6}, d, out));
    QVERIFY(!resolveProjectPath(p, "other.qdr", PathUse::Output, {"P.Inp", 7}, d, out));
    QVERIFY(!resolveProjectPath(p, "missing.txt", PathUse::Input, {"P.Inp", 8}, d, out));
    QVERIFY(!resolveProjectPath(p, "sub", PathUse::Input, {"P.Inp", 9}, d, out));
    fs::create_directory_symlink(dir, dir + "/proj/up");
    QVERIFY(!resolveProjectPath(p, "up/x.m", PathUse::Output, {"P.Inp", 10}, d, out));
    QCOMPARE(d.errorCount(), 8);
    const auto& all = d.all();
    QCOMPARE(
        all[0].format(),
        std::string(
            "P.Inp:3: error: the file '../x.m' leaves the project folder through '..'; files named "
            "in datasets must be inside the project folder (the folder of the input file)"));
    // The core names the option; the command line words it (tests/project/test_hostile_inputs).
    QCOMPARE(all[0].option, std::string("allowOutsideProject"));
    QVERIFY(all[3].message.find("is the systems file in use") != std::string::npos);
    QVERIFY(all[4].message.find("must not be input files (.Inp) or systems files (.Qdr)") !=
            std::string::npos);
    QVERIFY(all[5].message.find("no such file") != std::string::npos);
    QVERIFY(all[6].message.find("it is a folder") != std::string::npos);
    QVERIFY(all[7].message.find("through a symbolic link") != std::string::npos);
    // The opt-in.
    p.allowOutsideProject = true;
    Diagnostics ok;
    QVERIFY(resolveProjectPath(p, "../x.m", PathUse::Output, {"P.Inp", 3}, ok, out));
    QVERIFY(!resolveProjectPath(p, "../proj/P.Qdr", PathUse::Output, {"P.Inp", 3}, ok,
                                out));  // still protected
  }
};

QTEST_GUILESS_MAIN(TestInputPolicy)
#include "test_input_policy.moc"
