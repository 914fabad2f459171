// The run directory's lock and clearing, probes.csv at a restart, the output estimate (E141) and
// the interrupt flag (simulation/run_dir.hpp, core/interrupt.hpp; issue 12 items 4, 5, 10).
#include <gtest/gtest.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "csph/core/interrupt.hpp"
#include "csph/core/require.hpp"
#include "csph/simulation/run_dir.hpp"

namespace fs = std::filesystem;

namespace csph {
namespace {

fs::path fresh_dir(const char* name) {
  const fs::path d =
      fs::temp_directory_path() / ("csph_test_run_dir_" + std::to_string(getpid()) + "_" + name);
  fs::remove_all(d);
  return d;
}

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(RunDirLock, SecondHolderRefusedWithPid) {
  const fs::path d = fresh_dir("lock");
  {
    const RunDirLock a = RunDirLock::acquire(d.string());
    EXPECT_EQ(read(d / ".csph.lock"), std::to_string(getpid()) + "\n");
    // flock belongs to the open file: a second acquire, even in this process, is refused.
    try {
      RunDirLock::acquire(d.string());
      ADD_FAILURE() << "second lock taken";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("PID " + std::to_string(getpid())), std::string::npos)
          << e.what();
    }
  }
  EXPECT_NO_THROW(RunDirLock::acquire(d.string()));  // released with the first
  fs::remove_all(d);
}

TEST(RunDir, ClearRemovesOnlyCsphOutputs) {
  const fs::path d = fresh_dir("clear");
  fs::create_directories(d / "snapshots");
  fs::create_directories(d / "checkpoints");
  for (const char* f : {"snapshots/snap_000000.h5", "checkpoints/ckpt_000001.h5", "probes.csv",
                        "summary.json", "log.txt", "used_deck.toml", "snapshots.xdmf", "mine.txt"})
    std::ofstream(d / f) << "x";
  EXPECT_EQ(clear_run_outputs(d.string()), 7);
  EXPECT_TRUE(fs::exists(d / "mine.txt"));
  EXPECT_FALSE(fs::exists(d / "snapshots"));
  EXPECT_FALSE(fs::exists(d / "summary.json"));
  EXPECT_EQ(clear_run_outputs(d.string()), 0);
  fs::remove_all(d);
}

TEST(RunDir, CutProbesCsv) {
  const fs::path d = fresh_dir("probes");
  fs::create_directories(d);
  const fs::path p = d / "probes.csv";
  const std::string head = "time_us,a", rows = head + "\n0,1\n0.1,2\n";
  std::ofstream(p) << rows << "0.2,3\n0.3,";  // a row after the checkpoint and half a row
  ASSERT_TRUE(cut_probes_csv(p.string(), static_cast<std::int64_t>(rows.size()), head));
  EXPECT_EQ(read(p), rows);
  EXPECT_FALSE(cut_probes_csv(p.string(), static_cast<std::int64_t>(rows.size()) + 1, head));
  EXPECT_FALSE(cut_probes_csv(p.string(), 5, "time_us,b"));  // another deck's header
  EXPECT_FALSE(cut_probes_csv(p.string(), -1, head));        // no length recorded
  EXPECT_EQ(read(p), rows);                                  // refused: untouched
  fs::remove_all(d);
}

TEST(RunDir, OutputEstimateE141) {
  SimulationConfig c;
  c.run.t_end = 1.0;
  c.output.snapshot_times = {0.5};
  c.output.snapshot_every = 0.25;
  c.output.checkpoint_every = 0.5;
  // 2 (initial, final) + 1 listed + 4 every + 2 checkpoints = 9 files of 100 x 8 bytes.
  EXPECT_DOUBLE_EQ(estimate_output_bytes(c, 100, 8), 9 * 800.0);
  EXPECT_GT(free_bytes(fs::temp_directory_path().string()), 0);
}

TEST(Interrupt, FlagAndThrow) {
  {
    const InterruptGuard g;
    EXPECT_EQ(interrupt_signal(), 0);
    EXPECT_NO_THROW(throw_if_interrupted("nothing"));
    std::raise(SIGHUP);
    EXPECT_EQ(interrupt_signal(), SIGHUP);
    try {
      throw_if_interrupted("the test loop");
      ADD_FAILURE() << "no Interrupted";
    } catch (const Interrupted& e) {
      EXPECT_EQ(e.signal(), SIGHUP);
      EXPECT_STREQ(e.what(), "interrupted by signal 1 during the test loop");
    }
  }
  const InterruptGuard again;  // a new outermost guard starts clear
  EXPECT_EQ(interrupt_signal(), 0);
}

}  // namespace
}  // namespace csph
