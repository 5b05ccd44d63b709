// The test_batch program: the batch runner, the malformed-input catalog and the documented
// examples, three QtTest classes run in turn (as QTEST_GUILESS_MAIN would run one). The exit
// code is the total number of failed test functions.
#include <QCoreApplication>

int runTestBatch(int argc, char** argv);
int runTestMalformed(int argc, char** argv);
int runTestDocsExamples(int argc, char** argv);

int main(int argc, char** argv) {
  QCoreApplication app(argc, argv);
  int failed = 0;
  for (auto run : {runTestBatch, runTestMalformed, runTestDocsExamples}) failed += run(argc, argv);
  return failed;
}
