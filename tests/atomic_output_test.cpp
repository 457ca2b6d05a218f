// io::AtomicOutput: outputs appear complete or not at all, special files are
// written through and never replaced, leftovers of killed runs are removed by
// the next run, SIGTERM removes the live temporary, and an output that is an
// input is refused.
#include "io/atomic_output.h"

#include "support/fresh_dir.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace fs = std::filesystem;
using pullbounds::io::AtomicOutput;

namespace {
fs::path fresh_dir(const std::string& name) { return pullbounds::test::fresh_dir("atomic_" + name); }
size_t temporaries_in(const fs::path& d) {
  size_t n = 0;
  for (const auto& e : fs::directory_iterator(d)) n += e.path().filename().string().find(".pullbounds-tmp.") != std::string::npos;
  return n;
}
std::string read(const fs::path& p) {
  std::ifstream f(p);
  return std::string(std::istreambuf_iterator<char>(f), {});
}
}  // namespace

TEST(AtomicOutput, ReplacesARegularFileOnlyOnCommit) {
  const fs::path d = fresh_dir("commit");
  const fs::path target = d / "out.csv";
  std::ofstream(target) << "old";
  {
    AtomicOutput out(target.string(), AtomicOutput::Kind::Stream);
    std::ofstream(out.temporary_path()) << "new";
    EXPECT_EQ(read(target), "old");  // not yet
    EXPECT_EQ(temporaries_in(d), 1u);
    out.commit();
  }
  EXPECT_EQ(read(target), "new");
  {
    AtomicOutput abandoned(target.string(), AtomicOutput::Kind::Stream);
    std::ofstream(abandoned.temporary_path()) << "half";
  }  // no commit: the target keeps its content, the temporary is gone
  EXPECT_EQ(read(target), "new");
  EXPECT_EQ(temporaries_in(d), 0u);
}

TEST(AtomicOutput, WritesThroughSpecialFilesAndNeverReplacesThem) {
  AtomicOutput null_out("/dev/null", AtomicOutput::Kind::Stream);
  EXPECT_TRUE(null_out.writes_through());
  EXPECT_EQ(null_out.temporary_path(), "/dev/null");
  null_out.commit();
  struct stat st {};
  ASSERT_EQ(::stat("/dev/null", &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode)) << "/dev/null was replaced";
  // HDF5 needs a regular file: refused, not replaced.
  EXPECT_THROW(AtomicOutput("/dev/null", AtomicOutput::Kind::Seekable), std::invalid_argument);
  const fs::path d = fresh_dir("special");
  EXPECT_THROW(AtomicOutput(d.string(), AtomicOutput::Kind::Stream), std::invalid_argument);  // a directory
}

TEST(AtomicOutput, FollowsASymbolicLinkAndKeepsIt) {
  const fs::path d = fresh_dir("link");
  std::ofstream(d / "real.csv") << "old";
  fs::create_symlink(d / "real.csv", d / "link.csv");
  AtomicOutput out((d / "link.csv").string(), AtomicOutput::Kind::Stream);
  std::ofstream(out.temporary_path()) << "new";
  out.commit();
  EXPECT_TRUE(fs::is_symlink(d / "link.csv"));
  EXPECT_EQ(read(d / "real.csv"), "new");
}

TEST(AtomicOutput, RemovesLeftoversOfDeadRunsAndKeepsLiveOnes) {
  const fs::path d = fresh_dir("stale");
  // PID 1 is alive; a PID above the kernel's maximum (2^22) never is.
  const fs::path live = d / ".out.h5.pullbounds-tmp.1", dead = d / ".out.h5.pullbounds-tmp.99999999";
  const fs::path other = d / ".other.h5.pullbounds-tmp.99999999";
  for (const auto& p : {live, dead, other}) std::ofstream(p) << "x";
  AtomicOutput out((d / "out.h5").string());
  EXPECT_TRUE(fs::exists(live));
  EXPECT_FALSE(fs::exists(dead));
  EXPECT_TRUE(fs::exists(other)) << "another target's leftovers are not ours to judge here";
}

TEST(AtomicOutput, SigtermRemovesTheLiveTemporary) {
  const fs::path d = fresh_dir("signal");
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    AtomicOutput out((d / "out.h5").string());
    std::ofstream(out.temporary_path()) << "partial";
    ::raise(SIGTERM);
    ::_exit(0);  // not reached
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGTERM) << "the signal still ends the process";
  EXPECT_EQ(temporaries_in(d), 0u);
  EXPECT_FALSE(fs::exists(d / "out.h5"));
}

TEST(AtomicOutput, RefusesAnOutputThatIsAnInput) {
  const fs::path d = fresh_dir("same");
  std::ofstream(d / "in.h5") << "x";
  fs::create_hard_link(d / "in.h5", d / "hard.h5");
  fs::create_symlink(d / "in.h5", d / "soft.h5");
  const std::string in = (d / "in.h5").string();
  EXPECT_THROW(pullbounds::io::refuse_output_equal_to_input(in, {in}), std::invalid_argument);
  EXPECT_THROW(pullbounds::io::refuse_output_equal_to_input((d / "hard.h5").string(), {in}), std::invalid_argument);
  EXPECT_THROW(pullbounds::io::refuse_output_equal_to_input((d / "soft.h5").string(), {in}), std::invalid_argument);
  EXPECT_NO_THROW(pullbounds::io::refuse_output_equal_to_input((d / "new.h5").string(), {in}));
}

TEST(AtomicOutput, TemporariesAreExclusiveUnpredictableAndNeverFollowed) {
  const fs::path d = fresh_dir("exclusive");
  const std::string target = (d / "out.csv").string();
  AtomicOutput a(target, AtomicOutput::Kind::Stream), b(target, AtomicOutput::Kind::Stream);
  // Created at once, as regular files, under different names.
  EXPECT_NE(a.temporary_path(), b.temporary_path());
  struct stat st {};
  ASSERT_EQ(::lstat(a.temporary_path().c_str(), &st), 0);
  EXPECT_TRUE(S_ISREG(st.st_mode));
  // Replaced by a link to a victim: the writer refuses the link, and commit
  // refuses a temporary that is not the file it created.
  const fs::path victim = d / "victim";
  std::ofstream(victim) << "precious";
  fs::remove(a.temporary_path());
  fs::create_symlink(victim, a.temporary_path());
  EXPECT_THROW(pullbounds::io::write_text(a.temporary_path(), "evil", /*follow_links=*/false), std::runtime_error);
  EXPECT_THROW(a.commit(), std::runtime_error);
  EXPECT_EQ(read(victim), "precious");
  EXPECT_FALSE(fs::exists(target));
  // Replaced by another regular file (renamed over it, so a different inode
  // for certain): refused too.
  std::ofstream(d / "planted") << "planted";
  fs::rename(d / "planted", b.temporary_path());
  EXPECT_THROW(b.commit(), std::runtime_error);
  EXPECT_FALSE(fs::exists(target));
}

TEST(AtomicOutput, LongTargetNamesWork) {
  const fs::path d = fresh_dir("long");
  const std::string name(250, 'n');  // within NAME_MAX (255); the temporary's name is cut to fit
  pullbounds::io::write_text_atomically((d / name).string(), "ok\n");
  EXPECT_EQ(read(d / name), "ok\n");
  EXPECT_EQ(temporaries_in(d), 0u);
}

TEST(AtomicOutput, AFullDeviceIsAnErrorAndTheOldOutputStays) {
  const fs::path d = fresh_dir("full");
  // Written through: /dev/full fails at the write, with ENOSPC named.
  try {
    pullbounds::io::write_text_atomically("/dev/full", "x");
    FAIL() << "a write to /dev/full succeeded";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("No space left"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(fs::is_character_file("/dev/full"));
}

TEST(AtomicOutput, ADanglingLinkIsRefused) {
  // The README's rule: a link to an existing file is followed; a dangling one
  // is refused (it would let whoever planted it choose where the file goes),
  // and nothing is created.
  const fs::path d = fresh_dir("dangling");
  fs::create_symlink(d / "sub" / "real.csv", d / "link.csv");
  EXPECT_THROW(pullbounds::io::write_text_atomically((d / "link.csv").string(), "x\n"), std::invalid_argument);
  EXPECT_TRUE(fs::is_symlink(d / "link.csv"));
  EXPECT_FALSE(fs::exists(d / "sub"));
  EXPECT_EQ(temporaries_in(d), 0u);
}
