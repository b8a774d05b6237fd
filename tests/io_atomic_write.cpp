// io/atomic_write.hpp: an output is all there or not there. A writer that throws halfway leaves the
// target as it was (absent, or its old bytes) and no temporary in the folder; several targets are
// written as one; the temporary sits beside its target with the target's extension. Every check is
// exact (file contents compared byte for byte, folder listings compared as sets): nothing here is
// approximate.
#include <bsolid/errors.hpp>
#include <bsolid/io/atomic_write.hpp>

#include <gtest/gtest.h>

#include "test_folder.hpp"

#include <csignal>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <new>
#include <set>
#include <stdexcept>
#include <string>

namespace fs = std::filesystem;
using namespace bsolid;

namespace {

using test::get;
using test::put;

fs::path folder() {
  return test::fresh_folder("io_atomic_write");
}

std::set<std::string> listing(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.insert(e.path().filename().string());
  return names;
}

}  // namespace

TEST(AtomicWrite, WritesThroughATemporaryBesideTheTarget) {
  const fs::path dir = folder(), target = dir / "solid.vtu";
  fs::path seen;
  io::write_atomically(target, [&](const fs::path& tmp) {
    seen = tmp;
    EXPECT_FALSE(fs::exists(target)) << "the target appears only at the rename";
    put(tmp, "new contents");
  });
  // Same folder (so the rename is atomic) and same extension (writers that look at it behave).
  EXPECT_EQ(seen.parent_path(), dir);
  EXPECT_EQ(seen.extension(), ".vtu");
  EXPECT_NE(seen, target);
  EXPECT_EQ(get(target), "new contents");
  EXPECT_EQ(listing(dir), std::set<std::string>{"solid.vtu"});
}

TEST(AtomicWrite, AWriterThatThrowsLeavesTheOldFileAndNoTemporary) {
  const fs::path dir = folder(), target = dir / "solid.json";
  put(target, "previous contents\n");
  fs::path tmp_seen;
  EXPECT_THROW(io::write_atomically(target,
                                    [&](const fs::path& tmp) {
                                      tmp_seen = tmp;
                                      put(tmp, "half a fi");  // a partial output...
                                      throw DataError("x", "", "the writer failed");  // ...then
                                    }),
               DataError);  // the writer's own exception, unchanged
  EXPECT_EQ(get(target), "previous contents\n");
  EXPECT_FALSE(fs::exists(tmp_seen));
  EXPECT_EQ(listing(dir), std::set<std::string>{"solid.json"});
}

TEST(AtomicWrite, AWriterThatThrowsCreatesNothing) {
  const fs::path dir = folder(), target = dir / "new.obj";
  EXPECT_THROW(io::write_atomically(target,
                                    [&](const fs::path& tmp) {
                                      put(tmp, "v 0 0 0\n");
                                      throw std::runtime_error("disk full");
                                    }),
               std::runtime_error);
  EXPECT_TRUE(listing(dir).empty());
}

TEST(AtomicWrite, SeveralTargetsAreAllWrittenOrNone) {
  const fs::path dir = folder();
  const std::vector<fs::path> targets = {dir / "a.json", dir / "b.vtu", dir / "c.obj"};
  put(targets[0], "old a");
  // The third writer fails after the first two wrote theirs: nothing is renamed.
  try {
    io::write_all_atomically(targets, [&](std::size_t i, const fs::path& tmp) {
      put(tmp, "new " + std::to_string(i));
      if (i == 2) throw Error(tmp.string() + ": cannot write: disk full");
    });
    ADD_FAILURE() << "the failing writer was not reported";
  } catch (const Error& e) {
    // The message names the target, not the temporary the writer was given.
    EXPECT_NE(std::string(e.what()).find(targets[2].string() + ": cannot write"), std::string::npos)
        << e.what();
    EXPECT_EQ(std::string(e.what()).find(".tmp"), std::string::npos) << e.what();
  }
  EXPECT_EQ(get(targets[0]), "old a");
  EXPECT_EQ(listing(dir), std::set<std::string>{"a.json"});
  // And when every writer succeeds, every target is there.
  io::write_all_atomically(
      targets, [&](std::size_t i, const fs::path& tmp) { put(tmp, "new " + std::to_string(i)); });
  for (std::size_t i = 0; i < targets.size(); ++i)
    EXPECT_EQ(get(targets[i]), "new " + std::to_string(i));
  EXPECT_EQ(listing(dir), (std::set<std::string>{"a.json", "b.vtu", "c.obj"}));
}

TEST(AtomicWrite, SeveralTargetsKeepTheKindOfTheFailure) {
  const fs::path dir = folder();
  const std::vector<fs::path> targets = {dir / "a.json", dir / "b.vts"};
  // An option that does not apply stays an OptionError (the tools exit 2 on it, not 1) ...
  EXPECT_THROW(io::write_all_atomically(targets,
                                        [&](std::size_t i, const fs::path& tmp) {
                                          put(tmp, "x");
                                          if (i == 1) throw OptionError("", "", "3 regions");
                                        }),
               OptionError);
  // ... and running out of memory stays std::bad_alloc (the tools say "out of memory").
  EXPECT_THROW(io::write_all_atomically(targets,
                                        [&](std::size_t i, const fs::path& tmp) {
                                          put(tmp, "x");
                                          if (i == 1) throw std::bad_alloc();
                                        }),
               std::bad_alloc);
  EXPECT_TRUE(listing(dir).empty());
}

TEST(AtomicWrite, CheckWritableNamesWhatIsWrong) {
  const fs::path dir = folder();
  io::check_writable(dir / "fine.json");  // nothing thrown
  try {
    io::check_writable(dir / "missing" / "x.json");
    ADD_FAILURE() << "a missing folder was taken";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("does not exist"), std::string::npos) << e.what();
  }
  fs::create_directory(dir / "sub.json");
  try {
    io::check_writable(dir / "sub.json");
    ADD_FAILURE() << "a folder was taken as a target";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("it is a folder"), std::string::npos) << e.what();
  }
}

TEST(AtomicWrite, TemporariesAreUniquePerCall) {
  const fs::path dir = folder(), target = dir / "m.bezier.vtu";
  std::set<fs::path> seen;
  for (int i = 0; i < 50; ++i) {
    const fs::path t = io::temporary_beside(target);
    EXPECT_EQ(t.parent_path(), dir);
    EXPECT_EQ(t.extension(), ".vtu");
    seen.insert(t);
  }
  EXPECT_EQ(seen.size(), 50u);  // 50 draws from 1e8 names: a collision has odds ~1e-5
}

// A temporary is live (the signal handlers would remove it) exactly while it is being written.
TEST(AtomicWrite, TemporariesAreLiveOnlyWhileWritten) {
  const fs::path dir = folder();
  ASSERT_EQ(io::live_temporaries(), 0u);
  std::size_t during = 0;
  io::write_all_atomically({dir / "a.txt", dir / "b.txt"}, [&](std::size_t, const fs::path& tmp) {
    put(tmp, "x");
    during = io::live_temporaries();
  });
  EXPECT_EQ(during, 2u);  // seen while writing the second: both staged
  EXPECT_EQ(io::live_temporaries(), 0u);
  EXPECT_THROW(io::write_atomically(dir / "c.txt",
                                    [&](const fs::path&) {
                                      during = io::live_temporaries();
                                      throw std::runtime_error("fails");
                                    }),
               std::runtime_error);
  EXPECT_EQ(during, 1u);
  EXPECT_EQ(io::live_temporaries(), 0u);
  {
    io::LiveTemporary a(dir / "x.tmp1"), b;
    b = std::move(a);  // moved, not doubled
    EXPECT_EQ(io::live_temporaries(), 1u);
  }
  EXPECT_EQ(io::live_temporaries(), 0u);
}

// SIGTERM or SIGINT in the middle of a write: the handler unlinks the live temporaries, keeps the
// old target, says so and exits 128 + the signal (checked in a child process).
TEST(AtomicWrite, ASignalRemovesTheLiveTemporaries) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  for (int sig : {SIGTERM, SIGINT}) {
    const fs::path dir = folder() / std::to_string(sig);
    fs::create_directories(dir);
    put(dir / "out.txt", "old");
    EXPECT_EXIT(
        {
          io::remove_temporaries_on_signals("writer");
          io::write_all_atomically({dir / "new.txt", dir / "out.txt"},
                                   [&](std::size_t i, const fs::path& tmp) {
                                     put(tmp, "partial");
                                     if (i == 1) std::raise(sig);
                                   });
        },
        ::testing::ExitedWithCode(128 + sig),
        std::string("writer: stopped by ") + (sig == SIGTERM ? "SIGTERM" : "SIGINT"));
    EXPECT_EQ(listing(dir), std::set<std::string>{"out.txt"});
    EXPECT_EQ(get(dir / "out.txt"), "old");
  }
}
