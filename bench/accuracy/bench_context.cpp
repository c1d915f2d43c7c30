#include "bench_context.h"

#include <unistd.h>

#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iterator>
#include <stdexcept>

namespace sandray::accuracy {

namespace fs = std::filesystem;

BenchContext::BenchContext(SandrayCommand sandray, std::string scenesDir, std::string chartsDir, int runs)
    : sandray_(std::move(sandray)),
      scenes_(std::move(scenesDir)),
      charts_(std::move(chartsDir)),
      work_((fs::temp_directory_path() / ("sandray_accuracy_" + std::to_string(getpid()))).string()),
      runs_(runs) {
  fs::create_directories(work_);
  fs::create_directories(charts_);
  summary_.open(charts_ + "/summary.md");
}

BenchContext::~BenchContext() { fs::remove_all(work_); }

namespace {

// A job's runs as they come, reduced to medians by finish().
struct Runs {
  std::vector<double> render, wall, compile, read;
  std::string log;
  void add(const RunResult& run) {
    render.push_back(run.renderSeconds);
    wall.push_back(run.wallSeconds);
    compile.push_back(run.compileSeconds);
    read.push_back(run.readSeconds);
    log = run.log;
  }
  Measured finish(std::string image) const {
    Measured m;
    m.image = std::move(image);
    m.log = log;
    m.renderSeconds = median(render);
    m.wallSeconds = median(wall);
    m.compileSeconds = median(compile);
    m.readSeconds = median(read);
    m.ok = true;
    return m;
  }
};

}  // namespace

Measured BenchContext::render(const std::string& scene, const std::string& name, const std::vector<std::string>& args,
                              int runs) const {
  std::vector<Measured> m = renderRounds({RenderJob{scene, name, args}}, runs);
  return m.front();
}

std::vector<Measured> BenchContext::renderRounds(const std::vector<RenderJob>& jobs, int runs) const {
  std::vector<Runs> runsOf(jobs.size());
  for (int r = 0; r < (runs > 0 ? runs : runs_); ++r)
    for (size_t j = 0; j < jobs.size(); ++j) {
      RunResult run = sandray_.run(jobs[j].scene, imageOf(jobs[j]), jobs[j].args);
      if (!run.ok()) throw std::runtime_error("sandray failed on " + jobs[j].scene + " (" + jobs[j].name + "):\n" + run.log);
      runsOf[j].add(run);
    }
  std::vector<Measured> measured;
  for (size_t j = 0; j < jobs.size(); ++j) measured.push_back(runsOf[j].finish(imageOf(jobs[j])));
  return measured;
}

std::string BenchContext::imageOf(const RenderJob& job) const { return work_ + "/" + job.name + ".exr"; }

std::string BenchContext::scene(const std::string& file) const { return scenes_ + "/" + file; }

std::string BenchContext::variant(const std::string& file, const std::string& from, const std::string& to) const {
  std::ifstream in(scene(file));
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  size_t at = text.find(from);
  if (at == std::string::npos) throw std::runtime_error(file + " has no '" + from + "' to replace");
  text.replace(at, from.size(), to);
  // In the scratch folder: the scenes find what they include through -I, not beside themselves.
  return writeScene(fs::path(file).stem().string() + "_" + std::to_string(std::hash<std::string>()(to)), text);
}

std::string BenchContext::writeScene(const std::string& name, const std::string& text) const {
  std::string path = work_ + "/" + name + ".mi";
  std::ofstream(path) << text;
  return path;
}

void BenchContext::writeCsv(const std::string& name, const std::string& header, const std::vector<std::string>& rows) const {
  std::ofstream out(charts_ + "/" + name + ".csv");
  out << header << "\n";
  for (const std::string& row : rows) out << row << "\n";
}

void BenchContext::summary(const std::string& markdown) {
  summary_ << markdown << "\n";
  summary_.flush();
  std::printf("%s\n", markdown.c_str());
  std::fflush(stdout);
}

std::string format(const char* fmt, ...) {
  va_list args;
  va_start(args, fmt);
  char buf[1024];
  std::vsnprintf(buf, sizeof buf, fmt, args);
  va_end(args);
  return buf;
}

}  // namespace sandray::accuracy
