// The process group's collectives at any rank count (tests/mpi: 1, 2, 4 ranks).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include "csph/parallel/comm.hpp"

using csph::par::Comm;

TEST(Comm, ReductionsAgreeWithTheSerialFormulas) {
  const Comm& c = Comm::world();
  const int r = c.rank(), p = c.size();
  EXPECT_EQ(c.sum(std::int64_t{r + 1}), std::int64_t{p} * (p + 1) / 2);
  EXPECT_DOUBLE_EQ(c.min(10.0 - r), 10.0 - (p - 1));
  EXPECT_DOUBLE_EQ(c.max(static_cast<double>(r)), p - 1.0);
  EXPECT_EQ(c.exclusive_scan(std::int64_t{r + 1}), std::int64_t{r} * (r + 1) / 2);
  EXPECT_TRUE(c.any(r == p - 1));
  EXPECT_FALSE(c.any(false));
  const auto g = c.allgather(std::int64_t{3 * r});
  ASSERT_EQ(static_cast<int>(g.size()), p);
  for (int k = 0; k < p; ++k) EXPECT_EQ(g[k], 3 * k);
  const auto [v, who] = c.argmin(r == p / 2 ? -1.0 : 1.0);
  EXPECT_EQ(v, -1.0);
  EXPECT_EQ(who, p / 2);
}

TEST(Comm, FailureOfOneRankReachesEveryRank) {
  const Comm& c = Comm::world();
  const int last = c.size() - 1;
  const std::string msg =
      c.agree_failure(c.rank() == last ? fmt::format("rank {}", last) : std::string());
  EXPECT_EQ(msg, fmt::format("rank {}", last));
  EXPECT_EQ(c.agree_failure(""), "");
  // The lowest failing rank's message wins on every rank.
  EXPECT_EQ(c.agree_failure(fmt::format("r{}", c.rank())), "r0");
}
