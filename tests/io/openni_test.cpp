// OpenNI2 plumbing through the DummyDevice driver that Debian's libopenni2-0 ships. Its own test
// program, and each test that opens the Dummy device runs that part in a child process: the
// driver's teardown is known to crash at times (a driver thread faults after Device::close, seen
// here as SIGSEGV in libDummyDevice.so in 3 of 5 runs on a loaded machine). A crash while the test
// body runs is that test's failure, with the signal; one after the body has returned (every
// check done, our source closed) is the third-party driver's exit-time teardown and is only
// reported, so it neither kills whatever runs next nor fails the suite at random.
#include "io/openni_source.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <functional>
#include <sys/wait.h>
#include <unistd.h>

namespace semap::io {
namespace {

constexpr char kBodyDone = '\x01';

// Runs body() in a child process. The body returns "" on success or a description of what went
// wrong; "skip: ..." asks for a skip. Returns the child's report, or a failure naming the signal.
std::string isolated(const std::function<std::string()>& body) {
  int fds[2];
  if (pipe(fds) != 0) return "pipe failed";
  std::fflush(nullptr);
  const pid_t pid = fork();
  if (pid < 0) return "fork failed";
  if (pid == 0) {
    close(fds[0]);
    std::string report;
    try {
      report = body();
    } catch (const std::exception& e) {
      report = std::string("exception: ") + e.what();
    }
    report += kBodyDone;  // from here on only exit-time teardown runs
    (void)!write(fds[1], report.data(), report.size());
    close(fds[1]);
    std::exit(0);  // a normal exit: OpenNI's own exit-time teardown runs too
  }
  close(fds[1]);
  std::string report;
  char buf[512];
  for (ssize_t n; (n = read(fds[0], buf, sizeof buf)) > 0;) report.append(buf, std::size_t(n));
  close(fds[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  const bool body_done = !report.empty() && report.back() == kBodyDone;
  if (body_done) report.pop_back();
  if (WIFSIGNALED(status) && body_done) {
    std::fprintf(stderr, "[openni test] the driver crashed at exit (signal %d) after the test body had finished\n",
                 WTERMSIG(status));
  } else if (WIFSIGNALED(status))
    report += (report.empty() ? "" : "; ") + std::string("child killed by signal ") + std::to_string(WTERMSIG(status)) +
              " (OpenNI2 driver teardown)";
  else if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    report += "; child exited with status " + std::to_string(WEXITSTATUS(status));
  return report;
}

#define SEMAP_REPORT_ISOLATED(report)                          \
  do {                                                         \
    const std::string r = (report);                            \
    if (r.rfind("skip: ", 0) == 0) GTEST_SKIP() << r.substr(6); \
    EXPECT_EQ(r, "");                                          \
  } while (0)

std::string check(bool ok, const std::string& what) { return ok ? "" : what + "; "; }

TEST(OpenNi, DummyDeviceDeliversFramesInTheCommonForm) {
  if (!have_openni()) GTEST_SKIP() << "built without OpenNI2";
  SEMAP_REPORT_ISOLATED(isolated([] {
    SourceOptions o;
    o.max_frames = 3;
    std::unique_ptr<FrameSource> src;
    try {
      src = open_source("openni:Dummy", o);
    } catch (const IoError& e) {
      return std::string("skip: the DummyDevice driver is not installed here: ") + e.what();
    }
    std::string bad;
    bad += check(src->description().find("OpenNI2") != std::string::npos, "description " + src->description());
    bad += check(src->intrinsics().width == 320 && src->intrinsics().height == 240, "processing size not 320x240");
    bad += check(src->intrinsics().fx > 0.0f, "no focal length");
    std::size_t n = 0;
    while (auto f = src->next()) {
      bad += check(f->rgb.type() == CV_8UC3 && f->depth.type() == CV_32FC1, "frame types");
      bad += check(f->rgb.size() == cv::Size(320, 240) && f->depth.size() == cv::Size(320, 240), "frame sizes");
      bad += check(f->index == n, "frame index");
      ++n;
    }
    bad += check(n == 3, "expected 3 frames, got " + std::to_string(n));
    src.reset();  // the teardown happens here, inside the child
    return bad;
  }));
}

TEST(OpenNi, NoSuchDeviceIsAClearError) {
  if (!have_openni()) GTEST_SKIP() << "built without OpenNI2";
  try {
    open_source("openni:no-such-device-uri", {});
    ADD_FAILURE() << "expected an IoError";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("no-such-device-uri"), std::string::npos) << e.what();
  }
  EXPECT_THROW(open_source("/nonexistent/recording.oni", {}), IoError);
}

}  // namespace
}  // namespace semap::io
