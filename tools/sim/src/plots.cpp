#include "isa/sim/plots.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <optional>
#include <vector>

extern char** environ;

namespace isa::sim {
namespace {

namespace fs = std::filesystem;

// Runs argv (PATH searched), its output to ours unless `quiet`; the exit status, or nullopt
// if it could not be started.
std::optional<int> run(const std::vector<std::string>& args, bool quiet) {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (quiet) {
    posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  }
  pid_t pid = 0;
  const int spawned = posix_spawnp(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) return std::nullopt;
  int status = 0;
  if (waitpid(pid, &status, 0) < 0) return std::nullopt;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

std::string find_script(const std::string& given) {
  if (!given.empty()) return fs::exists(given) ? given : "";
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  const std::vector<fs::path> candidates{
      fs::path(ISA_SIM_SOURCE_DIR) / "plot_study.py",
      ec ? fs::path() : exe.parent_path().parent_path() / "share/isa-service/plot_study.py",
      fs::path(ISA_SIM_INSTALL_DATADIR) / "plot_study.py"};
  for (const fs::path& candidate : candidates) {
    if (!candidate.empty() && fs::exists(candidate)) return candidate.string();
  }
  return "";
}

}  // namespace

PlotOutcome plot_study(const std::string& study_dir, const std::string& script_path) {
  const std::string script = find_script(script_path);
  if (script.empty()) {
    return {false, "plot_study.py not found" +
                       (script_path.empty() ? std::string(" (source tree or install)")
                                            : " at " + script_path) +
                       "; no PNGs"};
  }
  std::vector<std::string> pythons;
  if (const char* env = std::getenv("ISA_SIM_PYTHON")) pythons.emplace_back(env);
  pythons.emplace_back("python3");
  pythons.emplace_back("/usr/bin/python3");
  std::string found_without_matplotlib;
  for (const std::string& python : pythons) {
    const std::optional<int> probe = run({python, "-c", "import matplotlib"}, true);
    if (!probe) continue;  // not there
    if (*probe != 0) {
      if (found_without_matplotlib.empty()) found_without_matplotlib = python;
      continue;
    }
    const std::optional<int> status = run({python, script, study_dir}, false);
    if (status && *status == 0) return {true, python + " " + script + " " + study_dir};
    return {false, python + " " + script + " " + study_dir + " failed (exit status " +
                       (status ? std::to_string(*status) : std::string("?")) + "); no PNGs"};
  }
  if (!found_without_matplotlib.empty()) {
    return {false, found_without_matplotlib +
                       " has no matplotlib (Debian: apt-get install python3-matplotlib, or set "
                       "ISA_SIM_PYTHON to a Python that has it); no PNGs"};
  }
  return {false,
          "no Python found (python3 on PATH, /usr/bin/python3 or $ISA_SIM_PYTHON; Debian: "
          "apt-get install python3 python3-matplotlib); no PNGs"};
}

}  // namespace isa::sim
