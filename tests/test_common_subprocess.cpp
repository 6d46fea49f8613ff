// Tests of common/subprocess.hpp with real child processes of /bin/sh: exit statuses and
// signals, output into a file, a pipe read, a missing program, and a child that is left running.

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include "common/subprocess.hpp"

namespace {

namespace fs = std::filesystem;
using gannet::Redirect;
using gannet::SpawnOptions;

std::string slurp(const fs::path& p) {
  std::ostringstream text;
  text << std::ifstream(p, std::ios::binary).rdbuf();
  return text.str();
}

class Subprocess : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           fmt::format("gannet_test_subprocess_{}", std::random_device{}());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(Subprocess, ExitStatusIsTheChildsOwn) {
  const gannet::ExitStatus s = gannet::spawn({"/bin/sh", "-c", "exit 3"}).wait();
  EXPECT_EQ(s.exit_code, 3);
  EXPECT_EQ(s.signal, 0);
  EXPECT_FALSE(s.ok());
  EXPECT_EQ(s.describe(), "exit 3");
  // Looked up on PATH when the name has no '/'.
  EXPECT_TRUE(gannet::spawn({"sh", "-c", "exit 0"}).wait().ok());
}

TEST_F(Subprocess, ASignalIsReported) {
  const gannet::ExitStatus s = gannet::spawn({"/bin/sh", "-c", "kill -SEGV $$"}).wait();
  EXPECT_EQ(s.exit_code, -1);
  EXPECT_EQ(s.signal, SIGSEGV);
  EXPECT_EQ(s.describe(), fmt::format("killed by signal {} ({})", SIGSEGV, ::strsignal(SIGSEGV)));
}

TEST_F(Subprocess, OutputAndErrorIntoAFileReplacedOrAppended) {
  const fs::path log = dir_ / "out.log";
  std::ofstream(log) << "old text\n";
  SpawnOptions io;
  io.in = Redirect::null();
  io.out = Redirect::file(log);
  io.err = Redirect::to_stdout();
  ASSERT_TRUE(
      gannet::spawn({"/bin/sh", "-c", "echo to-out; echo to-err >&2; read x || echo eof"}, io)
          .wait()
          .ok());
  EXPECT_EQ(slurp(log), "to-out\nto-err\neof\n");  // replaced; stdin at end of file at once
  io.out = Redirect::file(log, true);
  io.err = Redirect::null();
  ASSERT_TRUE(gannet::spawn({"/bin/sh", "-c", "echo more; echo hidden >&2"}, io).wait().ok());
  EXPECT_EQ(slurp(log), "to-out\nto-err\neof\nmore\n");
}

TEST_F(Subprocess, StdinFromAFile) {
  std::ofstream(dir_ / "in.txt") << "42\n";
  SpawnOptions io;
  io.in = Redirect::file(dir_ / "in.txt");
  io.out = Redirect::file(dir_ / "out.txt");
  ASSERT_TRUE(gannet::spawn({"/bin/sh", "-c", "read x; echo $((x + 1))"}, io).wait().ok());
  EXPECT_EQ(slurp(dir_ / "out.txt"), "43\n");
}

TEST_F(Subprocess, MissingProgramIsAClearError) {
  const std::string missing = (dir_ / "no_such_program").string();
  try {
    gannet::spawn({missing, "--help"});
    FAIL() << "spawn of a missing program did not throw";
  } catch (const gannet::SubprocessError& e) {
    EXPECT_EQ(e.error_number(), ENOENT);
    EXPECT_EQ(std::string(e.what()), fmt::format("{}: {}", missing, std::strerror(ENOENT)));
  }
  // The same on PATH, and for an output file whose folder does not exist.
  EXPECT_THROW(gannet::spawn({"gannet_no_such_program_on_path"}), gannet::SubprocessError);
  SpawnOptions io;
  io.out = Redirect::file(dir_ / "no_such_folder" / "out.log");
  EXPECT_THROW(gannet::spawn({"/bin/sh", "-c", "exit 0"}, io), gannet::SubprocessError);
}

TEST_F(Subprocess, PipeReadsTheChildsOutput) {
  SpawnOptions io;
  io.out = Redirect::pipe();
  gannet::Child child = gannet::spawn({"/bin/sh", "-c", "echo first; echo second"}, io);
  ASSERT_GE(child.pipe_fd(1), 0);
  EXPECT_EQ(child.pipe_fd(0), -1);
  // Up to a newline: nothing after it is taken from the pipe.
  const gannet::PipeRead line = gannet::read_pipe(child.pipe_fd(1), "sh", std::nullopt, '\n');
  EXPECT_EQ(line.text, "first\n");
  EXPECT_FALSE(line.end_of_file);
  const gannet::PipeRead rest = gannet::read_pipe(child.pipe_fd(1), "sh");
  EXPECT_EQ(rest.text, "second\n");
  EXPECT_TRUE(rest.end_of_file);
  EXPECT_TRUE(child.wait().ok());
}

TEST_F(Subprocess, PipeToStdinAndATimedOutRead) {
  SpawnOptions io;
  io.in = Redirect::pipe();
  io.out = Redirect::pipe();
  gannet::Child child = gannet::spawn({"/bin/sh", "-c", "read x; echo got $x"}, io);
  // Nothing written yet: the child waits, and the read gives up after its timeout.
  const gannet::PipeRead early =
      gannet::read_pipe(child.pipe_fd(1), "sh", std::chrono::milliseconds(100));
  EXPECT_TRUE(early.timed_out);
  EXPECT_EQ(early.text, "");
  EXPECT_TRUE(child.running());
  ASSERT_EQ(::write(child.pipe_fd(0), "7\n", 2), 2);
  child.close_pipe(0);
  EXPECT_EQ(gannet::read_pipe(child.pipe_fd(1), "sh").text, "got 7\n");
  EXPECT_TRUE(child.wait().ok());
}

TEST_F(Subprocess, KillPollAndAChildLeftRunning) {
  gannet::Child child = gannet::spawn({"/bin/sh", "-c", "sleep 30"});
  EXPECT_FALSE(child.poll().has_value());
  child.kill(SIGTERM);
  const gannet::ExitStatus s = child.wait();
  EXPECT_EQ(s.signal, SIGTERM);
  EXPECT_FALSE(child.running());
  EXPECT_EQ(child.poll()->signal, SIGTERM);  // the status is kept
  child.kill(SIGTERM);                       // reaped: a no-op, not an error

  // A handle destroyed while its child runs kills and reaps it: the pid is gone at once.
  pid_t pid = -1;
  {
    gannet::Child left = gannet::spawn({"/bin/sh", "-c", "sleep 30"});
    pid = left.pid();
    gannet::Child moved = std::move(left);  // the handle moves; the child stays one
    EXPECT_EQ(moved.pid(), pid);
    EXPECT_FALSE(left.running());
  }
  EXPECT_EQ(::kill(pid, 0), -1);
  EXPECT_EQ(errno, ESRCH);
}

TEST(FindOnPath, FindsShAndNotAMissingProgram) {
  EXPECT_FALSE(gannet::find_on_path("sh").empty());
  EXPECT_TRUE(gannet::find_on_path("gannet_no_such_program_on_path").empty());
}

}  // namespace
