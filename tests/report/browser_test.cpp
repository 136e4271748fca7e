// report.html and trial.html in a real browser: headless Chromium (Debian's `chromium`, installed
// by scripts/install-deps.sh) loads each page from disk, takes a screenshot and dumps the DOM; the
// test checks that the page loaded (no load error, the whole document parsed up to its footer)
// and that the tables and the SVG charts are in the DOM. Chromium runs on virtual time
// (--virtual-time-budget), so nothing waits on the clock, except where the default run's report
// is timed to its load event (a measurement, printed, not checked). Without chromium the test
// fails.

#include <gtest/gtest.h>

#include <iostream>
#include <regex>

#include "tests/report/report_test_support.h"

namespace lipbench::report {
namespace {

namespace fs = std::filesystem;
using testing::read_file;
using testing::run_command;

const std::string kProgram = std::string(LIPBENCH_BINARY_DIR) + "/app/lipbench";

std::string quoted(const fs::path& p) {
  std::string out(1, '\'');
  out.append(p.string()).push_back('\'');
  return out;
}

/// The chromium on PATH; fails the test when there is none.
std::string chromium() {
  std::string path = run_command("command -v chromium 2>/dev/null").out;
  while (!path.empty() && (path.back() == '\n' || path.back() == ' ')) path.pop_back();
  if (path.empty()) {
    ADD_FAILURE() << "chromium is not installed: this test loads report.html in headless "
                     "Chromium. Install Debian's chromium package (scripts/install-deps.sh, "
                     "run by `make test`, does: apt-get install --no-install-recommends chromium)";
  }
  return path;
}

/// What Chromium made of a page.
struct Loaded {
  std::string dom;                            ///< the serialized DOM after load
  std::string log;                            ///< Chromium's stderr
  std::size_t png_width = 0, png_height = 0;  ///< of the screenshot; 0 when none was written
};

std::size_t big_endian(const std::string& bytes, std::size_t at) {
  std::size_t v = 0;
  for (std::size_t i = 0; i < 4; ++i) v = v << 8 | static_cast<unsigned char>(bytes.at(at + i));
  return v;
}

/// Loads `page` twice in headless Chromium: a screenshot into DIR/screenshot.png, then the DOM.
Loaded load(const std::string& browser, const fs::path& page, const fs::path& dir) {
  const std::string common = "timeout 180 " + browser +
                             " --headless --no-sandbox --disable-gpu --no-first-run"
                             " --disable-dev-shm-usage --virtual-time-budget=10000"
                             " --user-data-dir=" +
                             quoted(dir / "profile");
  const std::string url = "'file://" + fs::absolute(page).string() + "'";
  const fs::path png = dir / "screenshot.png";
  Loaded loaded;
  const auto shot = run_command(common + " --window-size=1280,2000 --screenshot=" + quoted(png) +
                                " " + url + " > /dev/null 2> " + quoted(dir / "shot.log"));
  EXPECT_EQ(shot.status, 0) << "chromium --screenshot failed:\n" << read_file(dir / "shot.log");
  const std::string bytes = read_file(png);
  if (bytes.size() > 24 && bytes.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0) {
    loaded.png_width = big_endian(bytes, 16);
    loaded.png_height = big_endian(bytes, 20);
  }
  const auto dump = run_command(common + " --dump-dom " + url + " 2> " + quoted(dir / "dom.log"));
  EXPECT_EQ(dump.status, 0) << "chromium --dump-dom failed:\n" << read_file(dir / "dom.log");
  loaded.dom = dump.out;
  loaded.log = read_file(dir / "shot.log") + read_file(dir / "dom.log");
  return loaded;
}

std::size_t count(const std::string& text, const std::string& pattern) {
  const std::regex re(pattern);
  return static_cast<std::size_t>(
      std::distance(std::sregex_iterator(text.begin(), text.end(), re), std::sregex_iterator()));
}

void expect_loaded(const Loaded& page, const std::string& title) {
  EXPECT_EQ(page.log.find("Page load failed"), std::string::npos) << page.log;
  EXPECT_EQ(page.dom.find("chrome-error://"), std::string::npos);
  EXPECT_NE(page.dom.find("<title>" + title), std::string::npos) << page.dom.substr(0, 500);
  EXPECT_NE(page.dom.find("<footer id=\"report-end\">"), std::string::npos)
      << "the document did not load to its end";
  EXPECT_EQ(page.png_width, 1280u);
  EXPECT_EQ(page.png_height, 2000u);
}

TEST(Browser, RunReportLoadsWithItsTablesAndCharts) {
  const std::string browser = chromium();
  ASSERT_FALSE(browser.empty());
  const fs::path dir = testing::test_dir();
  const fs::path run = dir / "run";
  const auto ran = run_command(kProgram +
                               " run --experiment exp1 --env A --groups G1 --constraints C1"
                               " --jobs 2 --out " +
                               quoted(run) + " > /dev/null 2>&1");
  ASSERT_EQ(ran.status, 0) << "lipbench run failed";
  ASSERT_TRUE(fs::exists(run / "report.html")) << "lipbench run wrote no report.html";
  std::size_t records = 0;
  for (char c : read_file(run / "trials.jsonl")) records += c == '\n';

  const Loaded page = load(browser, run / "report.html", dir);
  expect_loaded(page, "lipbench report: ");
  EXPECT_EQ(count(page.dom, R"(<table class="results">)"), 2u);  // Tables II and III
  EXPECT_EQ(count(page.dom, R"(<svg [^>]*class="bar-chart")"), 2u);
  EXPECT_EQ(count(page.dom, R"(<svg [^>]*class="failure-chart")"), 1u);
  EXPECT_EQ(count(page.dom, R"(<tr class="trial")"), records);
  // Every record's page is linked and loads with its pictures.
  std::size_t pages = 0;
  for (const auto& entry : fs::directory_iterator(run / "trials")) {
    ++pages;
    EXPECT_NE(page.dom.find("href=\"trials/" + entry.path().filename().string() + "\""),
              std::string::npos)
        << entry.path();
  }
  EXPECT_EQ(pages, records);
  const fs::path first = *fs::directory_iterator(run / "trials");
  const Loaded trial = load(browser, first, dir);
  expect_loaded(trial, "lipbench trial ");
  EXPECT_EQ(count(trial.dom, R"(<table class="llm-summary">)"), 1u);
  EXPECT_EQ(count(trial.dom, R"(<svg [^>]*class="dependency-graph")"), 1u);
  EXPECT_EQ(count(trial.dom, R"(<svg [^>]*class="gantt")"), 1u);
  EXPECT_GT(count(trial.dom, R"(<g class="bar[ "])"), 0u);  // the Gantt chart's bars
}

/// The report of the default run (`lipbench reproduce`, every trial of Tables II-V): at most 5 MB,
/// and it loads to its end. The time to its load event (in an iframe of a blank page, in real
/// time, not virtual) is printed and recorded as the test property report_load_ms; it is a
/// measurement for docs/performance.md, not a pass/fail criterion.
TEST(Browser, DefaultRunReportIsSmallAndItsLoadTimeIsMeasured) {
  const std::string browser = chromium();
  ASSERT_FALSE(browser.empty());
  const fs::path dir = testing::test_dir();
  const fs::path run = dir / "run";
  const auto ran =
      run_command(kProgram + " reproduce --jobs 2 --out " + quoted(run) + " > /dev/null 2>&1");
  ASSERT_EQ(ran.status, 0) << "lipbench reproduce failed";
  const auto bytes = fs::file_size(run / "report.html");
  EXPECT_LE(bytes, 5u * 1024 * 1024) << "report.html of the default run is " << bytes << " bytes";

  const fs::path timing = dir / "timing.html";
  testing::write_file(timing, R"(<!DOCTYPE html><html><head><title>timing</title></head><body>
<script>
const frame = document.createElement('iframe');
frame.width = 1280; frame.height = 2000;
const start = performance.now();
frame.onload = () => {
  document.title = 'load event after ' + Math.round(performance.now() - start) + ' ms';
};
frame.src = 'run/report.html';
document.body.appendChild(frame);
</script></body></html>
)");
  const std::string url = "'file://" + fs::absolute(timing).string() + "'";
  const auto dump = run_command("timeout 180 " + browser +
                                " --headless --no-sandbox --disable-gpu --no-first-run"
                                " --disable-dev-shm-usage --allow-file-access-from-files"
                                " --user-data-dir=" +
                                quoted(dir / "profile") + " --dump-dom " + url + " 2> " +
                                quoted(dir / "timing.log"));
  ASSERT_EQ(dump.status, 0) << read_file(dir / "timing.log");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(dump.out, m, std::regex(R"(load event after (\d+) ms)")))
      << dump.out.substr(0, 500);
  RecordProperty("report_bytes", std::to_string(bytes));
  RecordProperty("report_load_ms", m[1].str());
  std::cout << "report.html of the default run: " << bytes << " bytes, load event after " << m[1]
            << " ms\n";
}

TEST(Browser, TrialPageLoadsWithItsGraphAndGanttChart) {
  const std::string browser = chromium();
  ASSERT_FALSE(browser.empty());
  const fs::path dir = testing::test_dir();
  const auto planned = run_command(kProgram + " plan --scenario exp1:A:G1-01:C1 --out " +
                                   quoted(dir / "plan") + " > /dev/null 2>&1");
  ASSERT_TRUE(planned.status == 0 || planned.status == 1) << "lipbench plan failed";
  const Loaded page = load(browser, dir / "plan" / "trial.html", dir);
  expect_loaded(page, "lipbench trial exp1:A:G1-01:C1");
  EXPECT_EQ(count(page.dom, R"(<table class="llm-summary">)"), 1u);
  EXPECT_EQ(count(page.dom, R"(<svg [^>]*class="dependency-graph")"), 1u);
  EXPECT_EQ(count(page.dom, R"(<svg [^>]*class="gantt")"), 1u);
  EXPECT_GT(count(page.dom, R"(<g class="node )"), 0u);
}

}  // namespace
}  // namespace lipbench::report
