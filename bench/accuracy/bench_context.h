// What every part of scripts/bench accuracy shares: the sandray command line, a scratch
// folder, repeated runs reduced to medians, CSV files for the charts and the summary page.
#pragma once

#include <fstream>
#include <string>
#include <vector>

#include "run_sandray.h"

namespace sandray::accuracy {

// A setting rendered `runs` times: the medians, and the image of the last run.
struct Measured {
  double renderSeconds = 0, wallSeconds = 0, compileSeconds = 0, readSeconds = 0;
  std::string image;
  std::string log;  // of the last run
  bool ok = false;
};

// One setting of a part: what renderRounds renders.
struct RenderJob {
  std::string scene, name;
  std::vector<std::string> args;
};

class BenchContext {
 public:
  BenchContext(SandrayCommand sandray, std::string scenesDir, std::string chartsDir, int runs);
  ~BenchContext();

  // Renders `scene` `runs` times (`runs` 0: the context's) with `args` into work/<name>.exr.
  // A failed render stops the benchmark: its figures would mean nothing.
  Measured render(const std::string& scene, const std::string& name, const std::vector<std::string>& args,
                  int runs = 0) const;
  // Renders every job `runs` times (`runs` 0: the context's), round after round, each job once
  // a round: the machine's load, which drifts over minutes on a shared machine, then weighs on
  // every job alike, and ratios between them hold. One Measured per job, in order.
  std::vector<Measured> renderRounds(const std::vector<RenderJob>& jobs, int runs = 0) const;
  // bench/scenes/<file>, or a copy in the scratch folder with `from` replaced by `to`
  // (which must be there).
  std::string scene(const std::string& file) const;
  std::string variant(const std::string& file, const std::string& from, const std::string& to) const;
  // Writes .mi text into the scratch folder; returns its path.
  std::string writeScene(const std::string& name, const std::string& text) const;
  // docs/charts/<name>.csv: a header line, then one line per row.
  void writeCsv(const std::string& name, const std::string& header, const std::vector<std::string>& rows) const;
  // A line of the summary page (Markdown), docs/charts/summary.md.
  void summary(const std::string& markdown);

  int runs() const { return runs_; }
  const std::string& work() const { return work_; }

 private:
  std::string imageOf(const RenderJob& job) const;  // work/<name>.exr

  SandrayCommand sandray_;
  std::string scenes_, charts_, work_;
  int runs_;
  std::ofstream summary_;
};

// printf into a std::string.
std::string format(const char* fmt, ...) __attribute__((format(printf, 1, 2)));

}  // namespace sandray::accuracy
