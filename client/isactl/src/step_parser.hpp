// isactl's commands on a CLI11 app: the same subcommands serve a single command
// (`isactl --actuator 1 status`) and each step of `isactl run "move --to-mm 50" ...`, which
// is parsed on an app of its own so no option of one step leaks into the next.
#pragma once

#include <CLI/CLI.hpp>
#include <memory>
#include <string>

#include "step.hpp"

namespace isactl {

// Adds every command to `app`; after app.parse(), step_of() converts the one given.
class StepCommands {
 public:
  explicit StepCommands(CLI::App& app);
  StepCommands(const StepCommands&) = delete;
  StepCommands& operator=(const StepCommands&) = delete;
  ~StepCommands();

  // The command parsed (nullopt when none of them was given). Throws UsageError.
  std::optional<Step> step_of() const;
  // Whether `name` is one of the commands; all of them, for messages.
  bool knows(const std::string& name) const;
  std::string names() const;

 private:
  struct Flags;
  std::unique_ptr<Flags> flags_;
};

// One step of a run: "move --to-mm 50". Throws UsageError naming the step.
Step parse_step(const std::string& text);

}  // namespace isactl
