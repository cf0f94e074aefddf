#include "tests/support/spawn_process.h"

#include <spawn.h>
#include <unistd.h>

#include <cstring>
#include <stdexcept>

namespace zsm::testing {

pid_t spawn_process(const std::vector<std::string>& args, const std::vector<std::string>& extra_env) {
  if (args.empty()) throw std::runtime_error("spawn_process: no program");
  std::vector<std::string> strings(args);
  const std::size_t env_start = strings.size();
  for (char** e = environ; *e != nullptr; ++e) strings.emplace_back(*e);
  strings.insert(strings.end(), extra_env.begin(), extra_env.end());
  std::vector<char*> argv, envp;
  for (std::size_t i = 0; i < strings.size(); ++i) (i < env_start ? argv : envp).push_back(strings[i].data());
  argv.push_back(nullptr);
  envp.push_back(nullptr);
  pid_t pid = 0;
  if (const int rc = posix_spawn(&pid, args[0].c_str(), nullptr, nullptr, argv.data(), envp.data()); rc != 0)
    throw std::runtime_error("cannot start " + args[0] + ": " + std::strerror(rc));
  return pid;
}

}  // namespace zsm::testing
