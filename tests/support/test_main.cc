// main() of every test program.  The tests of one area (tests/<area>/*_test.cc)
// are linked into one program, build/tests/<area>_tests, and each source file
// also gets a symlink build/tests/<name>_test to it: started under that name,
// the program runs only the tests defined in <name>_test.cc, intersected with
// any --gtest_filter given, so `build/tests/ins_accuracy_test
// --gtest_also_run_disabled_tests` means what it meant when every file was a
// program of its own.  ctest runs each test case in a process of its own
// (gtest_discover_tests), whatever the program holds.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

namespace {

std::string baseName(const char* path) {
  const std::string p(path);
  const auto slash = p.find_last_of('/');
  return slash == std::string::npos ? p : p.substr(slash + 1);
}

// Narrows the filter to the tests whose TEST*() line is in `source` (a file
// base name), by excluding every other test of the program.  Returns false
// when no test comes from that file (the program was started by its own name).
bool selectSourceFile(const std::string& source) {
  const auto* unit = ::testing::UnitTest::GetInstance();
  std::string others;
  bool found = false;
  for (int i = 0; i < unit->total_test_suite_count(); ++i) {
    const auto* suite = unit->GetTestSuite(i);
    for (int j = 0; j < suite->total_test_count(); ++j) {
      const auto* info = suite->GetTestInfo(j);
      if (baseName(info->file()) == source) {
        found = true;
        continue;
      }
      others += ':';
      others += suite->name();
      others += '.';
      others += info->name();
    }
  }
  if (!found) return false;
  // A filter is POSITIVE[-NEGATIVE]; the other files' tests join NEGATIVE.
  const std::string filter = GTEST_FLAG_GET(filter);
  const auto dash = filter.find('-');
  std::string positive = filter.substr(0, dash);
  std::string negative = dash == std::string::npos ? std::string() : filter.substr(dash + 1);
  if (positive.empty()) positive = "*";
  if (negative.empty()) others.erase(0, 1);
  GTEST_FLAG_SET(filter, positive + "-" + negative + others);
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleMock(&argc, argv);
  const std::string program = baseName(argv[0]);
  if (program.size() > 5 && program.ends_with("_test")) {
    if (!selectSourceFile(program + ".cc")) {
      std::fprintf(stderr, "%s: no test of this program is defined in %s.cc\n", program.c_str(), program.c_str());
      return 2;
    }
  }
  return RUN_ALL_TESTS();
}
