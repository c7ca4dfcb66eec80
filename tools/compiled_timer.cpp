#include "compiled_timer.hpp"

#include <dlfcn.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <fmt/format.h>

namespace loopdyn::cli {

namespace fs = std::filesystem;

namespace {

using Feedforward = int (*)(const double*, const double*, const double*, const double*, double*);

}  // namespace

double time_compiled(const codegen::Program& p, const study::Trajectory& cyc, const std::vector<double>& theta,
                     std::string& how) {
  std::vector<double> tau(cyc.q.empty() ? 0 : cyc.q[0].size());
  char tmpl[] = "/tmp/loopdyn_compare_XXXXXX";
  const char* dir = ::mkdtemp(tmpl);
  if (dir) {
    const fs::path d(dir);
    codegen::EmitOptions eo;
    eo.id = "variant";
    std::ofstream(d / "variant_feedforward.h") << codegen::emit_c_header(p, eo);
    std::ofstream(d / "variant_feedforward.c") << codegen::emit_c_source(p, eo);
    const std::string cmd = fmt::format("cc -std=c99 -O2 -shared -fPIC -o '{0}/v.so' '{0}/variant_feedforward.c' -lm "
                                        ">'{0}/cc.log' 2>&1",
                                        d.string());
    void* lib = nullptr;
    if (std::system(cmd.c_str()) == 0) lib = ::dlopen((d / "v.so").c_str(), RTLD_NOW | RTLD_LOCAL);
    if (lib) {
      auto f = reinterpret_cast<Feedforward>(::dlsym(lib, "variant_feedforward"));
      double ns = 0;
      if (f)
        ns = study::best_time_per_call(cyc.t.size(), [&](size_t k) {
          f(cyc.q[k].data(), cyc.qd[k].data(), cyc.qdd[k].data(), theta.data(), tau.data());
        });
      ::dlclose(lib);
      std::error_code ec;
      fs::remove_all(d, ec);
      if (f) {
        how = "generated C compiled with cc -O2 (shared object), called along the palletizing cycle; best of 3";
        return ns;
      }
    }
    std::error_code ec;
    fs::remove_all(d, ec);
  }
  const double ns = study::time_interpreted(p, cyc, theta, how);
  how = "no C compiler (cc) found: the straight-line program interpreted by codegen::evaluate along the cycle";
  return ns;
}

}  // namespace loopdyn::cli
