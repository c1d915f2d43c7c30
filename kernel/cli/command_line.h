// Parses mental ray `ray`-style options: single-dash long names, abbreviable to
// any unambiguous prefix (-verb 5), through Boost.Program_options.
#pragma once

#include <string>
#include <vector>

namespace sandray {

struct CommandLine {
  int verbosity = -1;
  std::vector<std::string> includePaths;
  std::vector<std::string> libraryPaths;
  std::vector<std::string> texturePaths;  // -texture_path a:b (may be given again)
  std::string echoFile;
  bool allowSystem = false;
  int threads = 0;  // -threads: render threads, 0 = every core
  std::vector<int> resolution, samples, traceDepth;  // -resolution x y, -samples min max, -trace_depth r r s
  std::vector<int> window;                           // -window xl yl xh yh
  std::vector<float> contrast;                       // -contrast r g b [a]
  float jitter = -1;                                 // -jitter j, 0..1; -1: the options'
  float contrastGrowth = 0;                          // -contrast_growth g, at least 1; 0: the options'
  std::vector<std::string> filter;                   // -filter type [width [height]]
  std::string outputPath, outputType;              // -o / -file_name, -file_type
  std::string sandbox = "untrusted";  // -sandbox off|untrusted|all
  std::vector<std::string> trusted;   // -trust PATH: a shader library that runs in the renderer process
  double sandboxTimeout = 0;          // -sandbox_timeout S: a sandboxed job's deadline; 0: from the scene size
  int sandboxMemory = 4096;           // -sandbox_memory MB: address space a worker may add
  int taskSize = -1;                  // -task_size N: pixels a side of a task; 0: sandray's choice, -1: the options'
  bool help = false;
  bool version = false;
  std::vector<std::string> files;
  std::string helpText;
};

// False with `problem` set for unknown, ambiguous or malformed options.
bool parseCommandLine(int argc, const char* const* argv, CommandLine& out, std::string& problem);

}  // namespace sandray
