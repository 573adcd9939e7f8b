// Runs the `semap` program as a user would, for the CLI tests: arguments in, exit status,
// stdout and stderr out (through files, so that a long run can be watched and signalled).
#pragma once

#include <sys/types.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

namespace semap::test {

// The semap program built with the tests.
std::filesystem::path semap_program();

class CliProcess {
public:
  // Starts `semap args...`; stdout and stderr go to files in `dir`.
  CliProcess(const std::vector<std::string>& args, const std::filesystem::path& dir);
  ~CliProcess();  // kills a process still running
  CliProcess(const CliProcess&) = delete;
  CliProcess& operator=(const CliProcess&) = delete;

  void signal(int sig);
  // Exit status, or 128 + the signal that ended it.
  int wait();
  // Polls stderr until it contains `needle` or the process ends or the time passes.
  bool wait_for_stderr(const std::string& needle, std::chrono::seconds timeout);
  std::string out() const;
  std::string err() const;

private:
  pid_t pid_ = -1;
  std::filesystem::path out_, err_;
  int status_ = -1;
};

struct CliResult {
  int status = -1;
  std::string out, err;
};
CliResult run_semap(const std::vector<std::string>& args, const std::filesystem::path& dir);

std::string read_file(const std::filesystem::path& file);

}  // namespace semap::test
