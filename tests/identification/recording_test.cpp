// Reading and writing recordings of measured joint data (include/loopdyn/identification/recording.hpp).
//
// Oracles: the writer and the reader against each other bit for bit (17 significant digits); the
// same samples in every delimiter, in any column order and as a .mat file written here with
// libmatio itself (v5 and v7.3); every error's place found in the test text by searching for the
// offending token (test_support.hpp, place()), independently of the reader's field splitting;
// for the resampling, polynomials up to degree 3 (which a not-a-knot cubic spline reproduces
// exactly) and a sine against its exact values, with the error of linear interpolation on the same
// samples as the yardstick.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include <fmt/format.h>
#include <matio.h>

#include "loopdyn/dynamics/closed_chain.hpp"
#include "loopdyn/dynamics/drive_train.hpp"
#include "loopdyn/identification/recording.hpp"
#include "loopdyn/identification/simulate.hpp"
#include "loopdyn/model/parameters.hpp"
#include "support/test_support.hpp"

namespace {

using namespace loopdyn;
using namespace loopdyn::test;
namespace fs = std::filesystem;

const Model& kr700pa() {
  static const Model m = load_model(source_path("robots/kr700pa.yaml"));
  return m;
}

/// The active coordinates' names of the model.
std::vector<std::string> active_names(const Model& m) {
  return std::vector<std::string>(m.coord_name.begin(), m.coord_name.begin() + m.n_active);
}

/// True when both matrices have the same shape and the same bits.
bool same_bits(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<size_t>(a.size())) == 0;
}

void expect_same_recording(const Recording& a, const Recording& b) {
  EXPECT_TRUE(same_bits(a.t, b.t));
  EXPECT_TRUE(same_bits(a.q, b.q));
  EXPECT_TRUE(same_bits(a.qd, b.qd));
  EXPECT_TRUE(same_bits(a.qdd, b.qdd));
  EXPECT_TRUE(same_bits(a.tau, b.tau));
  EXPECT_EQ(a.has_qd, b.has_qd);
  EXPECT_EQ(a.has_qdd, b.has_qdd);
}

/// A recording of the model with `n` samples of random values over many magnitudes (and a -0),
/// t = t0 + k dt; rates where has_qd / has_qdd, zero elsewhere.
Recording random_recording(const Model& m, int n, double t0, double dt, std::mt19937_64& rng,
                           const std::vector<bool>& has_qd, const std::vector<bool>& has_qdd) {
  std::uniform_real_distribution<double> u(-1, 1), e(-8, 8);
  const auto value = [&] { return u(rng) * std::pow(10.0, e(rng)); };
  const int na = m.n_active;
  Recording r;
  r.t.resize(n);
  for (int k = 0; k < n; ++k) r.t[k] = t0 + k * dt;
  r.q = r.qd = r.qdd = r.tau = Eigen::MatrixXd::Zero(n, na);
  for (int k = 0; k < n; ++k)
    for (int i = 0; i < na; ++i) {
      r.q(k, i) = value();
      r.tau(k, i) = value();
      if (has_qd[i]) r.qd(k, i) = value();
      if (has_qdd[i]) r.qdd(k, i) = value();
    }
  r.q(1, 0) = -0.0;
  r.has_qd = has_qd;
  r.has_qdd = has_qdd;
  return r;
}

std::string to_csv(const Model& m, const Recording& r, bool with_rates) {
  std::ostringstream out;
  write_recording_csv(m, r, out, with_rates);
  return out.str();
}

/// A small CSV text of the model: header t, <var>..., tau_<var>...; sample k at t = k ms, position
/// i = 0.1 (i + 1) + 0.001 k, force i = 10 (i + 1) + 0.1 k; with the delimiter `d`.
std::string small_csv(const Model& m, int n = 5, const std::string& d = ",") {
  std::string s = "t";
  for (const std::string& v : active_names(m)) s += d + v;
  for (const std::string& v : active_names(m)) s += d + "tau_" + v;
  s += "\n";
  for (int k = 0; k < n; ++k) {
    s += fmt::format("{:.3f}", 0.001 * k);
    for (int i = 0; i < m.n_active; ++i) s += fmt::format("{}{:.4f}", d, 0.1 * (i + 1) + 0.001 * k);
    for (int i = 0; i < m.n_active; ++i) s += fmt::format("{}{:.1f}", d, 10.0 * (i + 1) + 0.1 * k);
    s += "\n";
  }
  return s;
}

/// The lines of a text, and a text from lines.
std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> v;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) v.push_back(l);
  return v;
}
std::string joined(const std::vector<std::string>& lines) {
  std::string s;
  for (const std::string& l : lines) s += l + "\n";
  return s;
}

std::string csv_error(const std::string& text, const RecordingOptions& o = {}) {
  return input_error_of([&] { parse_recording_csv(kr700pa(), text, "rec.csv", o); }, "the text\n" + text);
}

/// "LINE:COL" moved `by` columns to the right.
std::string shifted(const std::string& where, int by) {
  const size_t colon = where.find(':');
  return where.substr(0, colon + 1) + std::to_string(std::stoi(where.substr(colon + 1)) + by);
}

/// Asserts the one-line message "rec.csv:WHERE: error: ..." (WHERE "" : "rec.csv: error: ...")
/// with every one of `parts`.
void expect_csv_error(const std::string& text, const std::string& where, const std::vector<std::string>& parts,
                      const RecordingOptions& o = {}) {
  const std::string msg = csv_error(text, o);
  const std::string prefix = where.empty() ? "rec.csv: error: " : "rec.csv:" + where + ": error: ";
  EXPECT_EQ(msg.substr(0, prefix.size()), prefix) << "message: " << msg;
  for (const std::string& p : parts) EXPECT_NE(msg.find(p), std::string::npos) << "missing '" << p << "' in: " << msg;
  EXPECT_EQ(msg.find('\n'), std::string::npos) << "one line expected: " << msg;
}

/// A fresh directory for the files of one test, removed afterwards.
class TempDir : public testing::Test {
 protected:
  void SetUp() override {
    std::random_device rd;
    dir_ = fs::temp_directory_path() /
           fmt::format("loopdyn_recording_{}_{}", testing::UnitTest::GetInstance()->current_test_info()->name(), rd());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

// ---------------------------------------------------------------------------------------------
// Writing and reading back

TEST(Recording, RoundTripIsBitwise) {
  const Model& m = kr700pa();
  ASSERT_EQ(m.n_active, 4);
  std::mt19937_64 rng(20261217);
  const std::vector<bool> has_qd{true, false, true, true}, has_qdd{false, true, false, false};
  const Recording r = random_recording(m, 200, 12.345, 0.004, rng, has_qd, has_qdd);
  const std::string text = to_csv(m, r, true);
  EXPECT_EQ(text.rfind("# loopdyn recording: " + m.name + "\n", 0), 0u) << text.substr(0, 200);

  const Recording back = parse_recording_csv(m, text, "rt.csv");
  expect_same_recording(r, back);
  EXPECT_EQ(back.file, "rt.csv");
  EXPECT_TRUE(back.ignored_columns.empty());
  EXPECT_TRUE(back.notes.empty()) << back.notes.front();
  EXPECT_NEAR(back.sample_period(), 0.004, 1e-15);
  EXPECT_EQ(to_csv(m, back, true), text);  // and writing it again gives the same text

  // without the rates: positions and forces only, every rate to be computed
  const Recording bare = parse_recording_csv(m, to_csv(m, r, false), "rt.csv");
  EXPECT_TRUE(same_bits(bare.q, r.q));
  EXPECT_TRUE(same_bits(bare.tau, r.tau));
  EXPECT_EQ(bare.has_qd, std::vector<bool>(4, false));
  EXPECT_EQ(bare.has_qdd, std::vector<bool>(4, false));
  EXPECT_EQ(bare.qd, Eigen::MatrixXd::Zero(200, 4));
  EXPECT_EQ(bare.qdd, Eigen::MatrixXd::Zero(200, 4));
}

TEST(Recording, HeaderOfTheWrittenFile) {
  const Model& m = kr700pa();
  std::mt19937_64 rng(1);
  const Recording r = random_recording(m, 3, 0, 0.01, rng, {false, true, false, false}, {false, true, false, true});
  const std::vector<std::string> lines = lines_of(to_csv(m, r, true));
  ASSERT_EQ(lines.size(), 6u);
  EXPECT_EQ(lines[0], "# loopdyn recording: KR 700 PA type");
  EXPECT_EQ(lines[1][0], '#');
  EXPECT_EQ(lines[2], "t,q1,q2,q3,q4,qd_q2,qdd_q2,qdd_q4,tau_q1,tau_q2,tau_q3,tau_q4");
  EXPECT_EQ(lines[3].substr(0, 2), "0,");
  EXPECT_EQ(lines_of(to_csv(m, r, false))[2], "t,q1,q2,q3,q4,tau_q1,tau_q2,tau_q3,tau_q4");
}

TEST_F(TempDir, ReadsCsvAndTxtFiles) {
  const Model& m = kr700pa();
  std::mt19937_64 rng(7);
  const Recording r = random_recording(m, 50, 0, 0.001, rng, {true, true, true, true}, {true, true, true, true});
  for (const std::string name : {"a.csv", "b.txt", "C.CSV"}) {
    {
      std::ofstream out(path(name));
      write_recording_csv(m, r, out, true);
    }
    const Recording back = read_recording(m, path(name));
    expect_same_recording(r, back);
    EXPECT_EQ(back.file, path(name));
  }
}

TEST(Recording, WriterChecksItsArgument) {
  const Model& m = kr700pa();
  std::mt19937_64 rng(3);
  Recording r = random_recording(m, 10, 0, 0.01, rng, {true, true, true, true}, {true, true, true, true});
  std::ostringstream out;
  Recording wrong = r;
  wrong.tau.conservativeResize(10, 3);
  EXPECT_THROW(write_recording_csv(m, wrong, out, false), std::invalid_argument);
  wrong = r;
  wrong.q.conservativeResize(9, 4);
  try {
    write_recording_csv(m, wrong, out, false);
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("write_recording_csv: r.q has 9 rows, r.t has 10 samples"), std::string::npos)
        << e.what();
  }
  wrong = r;
  wrong.has_qdd.pop_back();
  EXPECT_THROW(write_recording_csv(m, wrong, out, true), std::invalid_argument);
  EXPECT_NO_THROW(write_recording_csv(m, wrong, out, false));  // rates not written, not needed
  wrong = r;
  wrong.qd(4, 2) = std::nan("");
  try {
    write_recording_csv(m, wrong, out, true);
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("column 'qd_q3' sample 4 is nan"), std::string::npos) << e.what();
  }
}

// ---------------------------------------------------------------------------------------------
// The format: delimiters, comments, column order

TEST(Recording, EveryDelimiterReadsTheSame) {
  const Model& m = kr700pa();
  const Recording comma = parse_recording_csv(m, small_csv(m, 5, ","), "a.csv");
  ASSERT_EQ(comma.samples(), 5);
  EXPECT_EQ(comma.t[3], 0.003);
  EXPECT_EQ(comma.q(3, 1), 0.203);
  EXPECT_EQ(comma.tau(4, 3), 40.4);
  for (const std::string d : {";", "\t", " ; ", " ,", "\t "}) {
    SCOPED_TRACE("delimiter '" + d + "'");
    expect_same_recording(comma, parse_recording_csv(m, small_csv(m, 5, d), "a.csv"));
  }
}

TEST(Recording, CommentsBlankLinesAndLineEnds) {
  const Model& m = kr700pa();
  const Recording plain = parse_recording_csv(m, small_csv(m), "a.csv");
  std::vector<std::string> l = lines_of(small_csv(m));
  l.insert(l.begin() + 3, "# a comment between samples, with, commas; and semicolons");
  l.insert(l.begin() + 2, "");
  l.insert(l.begin() + 1, "   ");
  l.insert(l.begin(), "  # indented comment before the header");
  l.insert(l.begin(), "");
  l.insert(l.begin(), "# recorded on the test bench");
  const Recording commented = parse_recording_csv(m, joined(l), "a.csv");
  expect_same_recording(plain, commented);
  // CRLF line ends, a UTF-8 byte-order mark, no newline at the end
  std::string crlf = "\xEF\xBB\xBF";
  for (const std::string& line : l) crlf += line + "\r\n";
  crlf.resize(crlf.size() - 2);
  expect_same_recording(plain, parse_recording_csv(m, crlf, "a.csv"));
}

TEST(Recording, ColumnsInAnyOrderExtraColumnsListed) {
  const Model& m = kr700pa();
  const Recording plain = parse_recording_csv(m, small_csv(m), "a.csv");
  const std::vector<std::string> v = active_names(m);
  // header: a shuffled order with quoted names, optional rates of two coordinates, an extra
  // text column, a passive coordinate and another passive one's rate
  std::string header = fmt::format("tau_{3},status,\"{1}\",qd_{2},tau_{0},{0},t,xi34,tau_{2},{3},qdd_{0},tau_{1},"
                                   "qd_eta16,{2},notes",
                                   v[0], v[1], v[2], v[3]);
  std::string text = "# shuffled\n" + header + "\n";
  for (int k = 0; k < 5; ++k) {
    const auto q = [&](int i) { return fmt::format("{:.4f}", 0.1 * (i + 1) + 0.001 * k); };
    const auto tau = [&](int i) { return fmt::format("{:.1f}", 10.0 * (i + 1) + 0.1 * k); };
    text += fmt::format("{},OK,{},{},{},{},{:.3f},0.5,{},{},{},{},n/a,{},free text; here\n", tau(3), q(1), 100 + k,
                        tau(0), q(0), 0.001 * k, tau(2), q(3), -k, tau(1), q(2));
  }
  const Recording r = parse_recording_csv(m, text, "a.csv");
  EXPECT_TRUE(same_bits(r.t, plain.t));
  EXPECT_TRUE(same_bits(r.q, plain.q));
  EXPECT_TRUE(same_bits(r.tau, plain.tau));
  EXPECT_EQ(r.has_qd, (std::vector<bool>{false, false, true, false}));
  EXPECT_EQ(r.has_qdd, (std::vector<bool>{true, false, false, false}));
  EXPECT_EQ(r.qd(4, 2), 104);
  EXPECT_EQ(r.qdd(3, 0), -3);
  EXPECT_EQ(r.qd.col(0), Eigen::VectorXd::Zero(5));
  EXPECT_EQ(r.ignored_columns, (std::vector<std::string>{"status", "xi34", "qd_eta16", "notes"}));
  ASSERT_EQ(r.notes.size(), 1u);
  EXPECT_NE(r.notes[0].find("columns 'xi34', 'qd_eta16' name passive coordinates"), std::string::npos) << r.notes[0];
}

// Every shipped robot and test fixture: its own column names read, and round-trip.
class RecordingOfRobot : public RobotFileTest {};

TEST_P(RecordingOfRobot, ReadsItsOwnColumns) {
  const Model& m = model_;
  const Recording r = parse_recording_csv(m, small_csv(m), "a.csv");
  ASSERT_EQ(r.samples(), 5);
  ASSERT_EQ(r.q.cols(), m.n_active);
  for (int i = 0; i < m.n_active; ++i) {
    EXPECT_EQ(r.q(2, i), std::stod(fmt::format("{:.4f}", 0.1 * (i + 1) + 0.002))) << m.coord_name[i];
    EXPECT_EQ(r.tau(2, i), std::stod(fmt::format("{:.1f}", 10.0 * (i + 1) + 0.2))) << m.coord_name[i];
  }
  expect_same_recording(r, parse_recording_csv(m, to_csv(m, r, true), "b.csv"));
}

INSTANTIATE_TEST_SUITE_P(Robots, RecordingOfRobot, testing::ValuesIn(robot_files()), param_name);

// A coordinate named t, or x beside qd_x: the column names would mean two things.
TEST(Recording, AmbiguousCoordinateNamesAreRefused) {
  for (const std::string& vars : {"t, var2: q", "x, var2: qd_x"}) {
    const std::string yaml =
        "loopdyn: 1\nframes:\n  - {id: 1, pred: 0, joint: revolute, active: true, var: " +
        with(vars, ", var2: ", "}\n  - {id: 2, pred: 1, joint: revolute, active: true, a: 1, var: ") + "}\n";
    const Model m = load_model_from_string(yaml, "two.yaml");
    ASSERT_EQ(m.n_active, 2);
    const std::string msg = input_error_of([&] { parse_recording_csv(m, "t,x\n0,0\n", "a.csv"); }, yaml);
    EXPECT_EQ(msg.rfind("two.yaml: error: the coordinate names make the recording column '", 0), 0u) << msg;
    EXPECT_NE(msg.find("ambiguous"), std::string::npos) << msg;
  }
}

TEST(Recording, ReadOptionsAreChecked) {
  const Model& m = kr700pa();
  const std::string text = small_csv(m);
  RecordingOptions o;
  o.min_samples = -1;
  EXPECT_THROW(parse_recording_csv(m, text, "a.csv", o), std::invalid_argument);
  o = {};
  o.uniform_tolerance = 0.5;
  EXPECT_THROW(parse_recording_csv(m, text, "a.csv", o), std::invalid_argument);
  o = {};
  o.max_step = 1.005;
  EXPECT_THROW(parse_recording_csv(m, text, "a.csv", o), std::invalid_argument);
  o.uniform_tolerance = 0;
  EXPECT_NO_THROW(parse_recording_csv(m, text, "a.csv", o));
}

// ---------------------------------------------------------------------------------------------
// Errors, each at its place

TEST(RecordingErrors, MissingColumnsAreAllListed) {
  const Model& m = kr700pa();
  std::vector<std::string> l = lines_of(small_csv(m));
  // drop tau_q3 and tau_q4 (the last two columns) and rename q2 to Q2
  for (std::string& line : l) line = line.substr(0, line.rfind(',', line.rfind(',') - 1));
  l[0] = with(l[0], ",q2,", ",Q2,");
  const std::string text = "# two comment lines\n#\n" + joined(l);
  expect_csv_error(
      text, "3:1",
      {"missing columns 'q2', 'tau_q3', 'tau_q4'", "'Q2' is not 'q2' (names are case-sensitive)",
       "needs t, q1, q2, q3, q4, tau_q1, tau_q2, tau_q3, tau_q4", "the file has t, q1, Q2, q3, q4, tau_q1, tau_q2"});
  expect_csv_error("t;q1\n0;0\n", "1:1", {"missing columns 'q2', 'q3', 'q4', 'tau_q1'", "the file has t, q1"});
}

TEST(RecordingErrors, DuplicateColumn) {
  const Model& m = kr700pa();
  const std::string text = with(small_csv(m), "tau_q2,", "q3,tau_q2,");
  expect_csv_error(text, place(text, "q3,tau_q2"), {"column 'q3' (field 7) appears twice: field 4 has the same name"});
}

TEST(RecordingErrors, EmptyColumnName) {
  const Model& m = kr700pa();
  const std::string text = with(small_csv(m), "tau_q4\n", "tau_q4, \n");
  expect_csv_error(text, "1:" + std::to_string(text.find('\n')),
                   {"field 10 of the header is empty", "a delimiter at the end?"});
  const std::string middle = with(small_csv(m), ",tau_q1,", ",,tau_q1,");
  expect_csv_error(middle, "1:" + std::to_string(middle.find(",,") + 2), {"field 6 of the header is empty"});
}

TEST(RecordingErrors, RowWithTooManyOrTooFewFields) {
  const Model& m = kr700pa();
  const std::string base = small_csv(m);
  std::vector<std::string> l = lines_of(base);
  l[3] += ",99.5";  // sample 2 (line 4): one field too many
  std::string text = joined(l);
  expect_csv_error(text, place(text, "99.5"),
                   {"the line has 10 fields, the header (line 1) has 9: field 10 has no column"});
  l = lines_of(base);
  l[3] += ",";
  text = joined(l);
  expect_csv_error(text, "4:" + std::to_string(l[3].size() + 1), {"field 10 has no column", "delimiter at the end"});
  l = lines_of(base);
  l[4] = l[4].substr(0, l[4].rfind(','));  // sample 3 (line 5): no tau_q4
  text = joined(l);
  expect_csv_error(text, "5:" + std::to_string(l[4].size() + 1),
                   {"the line has 8 fields, the header (line 1) has 9: no field for column 'tau_q4' (field 9)"});
  l = lines_of(base);
  l[2] = "0.001";
  text = joined(l);
  expect_csv_error(text, "3:6",
                   {"the line has 1 field, the header (line 1) has 9", "column 'q1' (field 2) and the ones after it"});
}

TEST(RecordingErrors, ValuesThatAreNotFiniteNumbers) {
  const Model& m = kr700pa();
  const std::string base = small_csv(m);
  const struct {
    std::string from, to, token, column, problem;
  } cases[] = {
      {"0.002,0.1020", "0.002,abc", "abc", "column 'q1' (field 2)", "'abc' is not a number"},
      {"0.2020", "nan", "nan", "column 'q2' (field 3)", "'nan' is not a finite number"},
      {"0.3030", "-inf", "-inf", "column 'q3' (field 4)", "'-inf' is not a finite number"},
      {"0.4040", "Infinity", "Infinity", "column 'q4' (field 5)", "'Infinity' is not a finite number"},
      {"20.3", "1e999", "1e999", "column 'tau_q2' (field 7)", "'1e999' is out of the range of a double"},
      {"30.4", "3.0.4", "3.0.4", "column 'tau_q3' (field 8)", "'3.0.4' is not a number"},
      {"10.1", "1 0.1", "1 0.1", "column 'tau_q1' (field 6)", "'1 0.1' is not a number"},
      {"0.004,", "0x4,", "0x4", "column 't' (field 1)", "'0x4' is not a number"},
      {"40.1", "++40.1", "++40.1", "column 'tau_q4' (field 9)", "'++40.1' is not a number"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.to);
    const std::string text = with(base, c.from, c.to);
    expect_csv_error(text, place(text, c.token), {c.column + ": " + c.problem});
  }
  // an empty field: at the column right after its delimiter
  const std::string text = with(base, ",0.2030,", ",  ,");
  expect_csv_error(text, shifted(place(text, ",  ,"), 1), {"column 'q2' (field 3) is empty"});
  // signs and exponents are numbers; an ignored column is not interpreted
  const Recording r = parse_recording_csv(m, with(with(base, "0.1030", "+1.03e-1"), "0.2040", "2.04E-1"), "a.csv");
  EXPECT_EQ(r.q(3, 0), 0.103);
  EXPECT_EQ(r.q(4, 1), 0.204);
}

TEST(RecordingErrors, TimeMustIncreaseStrictly) {
  const Model& m = kr700pa();
  std::vector<std::string> l = lines_of(small_csv(m));
  l.insert(l.begin() + 4, "# a comment line");
  l[5] = with(l[5], "0.003,", "0.002,");  // sample 3 (line 6) repeats the time of sample 2 (line 4)
  std::string text = joined(l);
  expect_csv_error(text, "6:1", {"t must increase strictly: t = 0.002 at line 6 follows t = 0.002 at line 4"});
  // t in another column than the first: the place is its field
  l = lines_of(small_csv(m));
  for (std::string& line : l) {
    const size_t c = line.find(',');
    line = line.substr(c + 1, line.find(',', c + 1) - c - 1) + "," + line.substr(0, c) +
           line.substr(line.find(',', c + 1));
  }
  l[3] = with(l[3], ",0.002,", ",0.001,");
  text = joined(l);
  expect_csv_error(text, place(text, "0.001", "0.1020"), {"t = 0.001 at line 4 follows t = 0.001 at line 3"});
}

TEST(RecordingErrors, TooFewSamples) {
  const Model& m = kr700pa();
  RecordingOptions o;
  o.min_samples = 22;
  o.min_samples_reason = "at least one per base parameter (22)";
  expect_csv_error(small_csv(m, 5), "",
                   {"the recording has 5 samples, at least 22 are needed: at least one per base parameter (22)"}, o);
  o.min_samples_reason.clear();
  expect_csv_error(small_csv(m, 21), "", {"the recording has 21 samples, at least 22 are needed"}, o);
  EXPECT_EQ(parse_recording_csv(m, small_csv(m, 22), "a.csv", o).samples(), 22);
  // one sample has no period
  const std::string one = "# one\n" + small_csv(m, 1);
  expect_csv_error(one, "3:1", {"only one sample (line 3): a recording needs at least 2"});
}

TEST(RecordingErrors, HeaderWithoutDelimiter) {
  expect_csv_error("# a recording\nt q1 q2 q3 q4 tau_q1 tau_q2 tau_q3 tau_q4\n0 1 2 3 4 5 6 7 8\n", "2:1",
                   {"the header 't q1 q2 q3 q4 tau_q1 tau_q2 tau_q3 tau_q4' has no delimiter",
                    "separated by ',', ';' or a tab", "spaces are not delimiters"});
  expect_csv_error("time\n0\n", "1:1", {"the header 'time' has no delimiter"});
  expect_csv_error("t,q1;q2\n", "1:1", {"as many ';' as ','"});
}

TEST(RecordingErrors, EmptyFileAndHeaderOnly) {
  expect_csv_error("", "", {"the file is empty: expected a header line of column names (t, q1, q2, q3, q4, tau_q1"});
  expect_csv_error("\n  \n\r\n", "", {"the file is empty"});
  expect_csv_error("# only\n\n# comments\n", "", {"the file has only comments and blank lines"});
  const std::string header_only = "# header only\n" + lines_of(small_csv(kr700pa()))[0] + "\n# no data\n\n";
  expect_csv_error(header_only, "2:1", {"no samples: no line after the header holds values"});
}

TEST(RecordingErrors, DecimalComma) {
  const Model& m = kr700pa();
  std::string text = small_csv(m, 5, ";");
  text = with(text, "0.2030", "0,2030");
  expect_csv_error(text, place(text, "0,2030"),
                   {"column 'q2' (field 3): '0,2030' has a decimal comma: the decimal point must be '.' (0.2030)"});
  text = with(small_csv(m, 5, "\t"), "\n0.001\t", "\n0,001\t");
  expect_csv_error(text, place(text, "0,001"), {"column 't' (field 1): '0,001' has a decimal comma"});
}

TEST_F(TempDir, FilesThatCannotBeRead) {
  const Model& m = kr700pa();
  const auto error = [&](const std::string& p) { return input_error_of([&] { read_recording(m, p); }, "'" + p + "'"); };
  EXPECT_EQ(error(path("missing.csv")),
            path("missing.csv") + ": error: cannot open the file: no such file or not readable");
  fs::create_directories(path("dir.csv"));
  EXPECT_EQ(error(path("dir.csv")),
            path("dir.csv") + ": error: cannot read: this is a directory, not a recording (a CSV or .mat file)");
  std::ofstream(path("rec.xlsx")) << small_csv(m);
  EXPECT_EQ(error(path("rec.xlsx")),
            path("rec.xlsx") + ": error: cannot tell the format from the extension '.xlsx': a recording is .csv or "
                               ".txt (CSV) or .mat (MATLAB)");
  std::ofstream(path("empty.csv")).flush();
  EXPECT_EQ(error(path("empty.csv")).rfind(path("empty.csv") + ": error: the file is empty", 0), 0u);
  // the file name in the messages of the text
  std::ofstream(path("bad.csv")) << with(small_csv(m), "0.3020", "x");
  EXPECT_EQ(error(path("bad.csv")).rfind(path("bad.csv") + ":4:", 0), 0u) << error(path("bad.csv"));
}

// ---------------------------------------------------------------------------------------------
// Uneven sampling

/// A recording of `f` (position i: f(t) + i, force i: 10 f(t) - i) at the times t.
Recording recording_of(const Model& m, const std::vector<double>& t, double (*f)(double)) {
  const int n = static_cast<int>(t.size()), na = m.n_active;
  Recording r;
  r.t = Eigen::Map<const Eigen::VectorXd>(t.data(), n);
  r.q = r.qd = r.qdd = r.tau = Eigen::MatrixXd::Zero(n, na);
  r.has_qd.assign(na, true);
  r.has_qdd.assign(na, false);
  for (int k = 0; k < n; ++k)
    for (int i = 0; i < na; ++i) {
      r.q(k, i) = f(t[k]) + i;
      r.qd(k, i) = 2 * f(t[k]);
      r.tau(k, i) = 10 * f(t[k]) - i;
    }
  return r;
}

/// n times from 0 with step h, each but the first shifted by up to `jitter` h (uniform, seeded).
std::vector<double> jittered(int n, double h, double jitter, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-jitter, jitter);
  std::vector<double> t(n);
  for (int k = 0; k < n; ++k) t[k] = k * h + (k == 0 ? 0 : u(rng) * h);
  return t;
}

double cubic(double t) { return 2 - 3 * t + 40 * t * t - 700 * t * t * t; }
double parabola(double t) { return 1 + 5 * t - 30 * t * t; }
double wave(double t) { return std::sin(2 * M_PI * 5 * t); }

TEST(RecordingSampling, SmallJitterIsKeptAsMeasured) {
  const Model& m = kr700pa();
  const std::vector<double> t = jittered(400, 1e-3, 0.004, 11);  // steps within 0.8 % of 1 ms
  const Recording r = recording_of(m, t, wave);
  const Recording back = parse_recording_csv(m, to_csv(m, r, true), "a.csv");
  expect_same_recording(r, back);
  ASSERT_EQ(back.notes.size(), 1u);
  EXPECT_NE(back.notes[0].find("time stamps jitter up to 0."), std::string::npos) << back.notes[0];
  EXPECT_NE(back.notes[0].find("% of the median step "), std::string::npos) << back.notes[0];
  EXPECT_NE(back.notes[0].find(" ms: kept as measured (within the 1 % treated as uniform)"), std::string::npos)
      << back.notes[0];
  // with a tighter tolerance the same samples are resampled
  RecordingOptions o;
  o.uniform_tolerance = 0.001;
  EXPECT_EQ(parse_recording_csv(m, to_csv(m, r, true), "a.csv", o).notes[0].rfind("resampled", 0), 0u);
}

TEST(RecordingSampling, LargeJitterIsResampledByCubicSpline) {
  const Model& m = kr700pa();
  const double h = 1e-3;
  const std::vector<double> t = jittered(500, h, 0.2, 12);  // steps 0.6 ... 1.4 ms
  // a cubic is reproduced exactly by the not-a-knot spline, in every column
  const Recording r = parse_recording_csv(m, to_csv(m, recording_of(m, t, cubic), true), "a.csv");
  ASSERT_EQ(r.notes.size(), 1u);
  EXPECT_EQ(r.notes[0].rfind("resampled to a uniform grid of ", 0), 0u) << r.notes[0];
  EXPECT_NE(r.notes[0].find("by cubic spline interpolation"), std::string::npos) << r.notes[0];
  EXPECT_NE(r.notes[0].find("500 samples -> "), std::string::npos) << r.notes[0];
  std::vector<double> dt(t.size() - 1);
  for (size_t k = 0; k + 1 < t.size(); ++k) dt[k] = t[k + 1] - t[k];
  std::sort(dt.begin(), dt.end());
  ASSERT_EQ(dt.size() % 2, 1u);
  const double med = dt[dt.size() / 2];  // the median step (an odd number of steps)
  EXPECT_GT(dt.front(), 0.6 * h);
  EXPECT_LT(dt.back(), 1.4 * h);
  EXPECT_NE(r.notes[0].find(fmt::format("grid of {:.4g} ms", med * 1e3)), std::string::npos) << r.notes[0];
  const int n_out = static_cast<int>(std::floor((t.back() - t.front()) / med + 1e-6)) + 1;
  ASSERT_EQ(r.samples(), n_out);
  EXPECT_NEAR(r.sample_period(), med, 1e-15);
  double worst = 0;
  for (int k = 0; k < r.samples(); ++k) {
    EXPECT_NEAR(r.t[k], k * med, 1e-15);
    for (int i = 0; i < m.n_active; ++i) {
      worst = std::max({worst, std::abs(r.q(k, i) - (cubic(r.t[k]) + i)), std::abs(r.qd(k, i) - 2 * cubic(r.t[k])),
                        std::abs(r.tau(k, i) - (10 * cubic(r.t[k]) - i)) / 10});
      EXPECT_EQ(r.qdd(k, i), 0);  // a zero column (not in the file) stays zero
    }
  }
  EXPECT_LT(worst, 1e-12);
  EXPECT_EQ(r.has_qd, std::vector<bool>(4, true));
  EXPECT_EQ(r.has_qdd, std::vector<bool>(4, false));

  // a sine: far better than linear interpolation on the same samples
  const Recording s = parse_recording_csv(m, to_csv(m, recording_of(m, t, wave), true), "a.csv");
  double spline_err = 0, linear_err = 0;
  for (int k = 0; k < s.samples(); ++k) {
    const double tk = s.t[k];
    spline_err = std::max(spline_err, std::abs(s.q(k, 0) - wave(tk)));
    const auto hi = std::upper_bound(t.begin(), t.end(), tk);
    if (hi == t.begin() || hi == t.end()) continue;
    const double t0 = *(hi - 1), t1 = *hi;
    linear_err = std::max(linear_err, std::abs(wave(t0) + (wave(t1) - wave(t0)) * (tk - t0) / (t1 - t0) - wave(tk)));
  }
  EXPECT_LT(spline_err, 1e-6);
  EXPECT_GT(linear_err, 100 * spline_err) << "spline " << spline_err << ", linear " << linear_err;
}

// A value near the double range in a column that is resampled: the spline's differences overflowed
// and every sample of the column came out NaN (a fuzzed .mat file, fuzz_mat); each column is now
// interpolated in units of its own size, and the result is finite.
TEST(RecordingSampling, HugeValuesAreResampledWithoutOverflow) {
  const Model m = load_model(source_path("robots/lifting_fourbar.yaml"));
  std::string csv = "t,phi,tau_phi\n";
  for (int k = 0; k < 20; ++k)
    csv += fmt::format("{:.17g},{:.17g},{:.17g}\n", 0.01 * k + (k == 10 ? 0.0003 : 0.0),
                       k == 0 ? -7e307 : 0.3 * std::sin(k), k == 5 ? 1.5e308 : 1.0);
  const Recording r = parse_recording_csv(m, csv, "huge.csv");
  ASSERT_EQ(r.notes.size(), 1u);
  EXPECT_EQ(r.notes[0].rfind("resampled to a uniform grid", 0), 0u) << r.notes[0];
  EXPECT_TRUE(r.q.allFinite());
  EXPECT_NEAR(r.q(0, 0), -7e307, 7e307 * 1e-15);  // the grid's first point is the first sample
  // a value so near the largest double that the interpolation's overshoot leaves the range: named
  std::string over = "t,phi,tau_phi\n";
  for (int k = 0; k < 20; ++k)
    over += fmt::format("{:.17g},{:.17g},1\n", 0.01 * k + (k % 3 == 1 ? 0.004 : 0.0), k % 2 ? 1.7e308 : -1.7e308);
  EXPECT_EQ(input_error_of([&] { parse_recording_csv(m, over, "over.csv"); }, "over.csv"),
            "over.csv: error: column 'phi': its values (up to 1.7e+308 in magnitude) overflow when resampled to a "
            "uniform grid: a value of that size is no measurement; check the file");
}

TEST(RecordingSampling, FewSamplesAreResampledExactly) {
  const Model& m = kr700pa();
  // 3 samples: the parabola through them; 4: the cubic
  for (const auto& [t, f] : {std::pair<std::vector<double>, double (*)(double)>{{0, 0.0008, 0.002}, parabola},
                             {{0, 0.0012, 0.002, 0.0031}, cubic},
                             {{0, 0.0009, 0.002, 0.0028, 0.0041}, cubic}}) {
    const Recording r = parse_recording_csv(m, to_csv(m, recording_of(m, t, f), true), "a.csv");
    ASSERT_EQ(r.notes.size(), 1u);
    EXPECT_EQ(r.notes[0].rfind("resampled", 0), 0u);
    for (int k = 0; k < r.samples(); ++k) EXPECT_NEAR(r.q(k, 2), f(r.t[k]) + 2, 1e-13) << "k = " << k;
  }
}

TEST(RecordingSampling, LostSamplesAreRefused) {
  const Model& m = kr700pa();
  std::vector<std::string> l = lines_of(small_csv(m, 12));
  // samples 5 and 6 (lines 7, 8) lost: from t = 4 ms at line 6 to 7 ms at line 9 (now line 7)
  l.erase(l.begin() + 6, l.begin() + 8);
  l.back() = with(l.back(), "0.011,", "0.012,");  // and a second gap, of 2 ms
  const std::string text = joined(l);
  expect_csv_error(text, "7:1",
                   {"samples lost: from t = 0.004 at line 6 to t = 0.007 at line 7 the step is 3 ms, 3 times the "
                    "median step 1 ms; 1 more gap after it",
                    "steps up to 1.5 median steps are resampled", "split the recording at the gap"});
  RecordingOptions o;
  o.max_step = 3.5;
  const Recording r = parse_recording_csv(m, text, "a.csv", o);
  EXPECT_EQ(r.notes[0].rfind("resampled", 0), 0u);
}

TEST(RecordingSampling, MinSamplesCountsTheResampledGrid) {
  const Model& m = kr700pa();
  // steps 1.2, 0.8, 1.1 ms: median 1.1 ms, a grid of 3 samples over the 3.1 ms
  const std::string text = to_csv(m, recording_of(m, {0, 0.0012, 0.002, 0.0031}, cubic), true);
  RecordingOptions o;
  o.min_samples = 3;
  EXPECT_EQ(parse_recording_csv(m, text, "rec.csv", o).samples(), 3);
  o.min_samples = 4;
  o.min_samples_reason = "a test";
  expect_csv_error(text, "",
                   {"the recording has 3 samples after resampling (4 in the file), at least 4 are needed: a test"}, o);
}

// ---------------------------------------------------------------------------------------------
// MATLAB .mat files

/// A variable for write_mat: double or int32 values (rows x cols, column-major), or text.
struct MatVarSpec {
  std::string name;
  std::vector<double> values;
  size_t rows = 0, cols = 1;
  enum Kind { Double, Int32, Text, Complex } kind = Double;
};

void write_mat(const std::string& path, const std::vector<MatVarSpec>& vars, mat_ft version,
               matio_compression compression = MAT_COMPRESSION_NONE) {
  mat_t* mat = Mat_CreateVer(path.c_str(), nullptr, version);
  ASSERT_NE(mat, nullptr) << path;
  for (const MatVarSpec& v : vars) {
    size_t dims[2] = {v.rows, v.cols};
    std::vector<int32_t> ints(v.values.begin(), v.values.end());
    std::string text = v.name + " is text";
    std::vector<double> im(v.values.size(), 1.0);
    mat_complex_split_t split{const_cast<double*>(v.values.data()), im.data()};
    matvar_t* var = nullptr;
    switch (v.kind) {
      case MatVarSpec::Double:
        var =
            Mat_VarCreate(v.name.c_str(), MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, const_cast<double*>(v.values.data()), 0);
        break;
      case MatVarSpec::Int32:
        var = Mat_VarCreate(v.name.c_str(), MAT_C_INT32, MAT_T_INT32, 2, dims, ints.data(), 0);
        break;
      case MatVarSpec::Text:
        dims[0] = 1;
        dims[1] = text.size();
        var = Mat_VarCreate(v.name.c_str(), MAT_C_CHAR, MAT_T_UINT8, 2, dims, text.data(), 0);
        break;
      case MatVarSpec::Complex:
        var = Mat_VarCreate(v.name.c_str(), MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, &split, MAT_F_COMPLEX);
        break;
    }
    ASSERT_NE(var, nullptr) << v.name;
    EXPECT_EQ(Mat_VarWrite(mat, var, compression), 0) << v.name;
    Mat_VarFree(var);
  }
  Mat_Close(mat);
}

/// The variables of a recording: t as a column, positions as rows, the rest as columns; with an
/// extra text variable and a passive coordinate's variable.
std::vector<MatVarSpec> mat_vars(const Model& m, const Recording& r) {
  const size_t n = static_cast<size_t>(r.samples());
  const auto col = [&](const Eigen::MatrixXd& a, int i) {
    return std::vector<double>(a.col(i).data(), a.col(i).data() + n);
  };
  std::vector<MatVarSpec> v{{"t", std::vector<double>(r.t.data(), r.t.data() + n), n, 1}};
  v.push_back({"comment", {}, 0, 0, MatVarSpec::Text});
  for (int i = 0; i < m.n_active; ++i) {
    const std::string& name = m.coord_name[i];
    v.push_back({name, col(r.q, i), 1, n});
    v.push_back({"tau_" + name, col(r.tau, i), n, 1});
    if (r.has_qd[i]) v.push_back({"qd_" + name, col(r.qd, i), n, 1});
    if (r.has_qdd[i]) v.push_back({"qdd_" + name, col(r.qdd, i), 1, n});
  }
  v.push_back({"xi34", col(r.q, 0), n, 1});
  return v;
}

std::vector<MatVarSpec> without(std::vector<MatVarSpec> v, const std::string& name) {
  v.erase(std::remove_if(v.begin(), v.end(), [&](const MatVarSpec& s) { return s.name == name; }), v.end());
  return v;
}

std::vector<MatVarSpec> replaced(std::vector<MatVarSpec> v, const MatVarSpec& by) {
  for (MatVarSpec& s : v)
    if (s.name == by.name) s = by;
  return v;
}

TEST_F(TempDir, MatFilesReadLikeCsv) {
  const Model& m = kr700pa();
  std::mt19937_64 rng(5);
  const Recording r = random_recording(m, 120, 3.5, 0.002, rng, {true, false, false, true}, {false, false, true, true});
  for (const mat_ft version : {MAT_FT_MAT5, MAT_FT_MAT73}) {
    SCOPED_TRACE(version == MAT_FT_MAT5 ? "v5" : "v7.3");
    const std::string p = path(version == MAT_FT_MAT5 ? "rec.mat" : "rec73.MAT");
    write_mat(p, mat_vars(m, r), version);
    const Recording back = read_recording(m, p);
    expect_same_recording(r, back);
    EXPECT_EQ(back.file, p);
    // the other variables, in the order the file lists them (v7.3: HDF5 lists them by name)
    std::vector<std::string> ignored = back.ignored_columns;
    std::sort(ignored.begin(), ignored.end());
    EXPECT_EQ(ignored, (std::vector<std::string>{"comment", "xi34"}));
    if (version == MAT_FT_MAT5) EXPECT_EQ(back.ignored_columns, (std::vector<std::string>{"comment", "xi34"}));
    ASSERT_EQ(back.notes.size(), 1u);
    EXPECT_EQ(back.notes[0], "variable 'xi34' names a passive coordinate, ignored: the passive coordinates follow from "
                             "the active ones by the loop closure");
    // and the same as its CSV
    expect_same_recording(back, parse_recording_csv(m, to_csv(m, r, true), "a.csv"));
  }
}

TEST_F(TempDir, MatFilesWithWrongVariables) {
  const Model& m = kr700pa();
  std::mt19937_64 rng(6);
  const Recording r =
      random_recording(m, 100, 0, 0.0078125, rng, {true, true, true, true}, {false, false, false, false});
  const std::vector<MatVarSpec> good = mat_vars(m, r);
  std::vector<double> q2(r.q.col(1).data(), r.q.col(1).data() + 100);
  std::vector<double> two(200, 1.0), t_back(r.t.data(), r.t.data() + 100);
  t_back[7] = t_back[6];
  std::vector<double> nan_qd = q2;
  nan_qd[16] = std::nan("");
  const struct {
    std::vector<MatVarSpec> vars;
    std::string message;
  } cases[] = {
      {replaced(good, {"q2", q2, 100, 1, MatVarSpec::Int32}),
       "variable 'q2' is int32, expected a real double vector (convert it: double(q2))"},
      {replaced(good, {"tau_q1", two, 100, 2}),
       "variable 'tau_q1' is a 100x2 matrix, expected a vector (1xN or Nx1) with one value per sample"},
      {replaced(good, {"qd_q3", std::vector<double>(99, 0.0), 1, 99}),
       "variable 'qd_q3' has 99 values, 't' has 100: every variable needs one value per sample"},
      {replaced(good, {"t", std::vector<double>(r.t.data(), r.t.data() + 100), 100, 1, MatVarSpec::Complex}),
       "variable 't' is complex double, expected a real double vector (real part: real(t))"},
      {replaced(good, {"q4", {}, 0, 0}), "variable 'q4' is empty (0x0)"},
      {replaced(good, {"q4", {}, 0, 0, MatVarSpec::Text}), "variable 'q4' is char (text), expected a real double"},
      {replaced(good, {"qd_q2", nan_qd, 100, 1}), "variable 'qd_q2' element 17 is nan"},
      {replaced(good, {"t", t_back, 100, 1}),
       "variable 't': t must increase strictly: t = 0.046875 at element 8 follows t = 0.046875 at element 7"},
      {without(without(good, "tau_q4"), "q1"),
       "missing variables 'q1', 'tau_q4': a recording of 'KR 700 PA type' needs t, q1, q2, q3, q4, tau_q1"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.message);
    const std::string p = path("bad.mat");
    write_mat(p, c.vars, MAT_FT_MAT5);
    const std::string msg = input_error_of([&] { read_recording(m, p); }, p);
    EXPECT_EQ(msg.rfind(p + ": error: ", 0), 0u) << msg;
    EXPECT_NE(msg.find(c.message), std::string::npos) << msg;
    fs::remove(p);
  }
  // what is in the file: the variables listed
  write_mat(path("few.mat"), {{"t", {0, 1}, 2, 1}, {"q1", {0, 1}, 2, 1}}, MAT_FT_MAT73);
  const std::string few = input_error_of([&] { read_recording(m, path("few.mat")); }, "few.mat");
  EXPECT_NE(few.find("missing variables 'q2', 'q3', 'q4', 'tau_q1'"), std::string::npos) << few;
  EXPECT_NE(few.find("the file has q1, t"), std::string::npos) << few;  // HDF5 lists the names sorted
}

TEST_F(TempDir, FilesThatAreNoMatFiles) {
  const Model& m = kr700pa();
  // text: a CSV file named .mat
  std::ofstream(path("text.mat")) << small_csv(m);
  EXPECT_EQ(input_error_of([&] { read_recording(m, path("text.mat")); }, "text.mat"),
            path("text.mat") + ": error: this is text, not a MATLAB .mat file (it begins 't,q1,q2,q3,q4,tau_q1,tau_q2,"
                               "tau_q3,tau_q...'): a CSV recording is read by the name FILE.csv or FILE.txt");
  // binary, but no layout libmatio knows
  std::ofstream(path("noise.mat"), std::ios::binary) << std::string("\x01\x02\0\0garbage\0\0\0", 15);
  EXPECT_EQ(input_error_of([&] { read_recording(m, path("noise.mat")); }, "noise.mat"),
            path("noise.mat") + ": error: not a MATLAB .mat file that libmatio can read (versions 4, 5 and 7.3 are "
                                "read; save it with save(..., '-v7') or '-v7.3')");
  std::ofstream(path("empty.mat")).flush();
  EXPECT_EQ(input_error_of([&] { read_recording(m, path("empty.mat")); }, "empty.mat"),
            path("empty.mat") + ": error: the file is empty: expected a MATLAB .mat file");
  EXPECT_EQ(input_error_of([&] { read_recording(m, path("none.mat")); }, "none.mat"),
            path("none.mat") + ": error: cannot open the file: no such file or not readable");
}

// A .mat file cut short anywhere (a copy or download that stopped): never read as a shorter
// recording. Versions 4, 5 and 7 (compressed) name the variable the file ends in, 7.3 (HDF5) the end
// its superblock states; libmatio read a cut v7 file without a word (the last variable short, its
// tail undefined) before, and HDF5 printed its error stack for a cut v7.3 file.
TEST_F(TempDir, TruncatedMatFilesAreRefused) {
  const Model& m = kr700pa();
  std::mt19937_64 rng(8);
  const Recording r =
      random_recording(m, 60, 0, 0.004, rng, {false, false, false, false}, {false, false, false, false});
  std::vector<MatVarSpec> vars;
  const auto col = [&](const Eigen::MatrixXd& a, int i) {
    return std::vector<double>(a.col(i).data(), a.col(i).data() + 60);
  };
  vars.push_back({"t", std::vector<double>(r.t.data(), r.t.data() + 60), 60, 1});
  for (int i = 0; i < m.n_active; ++i) {
    vars.push_back({m.coord_name[i], col(r.q, i), 60, 1});
    vars.push_back({"tau_" + m.coord_name[i], col(r.tau, i), 60, 1});
  }
  const struct {
    const char* name;
    mat_ft version;
    matio_compression compression;
    const char* says;  // what the message of a cut after the header says
  } kinds[] = {{"v4", MAT_FT_MAT4, MAT_COMPRESSION_NONE, "the file is truncated: the "},
               {"v5", MAT_FT_MAT5, MAT_COMPRESSION_NONE, "the file is truncated: the "},
               {"v7", MAT_FT_MAT5, MAT_COMPRESSION_ZLIB, "the file is truncated: the "},
               {"v7.3", MAT_FT_MAT73, MAT_COMPRESSION_NONE, "the file is truncated: "}};
  for (const auto& k : kinds) {
    SCOPED_TRACE(k.name);
    const std::string whole = path(std::string(k.name) + ".mat");
    write_mat(whole, vars, k.version, k.compression);
    expect_same_recording(r, read_recording(m, whole));
    std::ifstream in(whole, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    int named = 0, cuts = 0;
    for (size_t cut = 1; cut < bytes.size(); cut += 1 + bytes.size() / 40, ++cuts) {
      const std::string p = path(fmt::format("cut{}.mat", cut));
      std::ofstream(p, std::ios::binary) << bytes.substr(0, cut);
      try {
        read_recording(m, p);
        ADD_FAILURE() << "a file cut at byte " << cut << " of " << bytes.size() << " was read";
      } catch (const InputError& e) {
        const std::string msg = e.what();
        EXPECT_EQ(msg.rfind(p + ": error: ", 0), 0u) << msg;
        if (msg.find(k.says) != std::string::npos) ++named;
      }
      fs::remove(p);
    }
    // past the header (v7.3: the user block and the superblock), every cut says where the file ends
    EXPECT_GE(named, cuts - 2) << named << " of " << cuts;
  }
}

/// Hand-written v5 .mat content (MAT-File Format): a number as 4 little-endian bytes, a tagged
/// element padded to 8 bytes, a zlib stream of one stored (uncompressed) deflate block (RFC 1950,
/// RFC 1951), and the 128-byte header.
namespace mat5 {
void u32(std::string& s, std::uint32_t v) {
  for (int k = 0; k < 4; ++k) s += static_cast<char>(v >> (8 * k) & 0xff);
}
std::string element(std::uint32_t type, const std::string& data) {
  std::string e;
  u32(e, type);
  u32(e, static_cast<std::uint32_t>(data.size()));
  e += data + std::string((8 - data.size() % 8) % 8, '\0');
  return e;
}
std::string zlib_stored(const std::string& data) {
  std::string z = "\x78\x01";
  z += '\x01';  // BFINAL, BTYPE 00
  const auto len = static_cast<std::uint16_t>(data.size());
  z += static_cast<char>(len & 0xff);
  z += static_cast<char>(len >> 8);
  z += static_cast<char>(~len & 0xff);
  z += static_cast<char>((~len >> 8) & 0xff);
  z += data;
  std::uint32_t a = 1, b = 0;
  for (unsigned char c : data) {
    a = (a + c) % 65521;
    b = (b + a) % 65521;
  }
  const std::uint32_t adler = b << 16 | a;
  for (int k = 3; k >= 0; --k) z += static_cast<char>(adler >> (8 * k) & 0xff);
  return z;
}
std::string header(const std::string& text) {
  std::string file = "MATLAB 5.0 MAT-file, " + text;
  file.resize(116, ' ');
  return file + std::string(8, '\0') + std::string("\x00\x01IM", 4);
}
/// A double column vector `name` of `n` values (all 0.5 + k), its dimensions tag claiming
/// `dims_bytes` bytes (8 when sound) and its rows `rows` (n when 0), as a miMATRIX element or
/// compressed (miCOMPRESSED).
std::string column(const std::string& name, std::uint32_t n, bool compressed, std::uint32_t dims_bytes = 8,
                   std::uint32_t rows = 0) {
  std::string flags, dims, values;
  u32(flags, 6);  // mxDOUBLE_CLASS
  u32(flags, 0);
  u32(dims, rows != 0 ? rows : n);
  u32(dims, 1);
  for (std::uint32_t k = 0; k < n; ++k) {
    const double v = 0.5 + k;
    values.append(reinterpret_cast<const char*>(&v), 8);
  }
  std::string dims_element = element(5, dims);
  dims_element.replace(4, 4, std::string(reinterpret_cast<const char*>(&dims_bytes), 4));  // little endian
  const std::string body = element(6, flags) + dims_element + element(1, name) + element(9, values);
  const std::string matrix = element(14, body);
  if (!compressed) return matrix;
  const std::string z = zlib_stored(matrix);  // a compressed element is not padded
  std::string e;
  u32(e, 15);
  u32(e, static_cast<std::uint32_t>(z.size()));
  return e + z;
}
}  // namespace mat5

// A compressed .mat file's variables may claim any size: the used ones are refused by their
// dimensions before one is read (before, a 294-byte file of three variables of 3e8 elements took
// 18.7 GB and 109 s). The file is written by hand: v5 header, then per variable a miCOMPRESSED
// element holding a zlib stream of stored (uncompressed) deflate blocks.
TEST_F(TempDir, MatVariablesLargerThanARecordingAreRefusedBeforeReading) {
  using mat5::element, mat5::u32, mat5::zlib_stored;
  std::string file = mat5::header("loopdyn test: huge dimensions");
  for (const char* name : {"t", "q1", "q2", "q3", "q4", "tau_q1", "tau_q2", "tau_q3", "tau_q4"}) {
    std::string flags, dims, body;
    u32(flags, 6);  // mxDOUBLE_CLASS
    u32(flags, 0);
    u32(dims, 300000000);
    u32(dims, 1);
    std::string data;
    u32(data, 9);  // miDOUBLE, 2.4 GB claimed, 32 bytes there
    u32(data, 2400000000u);
    data += std::string(32, '\0');
    body = element(6, flags) + element(5, dims) + element(1, name) + data;
    // the variable's size as its data claim it (the stream ends early: a variable of that size,
    // uncompressed, holds 2.4 GB)
    std::string matrix;
    u32(matrix, 14);
    u32(matrix, static_cast<std::uint32_t>(body.size() - 32 + 2400000000u));
    const std::string z = zlib_stored(matrix + body);
    u32(file, 15);
    u32(file, static_cast<std::uint32_t>(z.size()));
    file += z;
  }
  std::ofstream(path("huge.mat"), std::ios::binary) << file;
  EXPECT_EQ(input_error_of([&] { read_recording(kr700pa(), path("huge.mat")); }, "huge.mat"),
            path("huge.mat") + ": error: the variables a recording uses hold 2.7e+09 values (20.1 GiB as doubles), "
                               "more than the 2 GiB a recording may have (docs/recording.md): split it into shorter "
                               "recordings");
}

// A variable whose header's sub-elements claim more than the variable holds: libmatio allocated what
// the dimensions tag says before it noticed (a fuzzed 784-byte file whose tag's top byte flipped
// asked for 4 GB, fuzz_mat); the header is checked first, plain and compressed (the compressed one
// inflated), and named with its place.
TEST_F(TempDir, MatVariablesWithDamagedHeadersAreRefusedBeforeLibmatioReadsThem) {
  const Model m = load_model(source_path("robots/lifting_fourbar.yaml"));
  for (const bool compressed : {false, true}) {
    SCOPED_TRACE(compressed ? "compressed" : "plain");
    const std::string sound = mat5::header("loopdyn test") + mat5::column("t", 20, compressed) +
                              mat5::column("phi", 20, compressed) + mat5::column("tau_phi", 20, compressed);
    std::ofstream(path("sound.mat"), std::ios::binary) << sound;
    EXPECT_EQ(read_recording(m, path("sound.mat")).samples(), 20);
    for (const std::uint32_t claim : {0xEE000008u, 0x100u, 4u, 12u}) {
      const std::string file = mat5::header("loopdyn test") + mat5::column("t", 20, compressed) +
                               mat5::column("phi", 20, compressed) + mat5::column("tau_phi", 20, compressed, claim);
      std::ofstream(path("damaged.mat"), std::ios::binary) << file;
      // 12 bytes (three dimensions) fit in the variable; the name's tag is then read where the
      // dimensions end, and what stands there is no name
      const std::string third = fmt::format("the 3rd variable (from byte {}) is damaged: {}",
                                            128 + 2 * mat5::column("t", 20, compressed).size(),
                                            claim == 12 ? "where its name should begin, the type code"
                                                        : fmt::format("its dimensions claim {} bytes", claim));
      const std::string msg = input_error_of([&] { read_recording(m, path("damaged.mat")); }, "damaged.mat");
      EXPECT_EQ(msg.rfind(path("damaged.mat") + ": error: " + third, 0), 0u) << msg;
      EXPECT_NE(msg.find("copy or save the file again"), std::string::npos) << msg;
    }
    // dimensions of 1.3e9 bytes over 160 bytes of data (libmatio allocated the 1.3 GB)
    const std::string file = mat5::header("loopdyn test") + mat5::column("t", 20, compressed, 8, 0x0A000014u) +
                             mat5::column("phi", 20, compressed) + mat5::column("tau_phi", 20, compressed);
    std::ofstream(path("damaged.mat"), std::ios::binary) << file;
    EXPECT_EQ(input_error_of([&] { read_recording(m, path("damaged.mat")); }, "damaged.mat"),
              path("damaged.mat") +
                  ": error: the 1st variable (from byte 128) is damaged: its dimensions say "
                  "167772180 elements, more than its " +
                  std::to_string(mat5::column("t", 20, false).size() - 8) + " bytes hold; copy or save the file again");
    // fewer, but still more than its data: 21 rows over 20 values
    const std::string one_more = mat5::header("loopdyn test") + mat5::column("t", 20, compressed, 8, 21) +
                                 mat5::column("phi", 20, compressed) + mat5::column("tau_phi", 20, compressed);
    std::ofstream(path("damaged.mat"), std::ios::binary) << one_more;
    EXPECT_EQ(input_error_of([&] { read_recording(m, path("damaged.mat")); }, "damaged.mat"),
              path("damaged.mat") + ": error: the 1st variable (from byte 128) is damaged: its dimensions say 21 "
                                    "values (168 bytes), its data holds 160 bytes; copy or save the file again");
  }
  // what stands where a variable should, found by fuzz_mat (libmatio allocated 1 to 4 GB for each):
  // another type code at the top, a variable shorter than its header, data of no numeric type
  {
    const std::string t = mat5::column("t", 20, false), phi = mat5::column("phi", 20, false),
                      tau = mat5::column("tau_phi", 20, false);
    std::string other = mat5::header("loopdyn test") + t + phi + tau;
    other[128 + t.size()] = 7;  // phi's tag: miSINGLE
    std::string short_header = mat5::header("loopdyn test") + t + phi + tau;
    short_header.replace(128 + 4, 4, std::string("\x01\0\0\0", 4));  // t claims 1 byte
    std::string function_class = mat5::header("loopdyn test") + t + phi + tau;
    function_class[128 + 16] = 16;  // t's class: mxFUNCTION, its dimensions 20 x 1 over 168 bytes
    function_class.replace(128 + 32, 4, std::string("\x14\xfc\xff\xff", 4));  // 4294966292 rows
    std::string no_number = mat5::header("loopdyn test") + t + phi + tau;
    no_number[128 + 8 + 16 + 16 + 16] = 0;  // t's data type: 0 (after its tag, flags, dimensions, name)
    for (const auto& [bytes, says] :
         {std::pair<std::string, std::string>{other, fmt::format("the 2nd variable (from byte {}) is damaged: its type "
                                                                 "code is 7, where a variable (14 or 15) begins",
                                                                 128 + t.size())},
          {short_header, "the 1st variable (from byte 128) is damaged: it claims 1 bytes, less than the 40 of a "
                         "variable's header"},
          {function_class, "the 1st variable (from byte 128) is damaged: its dimensions say 4294966292 elements, "
                           "more than its 216 bytes hold"},
          {no_number, "the 1st variable (from byte 128) is damaged: its data have the type code 0, which is no numeric "
                      "type"}}) {
      std::ofstream(path("d5.mat"), std::ios::binary) << bytes;
      EXPECT_EQ(input_error_of([&] { read_recording(m, path("d5.mat")); }, "d5.mat"),
                path("d5.mat") + ": error: " + says + "; copy or save the file again");
    }
  }
  // version 4: per variable a 20-byte header (type, rows, columns, complex flag, name length); a
  // second header whose name length flipped to 2 GB took libmatio 12 s (it allocated and cleared it)
  std::vector<MatVarSpec> vars;
  for (const char* name : {"t", "phi", "tau_phi"}) {
    std::vector<double> v(20);
    for (size_t k = 0; k < v.size(); ++k) v[k] = 0.01 * static_cast<double>(k) + (name[0] == 't' ? 0 : 0.5);
    vars.push_back({name, v, 20, 1});
  }
  write_mat(path("v4.mat"), vars, MAT_FT_MAT4);
  std::string bytes;
  {
    std::ifstream in(path("v4.mat"), std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  const size_t second = 20 + 2 + 20 * 8;  // after t's header, name ("t" and its NUL) and data
  for (const auto& [offset, value, says] :
       {std::tuple<size_t, std::uint32_t, std::string>{16, 0x7F000004u, "its name claims 2130706436 bytes (1 to 4096)"},
        {12, 7u, "its complex flag is 7 (0 or 1)"},
        {0, 7777u, "its type code 7777 is none of version 4"}}) {
    std::string damaged = bytes;
    for (int k = 0; k < 4; ++k) damaged[second + offset + k] = static_cast<char>(value >> (8 * k) & 0xff);
    std::ofstream(path("v4d.mat"), std::ios::binary) << damaged;
    EXPECT_EQ(input_error_of([&] { read_recording(m, path("v4d.mat")); }, "v4d.mat"),
              path("v4d.mat") + ": error: the 2nd variable (from byte 182) is damaged: " + says +
                  "; copy or save the file again");
  }
}

// What a file holds instead of CSV text, said with what to do.
TEST(RecordingErrors, TextThatIsNoCsv) {
  const Model& m = kr700pa();
  const std::string csv = small_csv(m);
  std::string le = "\xFF\xFE", be = "\xFE\xFF", plain;
  for (char c : csv) {
    le += std::string(1, c) + '\0';
    be += std::string(1, '\0') + c;
    plain += std::string(1, c) + '\0';
  }
  const auto error = [&](const std::string& text) {
    return input_error_of([&] { parse_recording_csv(m, text, "rec.csv"); }, "the text");
  };
  EXPECT_EQ(error(le), "rec.csv: error: the file is UTF-16 text (it begins with the little-endian byte-order mark FF "
                       "FE): save it as UTF-8 (or ASCII) text, e.g. iconv -f UTF-16 -t UTF-8 IN > OUT.csv");
  EXPECT_NE(error(be).find("the big-endian byte-order mark FE FF"), std::string::npos) << error(be);
  EXPECT_EQ(error(plain).rfind("rec.csv: error: the file looks like little-endian UTF-16 text without a byte-order "
                               "mark (every second byte is NUL)",
                               0),
            0u)
      << error(plain);
  EXPECT_NE(error(std::string("\xFF\xFE\0\0t\0\0\0", 8)).find("the file is UTF-32 text"), std::string::npos);
  std::string mat = "MATLAB 5.0 MAT-file, Platform: GLNXA64, Created on: today";
  mat.resize(128, '\0');
  EXPECT_EQ(error(mat), "rec.csv: error: this is a MATLAB .mat file (its header says 'MATLAB 5.0 MAT-file'), not CSV "
                        "text: a CSV recording is text; a MATLAB recording is read by the name FILE.mat");
  EXPECT_NE(error(std::string("\x89HDF\r\n\x1a\n\0\0", 10)).find("an HDF5 file"), std::string::npos);
  EXPECT_NE(error(std::string("PK\x03\x04\x14\0", 6)).find("a ZIP archive (an .xlsx workbook is one)"),
            std::string::npos);
  const std::string nul = with(csv, "0.3020", std::string("0.3\0", 4) + "20");
  EXPECT_EQ(
      error(nul).rfind("rec.csv:" + place(nul, std::string("\0", 1)) + ": error: binary content: a NUL byte at byte " +
                           std::to_string(nul.find('\0')) + " (counted from 0)",
                       0),
      0u)
      << error(nul);
}

TEST(Recording, QuotedFieldsAreRead) {
  const Model& m = kr700pa();
  const std::string csv = small_csv(m, 5, ";");
  // every field quoted, a quote inside a name of an ignored column, the delimiter inside a quoted name
  std::string quoted;
  for (const std::string& line : lines_of(csv)) {
    std::string out;
    size_t start = 0;
    for (size_t end = 0; end <= line.size(); ++end)
      if (end == line.size() || line[end] == ';') {
        out += (start ? ";" : "") + std::string("\"") + line.substr(start, end - start) + "\"";
        start = end + 1;
      }
    quoted += out + (quoted.empty() ? ";\"say \"\"hi\"\"; there\"\n" : ";\"x\"\n");
  }
  const Recording a = parse_recording_csv(m, csv, "a.csv");
  const Recording b = parse_recording_csv(m, quoted, "b.csv");
  expect_same_recording(a, b);
  EXPECT_EQ(b.ignored_columns, (std::vector<std::string>{"say \"hi\"; there"}));
  expect_csv_error(lines_of(small_csv(m))[0] + "\n\"0.000,0.1\n", "2:1",
                   {"the quoted field that begins here is not closed on this line"});
  expect_csv_error("t,\"q1\"x,q2\n", "1:7", {"text after the closing quote of the field that begins at column 3"});
}

TEST(RecordingErrors, LineEndsOfCrAlone) {
  const Model& m = kr700pa();
  std::string cr = small_csv(m);
  for (char& c : cr)
    if (c == '\n') c = '\r';
  expect_csv_error(cr, place(cr, "\r"),
                   {"the lines end in a carriage return (CR) alone, the line end of classic Mac OS: ",
                    " CR and no line feed (LF) in the file; convert the line ends to LF or CRLF"});
  const std::string mixed = with(small_csv(m), "\n0.002", "\r0.002");
  expect_csv_error(mixed, place(mixed, "\r"), {"a carriage return (CR) inside the line: the file mixes line ends"});
  // CRLF is fine, and so is a header line alone ending in CR (no samples is the error)
  std::string crlf;
  for (char c : small_csv(m)) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  EXPECT_NO_THROW(parse_recording_csv(m, crlf, "a.csv"));
  expect_csv_error("t,q1,q2,q3,q4,tau_q1,tau_q2,tau_q3,tau_q4\r", "1:1", {"no samples"});
}

// A recording of another robot (the comment loopdyn writes) and columns of coordinates that do
// not exist are warned about, with the nearest column of an active coordinate.
TEST(Recording, WarnsAboutAnotherRobotAndUnknownCoordinates) {
  const Model& m = kr700pa();
  std::string csv = small_csv(m);
  Recording r = parse_recording_csv(m, "# loopdyn recording: KR 700 PA type\n" + csv, "a.csv");
  EXPECT_TRUE(r.warnings.empty()) << r.warnings.front();
  r = parse_recording_csv(m, "# a note\n  # loopdyn recording:   MPL800 type  \n" + csv, "b.csv");
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_EQ(r.warnings[0], "b.csv line 2 says it is a recording of 'MPL800 type', the description " + m.file +
                               " is 'KR 700 PA type': a recording of another robot gives wrong results; check that "
                               "the two belong together");
  // the comment after the header is no longer the file's own
  r = parse_recording_csv(m, with(csv, "tau_q4\n", "tau_q4\n# loopdyn recording: MPL800 type\n"), "c.csv");
  EXPECT_TRUE(r.warnings.empty());
  // unknown coordinates
  std::string cols = with(csv, "tau_q4", "tau_q4,tau_q5,qd_Q2,qdd_xyz,qd_,torque_q1");
  for (const std::string& line : lines_of(csv))
    if (line.rfind("t,", 0) != 0 && !line.empty() && line[0] != '#') cols = with(cols, line, line + ",1,2,3,4,5");
  r = parse_recording_csv(m, cols, "d.csv");
  ASSERT_EQ(r.warnings.size(), 3u) << fmt::format("{}", fmt::join(r.warnings, "\n"));
  EXPECT_EQ(r.warnings[0], "column 'tau_q5' is ignored: it reads as the force of a coordinate 'q5', which 'KR 700 PA "
                           "type' does not have (its active coordinates: q1, q2, q3, q4)");
  EXPECT_EQ(r.warnings[1], "column 'qd_Q2' is ignored: it reads as the velocity of a coordinate 'Q2', which 'KR 700 "
                           "PA type' does not have (its active coordinates: q1, q2, q3, q4); did you mean 'qd_q2'?");
  EXPECT_EQ(r.warnings[2].rfind("column 'qdd_xyz' is ignored: it reads as the acceleration of a coordinate 'xyz'", 0),
            0u);
  EXPECT_EQ(r.ignored_columns, (std::vector<std::string>{"tau_q5", "qd_Q2", "qdd_xyz", "qd_", "torque_q1"}));
}

// ---------------------------------------------------------------------------------------------
// The motor side: motor_<var>, motor_tau_<var>, motor_current_<var>, motor_qd_<var>, motor_qdd_<var>
//
// Oracles: the fixtures' drive trains written out by hand from their files (theta_6 = 30 (q6 + q5 +
// pi/2) ...), not through motor_matrix; the writer and the reader against each other (joint -> motor
// -> joint); the library's inverse dynamics on the joint side and the power balance
// theta_dot . tau_m = qd1 . tau1.

const Model& coupled_wrist() {
  static const Model m = load_model(source_path("tests/data/coupled_wrist.yaml"));
  return m;
}

const Model& kr700pa_coupled() {
  static const Model m = load_model(source_path("tests/data/kr700pa_coupled_axis3.yaml"));
  return m;
}

/// max |a - b| / (1 + max |b|).
double rel_diff(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / (1.0 + b.cwiseAbs().maxCoeff());
}

/// A smooth joint-side motion of `n` samples at 1 ms: sines within a radian, exact rates, and random
/// forces of the size of a robot's (1e3).
Recording smooth_recording(const Model& m, int n, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  const int na = m.n_active;
  Recording r;
  r.t.resize(n);
  r.q = r.qd = r.qdd = r.tau = Eigen::MatrixXd::Zero(n, na);
  for (int i = 0; i < na; ++i) {
    const double a = 0.5 + 0.4 * u(rng), w = 2 + u(rng), p = 3 * u(rng), c = 0.3 * u(rng);
    for (int k = 0; k < n; ++k) {
      const double t = 1e-3 * k;
      r.t[k] = t;
      r.q(k, i) = c + a * std::sin(w * t + p);
      r.qd(k, i) = a * w * std::cos(w * t + p);
      r.qdd(k, i) = -a * w * w * std::sin(w * t + p);
      r.tau(k, i) = 1e3 * u(rng);
    }
  }
  r.has_qd.assign(static_cast<size_t>(na), true);
  r.has_qdd.assign(static_cast<size_t>(na), true);
  return r;
}

std::string motor_csv(const Model& m, const Recording& r, bool with_rates) {
  std::ostringstream out;
  write_recording_csv(m, r, out, RecordingColumns{with_rates, true});
  return out.str();
}

/// The columns of a CSV text written by write_recording_csv, by name (comments skipped).
std::map<std::string, std::vector<double>> csv_columns(const std::string& text) {
  std::vector<std::string> header;
  std::map<std::string, std::vector<double>> cols;
  for (const std::string& line : lines_of(text)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
    if (header.empty()) {
      header = f;
      continue;
    }
    for (size_t j = 0; j < f.size(); ++j) cols[header[j]].push_back(std::stod(f[j]));
  }
  return cols;
}

TEST(MotorSide, RoundTripJointMotorJoint) {
  for (const Model* m : {&coupled_wrist(), &kr700pa_coupled()}) {
    SCOPED_TRACE(m->name);
    ASSERT_TRUE(has_motor_side(*m));
    std::mt19937_64 rng(21);
    const Recording r = smooth_recording(*m, 300, rng);
    const std::string text = motor_csv(*m, r, true);
    const Recording back = parse_recording_csv(*m, text, "motor.csv");
    EXPECT_TRUE(back.motor_side);
    EXPECT_TRUE(same_bits(back.t, r.t));
    // theta = G (q - zero) rounds once and G^-1 once more: 1e-12 relative to the motor angles
    EXPECT_LT(rel_diff(back.q, r.q), 1e-12);
    EXPECT_LT(rel_diff(back.qd, r.qd), 1e-12);
    EXPECT_LT(rel_diff(back.qdd, r.qdd), 1e-12);
    EXPECT_LT(rel_diff(back.tau, r.tau), 1e-12);
    EXPECT_EQ(back.has_qd, std::vector<bool>(static_cast<size_t>(m->n_active), true));
    EXPECT_EQ(back.has_qdd, std::vector<bool>(static_cast<size_t>(m->n_active), true));
    EXPECT_TRUE(back.ignored_columns.empty());
    ASSERT_EQ(back.notes.size(), 1u);
    EXPECT_EQ(back.notes[0].rfind("converted from the motor side: q = G^-1 theta + zero, qd = G^-1 theta_dot, qdd = "
                                  "G^-1 theta_ddot, tau = G^T tau_m; G = [",
                                  0),
              0u)
        << back.notes[0];
    // without rates: positions and forces only
    const Recording bare = parse_recording_csv(*m, motor_csv(*m, r, false), "motor.csv");
    EXPECT_LT(rel_diff(bare.q, r.q), 1e-12);
    EXPECT_LT(rel_diff(bare.tau, r.tau), 1e-12);
    EXPECT_EQ(bare.has_qd, std::vector<bool>(static_cast<size_t>(m->n_active), false));
    // and a joint-side recording is not motor side
    EXPECT_FALSE(parse_recording_csv(*m, to_csv(*m, r, false), "joint.csv").motor_side);
  }
}

TEST(MotorSide, HeaderAndNoteOfTheCoupledWrist) {
  const Model& m = coupled_wrist();
  std::mt19937_64 rng(2);
  const Recording r = smooth_recording(m, 4, rng);
  const std::vector<std::string> l = lines_of(motor_csv(m, r, true));
  ASSERT_GE(l.size(), 4u);
  EXPECT_EQ(l[0], "# loopdyn recording: coupled wrist");
  EXPECT_EQ(l[1].rfind("# motor side: ", 0), 0u) << l[1];
  EXPECT_NE(l[1].find("G = [80, 0, 0; 0, -50, 0; 0, 30, 30], zero = [0, -1.570796327, 0]"), std::string::npos) << l[1];
  EXPECT_EQ(
      l[2],
      "t,motor_phi,motor_q5,motor_q6,motor_qd_phi,motor_qd_q5,motor_qd_q6,motor_qdd_phi,motor_qdd_q5,motor_qdd_q6,"
      "motor_tau_phi,motor_tau_q5,motor_tau_q6");
  const Recording back = parse_recording_csv(m, motor_csv(m, r, false), "w.csv");
  ASSERT_EQ(back.notes.size(), 1u);
  EXPECT_EQ(back.notes[0], "converted from the motor side: q = G^-1 theta + zero, tau = G^T tau_m; G = [80, 0, 0; 0, "
                           "-50, 0; 0, 30, 30], zero = [0, -1.570796327, 0]");
}

/// The motor side of a joint-side recording of the coupled wrist, by hand from its file: theta_phi =
/// 80 phi, theta_5 = -50 (q5 + pi/2), theta_6 = 30 (q6 + q5 + pi/2) (theta = G (q - zero), zero_5 =
/// -pi/2), the same without the zeros for the rates, and tau1 = G^T tau_m solved for tau_m:
/// tau_m6 = tau_q6 / 30, tau_m5 = (tau_q5 - 30 tau_m6) / -50, tau_mphi = tau_phi / 80.
struct WristMotor {
  Eigen::MatrixXd theta, theta_d, theta_dd, tau_m;
};
WristMotor wrist_motor_by_hand(const Recording& r) {
  const Eigen::Index n = r.t.size();
  WristMotor w{Eigen::MatrixXd(n, 3), Eigen::MatrixXd(n, 3), Eigen::MatrixXd(n, 3), Eigen::MatrixXd(n, 3)};
  for (Eigen::Index k = 0; k < n; ++k) {
    w.theta.row(k) << 80 * r.q(k, 0), -50 * (r.q(k, 1) + M_PI / 2), 30 * (r.q(k, 2) + r.q(k, 1) + M_PI / 2);
    w.theta_d.row(k) << 80 * r.qd(k, 0), -50 * r.qd(k, 1), 30 * (r.qd(k, 2) + r.qd(k, 1));
    w.theta_dd.row(k) << 80 * r.qdd(k, 0), -50 * r.qdd(k, 1), 30 * (r.qdd(k, 2) + r.qdd(k, 1));
    const double m6 = r.tau(k, 2) / 30, m5 = (r.tau(k, 1) - 30 * m6) / -50, m1 = r.tau(k, 0) / 80;
    w.tau_m.row(k) << m1, m5, m6;
  }
  return w;
}

/// A CSV text of columns `names` (each a column of `values`, samples x columns) and t.
std::string csv_of(const Eigen::VectorXd& t, const std::vector<std::string>& names,
                   const std::vector<Eigen::VectorXd>& values) {
  std::string s = "t";
  for (const std::string& n : names) s += "," + n;
  s += "\n";
  for (Eigen::Index k = 0; k < t.size(); ++k) {
    s += fmt::format("{:.17g}", t[k]);
    for (const Eigen::VectorXd& v : values) s += fmt::format(",{:.17g}", v[k]);
    s += "\n";
  }
  return s;
}

TEST(MotorSide, TheCoupledWristsMotorsByHand) {
  const Model& m = coupled_wrist();
  std::mt19937_64 rng(8);
  const Recording r = smooth_recording(m, 50, rng);
  const WristMotor w = wrist_motor_by_hand(r);
  // what the writer writes is the drives' motor side
  const auto cols = csv_columns(motor_csv(m, r, true));
  const char* vars[3] = {"phi", "q5", "q6"};
  for (int i = 0; i < 3; ++i) {
    const auto col = [&](const std::string& name) {
      const std::vector<double>& v = cols.at(name);
      return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size())).eval();
    };
    EXPECT_LT(rel_diff(col(fmt::format("motor_{}", vars[i])), w.theta.col(i)), 1e-14) << vars[i];
    EXPECT_LT(rel_diff(col(fmt::format("motor_qd_{}", vars[i])), w.theta_d.col(i)), 1e-14) << vars[i];
    EXPECT_LT(rel_diff(col(fmt::format("motor_qdd_{}", vars[i])), w.theta_dd.col(i)), 1e-14) << vars[i];
    EXPECT_LT(rel_diff(col(fmt::format("motor_tau_{}", vars[i])), w.tau_m.col(i)), 1e-14) << vars[i];
  }
  // and what the reader makes of columns written by hand, in another order, is the joint side
  const std::string text =
      csv_of(r.t, {"motor_tau_q6", "motor_q6", "motor_phi", "motor_tau_phi", "motor_q5", "motor_tau_q5"},
             {w.tau_m.col(2), w.theta.col(2), w.theta.col(0), w.tau_m.col(0), w.theta.col(1), w.tau_m.col(1)});
  const Recording back = parse_recording_csv(m, text, "hand.csv");
  EXPECT_TRUE(back.motor_side);
  EXPECT_LT(rel_diff(back.q, r.q), 1e-12);
  EXPECT_LT(rel_diff(back.tau, r.tau), 1e-12);
}

TEST(MotorSide, MotorTorquesAreTheJointSideInverseDynamicsByPower) {
  // the KR 700 PA type with its axis-3 motor on the column: joint forces from the library's inverse
  // dynamics along an exact motion, written on the motor side and read back
  const Model& m = kr700pa_coupled();
  std::mt19937_64 rng(5);
  Recording motion = smooth_recording(m, 200, rng);
  for (Eigen::Index k = 0; k < motion.q.rows(); ++k) {  // within the limits of q2, q3
    motion.q(k, 1) = 1.17 + 0.3 * std::sin(motion.q(k, 1));
    motion.q(k, 2) = 1.17 + 0.3 * std::sin(motion.q(k, 2));
  }
  motion.has_qd.assign(4, false);  // rates of the positions by sixth-order differences
  motion.has_qdd.assign(4, false);
  SimulationNoise exact;
  exact.with_rates = true;
  const Recording joint = simulate_recording(m, standard_parameters(m).values, with_rates(motion), exact);
  const std::string text = motor_csv(m, joint, true);
  const Recording back = parse_recording_csv(m, text, "kr.csv");
  const auto cols = csv_columns(text);
  const ParameterSet P = standard_parameters(m);
  double worst_tau = 0, worst_power = 0, worst_theta = 0;
  std::vector<double> previous = m.q_ref;
  for (Eigen::Index k = 0; k < back.t.size(); ++k) {
    std::vector<double> q1(4), qd1(4), qdd1(4);
    for (int i = 0; i < 4; ++i) {
      q1[i] = back.q(k, i);
      qd1[i] = back.qd(k, i);
      qdd1[i] = back.qdd(k, i);
    }
    const ClosedState s = closed_state(m, q1, qd1, qdd1, KinematicsMethod::TE, previous);
    previous = s.q;
    const Eigen::VectorXd tau1 = inverse_dynamics(m, P.values, s, qd1, qdd1);
    worst_tau = std::max(worst_tau, rel_diff(back.tau.row(k).transpose(), tau1));
    // theta_dot . tau_m (the file's motor columns) = qd1 . tau1 (the joint side)
    double motor_power = 0, joint_power = 0, scale = 0;
    for (int i = 0; i < 4; ++i) {
      const std::string& v = m.coord_name[static_cast<size_t>(i)];
      motor_power +=
          cols.at("motor_qd_" + v)[static_cast<size_t>(k)] * cols.at("motor_tau_" + v)[static_cast<size_t>(k)];
      joint_power += qd1[i] * tau1[i];
      scale += std::abs(qd1[i] * tau1[i]);
    }
    worst_power = std::max(worst_power, std::abs(motor_power - joint_power) / (1 + scale));
    // theta_3 = 200 (q3 + q2) and theta_2 = -240 q2, by hand from the file
    worst_theta =
        std::max({worst_theta, std::abs(cols.at("motor_q3")[static_cast<size_t>(k)] - 200 * (q1[2] + q1[1])) / 600,
                  std::abs(cols.at("motor_q2")[static_cast<size_t>(k)] + 240 * q1[1]) / 600});
  }
  EXPECT_LT(worst_tau, 1e-12);
  EXPECT_LT(worst_power, 1e-12);
  EXPECT_LT(worst_theta, 1e-14);
}

TEST(MotorSide, CurrentsNeedTheTorqueConstant) {
  const Model& m = coupled_wrist();
  std::mt19937_64 rng(4);
  const Recording r = smooth_recording(m, 20, rng);
  const WristMotor w = wrist_motor_by_hand(r);
  // phi and q6 as currents (Kt 1.1 and 0.45 N m/A in the file), q5 as a torque
  const Eigen::VectorXd i_phi = w.tau_m.col(0) / 1.1, i_q6 = w.tau_m.col(2) / 0.45;
  const std::string text =
      csv_of(r.t, {"motor_phi", "motor_q5", "motor_q6", "motor_current_phi", "motor_tau_q5", "motor_current_q6"},
             {w.theta.col(0), w.theta.col(1), w.theta.col(2), i_phi, w.tau_m.col(1), i_q6});
  const Recording back = parse_recording_csv(m, text, "i.csv");
  EXPECT_LT(rel_diff(back.q, r.q), 1e-12);
  EXPECT_LT(rel_diff(back.tau, r.tau), 1e-12);
  ASSERT_EQ(back.notes.size(), 1u);
  EXPECT_NE(back.notes[0].find("; motor torques from currents, tau_m = Kt i: motor_current_phi (Kt = 1.1 N m/A), "
                               "motor_current_q6 (Kt = 0.45 N m/A)"),
            std::string::npos)
      << back.notes[0];
  // a current of the drive without a torque constant: the drive's place and the key to add
  const std::string no_kt = with(text, "motor_tau_q5", "motor_current_q5");
  const std::string msg = input_error_of([&] { parse_recording_csv(m, no_kt, "i.csv"); }, no_kt);
  const std::string yaml = slurp(source_path("tests/data/coupled_wrist.yaml"));
  EXPECT_EQ(msg, "i.csv:1:1: error: column 'motor_current_q5' is a motor current (A), and the drive of 'q5' (" +
                     m.file + ":" + place(yaml, "q5, gear_ratio: -50") +
                     ") has no torque constant to make it a torque (tau_m = Kt i): add 'torque_constant: Kt' (N m/A, "
                     "motor side) to that entry of drives:, or record the motor torque 'motor_tau_q5'");
  // a torque and a current of one drive
  std::string both_text =
      "t,motor_phi,motor_q5,motor_q6,motor_current_phi,motor_tau_q5,motor_current_q6,motor_tau_q6\n";
  for (const std::string& line : lines_of(text))
    if (line.rfind("t,", 0) != 0) both_text += line + ",1\n";
  EXPECT_NE(input_error_of([&] { parse_recording_csv(m, both_text, "b.csv"); }, both_text)
                .find("columns 'motor_tau_q6' and 'motor_current_q6' both give the motor torque of 'q6': keep one"),
            std::string::npos);
}

/// The coupled wrist's small motor-side text: header `t,<names>`, 5 samples of small values.
std::string wrist_text(const std::vector<std::string>& names) {
  std::string s = "t";
  for (const std::string& n : names) s += "," + n;
  s += "\n";
  for (int k = 0; k < 5; ++k) {
    s += fmt::format("{:.3f}", 0.001 * k);
    for (size_t j = 0; j < names.size(); ++j) s += fmt::format(",{:.3f}", 0.1 * (j + 1) + 0.01 * k);
    s += "\n";
  }
  return s;
}

std::string wrist_error(const std::string& text, const RecordingOptions& o = {}) {
  return input_error_of([&] { parse_recording_csv(coupled_wrist(), text, "rec.csv", o); }, text);
}

TEST(MotorSide, MixingTheSidesOfAKindIsRefused) {
  // positions: phi and q6 on the motor side, q5 on the joint side
  EXPECT_EQ(wrist_error(wrist_text({"motor_phi", "q5", "motor_q6", "motor_tau_phi", "motor_tau_q5", "motor_tau_q6"})),
            "rec.csv:1:1: error: the positions mix the joint side and the motor side: column 'q5' (joint side) and "
            "columns 'motor_phi', 'motor_q6' (motor side); give the positions of every active coordinate (phi, q5, q6) "
            "on one side: <var> for all of them, or motor_<var> for all of them (converted by the drives, "
            "docs/recording.md)");
  // forces
  EXPECT_NE(wrist_error(wrist_text({"motor_phi", "motor_q5", "motor_q6", "tau_phi", "motor_current_q5", "tau_q6"}))
                .find("the forces mix the joint side and the motor side: columns 'tau_phi', 'tau_q6' (joint side) and "
                      "column 'motor_current_q5' (motor side)"),
            std::string::npos);
  // velocities
  EXPECT_NE(wrist_error(wrist_text({"phi", "q5", "q6", "tau_phi", "tau_q5", "tau_q6", "qd_phi", "motor_qd_q5"}))
                .find("the velocities mix the joint side and the motor side"),
            std::string::npos);
  // motor velocities of some drives only
  EXPECT_EQ(wrist_error(wrist_text({"motor_phi", "motor_q5", "motor_q6", "motor_tau_phi", "motor_tau_q5",
                                    "motor_tau_q6", "motor_qd_q5", "motor_qd_q6"})),
            "rec.csv:1:1: error: the motor velocities 'motor_qd_q5', 'motor_qd_q6' are given for 2 of the 3 drives "
            "('motor_qd_phi' missing): the joint velocities follow from all of them (qd1 = G^-1 theta_dot); give "
            "motor_qd_<var> for every active coordinate (phi, q5, q6) or for none (then they are computed from the "
            "positions)");
  // a kind on each side is fine: motor angles with joint forces (a torque sensor on the joint)
  const Recording r = parse_recording_csv(
      coupled_wrist(), wrist_text({"motor_phi", "motor_q5", "motor_q6", "tau_phi", "tau_q5", "tau_q6"}), "a.csv");
  EXPECT_TRUE(r.motor_side);
  EXPECT_EQ(r.tau(0, 1), 0.5);  // as in the file
  EXPECT_NEAR(r.q(0, 0), 0.1 / 80, 1e-17);
  EXPECT_NEAR(r.q(0, 1), 0.2 / -50 - M_PI / 2, 1e-15);
  EXPECT_NEAR(r.q(0, 2), 0.3 / 30 - r.q(0, 1) - M_PI / 2, 1e-15);  // theta_6 = 30 (q6 + q5 + pi/2)
  ASSERT_EQ(r.notes.size(), 1u);
  EXPECT_EQ(r.notes[0].rfind("converted from the motor side: q = G^-1 theta + zero; G = ", 0), 0u) << r.notes[0];
}

TEST(MotorSide, MissingMotorColumnsAreListed) {
  EXPECT_EQ(wrist_error(wrist_text({"motor_phi", "motor_q5", "motor_q6", "motor_tau_phi"})),
            "rec.csv:1:1: error: missing columns 'motor_tau_q5' (or 'motor_current_q5'), 'motor_tau_q6' (or "
            "'motor_current_q6'): a motor-side recording of 'coupled wrist' needs t, motor_phi, motor_q5, motor_q6, "
            "motor_tau_phi (or motor_current_phi), motor_tau_q5 (or motor_current_q5), motor_tau_q6 (or "
            "motor_current_q6) (optional: motor_qd_<var>, motor_qdd_<var>, for <var> in phi, q5, q6); the file has t, "
            "motor_phi, motor_q5, motor_q6, motor_tau_phi");
  EXPECT_NE(wrist_error(wrist_text({"motor_phi", "motor_Q5", "motor_q6"}))
                .find("missing columns 'motor_q5', 'motor_tau_phi' (or 'motor_current_phi'), 'motor_tau_q5' (or "
                      "'motor_current_q5'), 'motor_tau_q6' (or 'motor_current_q6'); 'motor_Q5' is not 'motor_q5' "
                      "(names are case-sensitive)"),
            std::string::npos);
  // a motion (no forces needed) reads without them
  RecordingOptions motion;
  motion.torques = false;
  EXPECT_NO_THROW(
      parse_recording_csv(coupled_wrist(), wrist_text({"motor_phi", "motor_q5", "motor_q6"}), "m.csv", motion));
}

TEST(MotorSide, MotorColumnsNeedADriveOnEveryActiveCoordinate) {
  // no drives at all
  const Model& plain = kr700pa();
  std::string text = "t,motor_q1,motor_q2,motor_q3,motor_q4,motor_tau_q1,motor_tau_q2,motor_tau_q3,motor_tau_q4\n"
                     "0,1,2,3,4,5,6,7,8\n0.001,1,2,3,4,5,6,7,8\n";
  std::string msg = input_error_of([&] { parse_recording_csv(plain, text, "rec.csv"); }, text);
  EXPECT_EQ(msg, "rec.csv:1:1: error: columns 'motor_q1', 'motor_q2', 'motor_q3', 'motor_q4', 'motor_tau_q1', "
                 "'motor_tau_q2', 'motor_tau_q3', 'motor_tau_q4' are motor side, and a motor-side recording needs a "
                 "drive on every active coordinate (the joint side follows from all motor angles, q1 = G^-1 theta + "
                 "zero): 'q1', 'q2', 'q3', 'q4' have no drive in " +
                     plain.file +
                     "; add their drives under drives: (gear_ratio, coupling, zero; docs/format.md#drives), or record "
                     "the joint side (<var>, tau_<var>)");
  // every drive but one: the columns of that coordinate are named (and a joint-side motion with a
  // motor torque column also needs the drives)
  std::string yaml = slurp(source_path("tests/data/kr700pa_coupled_axis3.yaml"));
  yaml = with(
      yaml, "  - {coord: q4, gear_ratio: 150, rotor_inertia: 1.2e-3, viscous: 15, coulomb: 25, torque_constant: 1.6}\n",
      "");
  const Model three = load_model_from_string(yaml, "three.yaml");
  ASSERT_EQ(three.drives.size(), 3u);
  msg = input_error_of([&] { parse_recording_csv(three, text, "rec.csv"); }, text);
  EXPECT_EQ(msg.rfind("rec.csv:1:1: error: columns 'motor_q4', 'motor_tau_q4' are motor side, and a motor-side "
                      "recording needs a drive on every active coordinate",
                      0),
            0u)
      << msg;
  EXPECT_NE(msg.find("'q4' has no drive in three.yaml; add its drive under drives:"), std::string::npos) << msg;
  text = "t,q1,q2,q3,q4,tau_q1,tau_q2,tau_q3,motor_tau_q1,motor_tau_q2,motor_tau_q3,motor_tau_q4\n0,1,2,3,4,5,6,7,8,9,"
         "10,11\n";
  RecordingOptions motion;
  motion.torques = false;
  msg = input_error_of([&] { parse_recording_csv(three, text, "rec.csv", motion); }, text);
  EXPECT_NE(msg.find("the forces mix the joint side and the motor side"), std::string::npos) << msg;
  // a motor named after a passive coordinate
  text =
      wrist_text({"motor_phi", "motor_q5", "motor_q6", "motor_tau_phi", "motor_tau_q5", "motor_tau_q6", "motor_eta"});
  EXPECT_EQ(wrist_error(text),
            "rec.csv:1:1: error: column 'motor_eta' names a motor of the coordinate 'eta', passive in 'coupled wrist': "
            "motors drive active coordinates (phi, q5, q6); remove or rename the column, or make 'eta' active in " +
                coupled_wrist().file);
}

TEST(MotorSide, UnknownMotorColumnsWarn) {
  const Recording r =
      parse_recording_csv(coupled_wrist(),
                          wrist_text({"motor_phi", "motor_q5", "motor_q6", "motor_tau_phi", "motor_tau_q5",
                                      "motor_tau_q6", "motor_tau_q7", "motor_Q6", "motor_temperature_q5"}),
                          "u.csv");
  ASSERT_EQ(r.warnings.size(), 2u) << fmt::format("{}", fmt::join(r.warnings, "\n"));
  EXPECT_EQ(r.warnings[0], "column 'motor_tau_q7' is ignored: it reads as the motor torque of a coordinate 'q7', which "
                           "'coupled wrist' does not have (its active coordinates: phi, q5, q6)");
  EXPECT_EQ(r.warnings[1], "column 'motor_Q6' is ignored: it reads as the motor angle of a coordinate 'Q6', which "
                           "'coupled wrist' does not have (its active coordinates: phi, q5, q6); did you mean "
                           "'motor_q6'?");
  EXPECT_EQ(r.ignored_columns, (std::vector<std::string>{"motor_tau_q7", "motor_Q6", "motor_temperature_q5"}));
}

TEST(MotorSide, ResampledLikeTheJointSide) {
  // uneven time stamps: the motor columns are resampled like joint columns (the conversion is
  // affine per sample, and the not-a-knot spline reproduces constants, so the order does not matter)
  const Model& m = coupled_wrist();
  std::mt19937_64 rng(9);
  Recording r = smooth_recording(m, 40, rng);
  for (Eigen::Index k = 1; k + 1 < r.t.size(); k += 2) r.t[k] += 2e-4;  // 20 % jitter
  const Recording motor = parse_recording_csv(m, motor_csv(m, r, false), "m.csv");
  const Recording joint = parse_recording_csv(m, to_csv(m, r, false), "j.csv");
  ASSERT_EQ(motor.samples(), joint.samples());
  EXPECT_LT(rel_diff(motor.q, joint.q), 1e-12);
  EXPECT_LT(rel_diff(motor.tau, joint.tau), 1e-12);
  EXPECT_EQ(motor.notes.size(), 2u);
}

TEST(MotorSide, WriterChecksTheMotorSide) {
  std::mt19937_64 rng(3);
  const Recording r = smooth_recording(kr700pa(), 5, rng);
  std::ostringstream out;
  EXPECT_THROW(write_recording_csv(kr700pa(), r, out, RecordingColumns{false, true}), std::invalid_argument);
  Recording some = smooth_recording(coupled_wrist(), 5, rng);
  some.has_qd[1] = false;  // theta_dot = G qd1 needs every qd
  EXPECT_THROW(write_recording_csv(coupled_wrist(), some, out, RecordingColumns{true, true}), std::invalid_argument);
  EXPECT_NO_THROW(write_recording_csv(coupled_wrist(), some, out, RecordingColumns{false, true}));
}

TEST_F(TempDir, MotorSideMatFilesReadLikeCsv) {
  const Model& m = kr700pa_coupled();
  std::mt19937_64 rng(12);
  const Recording r = smooth_recording(m, 80, rng);
  const std::string text = motor_csv(m, r, true);
  const auto cols = csv_columns(text);
  std::vector<MatVarSpec> vars;
  for (const auto& [name, values] : cols) vars.push_back({name, values, values.size(), 1});
  // axis 4 as a current (Kt = 1.6 N m/A in the file)
  for (MatVarSpec& v : vars)
    if (v.name == "motor_tau_q4") {
      v.name = "motor_current_q4";
      for (double& x : v.values) x /= 1.6;
    }
  for (const mat_ft version : {MAT_FT_MAT5, MAT_FT_MAT73}) {
    SCOPED_TRACE(version == MAT_FT_MAT5 ? "v5" : "v7.3");
    const std::string p = path(version == MAT_FT_MAT5 ? "motor.mat" : "motor73.mat");
    write_mat(p, vars, version);
    const Recording back = read_recording(m, p);
    EXPECT_TRUE(back.motor_side);
    EXPECT_LT(rel_diff(back.q, r.q), 1e-12);
    EXPECT_LT(rel_diff(back.qd, r.qd), 1e-12);
    EXPECT_LT(rel_diff(back.qdd, r.qdd), 1e-12);
    EXPECT_LT(rel_diff(back.tau, r.tau), 1e-12);
    // a mixed file: the .mat reader checks the variables like the CSV reader the columns
    std::vector<MatVarSpec> mixed = vars;
    for (MatVarSpec& v : mixed)
      if (v.name == "motor_q2") v.name = "q2";
    write_mat(p, mixed, version);
    const std::string msg = input_error_of([&] { read_recording(m, p); }, p);
    EXPECT_EQ(
        msg.rfind(p + ": error: the positions mix the joint side and the motor side: variable 'q2' (joint side)", 0),
        0u)
        << msg;
  }
}

}  // namespace
