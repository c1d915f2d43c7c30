// Runs the sandray command line on a scene, as a user would, and reads what it reports: the
// exit status, the log, the wall time and the phases of `-verbose 4`'s statistics line.
// Shared by scripts/bench accuracy and the stability tests.
#pragma once

#include <string>
#include <vector>

namespace sandray::accuracy {

struct RunResult {
  int exitCode = -1;          // -1: did not exit normally
  std::string log;            // stderr
  double wallSeconds = 0;     // process start to exit
  double readSeconds = 0;     // the statistics line's phases (0 when absent)
  double compileSeconds = 0;  // scene compilation incl. BVH builds
  double renderSeconds = 0;   // the pixel loop
  bool ok() const { return exitCode == 0; }
};

class SandrayCommand {
 public:
  // `sandray`: the executable; the folders go to -L and -I, the libraries to -trust.
  SandrayCommand(std::string sandray, std::vector<std::string> libraryDirs, std::vector<std::string> includeDirs,
                 std::vector<std::string> trustedLibraries = {});
  // Renders `scene` with `-verbose 4 -o image` and the extra arguments. Never throws.
  RunResult run(const std::string& scene, const std::string& image, const std::vector<std::string>& args) const;

 private:
  std::string sandray_;
  std::vector<std::string> fixedArgs_;
};

// The median of the values (0 for none).
double median(std::vector<double> values);

}  // namespace sandray::accuracy
