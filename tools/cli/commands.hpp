// How subcommands plug into the forcebot CLI: each cmd_<name>.cpp defines Register<Name>(app, registry),
// which adds its CLI11 subcommand (options bound to its own options struct) and the function to run.
#pragma once

#include <CLI/CLI.hpp>

#include <functional>
#include <map>
#include <string>

namespace forcebot::cli {

class Registry {
 public:
  void Add(const std::string& name, std::function<int()> run) { runs_[name] = std::move(run); }
  void SetDefault(std::function<int()> run) { default_ = std::move(run); }
  int Run(const std::string& name) const { return runs_.at(name)(); }
  int RunDefault() const { return default_(); }

 private:
  std::map<std::string, std::function<int()>> runs_;
  std::function<int()> default_;
};

void RegisterSize(CLI::App& app, Registry& registry);
void RegisterReplay(CLI::App& app, Registry& registry);
void RegisterFit(CLI::App& app, Registry& registry);
void RegisterRender(CLI::App& app, Registry& registry);
void RegisterCan(CLI::App& app, Registry& registry);
void RegisterVr(CLI::App& app, Registry& registry);
void RegisterFaults(CLI::App& app, Registry& registry);
void RegisterValidate(CLI::App& app, Registry& registry);

inline void RegisterAll(CLI::App& app, Registry& registry) {
  RegisterSize(app, registry);
  RegisterReplay(app, registry);
  RegisterFit(app, registry);
  RegisterRender(app, registry);
  RegisterCan(app, registry);
  RegisterVr(app, registry);
  RegisterFaults(app, registry);
  RegisterValidate(app, registry);
}

}  // namespace forcebot::cli
