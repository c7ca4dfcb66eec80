// Runs a fuzz target over files without libFuzzer: the seed corpus in every build (a ctest per
// target, tests/CMakeLists.txt), and crash inputs by hand. Arguments: files or directories (every
// regular file in them). A failing input surfaces as in libFuzzer: an uncaught exception, an
// abort or a sanitizer report, after the file's name is printed.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  std::vector<fs::path> files;
  for (int i = 1; i < argc; ++i) {
    const fs::path p = argv[i];
    if (fs::is_directory(p)) {
      for (const auto& e : fs::directory_iterator(p))
        if (e.is_regular_file()) files.push_back(e.path());
    } else if (fs::is_regular_file(p)) {
      files.push_back(p);
    } else {
      std::cerr << "error: " << p.string() << ": no such file or directory\n";
      return 2;
    }
  }
  if (files.empty()) {
    std::cerr << "error: no input files (usage: " << argv[0] << " FILE|DIR ...)\n";
    return 2;
  }
  std::sort(files.begin(), files.end());
  for (const fs::path& f : files) {
    std::cout << f.filename().string() << std::endl;
    std::ifstream in(f, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    LLVMFuzzerTestOneInput(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
  }
  std::cout << files.size() << " inputs, no failure\n";
  return 0;
}
