// GoogleTest main for the MPI tests: MPI around the tests, and only rank 0 prints the report
// (a failure on any rank fails the process, so mpirun's exit status carries it).
#include <gtest/gtest.h>

#include "csph/parallel/comm.hpp"

int main(int argc, char** argv) {
  setenv("CSPH_MPI", "1", 1);
  csph::par::Comm::init(&argc, &argv);
  ::testing::InitGoogleTest(&argc, argv);
  if (!csph::par::Comm::world().root()) {
    auto& listeners = ::testing::UnitTest::GetInstance()->listeners();
    delete listeners.Release(listeners.default_result_printer());
  }
  const int rc = RUN_ALL_TESTS();
  // Every rank's verdict: a test that failed on rank 3 only must fail the run.
  const bool any = csph::par::Comm::world().any(rc != 0);
  csph::par::Comm::finalize();
  return any ? 1 : 0;
}
