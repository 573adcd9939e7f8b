#include "cli_process.hpp"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <fcntl.h>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

extern char** environ;

namespace semap::test {

std::filesystem::path semap_program() { return SEMAP_CLI_PATH; }

std::string read_file(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

CliProcess::CliProcess(const std::vector<std::string>& args, const std::filesystem::path& dir) {
  static int serial = 0;
  const std::string stem = "semap_" + std::to_string(++serial);
  out_ = dir / (stem + ".out");
  err_ = dir / (stem + ".err");
  std::vector<std::string> all{semap_program().string()};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, out_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, err_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  const int rc = posix_spawn(&pid_, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) throw std::runtime_error("cannot start " + all[0]);
}

CliProcess::~CliProcess() {
  if (status_ < 0 && pid_ > 0) {
    kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
  }
}

void CliProcess::signal(int sig) {
  if (status_ < 0) kill(pid_, sig);
}

int CliProcess::wait() {
  if (status_ >= 0) return status_;
  int raw = 0;
  while (waitpid(pid_, &raw, 0) < 0 && errno == EINTR) {
  }
  status_ = WIFEXITED(raw) ? WEXITSTATUS(raw) : 128 + WTERMSIG(raw);
  return status_;
}

bool CliProcess::wait_for_stderr(const std::string& needle, std::chrono::seconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < until) {
    if (err().find(needle) != std::string::npos) return true;
    int raw = 0;
    if (waitpid(pid_, &raw, WNOHANG) == pid_) {  // ended early
      status_ = WIFEXITED(raw) ? WEXITSTATUS(raw) : 128 + WTERMSIG(raw);
      return err().find(needle) != std::string::npos;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return false;
}

std::string CliProcess::out() const { return read_file(out_); }
std::string CliProcess::err() const { return read_file(err_); }

CliResult run_semap(const std::vector<std::string>& args, const std::filesystem::path& dir) {
  CliProcess p(args, dir);
  CliResult r;
  r.status = p.wait();
  r.out = p.out();
  r.err = p.err();
  return r;
}

}  // namespace semap::test
