// The command-line tool on hostile files and values (issue 20): long user text in messages and in
// --json, recordings that are no files or no text, outputs that are inputs, counts that would
// allocate without bound, files of other robots, and the summaries of long lists. Each case: the
// exit code (2 input error), the message (what was found, where, what to do), and that nothing
// was written or crashed.

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "support/test_support.hpp"

namespace {

namespace fs = std::filesystem;
using loopdyn::test::CliRun;
using loopdyn::test::slurp;

fs::path temp_dir() { return loopdyn::test::process_temp_dir("loopdyn_io_test"); }

/// Runs the tool with `args` under a time limit of 30 s (exit code 124 when it runs over): a
/// device read without end, a FIFO that blocks the open or a runaway allocation fails the test
/// instead of hanging it. Outside the sanitizers also with 4 GB of address space, so a runaway
/// allocation ends in bad_alloc instead of swapping the machine.
CliRun run(const std::string& args) {
#ifdef LOOPDYN_SANITIZED
  const std::string limit = "timeout -k 5 30";
#else
  const std::string limit = "ulimit -v 4000000; timeout -k 5 30";
#endif
  static int counter = 0;
  const fs::path out = temp_dir() / fmt::format("out{}.txt", counter);
  const fs::path err = temp_dir() / fmt::format("err{}.txt", counter++);
  const std::string cmd = fmt::format("cd '{}' && ({} '{}' {}) >'{}' 2>'{}'", LOOPDYN_SOURCE_DIR, limit, LOOPDYN_CLI,
                                      args, out.string(), err.string());
  const int status = std::system(cmd.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(out), slurp(err)};
}

fs::path write_file(const std::string& name, const std::string& text) {
  const fs::path p = temp_dir() / name;
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

std::string q(const fs::path& p) { return "'" + p.string() + "'"; }

bool has(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

/// A motion of the lifting four-bar (t, phi; with `torques` also tau_phi): n samples at 100 Hz.
std::string lifting_motion(int n, bool torques, const std::string& first_lines = "") {
  std::string s = first_lines + (torques ? "t,phi,tau_phi\n" : "t,phi\n");
  for (int k = 0; k < n; ++k) {
    s += fmt::format("{:.4f},{:.6f}", 0.01 * k, 0.3 * std::sin(0.01 * k));
    if (torques) s += fmt::format(",{:.6f}", 10 * std::cos(0.01 * k));
    s += "\n";
  }
  return s;
}

/// The checks of an input error: exit code 2, and stderr begins with `prefix` (the place and the
/// start of the message); `what` names the case in a failure.
void expect_input_error(const CliRun& r, const std::string& prefix, const std::string& what) {
  EXPECT_EQ(r.code, 2) << what << ": " << r.err;
  EXPECT_EQ(r.err.rfind(prefix, 0), 0u) << what << ": " << r.err;
}

// ---------------------------------------------------------------------------------------------
// Item 2: long user text in messages and in --json

/// Every run: exit 2 (no crash), stderr and the JSON message under 1 KB, stdout valid JSON.
void expect_short_error(const std::string& args, const std::string& what) {
  SCOPED_TRACE(what);
  const CliRun text = run(args);
  EXPECT_EQ(text.code, 2) << text.err.substr(0, 300);
  EXPECT_LT(text.err.size(), 1024u) << text.err.substr(0, 300);
  EXPECT_TRUE(text.out.empty()) << text.out.substr(0, 300);
  const CliRun json = run(args + " --json");
  EXPECT_EQ(json.code, 2) << json.err.substr(0, 300);
  EXPECT_LT(json.err.size(), 1024u);
  nlohmann::json j;
  ASSERT_NO_THROW(j = nlohmann::json::parse(json.out)) << json.out.substr(0, 300);
  ASSERT_TRUE(j.contains("error")) << json.out.substr(0, 300);
  EXPECT_EQ(j["error"]["kind"], "input");
  EXPECT_LT(j["error"]["message"].get<std::string>().size(), 1024u);
  EXPECT_FALSE(j["error"]["message"].get<std::string>().empty());
}

// Before: a message over about 30 KB crashed --json (std::regex recursion, SIGSEGV), and the
// messages quoted the whole header, name or value.
TEST(IoLongText, LongHeadersAreListedAsExcerptsAndJsonStaysValid) {
  // a 40 KB CSV header (6000 unknown columns, no phi)
  std::string header = "t";
  for (int k = 0; k < 6000; ++k) header += fmt::format(",c{}", k);
  const fs::path wide = write_file("wide.csv", header + "\n0," + std::string(6000, '1') + "\n");
  expect_short_error("identify robots/lifting_fourbar.yaml " + q(wide), "40 KB header");
  const CliRun r = run("identify robots/lifting_fourbar.yaml " + q(wide));
  EXPECT_TRUE(has(r.err, "the file has t, c0, c1, c2, c3, c4, c5, c6, c7, c8, c9, c10 and 5989 more")) << r.err;
  // a file with CR line ends only: the whole file is one line
  std::string cr = "t,phi,tau_phi";
  for (int k = 0; k < 3000; ++k) cr += fmt::format("\r{},{},{}", 0.01 * k, 0.001 * k, 1.0 * k);
  expect_short_error("identify robots/lifting_fourbar.yaml " + q(write_file("cr.csv", cr + "\r")), "CR only");
}

TEST(IoLongText, LongNamesAndValuesAreQuotedAsExcerpts) {
  const std::string name(100000, 'x');
  expect_short_error(name, "an unknown command");
  expect_short_error("check robots/kr700pa.yaml --" + name, "an unknown option");
  expect_short_error("kinematics robots/kr700pa.yaml --q 0,1,1,0 --method " + name, "a --method value");
  expect_short_error("compare robots/kr700pa.yaml --variants " + name, "a variant name");
  expect_short_error("kinematics robots/kr700pa.yaml --q " + name + ",1,1,0", "a --q value");
  expect_short_error("check " + name + ".yaml", "a file name");
  expect_short_error("simulate robots/kr700pa.yaml " + name + ".csv --out x.csv", "a motion file name");
  expect_short_error("excite robots/kr700pa.yaml --out x.csv --friction " + name, "a friction term");
}

TEST(IoLongText, LongFieldsAndColumnNamesAreQuotedAsExcerpts) {
  const std::string name(100000, 'x');
  const fs::path field = write_file("field.csv", "t,phi,tau_phi\n0," + name + ",1\n0.01,1,1\n");
  expect_short_error("identify robots/lifting_fourbar.yaml " + q(field), "a 100 KB field");
  const fs::path dup = write_file("dup.csv", "t,phi,tau_phi," + name + "," + name + "\n0,1,1,1,1\n");
  expect_short_error("identify robots/lifting_fourbar.yaml " + q(dup), "a 100 KB duplicate column");
}

// The place of an error in --json: FILE:LINE:COL, FILE, none; a file name with spaces; a prefix
// that is a sentence, not a file.
TEST(IoLongText, JsonErrorsCarryTheFileWhereAFileIsConcerned) {
  const auto error_of = [](const std::string& args) {
    const CliRun r = run(args + " --json");
    EXPECT_EQ(r.code, 2) << args << "\n" << r.err;
    return nlohmann::json::parse(r.out)["error"];
  };
  nlohmann::json e = error_of("check no_such_robot.yaml");
  EXPECT_EQ(e["file"], "no_such_robot.yaml") << e;
  EXPECT_EQ(e["message"], "cannot open the file: no such file or not readable") << e;
  const fs::path spaced = write_file("a dir/my robot.yaml", "loopdyn: 1\nname: x\nframes: [\n");
  e = error_of("check " + q(spaced));
  EXPECT_EQ(e["file"], spaced.string()) << e;
  EXPECT_GT(e["line"].get<int>(), 0) << e;
  e = error_of("identify robots/lifting_fourbar.yaml no_such_recording.csv");
  EXPECT_EQ(e["file"], "no_such_recording.csv") << e;
  const fs::path bad = write_file("bad.csv", "t,phi,tau_phi\n0,x,1\n");
  e = error_of("view robots/lifting_fourbar.yaml --out " + q(temp_dir() / "v") + " --trajectory " + q(bad));
  EXPECT_EQ(e["file"], bad.string()) << e;
  EXPECT_EQ(e["line"], 2);
  EXPECT_EQ(e["column"], 3);
  // export: the description's place
  std::string text = slurp(loopdyn::test::source_path("robots/fourbar.yaml"));
  text = loopdyn::test::with(text, "{xx: 0.35, yy: 13.5, zz: 13.6,", "{xx: 0.35, yy: 13.5, zz: 15.6,");
  const fs::path inertia = write_file("bad_inertia.yaml", text);
  e = error_of("export " + q(inertia) + " --format mjcf --out " + q(temp_dir() / "x.xml"));
  EXPECT_EQ(e["file"], inertia.string()) << e;
  EXPECT_TRUE(has(e["message"].get<std::string>(), "body 'crank AB' (frame 1)")) << e;
  EXPECT_FALSE(fs::exists(temp_dir() / "x.xml"));
  // a description that compare cannot study
  const fs::path no_limits =
      write_file("no_limits.yaml", loopdyn::test::with(slurp(loopdyn::test::source_path("robots/fourbar.yaml")),
                                                       "limits: {phi: [-3.14159, 3.14159]}\n", ""));
  e = error_of("compare " + q(no_limits));
  EXPECT_EQ(e["file"], no_limits.string()) << e;
  // an option error names no file
  e = error_of("check robots/kr700pa.yaml --loops squares");
  EXPECT_FALSE(e.contains("file")) << e;
}

// ---------------------------------------------------------------------------------------------
// Item 3: recordings that are no regular files, binary, or too large

// Before: /dev/zero and /dev/urandom as a recording grew to 5 GB in 30 s, a FIFO blocked the open.
TEST(IoRecordingFiles, DevicesFifosDirectoriesAndBinaryAreRefusedBeforeReading) {
  const fs::path d = temp_dir() / "devices";
  fs::create_directories(d);
  for (const char* dev : {"/dev/zero", "/dev/urandom"})
    for (const char* ext : {".csv", ".mat"}) {
      const fs::path link = d / (fs::path(dev).filename().string() + ext);
      fs::remove(link);
      fs::create_symlink(dev, link);
      expect_input_error(run("identify robots/lifting_fourbar.yaml " + q(link)),
                         link.string() + ": error: this is a character device, not a regular file", link.string());
    }
  // the other commands that read recordings, through the same reader
  for (const std::string& cmd :
       {"view robots/lifting_fourbar.yaml --out " + q(d / "v") + " --trajectory " + q(d / "zero.csv"),
        "simulate robots/lifting_fourbar.yaml " + q(d / "urandom.mat") + " --out " + q(d / "s.csv")}) {
    const CliRun r = run(cmd);
    EXPECT_EQ(r.code, 2) << cmd;
    EXPECT_TRUE(has(r.err, ": error: this is a character device, not a regular file")) << cmd << "\n" << r.err;
  }
  const fs::path fifo = d / "fifo.csv";
  fs::remove(fifo);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  expect_input_error(run("identify robots/lifting_fourbar.yaml " + q(fifo)),
                     fifo.string() + ": error: this is a FIFO (named pipe), not a regular file", "fifo");
  const fs::path dir = d / "dir.csv";
  fs::create_directories(dir);
  expect_input_error(run("identify robots/lifting_fourbar.yaml " + q(dir)),
                     dir.string() + ": error: cannot read: this is a directory", "directory");
  // a NUL byte: its byte offset and place
  const fs::path nul = write_file("devices/nul.csv", std::string("t,phi,tau_phi\n0,1\0,2\n", 21));
  expect_input_error(run("identify robots/lifting_fourbar.yaml " + q(nul)),
                     nul.string() + ":2:4: error: binary content: a NUL byte at byte 17", "NUL");
  // random bytes in a regular file
  std::string noise(4096, '\0');
  for (size_t k = 0; k < noise.size(); ++k) noise[k] = static_cast<char>((k * 2654435761u) >> 13);
  const CliRun r = run("identify robots/lifting_fourbar.yaml " + q(write_file("devices/noise.csv", noise)));
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(has(r.err, "binary content: a NUL byte at byte")) << r.err;
  // larger than the limit: refused by its size (a sparse file takes no disk space)
  const fs::path big = d / "big.csv";
  { std::ofstream(big) << "t,phi,tau_phi\n"; }
  fs::resize_file(big, (std::uintmax_t{1} << 31) + 1);
  expect_input_error(run("view robots/lifting_fourbar.yaml --out " + q(d / "v") + " --trajectory " + q(big)),
                     big.string() + ": error: the file has 2147483649 bytes (2 GiB), more than the 2 GiB a recording "
                                    "may have (docs/recording.md)",
                     "size");
  fs::remove(big);
  EXPECT_FALSE(fs::exists(d / "v"));
  EXPECT_FALSE(fs::exists(d / "s.csv"));
}

// ---------------------------------------------------------------------------------------------
// Item 15: what a file holds instead of CSV text, said with what to do

/// A MATLAB v4 file (the simplest layout: per variable 5 int32, the name, the doubles) of
/// column vectors, little-endian.
std::string mat_v4(const std::vector<std::pair<std::string, std::vector<double>>>& vars) {
  std::string s;
  const auto i32 = [&](std::int32_t v) { s.append(reinterpret_cast<const char*>(&v), 4); };
  for (const auto& [name, values] : vars) {
    i32(0);  // MOPT: little-endian, double, full matrix
    i32(static_cast<std::int32_t>(values.size()));
    i32(1);
    i32(0);
    i32(static_cast<std::int32_t>(name.size() + 1));
    s += name;
    s += '\0';
    s.append(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(double));
  }
  return s;
}

TEST(IoRecordingText, Utf16MatCsvQuotesAndLineEnds) {
  const std::string motion = lifting_motion(300, true);
  const auto identify = [](const fs::path& p) { return run("identify robots/lifting_fourbar.yaml " + q(p)); };
  // UTF-16 with and without a byte-order mark
  std::string utf16 = "\xFF\xFE", utf16_plain;
  for (char c : motion) {
    utf16 += c;
    utf16 += '\0';
    utf16_plain += c;
    utf16_plain += '\0';
  }
  CliRun r = identify(write_file("text/u16.csv", utf16));
  expect_input_error(r, (temp_dir() / "text/u16.csv").string() + ": error: the file is UTF-16 text", "UTF-16");
  EXPECT_TRUE(has(r.err, "save it as UTF-8")) << r.err;
  r = identify(write_file("text/u16_plain.csv", utf16_plain));
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(has(r.err, "looks like little-endian UTF-16 text without a byte-order mark")) << r.err;
  // a .mat file named .csv and a CSV named .mat
  std::vector<double> t, phi, tau;
  for (int k = 0; k < 300; ++k) {
    t.push_back(0.01 * k);
    phi.push_back(0.3 * std::sin(0.01 * k));
    tau.push_back(10 * std::cos(0.01 * k));
  }
  const std::string mat = mat_v4({{"t", t}, {"phi", phi}, {"tau_phi", tau}});
  r = run("view robots/lifting_fourbar.yaml --json --out " + q(temp_dir() / "text/v") + " --trajectory " +
          q(write_file("text/rec.mat", mat)));
  ASSERT_EQ(r.code, 0) << r.err;  // the hand-made v4 file is a valid recording
  EXPECT_EQ(nlohmann::json::parse(r.out)["samples"], 300);
  r = identify(write_file("text/mat.csv", mat));
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(has(r.err, "binary content")) << r.err;  // v4 has no text header
  r = identify(write_file("text/v5.csv", "MATLAB 5.0 MAT-file, Platform: GLNXA64" + std::string(90, '\0')));
  expect_input_error(r, (temp_dir() / "text/v5.csv").string() + ": error: this is a MATLAB .mat file", ".mat as .csv");
  EXPECT_TRUE(has(r.err, "FILE.mat")) << r.err;
  r = identify(write_file("text/csv.mat", motion));
  expect_input_error(r, (temp_dir() / "text/csv.mat").string() + ": error: this is text, not a MATLAB .mat file",
                     "CSV as .mat");
  EXPECT_TRUE(has(r.err, "it begins 't,phi,tau_phi'")) << r.err;
  // a truncated .mat file: the variable it ends in
  r = identify(write_file("text/cut.mat", mat.substr(0, mat.size() - 100)));
  expect_input_error(r, (temp_dir() / "text/cut.mat").string() + ": error: the file is truncated: the 3rd variable",
                     "truncated");
  // quoted fields (RFC 4180, as spreadsheets write them) are read
  std::string quoted = "\"t\",\"phi\"\n";
  for (int k = 0; k < 300; ++k) quoted += fmt::format("\"{:.2f}\",\"{:.6f}\"\n", 0.01 * k, 0.3 * std::sin(0.01 * k));
  r = run("view robots/lifting_fourbar.yaml --json --out " + q(temp_dir() / "text/v") + " --trajectory " +
          q(write_file("text/quoted.csv", quoted)));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["samples"], 300);
  const fs::path open_quote = write_file("text/open.csv", "t,phi,tau_phi\n0,\"1.5,2\n");
  expect_input_error(identify(open_quote),
                     open_quote.string() + ":2:3: error: the quoted field that begins here is "
                                           "not closed on this line",
                     "unclosed quote");
  // CR line ends only, and a CR inside a line
  std::string cr = motion;
  for (char& c : cr)
    if (c == '\n') c = '\r';
  r = identify(write_file("text/cr.csv", cr));
  expect_input_error(r,
                     (temp_dir() / "text/cr.csv").string() +
                         ":1:14: error: the lines end in a carriage return (CR) alone, the line end of classic Mac OS",
                     "CR only");
  EXPECT_TRUE(has(r.err, "convert the line ends to LF")) << r.err;
  const fs::path mixed = write_file("text/mixed.csv", "t,phi,tau_phi\n0,1,2\r0.01,1,2\n");
  expect_input_error(identify(mixed), mixed.string() + ":2:6: error: a carriage return (CR) inside the line", "mixed");
}

// ---------------------------------------------------------------------------------------------
// Item 16: a recording of another robot, columns of coordinates that do not exist

TEST(IoRecordingClues, AnotherRobotsRecordingAndUnknownCoordinatesAreWarned) {
  const fs::path other =
      write_file("clues/other.csv", lifting_motion(300, false, "# loopdyn recording: MPL800 type\n"));
  for (const std::string& cmd :
       {"view robots/lifting_fourbar.yaml --out " + q(temp_dir() / "clues/v") + " --trajectory " + q(other),
        "simulate robots/lifting_fourbar.yaml " + q(other) + " --out " + q(temp_dir() / "clues/s.csv")}) {
    const CliRun r = run(cmd);
    EXPECT_EQ(r.code, 0) << cmd << "\n" << r.err;
    EXPECT_TRUE(has(r.err, "warning: " + other.string() +
                               " line 1 says it is a recording of 'MPL800 type', the "
                               "description robots/lifting_fourbar.yaml is 'lifting "
                               "four-bar'"))
        << cmd << "\n"
        << r.err;
  }
  // what loopdyn writes names the robot: no warning when read back for it, one for another
  CliRun r = run("simulate robots/lifting_fourbar.yaml " + q(temp_dir() / "clues/s.csv") + " --out " +
                 q(temp_dir() / "clues/s2.csv"));
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_FALSE(has(r.err, "says it is a recording of")) << r.err;
  r = run("excite robots/lifting_fourbar.yaml --out " + q(temp_dir() / "clues/e.csv") +
          " --duration 4 --harmonics 3 --sample-rate 100 --starts 1 --max-evaluations 50");
  ASSERT_EQ(r.code, 0) << r.err;
  r = run("view tests/data/slider_crank.yaml --out " + q(temp_dir() / "clues/v") + " --trajectory " +
          q(temp_dir() / "clues/e.csv"));
  EXPECT_TRUE(has(r.err, "says it is a recording of 'lifting four-bar'")) << r.err;
  // tau_psi, qd_x9: rates and forces of coordinates the robot does not have
  std::string cols = "t,phi,tau_phi,tau_psi,qd_x9,qdd_PHI,temperature\n";
  for (int k = 0; k < 300; ++k) cols += fmt::format("{:.2f},{:.4f},1,2,3,4,20\n", 0.01 * k, 0.3 * std::sin(0.01 * k));
  r = run("simulate robots/lifting_fourbar.yaml " + q(write_file("clues/cols.csv", cols)) + " --out " +
          q(temp_dir() / "clues/s3.csv"));
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(has(r.err, "warning: column 'tau_psi' is ignored: it reads as the force of a coordinate 'psi', which "
                         "'lifting four-bar' does not have (its active coordinates: phi); did you mean 'tau_phi'?"))
      << r.err;
  EXPECT_TRUE(has(r.err, "warning: column 'qd_x9' is ignored: it reads as the velocity of a coordinate 'x9'")) << r.err;
  EXPECT_FALSE(has(r.err, "'qd_x9' is ignored: it reads as the velocity of a coordinate 'x9', which 'lifting "
                          "four-bar' does not have (its active coordinates: phi); did you mean"))
      << r.err;
  EXPECT_TRUE(has(r.err, "column 'qdd_PHI' is ignored: it reads as the acceleration of a coordinate 'PHI'")) << r.err;
  EXPECT_TRUE(has(r.err, "did you mean 'qdd_phi'?")) << r.err;
  EXPECT_FALSE(has(r.err, "temperature")) << r.err;
}

// ---------------------------------------------------------------------------------------------
// Item 14: an output that is an input

/// Refuses `cmd` (exit 2, the message with `part`) and leaves `input` as it was.
void expect_refused(const std::string& cmd, const fs::path& input, const std::string& part) {
  const std::string before = slurp(input);
  const CliRun r = run(cmd);
  EXPECT_EQ(r.code, 2) << cmd << "\n" << r.err;
  EXPECT_TRUE(has(r.err, part)) << cmd << "\n" << r.err;
  EXPECT_TRUE(has(r.err, "loopdyn does not write over a file it reads")) << cmd << "\n" << r.err;
  EXPECT_EQ(slurp(input), before) << cmd;
}

// Before: simulate m.csv --out m.csv replaced its motion, identify out/X_identified.yaml ... --out
// out --name X its description (both files carry loopdyn's marker, so --force was not needed).
TEST(IoOutputs, NoCommandWritesOverAFileItReads) {
  const fs::path d = temp_dir() / "same";
  fs::create_directories(d);
  const auto& refused = expect_refused;
  // simulate: the motion as the output, also through a symbolic and a hard link
  const fs::path motion = write_file("same/m.csv", lifting_motion(300, false));
  ASSERT_EQ(run("simulate robots/lifting_fourbar.yaml " + q(motion) + " --out " + q(d / "rec.csv")).code, 0);
  refused("simulate robots/lifting_fourbar.yaml " + q(motion) + " --out " + q(motion), motion,
          "--out " + motion.string() + ": the command reads this file (MOTION " + motion.string() + ")");
  fs::create_symlink(motion, d / "link.csv");
  refused("simulate robots/lifting_fourbar.yaml " + q(d / "link.csv") + " --out " + q(motion) + " --force", motion,
          "the same file through a link");
  fs::create_hard_link(d / "rec.csv", d / "hard.csv");
  refused("simulate robots/lifting_fourbar.yaml " + q(d / "hard.csv") + " --out " + q(d / "rec.csv"), d / "rec.csv",
          "(MOTION " + (d / "hard.csv").string() + ", the same file through a link)");
  // identify: the identified description as the input of the next run (3 s of a slow sine: the
  // quality gate refuses such an estimate for a PLC; here only which files are written matters)
  {
    const auto r0 = run("identify robots/lifting_fourbar.yaml " + q(d / "rec.csv") + " --method consistent --out " +
                        q(d / "out") + " --name X --accept-poor");
    ASSERT_EQ(r0.code, 0) << r0.err;
  }
  const fs::path identified = d / "out" / "X_identified.yaml";
  ASSERT_TRUE(fs::exists(identified));
  refused("identify " + q(identified) + " " + q(d / "rec.csv") + " --method consistent --out " + q(d / "out") +
              " --name X --accept-poor",
          identified, "(ROBOT " + identified.string() + ")");
  // two inputs may be one file
  EXPECT_EQ(run("identify robots/lifting_fourbar.yaml " + q(d / "rec.csv") + " --validate " + q(d / "rec.csv") +
                " --out " + q(d / "out") + " --name Y --accept-poor")
                .code,
            0);
}

// Every other command that reads and writes: the description stands where an output goes.
TEST(IoOutputs, EveryCommandRefusesToWriteOverItsDescription) {
  const fs::path d = temp_dir() / "same2";
  const std::string robot = slurp(loopdyn::test::source_path("robots/lifting_fourbar.yaml"));
  const auto robot_at = [&](const std::string& rel) { return write_file("same2/" + rel, robot); };
  const auto& refused = expect_refused;
  const fs::path rec = write_file("same2/rec.csv", lifting_motion(300, true));
  refused(
      "codegen " + q(robot_at("gen/kr_feedforward.c")) + " --lang c --out " + q(d / "gen") + " --name kr",
      d / "gen/kr_feedforward.c",
      "--out " + (d / "gen").string() + ": the command reads " + (d / "gen/kr_feedforward.c").string() + " (ROBOT ");
  refused("excite " + q(robot_at("e.csv")) + " --out " + q(d / "e.csv"), d / "e.csv",
          "--out " + (d / "e.csv").string() + ": the command reads this file (ROBOT ");
  refused("excite " + q(robot_at("ex/lf_excitation.st")) + " --out " + q(d / "ex/e.csv") + " --lang st --name lf",
          d / "ex/lf_excitation.st", "(ROBOT ");
  refused("view " + q(robot_at("page/r.html")) + " --out " + q(d / "page"), d / "page/r.html", "(ROBOT ");
  refused("view " + q(robot_at("s.svg")) + " --svg " + q(d / "s.svg"), d / "s.svg", "(ROBOT ");
  refused("export " + q(robot_at("r.xml")) + " --format mjcf --out " + q(d / "r.xml"), d / "r.xml", "(ROBOT ");
  refused("compare " + q(robot_at("rep/index.html")) + " --report " + q(d / "rep"), d / "rep/index.html", "(ROBOT ");
  refused("identify " + q(robot_at("rep2/index.html")) + " " + q(rec) + " --report " + q(d / "rep2"),
          d / "rep2/index.html", "(ROBOT ");
}

// ---------------------------------------------------------------------------------------------
// Item 4: counts that allocate per step

// Before: view --steps 10000000 reached 13.9 GB in 120 s; the others ran or allocated without bound.
TEST(IoCounts, AbsurdCountsAreThinnedOrRefusedWithTheLimit) {
  const fs::path d = temp_dir() / "counts";
  CliRun r = run("view robots/kr700pa.yaml --json --out " + q(d) + " --to 1,1,1,1 --steps 10000000");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["samples"], 3000);
  EXPECT_TRUE(has(j["motion"].get<std::string>(), "--steps 10000000 shown at 2999 steps, the most a page of this "
                                                  "robot holds (3000 samples)"))
      << j["motion"];
  const std::vector<std::pair<std::string, std::string>> refused = {
      {"trajectory robots/kr700pa.yaml --to 1,1,1,1 --steps 10000000",
       "error: --steps: must be at most 20000 (one table row or JSON point per step), got 10000000"},
      {"trajectory robots/kr700pa.yaml --to 1,1,1,1 --steps 99999999999999999999", "error: --steps: must be at most"},
      {"excite robots/kr700pa.yaml --out " + q(d / "e.csv") + " --harmonics 1000000",
       "error: --harmonics: must be at most 100 ("},
      {"excite robots/kr700pa.yaml --out " + q(d / "e.csv") + " --criterion-samples 10000000",
       "error: --criterion-samples: must be at most 100000 ("},
      {"excite robots/kr700pa.yaml --out " + q(d / "e.csv") + " --sample-rate 1e6",
       "error: --sample-rate 1000000 over a period of 10 s gives 1e+07 samples, more than the 6.608e+06 whose CSV"},
      {"compare robots/kr700pa.yaml --samples 2000000", "error: --samples 2000000: at most 1000000"},
  };
  for (const auto& [cmd, message] : refused) {
    r = run(cmd);
    EXPECT_EQ(r.code, 2) << cmd << "\n" << r.err;
    EXPECT_EQ(r.err.rfind(message, 0), 0u) << cmd << "\n" << r.err;
  }
  EXPECT_FALSE(fs::exists(d / "e.csv"));
}

// ---------------------------------------------------------------------------------------------
// Item 17: words and summaries

TEST(IoCosmetic, MessagesSayFileOrDirectoryAndSummariseLongLists) {
  CliRun r = run("excite robots/lifting_fourbar.yaml --out " + q(temp_dir() / "x.csv") + " --velocity-limit 1,2");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "error: --velocity-limit: expected 1 value (the robot has one active coordinate, phi), got 2\n");
  // --svg and export --out name files: a directory there is "not a file", a file as the directory
  const fs::path dir = temp_dir() / "words";
  fs::create_directories(dir / "sub");
  const fs::path plain = write_file("words/plain.txt", "mine\n");
  for (const auto& [cmd, message] : std::vector<std::pair<std::string, std::string>>{
           {"view robots/fourbar.yaml --svg " + q(dir / "sub"),
            "error: --svg " + (dir / "sub").string() +
                ": this is a directory, not a file: give a file name (e.g. --svg " + (dir / "sub/NAME").string() +
                ")\n"},
           {"view robots/fourbar.yaml --svg " + q(plain / "s.svg"),
            "error: --svg " + (plain / "s.svg").string() + ": " + plain.string() +
                " is a file, not a directory: give a path in a directory\n"},
           {"export robots/fourbar.yaml --format mjcf --out " + q(dir / "sub"),
            "error: --out " + (dir / "sub").string() +
                ": this is a directory, not a file: give a file name (e.g. --out " + (dir / "sub/NAME").string() +
                ")\n"},
           {"view robots/fourbar.yaml --svg " + q(plain),
            "error: " + plain.string() +
                " exists and was not generated by loopdyn: not overwritten (choose another "
                "--svg file, remove the file, or pass --force)\n"},
       }) {
    r = run(cmd);
    EXPECT_EQ(r.code, 2) << cmd;
    EXPECT_EQ(r.err, message) << cmd;
  }
  EXPECT_EQ(slurp(plain), "mine\n");
  // a robot of 1000 frames at a pose outside every limit: the first coordinates and warnings, then a count
  std::string yaml = "loopdyn: 1\nname: long chain\nframes:\n", limits, pose;
  for (int j = 1; j <= 1000; ++j) {
    yaml += fmt::format("  - {{id: {}, pred: {}, joint: revolute, active: true, var: q{}, a: 0.1}}\n", j, j - 1, j);
    limits += fmt::format("{}q{}: [-1, 1]", j > 1 ? ", " : "", j);
    pose += j > 1 ? ",2" : "2";
  }
  const fs::path chain = write_file("words/chain.yaml", yaml + "limits: {" + limits + "}\n");
  r = run("view " + q(chain) + " --out " + q(dir / "v") + " --q " + pose);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(has(r.out, "long chain: the pose q1 = 2, q2 = 2, q3 = 2, q4 = 2, q5 = 2, q6 = 2, q7 = 2, q8 = 2 and 992 "
                         "more (1 sample, by te)\n"))
      << r.out.substr(0, 300);
  EXPECT_LT(r.out.size(), 400u);
  EXPECT_EQ(loopdyn::test::lines(r.err).size(), 6u) << r.err.substr(0, 600);
  EXPECT_TRUE(has(r.err, "warning: q5 = 2 lies outside its limits [-1, 1]\nwarning: and 995 more active coordinates "
                         "lie outside their limits (of 1000)\n"))
      << r.err.substr(0, 600);
  r = run("kinematics " + q(chain) + " --q " + pose + " --json");
  EXPECT_EQ(r.code, 0) << r.err.substr(0, 300);
  EXPECT_EQ(nlohmann::json::parse(r.out)["warnings"].size(), 6u);
}

}  // namespace
