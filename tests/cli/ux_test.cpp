// What a user sees around the commands (issue 21, items 3, 6, 7): excite's exact rest, progress on
// a terminal only, check's proposed closed reference and singular poses inside the limits.

#include <gtest/gtest.h>
#include <pty.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "support/test_support.hpp"

namespace {

namespace fs = std::filesystem;
using loopdyn::test::CliRun;
using loopdyn::test::lines;
using loopdyn::test::slurp;

fs::path temp_dir() { return loopdyn::test::process_temp_dir("loopdyn_ux_test"); }
CliRun run(const std::string& args) { return loopdyn::test::run_cli(args, temp_dir()); }
std::string q(const fs::path& p) { return "'" + p.string() + "'"; }
bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

/// The numeric rows of a CSV (the `#` lines and the header skipped) and its header's names.
struct Csv {
  std::vector<std::string> head;
  std::vector<std::vector<double>> rows;
  size_t column(const std::string& name) const {
    for (size_t i = 0; i < head.size(); ++i)
      if (head[i] == name) return i;
    ADD_FAILURE() << "no column " << name;
    return 0;
  }
};
Csv read_csv(const fs::path& p) {
  Csv c;
  for (const std::string& line : lines(slurp(p))) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> cells;
    std::stringstream in(line);
    for (std::string cell; std::getline(in, cell, ',');) cells.push_back(cell);
    if (c.head.empty()) {
      c.head = cells;
      continue;
    }
    std::vector<double> row;
    for (const std::string& cell : cells) row.push_back(std::stod(cell));
    c.rows.push_back(row);
  }
  return c;
}

}  // namespace

// The excitation is at rest at t = 0 and t = T: its rates there are exact zeros (not the 1e-16 of
// the series' rounding), its end pose is its start pose, and `simulate` adds no Coulomb force at
// those samples (sign(0) = 0) while it does along the motion.
TEST(CliUx, ExciteIsExactlyAtRestAndSimulateAddsNoFrictionThere) {
  const fs::path dir = temp_dir() / "rest";
  fs::remove_all(dir);
  fs::create_directories(dir);
  for (const std::string robot : {"robots/lifting_fourbar.yaml", "robots/parallelogram.yaml"}) {
    const fs::path exc = dir / "exc.csv";
    const CliRun e = run("excite " + robot + " --out " + q(exc) +
                         " --duration 4 --harmonics 3 --sample-rate 50 --starts 1 " + "--max-evaluations 40 --force");
    ASSERT_EQ(e.code, 0) << e.err;
    const Csv c = read_csv(exc);
    ASSERT_GT(c.rows.size(), 3u);
    const size_t n = (c.head.size() - 1) / 3;
    ASSERT_EQ(c.head.size(), 1 + 3 * n);
    for (const auto* row : {&c.rows.front(), &c.rows.back()})
      for (size_t j = 1 + n; j < c.head.size(); ++j) EXPECT_EQ((*row)[j], 0.0) << robot << " " << c.head[j];
    for (size_t j = 1; j <= n; ++j) EXPECT_EQ(c.rows.back()[j], c.rows.front()[j]) << robot << " " << c.head[j];

    const fs::path plain = dir / "plain.csv", rubbing = dir / "rubbing.csv";
    ASSERT_EQ(run("simulate " + robot + " " + q(exc) + " --out " + q(plain) + " --noise 0 --force").code, 0);
    std::string coulomb = "5";
    for (size_t j = 1; j < n; ++j) coulomb += ",5";
    const CliRun s = run("simulate " + robot + " " + q(exc) + " --out " + q(rubbing) + " --noise 0 --coulomb " +
                         coulomb + " --force");
    ASSERT_EQ(s.code, 0) << s.err;
    const Csv a = read_csv(plain), b = read_csv(rubbing);
    ASSERT_EQ(a.rows.size(), c.rows.size());
    ASSERT_EQ(b.rows.size(), c.rows.size());
    double moving = 0;
    for (size_t j = 0; j < n; ++j) {
      const size_t col = a.column("tau_" + c.head[1 + j]);
      EXPECT_EQ(b.rows.front()[col], a.rows.front()[col]) << robot << " " << a.head[col];
      EXPECT_EQ(b.rows.back()[col], a.rows.back()[col]) << robot << " " << a.head[col];
      moving = std::max(moving, std::abs(b.rows[c.rows.size() / 3][col] - a.rows[c.rows.size() / 3][col]));
    }
    EXPECT_GT(moving, 1.0) << robot << ": the Coulomb force along the motion";
  }
}

// A new description whose passive reference values do not close the loops: check names every
// wrong value at once and proposes the closed reference (the assembly mode nearest the given
// values) in the description's syntax; pasted over the reference, the file loads. The class:
// values a little off (Newton from them converges elsewhere than given) and far off (Newton from
// them fails), on a parallelogram and a four-bar.
TEST(CliUx, CheckProposesTheClosedReference) {
  struct Case {
    std::string robot, from, to;
    std::vector<std::string> named;  // the passive coordinates reported as off
  };
  const std::string par = "passive: {rho: 1.5707963, eta: 1.5707963, xi: 1.5707963}";
  const std::string four = slurp(fs::path(LOOPDYN_SOURCE_DIR) / "robots/fourbar.yaml");
  const size_t at = four.find("passive: {"), end = four.find('}', at);
  ASSERT_NE(at, std::string::npos);
  const std::string four_passive = four.substr(at, end + 1 - at);
  for (const Case& c : std::vector<Case>{
           {"robots/parallelogram.yaml", par, "passive: {rho: 1.62, eta: 1.52, xi: 1.5707963}", {"rho", "eta"}},
           {"robots/parallelogram.yaml", par, "passive: {rho: 2.6, eta: 0.6, xi: 2.5}", {"rho", "eta", "xi"}},
           {"robots/fourbar.yaml", four_passive, "passive: {rho: 2.3, eta: 2.3, xi: 1.3}", {"rho", "eta", "xi"}}}) {
    std::string text = slurp(fs::path(LOOPDYN_SOURCE_DIR) / c.robot);
    const size_t p = text.find(c.from);
    ASSERT_NE(p, std::string::npos) << c.robot;
    text.replace(p, c.from.size(), c.to);
    const fs::path f = temp_dir() / "wrong_reference.yaml";
    std::ofstream(f) << text;
    const CliRun r = run("check " + q(f));
    EXPECT_EQ(r.code, 2) << c.robot << " " << c.to << ": " << r.out;
    for (const std::string& name : c.named) EXPECT_TRUE(contains(r.err, name + " = ")) << c.to << ": " << r.err;
    // the proposal, at the end of the one-line error: "... paste over the reference: reference: {...}"
    const size_t at_proposal = r.err.find("paste over the reference: reference: {q: [");
    ASSERT_NE(at_proposal, std::string::npos) << r.err;
    const size_t from = r.err.find("reference: {q: [", at_proposal);
    const std::string proposal = r.err.substr(from, r.err.find('\n', from) - from);
    EXPECT_EQ(lines(r.err).size(), 1u) << r.err;
    ASSERT_FALSE(proposal.empty()) << r.err;
    const size_t ref = text.find("reference: {");
    ASSERT_NE(ref, std::string::npos);
    text.replace(ref, text.find('\n', ref) - ref, proposal);
    std::ofstream(f) << text;
    const CliRun fixed = run("check " + q(f) + " --json");
    EXPECT_EQ(fixed.code, 0) << c.to << ": " << proposal << "\n" << fixed.err;
    // the closed configuration of the shipped file's reference (the mode the values were near),
    // to the 12 digits printed
    const CliRun shipped = run("check " + c.robot + " --json");
    ASSERT_EQ(shipped.code, 0);
    const nlohmann::json a = nlohmann::json::parse(shipped.out)["reference"],
                         b = nlohmann::json::parse(fixed.out)["reference"];
    for (const auto& [name, value] : a.items())
      EXPECT_NEAR(b[name].get<double>(), value.get<double>(), 1e-10) << c.to << ": " << name;
  }
}

// Limits through a parallelogram's collinear pose (phi = 0): check warns and names the pose,
// which invdyn then refuses; the shipped limits (10 deg clear of it) give no such warning.
TEST(CliUx, CheckWarnsOfASingularPoseInsideTheLimits) {
  std::string text = slurp(fs::path(LOOPDYN_SOURCE_DIR) / "robots/parallelogram.yaml");
  const std::string limits = "limits: {phi: [0.1745, 2.9671]}";
  const size_t p = text.find(limits);
  ASSERT_NE(p, std::string::npos);
  const CliRun clear = run("check robots/parallelogram.yaml");
  ASSERT_EQ(clear.code, 0) << clear.err;
  EXPECT_FALSE(contains(clear.out + clear.err, "singular pose")) << clear.out;
  for (const auto& [range, pose] : std::vector<std::pair<std::string, std::string>>{
           {"[-0.5, 2.9671]", "phi = 0 "}, {"[0.1745, 3.5]", "phi = 3.14159 "}}) {
    std::string t = text;
    t.replace(p, limits.size(), "limits: {phi: " + range + "}");
    const fs::path f = temp_dir() / "parallelogram_through.yaml";
    std::ofstream(f) << t;
    const CliRun r = run("check " + q(f));
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_TRUE(contains(r.out, "the limits include a singular pose of loop 1 (frame 5 closes frame 4)")) << r.out;
    EXPECT_TRUE(contains(r.out, pose)) << range << ": " << r.out;
  }
  const fs::path f = temp_dir() / "parallelogram_through.yaml";
  EXPECT_EQ(run("invdyn " + q(f) + " --q 0").code, 1);
}

namespace {

/// Runs the tool on a pseudo-terminal (stdout and stderr both the terminal, as in a shell) in the
/// source directory; everything it wrote and its exit code.
CliRun run_on_terminal(const std::vector<std::string>& args) {
  int master = -1;
  const pid_t pid = forkpty(&master, nullptr, nullptr, nullptr);
  if (pid < 0) return {};
  if (pid == 0) {
    if (chdir(LOOPDYN_SOURCE_DIR) != 0) _exit(127);
    std::vector<char*> argv{const_cast<char*>(LOOPDYN_CLI)};
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(LOOPDYN_CLI, argv.data());
    _exit(127);
  }
  CliRun r;
  char buf[4096];
  for (;;) {
    const ssize_t got = read(master, buf, sizeof buf);
    if (got > 0) r.out.append(buf, static_cast<size_t>(got));
    else if (got < 0 && errno == EINTR) continue;
    else break;  // EIO: the child closed the terminal
  }
  close(master);
  int status = 0;
  waitpid(pid, &status, 0);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

}  // namespace

// Progress: on a terminal excite shows one line rewritten in place (\r) and cleared before its
// results; with --quiet, or when stderr is no terminal (a file, as in run), nothing of it.
TEST(CliUx, ProgressOnATerminalOnly) {
  const fs::path out = temp_dir() / "progress.csv";
  const std::vector<std::string> excite = {
      "excite", "robots/lifting_fourbar.yaml", "--out", out.string(), "--duration", "4", "--harmonics", "3", "--starts",
      "1",      "--max-evaluations",           "40",    "--force"};
  const CliRun tty = run_on_terminal(excite);
  ASSERT_EQ(tty.code, 0) << tty.out;
  const size_t line = tty.out.find("\rexcite: ");
  ASSERT_NE(line, std::string::npos) << tty.out;
  EXPECT_TRUE(contains(tty.out, " %")) << tty.out;
  // cleared: the last \r of the progress is followed by blanks and another \r, before the results
  const size_t results = tty.out.find("exciting trajectory");
  ASSERT_NE(results, std::string::npos) << tty.out;
  const size_t last = tty.out.rfind('\r', results);
  ASSERT_NE(last, std::string::npos);
  const size_t clear = tty.out.rfind('\r', last - 1);
  ASSERT_NE(clear, std::string::npos);
  EXPECT_EQ(tty.out.find_first_not_of(' ', clear + 1), last) << tty.out;

  std::vector<std::string> quiet = excite;
  quiet.push_back("--quiet");
  const CliRun qt = run_on_terminal(quiet);
  ASSERT_EQ(qt.code, 0) << qt.out;
  EXPECT_FALSE(contains(qt.out, "excite: ")) << qt.out;
  EXPECT_TRUE(contains(qt.out, "exciting trajectory")) << qt.out;

  std::string words;
  for (const std::string& a : excite) words += " '" + a + "'";
  const CliRun file = run(words);
  ASSERT_EQ(file.code, 0) << file.err;
  EXPECT_FALSE(contains(file.err, "\r")) << file.err;
  EXPECT_FALSE(contains(file.err, "excite: ")) << file.err;
  // the other long commands alike: identify and base-params on a terminal, --quiet, a file
  const fs::path rec = temp_dir() / "progress_rec.csv";
  ASSERT_EQ(run("simulate robots/lifting_fourbar.yaml " + q(out) + " --out " + q(rec) + " --force").code, 0);
  for (const std::vector<std::string>& cmd :
       {std::vector<std::string>{"identify", "robots/lifting_fourbar.yaml", rec.string()},
        std::vector<std::string>{"base-params", "robots/fourbar.yaml"}}) {
    const CliRun t = run_on_terminal(cmd);
    EXPECT_EQ(t.code, 0) << t.out;
    EXPECT_TRUE(contains(t.out, "\r" + cmd[0] + ": ")) << t.out;
    std::vector<std::string> quiet_cmd = cmd;
    quiet_cmd.push_back("--quiet");
    const CliRun tq = run_on_terminal(quiet_cmd);
    EXPECT_EQ(tq.code, 0) << tq.out;
    EXPECT_FALSE(contains(tq.out, cmd[0] + ": ")) << tq.out;
    std::string w;
    for (const std::string& a : cmd) w += " '" + a + "'";
    const CliRun f = run(w);
    EXPECT_EQ(f.code, 0) << f.err;
    EXPECT_FALSE(contains(f.err, "\r")) << f.err;
  }
}

namespace {

/// The charts' data a report page embeds (tools/chart_page.hpp), parsed.
nlohmann::json embedded_charts(const std::string& page) {
  const std::string open = "<script type=\"application/json\" id=\"loopdyn-charts\">";
  const size_t a = page.find(open), b = page.find("</script>", a);
  return a == std::string::npos ? nlohmann::json()
                                : nlohmann::json::parse(page.substr(a + open.size(), b - a - open.size()));
}

const nlohmann::json* chart(const nlohmann::json& charts, const std::string& id) {
  for (const auto& c : charts)
    if (c["id"] == id) return &c;
  return nullptr;
}

}  // namespace

// identify --report with the consistent estimate and --validate: the page holds the identified
// bodies (mass, centre of mass, inertia of each, beside the description's), a validation residual
// chart whose RMS is the reported validation error, and a %sigma chart on a log scale with every
// value as identified (one above 100 % among them: not capped).
TEST(CliUx, IdentifyReportShowsBodiesValidationResidualAndUncappedSigma) {
  const fs::path dir = temp_dir() / "report_ux";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path exc = dir / "exc.csv", val = dir / "val.csv", rec = dir / "rec.csv", recv = dir / "recv.csv";
  ASSERT_EQ(run("excite robots/lifting_fourbar.yaml --out " + q(exc) +
                " --duration 4 --harmonics 3 --sample-rate 100 --starts 1 --max-evaluations 100")
                .code,
            0);
  ASSERT_EQ(run("excite robots/lifting_fourbar.yaml --out " + q(val) +
                " --duration 3 --harmonics 3 --sample-rate 100 --starts 1 --max-evaluations 50 --seed 4")
                .code,
            0);
  ASSERT_EQ(run("simulate robots/lifting_fourbar.yaml " + q(exc) + " --out " + q(rec) +
                " --noise 0.005 --viscous 3 --coulomb 5")
                .code,
            0);
  ASSERT_EQ(run("simulate robots/lifting_fourbar.yaml " + q(val) + " --out " + q(recv) +
                " --noise 0.005 --viscous 3 --coulomb 5 --seed 2")
                .code,
            0);
  const CliRun r = run("identify robots/lifting_fourbar.yaml " + q(rec) + " --method consistent --validate " + q(recv) +
                       " --report " + q(dir / "report") + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  const std::string page = slurp(dir / "report" / "index.html");
  const nlohmann::json charts = embedded_charts(page);

  // the validation residual: prediction - measurement on the validation recording
  const nlohmann::json* vr = chart(charts, "validation_residual1");
  ASSERT_NE(vr, nullptr) << charts.size();
  const nlohmann::json& y = (*vr)["series"][0]["y"];
  ASSERT_EQ(y.size(), (*vr)["t"].size());
  double ss = 0;
  for (const auto& e : y) ss += e.get<double>() * e.get<double>();
  const double rms = std::sqrt(ss / static_cast<double>(y.size())), want = j["validation"]["rms"][0].get<double>();
  EXPECT_NEAR(rms, want, 1e-4 * want);  // the page's numbers have 6 digits

  // %sigma: log scale, one point per finite value, each the identified one (6 digits)
  const nlohmann::json* sg = chart(charts, "sigma");
  ASSERT_NE(sg, nullptr);
  EXPECT_EQ((*sg)["y"]["log"], true);
  std::map<std::string, double> shown;
  for (const auto& s : (*sg)["series"])
    for (size_t k = 0; k < s["y"].size(); ++k) shown[s["tips"][k].get<std::string>()] = s["y"][k].get<double>();
  double largest = 0;
  for (const auto& p : j["parameters"]) {
    if (p["std_rel"].is_null()) continue;
    const double s = p["std_rel"].get<double>();
    largest = std::max(largest, s);
    ASSERT_TRUE(shown.count(p["name"].get<std::string>())) << p;
    EXPECT_NEAR(shown[p["name"].get<std::string>()], s, 1e-5 * s) << p;
  }
  EXPECT_GT(largest, 100) << "the fixture should have a %sigma above 100 % (the cap this checks is gone)";

  // the bodies: every body of the consistent estimate with its mass and centre of mass
  const size_t table = page.find("<table id=\"bodies\">");
  ASSERT_NE(table, std::string::npos);
  std::map<std::string, double> standard;
  for (const auto& s : j["standard"]) standard[s["name"].get<std::string>()] = s["value"].get<double>();
  for (const int frame : {1, 2, 3}) {
    const size_t row = page.find(fmt::format("<tr class=\"identified\" data-frame=\"{}\">", frame), table);
    ASSERT_NE(row, std::string::npos) << frame;
    const std::string line = page.substr(row, page.find('\n', row) - row);
    // the numeric cells: mass, com x, y, z, XX, XY, XZ, YY, YZ, ZZ (3 significant digits)
    std::vector<double> cells;
    for (size_t a = line.find("<td>"); a != std::string::npos; a = line.find("<td>", a + 4)) {
      const std::string cell = line.substr(a + 4, line.find("</td>", a) - a - 4);
      cells.push_back(std::stod(cell));
    }
    ASSERT_GE(cells.size(), 10u) << line;
    const double m = standard[fmt::format("M{}", frame)];
    const std::vector<double> want = {m,
                                      standard[fmt::format("MX{}", frame)] / m,
                                      standard[fmt::format("MY{}", frame)] / m,
                                      standard[fmt::format("MZ{}", frame)] / m,
                                      standard[fmt::format("XX{}", frame)],
                                      standard[fmt::format("XY{}", frame)],
                                      standard[fmt::format("XZ{}", frame)],
                                      standard[fmt::format("YY{}", frame)],
                                      standard[fmt::format("YZ{}", frame)],
                                      standard[fmt::format("ZZ{}", frame)]};
    for (size_t k = 0; k < want.size(); ++k)  // 3 digits: within half a unit of the third
      EXPECT_NEAR(cells[k], want[k], 5e-3 * std::abs(want[k]) + 1e-300) << frame << " cell " << k << ": " << line;
  }
}
