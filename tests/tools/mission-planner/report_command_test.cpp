// End-to-end tests of `mission-planner report` (issue 15 parts 4 and 6): the JSON numbers, and the
// HTML opened offline in headless Chromium (skipped when chromium is not installed; CI installs
// it through tools/setup.sh).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>

#include "cli_test_support.hpp"
#include "riskplan/plot/png_writer.hpp"

namespace riskplan::test {
namespace {

TEST(ReportCommand, JsonHasEveryTrajectoryAndMethodAgainstTheTls) {
  const auto r = run_planner(
      "report missions/examples/coastal_town.yaml --method dla,sif --tls 1e-5 --json --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  const auto json = nlohmann::json::parse(r.stdout_text);
  EXPECT_EQ(json.at("tls_per_flight_hour").get<double>(), 1e-5);
  const auto& t = json.at("trajectories");
  ASSERT_EQ(t.size(), 4u);  // A, B, C and around_hospital
  for (const auto& traj : t) {
    ASSERT_EQ(traj.at("methods").size(), 2u);
    for (const auto& m : traj.at("methods")) {
      const double per_h = m.at("fatalities_per_flight_hour");
      EXPECT_EQ(m.at("within_tls").get<bool>(), per_h <= 1e-5) << traj.at("name");
      // Per flight hour is per mission over the mission's hours.
      EXPECT_NEAR(per_h * traj.at("duration_s").get<double>() / 3600.0,
                  m.at("fatalities_per_mission").get<double>(), 1e-9 * per_h);
    }
    EXPECT_TRUE(traj.at("sora").contains("igrc"));
    EXPECT_TRUE(traj.at("margins").contains("min_power_margin_w"));
  }
  // The same numbers as evaluate prints.
  const auto e = run_planner("evaluate missions/examples/coastal_town.yaml --method sif --json");
  ASSERT_EQ(e.exit_code, 0) << e.stderr_text;
  const auto ej = nlohmann::json::parse(e.stdout_text);
  EXPECT_DOUBLE_EQ(ej.at("trajectories")[0].at("fatalities_per_flight_hour").get<double>(),
                   t[0].at("methods")[1].at("fatalities_per_flight_hour").get<double>());
  EXPECT_EQ(ej.at("trajectories")[0].at("sora"), t[0].at("sora"));
}

// The report of a re-plan's saved mission says what the flight carried before its start, with
// each method: the same figure as the re-plan's whole_flight. Lattice routes only, to be short.
TEST(ReportCommand, AReplannedMissionReportsTheFlightBeforeItsStart) {
  TempDir dir;
  const CommandResult replan = replan_coastal_town_at_10_s(dir.path());
  ASSERT_EQ(replan.exit_code, 0) << replan.stderr_text;
  const auto whole = nlohmann::json::parse(replan.stdout_text).at("whole_flight");
  const std::string saved = shell_quote((dir / "p2" / "plan_mission.yaml").string());
  const std::string html = (dir / "report.html").string();
  const auto r = run_planner("report " + saved + " --method dla,sif --json --quiet --out " +
                             shell_quote(html));
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  const auto flown = nlohmann::json::parse(r.stdout_text).at("flown_before");
  EXPECT_NEAR(flown.at("duration_s").get<double>(), whole.at("flown_s").get<double>(), 1e-9);
  ASSERT_EQ(flown.at("methods").size(), 2u);
  EXPECT_EQ(flown.at("methods")[0].at("method"), "dla");
  // The same evaluator on the same primitives: equal to rounding of the sums.
  const double dla = whole.at("flown_fatalities_per_mission").get<double>();
  EXPECT_NEAR(flown.at("methods")[0].at("fatalities_per_mission").get<double>(), dla, 1e-12 * dla);
  EXPECT_GT(flown.at("methods")[1].at("fatalities_per_mission").get<double>(), 0.0);
  EXPECT_NE(read_text(html).find("This mission continues a flight"), std::string::npos);
  // The route that continues the flight gets the whole flight by each method; the others none.
  std::size_t continuing = 0;
  const nlohmann::json numbers = nlohmann::json::parse(r.stdout_text);
  for (const nlohmann::json& t : numbers.at("trajectories")) {
    for (const nlohmann::json& m : t.at("methods")) {
      const nlohmann::json& w = m.at("whole_flight");
      if (t.at("name") != "planned" && t.at("name") != "planned from 10 s") {
        EXPECT_TRUE(w.is_null()) << t.at("name");
        continue;
      }
      ++continuing;
      const double own = m.at("fatalities_per_mission").get<double>();
      const double sum = w.at("fatalities_per_mission").get<double>();
      const double part = w.at("flown_fatalities_per_mission").get<double>();
      EXPECT_NEAR(sum, part + own, 1e-12 * sum);
      if (t.at("name") == "planned" && m.at("method") == "dla") {  // as the re-plan reported it
        EXPECT_NEAR(sum, whole.at("fatalities_per_mission").get<double>(), 1e-12 * sum);
      }
    }
  }
  EXPECT_EQ(continuing, 4u);  // the new route and the old one's rest, by dla and sif
  // A mission whose flight begins at its start has none.
  const auto plain = run_planner("report missions/examples/coastal_town.yaml --json --quiet");
  ASSERT_EQ(plain.exit_code, 0) << plain.stderr_text;
  EXPECT_TRUE(nlohmann::json::parse(plain.stdout_text).at("flown_before").is_null());
}

// The route charts are inline SVG: their size is in CSS pixels and fits the page. Cairo writes
// points (width="1100pt", 1467 px), which cut each chart's legend off behind a scroll bar.
TEST(ReportCommand, RouteChartsAreSizedInPixelsToFitThePage) {
  TempDir dir;
  const auto html = dir / "report.html";
  const auto r = run_planner("report missions/examples/coastal_town.yaml --method dla --out " +
                             shell_quote(html.string()) + " --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  const std::string page = read_text(html);
  const std::string chart = "<div class=\"rp-chart\"><svg";
  std::size_t charts = 0;
  for (std::size_t at = page.find(chart); at != std::string::npos; at = page.find(chart, at + 1)) {
    ++charts;
    const std::string root = page.substr(at, page.find('>', at + chart.size()) - at);
    EXPECT_NE(root.find("width=\"1100\""), std::string::npos) << root;
    EXPECT_NE(root.find("height=\"440\""), std::string::npos) << root;
    EXPECT_NE(root.find("max-width:100%"), std::string::npos) << root;
    EXPECT_EQ(root.find("pt\""), std::string::npos) << root;
  }
  EXPECT_EQ(charts, 4u);  // A, B, C and around_hospital
}

TEST(ReportCommand, NeedsAnOutputAndKnownMethods) {
  const auto none = run_planner("report missions/examples/coastal_town.yaml");
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_NE(none.stderr_text.find("--out"), std::string::npos) << none.stderr_text;
  const auto bad = run_planner("report missions/examples/coastal_town.yaml --json --method xyz");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.stderr_text.find("xyz"), std::string::npos) << bad.stderr_text;
}

// ---------------------------------------------------------------------------------------------
// The browser test.

/// What headless Chromium saw of a page opened from a file with the network disabled.
struct BrowserRun {
  std::string dom;                    // the DOM after the scripts ran
  std::vector<std::string> console;   // console messages (errors, warnings, logs)
  std::vector<std::string> requests;  // URLs the page asked for (not Chromium's own)
  std::filesystem::path screenshot;
};

std::string chromium_command() {
  const auto r = run_command("(command -v chromium || command -v chromium-browser)");
  std::string path = r.stdout_text.substr(0, r.stdout_text.find('\n'));
  return r.exit_code == 0 ? path : std::string();
}

// Every URL request the page started: in Chromium's net log, URL_REQUEST_START_JOB events whose
// initiator is an origin (Chromium's own update and account requests have "not an origin").
std::vector<std::string> page_requests(const std::filesystem::path& net_log) {
  const auto log = nlohmann::json::parse(read_text(net_log), nullptr, false);
  std::vector<std::string> out;
  if (log.is_discarded())
    return {"(net log unreadable)"};
  const int start_job = log.at("constants").at("logEventTypes").at("URL_REQUEST_START_JOB");
  for (const auto& e : log.at("events")) {
    if (e.value("type", -1) != start_job || !e.contains("params"))
      continue;
    const auto& p = e.at("params");
    if (p.value("initiator", std::string("not an origin")) != "not an origin")
      out.push_back(p.value("url", std::string("?")));
  }
  return out;
}

BrowserRun open_in_chromium(const std::string& chromium, const std::filesystem::path& page,
                            const std::filesystem::path& dir) {
  // No network: every host resolves to nothing and every connection goes to a dead proxy.
  const std::string common =
      shell_quote(chromium) +
      " --headless=new --no-sandbox --disable-gpu --no-first-run --disable-extensions "
      "--disable-background-networking --disable-component-update --disable-sync "
      "--proxy-server=socks5://127.0.0.1:9 --host-resolver-rules='MAP * ~NOTFOUND' "
      "--virtual-time-budget=5000 --user-data-dir=" +
      shell_quote((dir / "profile").string()) + " ";
  const std::string url = "file://" + std::filesystem::absolute(page).string();
  BrowserRun run;
  const auto net_log = dir / "net.json";
  const auto dom =
      run_command("timeout 120 " + common + "--enable-logging=stderr --v=0 --log-net-log=" +
                  shell_quote(net_log.string()) + " --dump-dom " + shell_quote(url));
  run.dom = dom.stdout_text;
  std::istringstream err(dom.stderr_text);
  for (std::string line; std::getline(err, line);)
    if (line.find(":CONSOLE") != std::string::npos)
      run.console.push_back(line);
  run.requests = page_requests(net_log);
  run.screenshot = dir / "shot.png";
  run_command("timeout 120 " + common + "--hide-scrollbars --window-size=1200,900 --screenshot=" +
              shell_quote(run.screenshot.string()) + " " + shell_quote(url));
  return run;
}

// Elements whose class attribute holds `name` as one of its classes (the attribute only, not
// the script text that names the class). No <regex>: GCC 12 warns falsely inside it under ASan.
std::size_t count_class(const std::string& dom, const std::string& name) {
  const std::string attribute = "class=\"";
  std::size_t count = 0;
  for (std::size_t at = dom.find(attribute); at != std::string::npos;
       at = dom.find(attribute, at + 1)) {
    const std::size_t begin = at + attribute.size();
    const std::size_t end = dom.find('"', begin);
    if (end == std::string::npos)
      break;
    std::istringstream classes(dom.substr(begin, end - begin));
    for (std::string c; classes >> c;) {
      if (c == name) {
        ++count;
        break;
      }
    }
  }
  return count;
}

TEST(ReportBrowser, OpensOfflineWithoutErrorsOrRequestsAndDrawsTheMap) {
  const std::string chromium = chromium_command();
  if (chromium.empty())
    GTEST_SKIP() << "chromium is not installed (Debian packages chromium, chromium-driver; "
                    "tools/setup.sh installs them): the browser test needs it";
  TempDir dir;
  const auto report = dir / "report.html";
  const auto r = run_planner("report missions/examples/city_center.yaml --method dla --out " +
                             shell_quote(report.string()) + " --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;

  // The checks can fail: a page with a console error and two outside requests is caught.
  write_text(dir / "control" / "bad.html",
             "<html><body><img src=\"http://example.com/x.png\"><script>console.error('x');"
             "fetch('https://example.org/y').catch(() => {});</script></body></html>");
  const BrowserRun control =
      open_in_chromium(chromium, dir / "control" / "bad.html", dir / "control");
  EXPECT_FALSE(control.console.empty());
  EXPECT_GE(control.requests.size(), 2u);

  const BrowserRun run = open_in_chromium(chromium, report, dir / "run");
  EXPECT_TRUE(run.console.empty()) << run.console.front();
  EXPECT_TRUE(run.requests.empty()) << run.requests.front();
  EXPECT_NE(run.dom.find("data-rp-ready=\"yes\""), std::string::npos);  // the script finished
  EXPECT_EQ(count_class(run.dom, "rp-overlay"), 1u);     // the risk map overlay image
  EXPECT_GT(count_class(run.dom, "rp-zone"), 0u);        // no-fly and obstacle polygons
  EXPECT_EQ(count_class(run.dom, "rp-trajectory"), 2u);  // straight and south_bypass
  EXPECT_GE(count_class(run.dom, "rp-primitive"), 2u);
  EXPECT_EQ(count_class(run.dom, "rp-chart"), 2u);

  // The screenshot is not blank: many colours, a spread of brightness and a good share of ink.
  const plot::Image shot = plot::read_png(run.screenshot);
  std::set<std::uint32_t> colours;
  double sum = 0.0, sum2 = 0.0;
  std::size_t ink = 0;
  const std::size_t n = static_cast<std::size_t>(shot.width()) * shot.height();
  for (int y = 0; y < shot.height(); ++y)
    for (int x = 0; x < shot.width(); ++x) {
      const plot::Rgb c = shot.at(x, y);
      colours.insert((std::uint32_t{c.r} << 16) | (std::uint32_t{c.g} << 8) | c.b);
      const double l = 0.299 * c.r + 0.587 * c.g + 0.114 * c.b;
      sum += l;
      sum2 += l * l;
      ink += l < 240.0;
    }
  const double mean = sum / n, sd = std::sqrt(std::max(0.0, sum2 / n - mean * mean));
  EXPECT_GT(colours.size(), 200u);
  EXPECT_GT(sd, 20.0);
  EXPECT_GT(static_cast<double>(ink) / n, 0.15);  // the map and its overlay fill much of the view
}

}  // namespace
}  // namespace riskplan::test
